/*
 * silhouette.perframe: every kind of edge found again every frame, the
 * baseline the 2004 write-up improved on by caching borders and creases.
 * Per edge and per frame: its face count (border), its faces' winding
 * (misoriented), the crease test and the silhouette test, each as
 * algorithms/silhouette.h defines them, in single precision. The crease
 * test compares the normals' dot product with cos(crease), the cheap form
 * a per-frame loop would use; at exactly the threshold it can differ from
 * the harness's angle test by rounding. precision=double makes the
 * silhouette test npr_sil_test_d (the crease test stays in float).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "silhouette_common.h"

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    npr_sil_state *s;
    if (npr_sil_setup(scene, 0, &s, err, errlen) != 0)
        return -1;
    s->tested = 1.0;
    *state = s;
    return 0;
}

static float dot3(const float *a, const float *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cpu(void *state, const npr_frame *f)
{
    npr_sil_state *s = state;
    float cos_crease = (float)cos(s->crease * (3.14159265358979323846 /
                                              180.0));
    const npr_adjacency *a = s->adj;
    const npr_mesh *m = s->mesh;
    const float *fn = s->sm.normals;
    int dbl = s->precision == NPR_SIL_DOUBLE;
    npr_sil_view view;
    npr_sil_view_set(&view, f->eye, f->ortho);
    uint32_t n = 0, other = 0;
    for (uint32_t e = 0; e < a->edge_count; e++) {
        const npr_edge *ed = &a->edges[e];
        if (ed->count != 2) {
            s->others[other++] = e; /* border or non-manifold */
            continue;
        }
        const float *n0 = &fn[3 * a->faces[ed->first]];
        const float *n1 = &fn[3 * a->faces[ed->first + 1]];
        if (dot3(n0, n0) == 0.0f || dot3(n1, n1) == 0.0f)
            continue;
        float flip = npr_edge_misoriented(m, a, e) ? -1.0f : 1.0f;
        if (flip * dot3(n0, n1) < cos_crease)
            s->others[other++] = e;
        if (dbl) {
            if (npr_sil_test_d(&s->sm, e, &view))
                s->found[n++] = e;
            continue;
        }
        const float *p = &m->positions[3 * ed->v0];
        float v[3];
        for (int k = 0; k < 3; k++)
            v[k] = f->ortho ? f->eye[k] : f->eye[k] - p[k];
        float d0 = dot3(v, n0), d1 = flip * dot3(v, n1);
        int s0 = (d0 > 0.0f) - (d0 < 0.0f), s1 = (d1 > 0.0f) - (d1 < 0.0f);
        if (s0 * s1 <= 0)
            s->found[n++] = e;
    }
    s->found_count = n;
    s->others_count = other;
    s->dirty = 1;
}

const npr_variant npr_variant_silhouette_perframe = {
    .name = "silhouette.perframe",
    NPR_SIL_CPU_VARIANT,
    .summary = "borders, creases and silhouettes all recomputed every frame "
               "(the baseline before caching)",
    .cite = "Markosian et al. 1997, SIGGRAPH (the silhouette test)",
    .params = npr_sil_precision_params,
    .needs = NPR_SIL_NEEDS,
    .exact = 1,
    .setup = setup,
    .cpu = cpu,
};
