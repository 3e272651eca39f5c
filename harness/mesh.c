#include "mesh.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cglm/cglm.h>
#include <meshoptimizer.h>

void npr_mesh_free(npr_mesh *m)
{
    free(m->positions);
    free(m->normals);
    free(m->indices);
    memset(m, 0, sizeof *m);
}

/* Applies a meshoptimizer remap to every per-vertex array of m. */
static int remap(npr_mesh *m, const unsigned int *map, size_t new_count)
{
    float *p = malloc(new_count * 3 * sizeof *p);
    float *n = m->normals ? malloc(new_count * 3 * sizeof *n) : NULL;
    if (!p || (m->normals && !n)) {
        free(p);
        free(n);
        return -1;
    }
    size_t ic = (size_t)m->face_count * 3;
    meshopt_remapVertexBuffer(p, m->positions, m->vertex_count,
                              3 * sizeof(float), map);
    if (n)
        meshopt_remapVertexBuffer(n, m->normals, m->vertex_count,
                                  3 * sizeof(float), map);
    meshopt_remapIndexBuffer(m->indices, m->indices, ic, map);
    free(m->positions);
    free(m->normals);
    m->positions = p;
    m->normals = n;
    m->vertex_count = (uint32_t)new_count;
    return 0;
}

int npr_mesh_weld_exact(npr_mesh *m)
{
    if (m->vertex_count == 0 || m->face_count == 0)
        return 0;
    unsigned int *map = malloc(m->vertex_count * sizeof *map);
    if (!map)
        return -1;
    size_t ic = (size_t)m->face_count * 3;
    size_t n = meshopt_generateVertexRemap(map, m->indices, ic, m->positions,
                                           m->vertex_count, 3 * sizeof(float));
    int rc = remap(m, map, n);
    free(map);
    return rc;
}

void npr_mesh_normalise(npr_mesh *m)
{
    if (m->vertex_count == 0)
        return;
    double lo[3] = {DBL_MAX, DBL_MAX, DBL_MAX};
    double hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
    for (uint32_t v = 0; v < m->vertex_count; v++)
        for (int k = 0; k < 3; k++) {
            double x = m->positions[3 * v + k];
            lo[k] = x < lo[k] ? x : lo[k];
            hi[k] = x > hi[k] ? x : hi[k];
        }
    double c[3], r2 = 0;
    for (int k = 0; k < 3; k++)
        c[k] = 0.5 * (lo[k] + hi[k]);
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        double d2 = 0;
        for (int k = 0; k < 3; k++) {
            double d = m->positions[3 * v + k] - c[k];
            d2 += d * d;
        }
        r2 = d2 > r2 ? d2 : r2;
    }
    double r = sqrt(r2);
    double s = r > 0 ? 1.0 / r : 1.0;
    for (uint32_t v = 0; v < m->vertex_count; v++)
        for (int k = 0; k < 3; k++)
            m->positions[3 * v + k] =
                (float)((m->positions[3 * v + k] - c[k]) * s);
    m->model_scale = r;
    memcpy(m->model_center, c, sizeof c);
}

int npr_mesh_vertex_normals(npr_mesh *m)
{
    float *n = calloc((size_t)m->vertex_count * 3 + 1, sizeof *n);
    if (!n)
        return -1;
    for (uint32_t f = 0; f < m->face_count; f++) {
        const uint32_t *t = &m->indices[3 * f];
        vec3 e1, e2, cr;
        glm_vec3_sub(&m->positions[3 * t[1]], &m->positions[3 * t[0]], e1);
        glm_vec3_sub(&m->positions[3 * t[2]], &m->positions[3 * t[0]], e2);
        /* |cross| is twice the face's area: the area weighting. */
        glm_vec3_cross(e1, e2, cr);
        for (int k = 0; k < 3; k++)
            glm_vec3_add(&n[3 * t[k]], cr, &n[3 * t[k]]);
    }
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        float *nv = &n[3 * v];
        float len = glm_vec3_norm(nv);
        if (!(len > 0.0f) || !isfinite(len)) {
            glm_vec3_copy(&m->positions[3 * v], nv);
            len = glm_vec3_norm(nv);
            if (!(len > 0.0f) || !isfinite(len)) {
                glm_vec3_copy((vec3){0.0f, 0.0f, 1.0f}, nv);
                len = 1.0f;
            }
        }
        glm_vec3_scale(nv, 1.0f / len, nv);
    }
    free(m->normals);
    m->normals = n;
    return 0;
}

/* An undirected edge key (low vertex in the high word) and the direction in
 * which its face used it, for sorting. */
typedef struct edge_use {
    uint64_t key;
    int forward; /* 1 when the face went from the lower to the higher index */
} edge_use;

static int edge_use_cmp(const void *a, const void *b)
{
    uint64_t x = ((const edge_use *)a)->key, y = ((const edge_use *)b)->key;
    return (x > y) - (x < y);
}

static int face_degenerate(const npr_mesh *m, const uint32_t *t)
{
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
        return 1;
    vec3 e1, e2, cr;
    glm_vec3_sub(&m->positions[3 * t[1]], &m->positions[3 * t[0]], e1);
    glm_vec3_sub(&m->positions[3 * t[2]], &m->positions[3 * t[0]], e2);
    glm_vec3_cross(e1, e2, cr);
    return glm_vec3_norm2(cr) == 0.0f;
}

int npr_mesh_topology(npr_mesh *m)
{
    npr_mesh_stats s = {0};
    size_t n = 0;
    edge_use *uses = malloc(((size_t)m->face_count * 3 + 1) * sizeof *uses);
    if (!uses)
        return -1;
    for (uint32_t f = 0; f < m->face_count; f++) {
        const uint32_t *t = &m->indices[3 * f];
        s.degenerate_faces += (uint32_t)face_degenerate(m, t);
        vec3 cr;
        glm_vec3_cross(&m->positions[3 * t[1]], &m->positions[3 * t[2]], cr);
        s.signed_volume += glm_vec3_dot(&m->positions[3 * t[0]], cr) / 6.0;
        for (int k = 0; k < 3; k++) {
            uint32_t a = t[k], b = t[(k + 1) % 3];
            if (a == b)
                continue;
            uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
            uses[n].key = ((uint64_t)lo << 32) | hi;
            uses[n].forward = a < b;
            n++;
        }
    }
    qsort(uses, n, sizeof *uses, edge_use_cmp);
    s.oriented = 1;
    for (size_t i = 0; i < n;) {
        size_t j = i, fwd = 0;
        for (; j < n && uses[j].key == uses[i].key; j++)
            fwd += (size_t)uses[j].forward;
        size_t faces = j - i;
        s.edges++;
        if (faces == 1)
            s.border_edges++;
        else if (faces > 2)
            s.nonmanifold_edges++;
        else if (fwd != 1)
            s.oriented = 0;
        i = j;
    }
    s.closed = m->face_count > 0 && s.border_edges == 0 &&
               s.nonmanifold_edges == 0;
    free(uses);
    m->stats = s;
    return 0;
}

int npr_mesh_optimise(npr_mesh *m)
{
    if (m->face_count == 0)
        return 0;
    size_t ic = (size_t)m->face_count * 3;
    meshopt_optimizeVertexCache(m->indices, m->indices, ic, m->vertex_count);
    unsigned int *map = malloc(m->vertex_count * sizeof *map);
    if (!map)
        return -1;
    size_t n = meshopt_optimizeVertexFetchRemap(map, m->indices, ic,
                                                m->vertex_count);
    int rc = remap(m, map, n);
    free(map);
    return rc;
}

int npr_mesh_sphere(npr_mesh *m, int rings, int segments)
{
    assert(rings >= 2 && segments >= 3);
    memset(m, 0, sizeof *m);
    uint32_t nv = (uint32_t)((rings - 1) * segments + 2);
    uint32_t nf = (uint32_t)(2 * segments * (rings - 1));
    m->positions = malloc((size_t)nv * 3 * sizeof(float));
    m->indices = malloc((size_t)nf * 3 * sizeof(uint32_t));
    if (!m->positions || !m->indices) {
        npr_mesh_free(m);
        return -1;
    }
    float *p = m->positions;
    const double pi = 3.14159265358979323846;
    *p++ = 0, *p++ = 1, *p++ = 0; /* north pole: vertex 0 */
    for (int r = 1; r < rings; r++) {
        double th = pi * r / rings;
        for (int s = 0; s < segments; s++) {
            double ph = 2 * pi * s / segments;
            *p++ = (float)(sin(th) * cos(ph));
            *p++ = (float)cos(th);
            *p++ = (float)(-sin(th) * sin(ph));
        }
    }
    *p++ = 0, *p++ = -1, *p++ = 0; /* south pole: vertex nv - 1 */
    uint32_t *t = m->indices;
    for (int s = 0; s < segments; s++) {
        uint32_t a = 1 + (uint32_t)s, b = 1 + (uint32_t)((s + 1) % segments);
        *t++ = 0, *t++ = a, *t++ = b;
    }
    for (int r = 1; r < rings - 1; r++)
        for (int s = 0; s < segments; s++) {
            uint32_t s1 = (uint32_t)((s + 1) % segments);
            uint32_t a = 1 + (uint32_t)((r - 1) * segments + s);
            uint32_t b = 1 + (uint32_t)((r - 1) * segments) + s1;
            uint32_t c = a + (uint32_t)segments, d = b + (uint32_t)segments;
            *t++ = a, *t++ = c, *t++ = d;
            *t++ = a, *t++ = d, *t++ = b;
        }
    uint32_t base = 1 + (uint32_t)((rings - 2) * segments);
    for (int s = 0; s < segments; s++) {
        uint32_t a = base + (uint32_t)s;
        uint32_t b = base + (uint32_t)((s + 1) % segments);
        *t++ = a, *t++ = nv - 1, *t++ = b;
    }
    m->vertex_count = nv;
    m->face_count = nf;
    m->model_scale = 1.0;
    return 0;
}
