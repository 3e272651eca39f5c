/*
 * What the mesh tests share: a mesh built from arrays. Include after
 * <cmocka.h>.
 */
#ifndef NPR_MESH_TEST_H
#define NPR_MESH_TEST_H

#include <stdlib.h>
#include <string.h>

#include "mesh.h"

/* Builds m from copies of the arrays (so npr_mesh_free can own them). */
static inline void mesh_from(npr_mesh *m, const float *pos, uint32_t nv,
                             const uint32_t *idx, uint32_t nf)
{
    memset(m, 0, sizeof *m);
    m->positions = malloc((size_t)nv * 3 * sizeof(float) + 1);
    m->indices = malloc((size_t)nf * 3 * sizeof(uint32_t) + 1);
    assert_non_null(m->positions);
    assert_non_null(m->indices);
    if (nv)
        memcpy(m->positions, pos, (size_t)nv * 3 * sizeof(float));
    if (nf)
        memcpy(m->indices, idx, (size_t)nf * 3 * sizeof(uint32_t));
    m->vertex_count = nv;
    m->face_count = nf;
}

#endif
