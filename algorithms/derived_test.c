/*
 * A derived item for the harness's own tests (tests/test_extension.c):
 * each vertex's distance to the model's centre, the origin of the unit
 * sphere models are normalised into. It shows that an item is one file
 * and one line of algorithms/derived_list.h.
 */
#include <math.h>
#include <stdlib.h>

#include "derived.h"

static int centre_distance_build(const npr_derived_input *in, void **out,
                                 size_t *bytes)
{
    const npr_mesh *m = in->mesh;
    size_t n = (size_t)m->vertex_count + 1;
    float *d = malloc(n * sizeof *d);
    if (!d)
        return -1;
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        const float *p = m->positions + 3 * (size_t)v;
        d[v] = sqrtf(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    }
    *out = d;
    *bytes = n * sizeof *d;
    return 0;
}

const npr_derived_item npr_item_test_centre_distance = {
    .name = "test_centre_distance",
    .build = centre_distance_build,
    .free = free,
};
