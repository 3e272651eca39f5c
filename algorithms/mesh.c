#include "mesh.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cglm/cglm.h>
#include <meshoptimizer.h>

#include "check.h"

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

/* The bounding box of m's positions (m must have vertices). */
static void bounds(const npr_mesh *m, double lo[3], double hi[3])
{
    for (int k = 0; k < 3; k++) {
        lo[k] = DBL_MAX;
        hi[k] = -DBL_MAX;
    }
    for (uint32_t v = 0; v < m->vertex_count; v++)
        for (int k = 0; k < 3; k++) {
            double x = m->positions[3 * v + k];
            lo[k] = x < lo[k] ? x : lo[k];
            hi[k] = x > hi[k] ? x : hi[k];
        }
}

/* Grid cells for welding: a key from integer cell coordinates. */
static uint64_t cell_key(int64_t x, int64_t y, int64_t z)
{
    /* 21 bits a coordinate, wrapped: distinct cells may share a key, which
     * only costs a distance test. */
    return ((uint64_t)(x & 0x1fffff) << 42) | ((uint64_t)(y & 0x1fffff) << 21) |
           (uint64_t)(z & 0x1fffff);
}

static uint64_t mix64(uint64_t k)
{
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    return k;
}

/* Tolerance welding, written here because meshoptimizer merges only exact
 * duplicates: a hash grid of cells one tolerance wide, so that every vertex
 * within the tolerance of v lies in v's cell or one of its 26 neighbours. */
int npr_mesh_weld(npr_mesh *m, double relative)
{
    if (npr_mesh_weld_exact(m) != 0)
        return -1;
    if (m->vertex_count == 0 || relative <= 0.0)
        return 0;
    double lo[3], hi[3];
    bounds(m, lo, hi);
    double diag = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) +
                       (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]));
    double tol = relative * diag;
    if (!(tol > 0.0) || !isfinite(tol))
        return 0;

    size_t nv = m->vertex_count, cap = 1;
    while (cap < 2 * nv)
        cap <<= 1;
    /* Open addressing: slot -> first vertex of a chain of vertices whose
     * cells share the key; next[] links the chain. */
    uint32_t *slot = malloc(cap * sizeof *slot);
    uint64_t *slot_key = malloc(cap * sizeof *slot_key);
    uint32_t *next = malloc(nv * sizeof *next);
    unsigned int *map = malloc(nv * sizeof *map);
    if (!slot || !slot_key || !next || !map) {
        free(slot);
        free(slot_key);
        free(next);
        free(map);
        return -1;
    }
    memset(slot, 0xff, cap * sizeof *slot);
    uint32_t kept = 0;
    for (uint32_t v = 0; v < nv; v++) {
        const float *p = &m->positions[3 * v];
        int64_t c[3];
        for (int k = 0; k < 3; k++)
            c[k] = (int64_t)floor((p[k] - lo[k]) / tol);
        uint32_t found = UINT32_MAX;
        for (int dx = -1; dx <= 1 && found == UINT32_MAX; dx++)
            for (int dy = -1; dy <= 1 && found == UINT32_MAX; dy++)
                for (int dz = -1; dz <= 1 && found == UINT32_MAX; dz++) {
                    uint64_t key = cell_key(c[0] + dx, c[1] + dy, c[2] + dz);
                    size_t h = mix64(key) & (cap - 1);
                    for (; slot[h] != UINT32_MAX; h = (h + 1) & (cap - 1)) {
                        if (slot_key[h] != key)
                            continue;
                        for (uint32_t u = slot[h]; u != UINT32_MAX;
                             u = next[u]) {
                            double d2 = 0.0;
                            for (int k = 0; k < 3; k++) {
                                double d = (double)p[k] -
                                           m->positions[3 * u + k];
                                d2 += d * d;
                            }
                            if (d2 <= tol * tol) {
                                found = u;
                                break;
                            }
                        }
                        break;
                    }
                }
        if (found != UINT32_MAX) {
            map[v] = map[found];
            continue;
        }
        map[v] = kept++;
        uint64_t key = cell_key(c[0], c[1], c[2]);
        size_t h = mix64(key) & (cap - 1);
        while (slot[h] != UINT32_MAX && slot_key[h] != key)
            h = (h + 1) & (cap - 1);
        next[v] = slot[h]; /* UINT32_MAX when the slot was empty */
        slot[h] = v;
        slot_key[h] = key;
    }
    int rc = kept < nv ? remap(m, map, kept) : 0;
    free(slot);
    free(slot_key);
    free(next);
    free(map);
    return rc;
}

int npr_mesh_validate(const npr_mesh *m, char *err, size_t errlen)
{
    for (uint32_t v = 0; v < m->vertex_count; v++)
        for (int k = 0; k < 3; k++)
            if (!isfinite(m->positions[3 * v + k])) {
                snprintf(err, errlen, "vertex %u has a NaN or infinite "
                         "coordinate", v);
                return -1;
            }
    for (size_t i = 0; i < (size_t)m->face_count * 3; i++)
        if (m->indices[i] >= m->vertex_count) {
            snprintf(err, errlen, "face %zu uses vertex %u of %u", i / 3,
                     m->indices[i], m->vertex_count);
            return -1;
        }
    return 0;
}

void npr_mesh_normalise(npr_mesh *m)
{
    if (m->vertex_count == 0)
        return;
    double lo[3], hi[3];
    bounds(m, lo, hi);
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

/* The vertices in the order the first n indices first use them
 * (meshoptimizer's fetch order), those no index uses dropped. */
static int fetch_order(npr_mesh *m, size_t n)
{
    unsigned int *map = malloc((m->vertex_count + 1) * sizeof *map);
    if (!map)
        return -1;
    size_t kept = meshopt_optimizeVertexFetchRemap(map, m->indices, n,
                                                   m->vertex_count);
    int rc = remap(m, map, kept);
    free(map);
    return rc;
}

int npr_mesh_optimise(npr_mesh *m)
{
    if (m->face_count == 0)
        return 0;
    size_t ic = (size_t)m->face_count * 3;
    meshopt_optimizeVertexCache(m->indices, m->indices, ic, m->vertex_count);
    return fetch_order(m, ic);
}

int npr_mesh_optimise_overdraw(npr_mesh *m, float threshold)
{
    if (m->face_count == 0)
        return 0;
    size_t ic = (size_t)m->face_count * 3;
    meshopt_optimizeVertexCache(m->indices, m->indices, ic, m->vertex_count);
    /* In place: meshoptimizer copies the indices first when dst is src. */
    meshopt_optimizeOverdraw(m->indices, m->indices, ic, m->positions,
                             m->vertex_count, 3 * sizeof(float), threshold);
    return fetch_order(m, ic);
}

int npr_mesh_simplify(npr_mesh *m, double ratio, double *error)
{
    assert(!m->normals);
    *error = 0.0;
    if (ratio >= 1.0 || m->face_count == 0)
        return 0;
    size_t ic = (size_t)m->face_count * 3;
    size_t target = (size_t)(ratio * (double)m->face_count) * 3;
    unsigned int *dst = malloc(ic * sizeof *dst);
    if (!dst)
        return -1;
    float err = 0.0f;
    /* target_error 1: stop at the face count, not at an error bound. */
    size_t n = meshopt_simplify(dst, m->indices, ic, m->positions,
                                m->vertex_count, 3 * sizeof(float), target,
                                1.0f, 0, &err);
    memcpy(m->indices, dst, n * sizeof *dst);
    free(dst);
    m->face_count = (uint32_t)(n / 3);
    *error = err;
    return fetch_order(m, n); /* and drops the vertices no face uses */
}

double npr_mesh_extent(const npr_mesh *m)
{
    if (m->vertex_count == 0)
        return 0.0;
    return meshopt_simplifyScale(m->positions, m->vertex_count,
                                 3 * sizeof(float));
}

int npr_mesh_simplify_to_error(const npr_mesh *src, double target,
                               npr_mesh *dst, double *error)
{
    memset(dst, 0, sizeof *dst);
    *error = 0.0;
    size_t ic = (size_t)src->face_count * 3;
    dst->positions = malloc(((size_t)src->vertex_count * 3 + 1) *
                            sizeof(float));
    dst->indices = malloc((ic + 1) * sizeof *dst->indices);
    if (!dst->positions || !dst->indices) {
        npr_mesh_free(dst);
        return -1;
    }
    memcpy(dst->positions, src->positions,
           (size_t)src->vertex_count * 3 * sizeof(float));
    dst->vertex_count = src->vertex_count;
    dst->model_scale = src->model_scale;
    memcpy(dst->model_center, src->model_center, sizeof dst->model_center);
    dst->source = src->source;
    float err = 0.0f;
    /* target_index_count 0: as far as the error allows. */
    size_t n = meshopt_simplify(dst->indices, src->indices, ic,
                                src->positions, src->vertex_count,
                                3 * sizeof(float), 0, (float)target, 0, &err);
    dst->face_count = (uint32_t)(n / 3);
    *error = err;
    if (fetch_order(dst, n) != 0) { /* and drops the vertices no face uses */
        npr_mesh_free(dst);
        return -1;
    }
    return 0;
}

int npr_mesh_sphere(npr_mesh *m, int rings, int segments)
{
    /* The counts below assume these: with one ring the pole fans would
     * write faces that were never allocated. */
    NPR_CHECK(rings >= 2 && segments >= 3, "sphere of %d rings, %d segments",
              rings, segments);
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
