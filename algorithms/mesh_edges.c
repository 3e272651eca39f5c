/*
 * Edges of a triangle mesh: adjacency, topology statistics, face normals
 * and creases.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cglm/cglm.h>

#include "mesh.h"

/* One face's use of an undirected edge, filed under its lower vertex. */
typedef struct edge_use {
    uint32_t hi, face;
} edge_use;

static int edge_use_cmp(const void *pa, const void *pb)
{
    const edge_use *a = pa, *b = pb;
    if (a->hi != b->hi)
        return (a->hi > b->hi) - (a->hi < b->hi);
    return (a->face > b->face) - (a->face < b->face);
}

/* Edge k of face t as (lo, hi). Returns 0 for an edge to skip: one of
 * zero length, or a second use of the one real edge of a face with a
 * repeated index, such as (a, a, b), which uses a-b once. */
static int face_edge(const uint32_t *t, int k, uint32_t *lo, uint32_t *hi)
{
    uint32_t p = t[k], q = t[(k + 1) % 3];
    if (p == q)
        return 0;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
        for (int j = 0; j < k; j++)
            if (t[j] != t[(j + 1) % 3])
                return 0;
    *lo = p < q ? p : q;
    *hi = p < q ? q : p;
    return 1;
}

/* Edge adjacency by a counting sort on the lower vertex, then an insertion
 * sort of each vertex's few uses by (higher vertex, face): linear in the
 * face count, and several times faster than qsort on the bunny. */
int npr_adjacency_build(const npr_mesh *m, npr_adjacency *a)
{
    memset(a, 0, sizeof *a);
    size_t nv = m->vertex_count, uses_max = (size_t)m->face_count * 3;
    uint32_t *start = calloc(nv + 2, sizeof *start);
    edge_use *uses = malloc((uses_max + 1) * sizeof *uses);
    if (!start || !uses) {
        free(start);
        free(uses);
        return -1;
    }
    for (uint32_t f = 0; f < m->face_count; f++)
        for (int k = 0; k < 3; k++) {
            uint32_t lo, hi;
            if (face_edge(&m->indices[3 * f], k, &lo, &hi))
                start[lo + 2]++;
        }
    for (size_t v = 2; v < nv + 2; v++)
        start[v] += start[v - 1];
    size_t n = start[nv + 1];
    for (uint32_t f = 0; f < m->face_count; f++)
        for (int k = 0; k < 3; k++) {
            uint32_t lo, hi;
            if (face_edge(&m->indices[3 * f], k, &lo, &hi))
                uses[start[lo + 1]++] = (edge_use){hi, f};
        }
    /* start[v] .. start[v + 1] now bound vertex v's uses. */
    size_t edges = 0;
    for (size_t v = 0; v < nv; v++) {
        edge_use *b = &uses[start[v]];
        size_t len = start[v + 1] - start[v];
        if (len > 16) /* a high-valence vertex: insertion sort is quadratic */
            qsort(b, len, sizeof *b, edge_use_cmp);
        for (size_t i = 1; len <= 16 && i < len; i++) {
            edge_use x = b[i];
            size_t j = i;
            for (; j > 0 && (b[j - 1].hi > x.hi ||
                             (b[j - 1].hi == x.hi && b[j - 1].face > x.face));
                 j--)
                b[j] = b[j - 1];
            b[j] = x;
        }
        for (size_t i = 0; i < len; i++)
            edges += i == 0 || b[i].hi != b[i - 1].hi;
    }
    a->edges = malloc((edges + 1) * sizeof *a->edges);
    a->faces = malloc((n + 1) * sizeof *a->faces);
    if (!a->edges || !a->faces) {
        free(start);
        free(uses);
        npr_adjacency_free(a);
        return -1;
    }
    for (size_t v = 0; v < nv; v++)
        for (size_t i = start[v]; i < start[v + 1]; i++) {
            if (i == start[v] || uses[i].hi != uses[i - 1].hi)
                a->edges[a->edge_count++] = (npr_edge){
                    (uint32_t)v, uses[i].hi, (uint32_t)i, 0};
            a->edges[a->edge_count - 1].count++;
            a->faces[i] = uses[i].face;
        }
    for (uint32_t i = 0; i < a->edge_count; i++) {
        a->border += a->edges[i].count == 1;
        a->nonmanifold += a->edges[i].count >= 3;
    }
    free(start);
    free(uses);
    return 0;
}

void npr_adjacency_free(npr_adjacency *a)
{
    free(a->edges);
    free(a->faces);
    memset(a, 0, sizeof *a);
}

double npr_face_cross_d(const npr_mesh *m, uint32_t f, double n[3])
{
    const uint32_t *t = &m->indices[3 * f];
    const float *p0 = &m->positions[3 * t[0]];
    const float *p1 = &m->positions[3 * t[1]];
    const float *p2 = &m->positions[3 * t[2]];
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) {
        e1[k] = (double)p1[k] - p0[k];
        e2[k] = (double)p2[k] - p0[k];
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    return sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

/* One rule for the statistics and the face normals, so that both call the
 * same faces degenerate. */
static int face_degenerate(const npr_mesh *m, uint32_t f)
{
    const uint32_t *t = &m->indices[3 * f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
        return 1;
    double n[3], len = npr_face_cross_d(m, f, n);
    return !(len > 0.0 && isfinite(len));
}

/* Six times the signed volume of the tetrahedron of face t and the
 * reference point o, in double and relative to o, so that it stays exact
 * far from the origin. */
static double tet_volume6(const float *pos, const float *o, const uint32_t *t)
{
    double a[3], b[3], c[3];
    for (int k = 0; k < 3; k++) {
        a[k] = (double)pos[3 * t[0] + k] - o[k];
        b[k] = (double)pos[3 * t[1] + k] - o[k];
        c[k] = (double)pos[3 * t[2] + k] - o[k];
    }
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) +
            a[1] * (b[2] * c[0] - b[0] * c[2]) +
            a[2] * (b[0] * c[1] - b[1] * c[0]));
}

/* 1 when face t runs from p straight to q. */
static int runs_forward(const uint32_t *t, uint32_t p, uint32_t q)
{
    for (int k = 0; k < 3; k++)
        if (t[k] == p && t[(k + 1) % 3] == q)
            return 1;
    return 0;
}

static uint32_t find_root(uint32_t *parent, uint32_t v)
{
    while (parent[v] != v) {
        parent[v] = parent[parent[v]]; /* path halving */
        v = parent[v];
    }
    return v;
}

int npr_mesh_topology(npr_mesh *m)
{
    npr_mesh_stats s = {0};
    npr_adjacency a;
    uint32_t *parent = malloc(((size_t)m->vertex_count + 1) * sizeof *parent);
    if (!parent || npr_adjacency_build(m, &a) != 0) {
        free(parent);
        return -1;
    }
    for (uint32_t v = 0; v < m->vertex_count; v++)
        parent[v] = v;
    for (uint32_t f = 0; f < m->face_count; f++) {
        const uint32_t *t = &m->indices[3 * f];
        s.degenerate_faces += (uint32_t)face_degenerate(m, f);
        s.signed_volume += tet_volume6(m->positions, m->positions, t);
        for (int k = 1; k < 3; k++) {
            uint32_t r0 = find_root(parent, t[0]), rk = find_root(parent, t[k]);
            if (r0 != rk)
                parent[rk] = r0;
        }
    }
    /* Components: distinct roots among the vertices that faces use. */
    uint8_t *used = calloc((size_t)m->vertex_count + 1, 1);
    if (!used) {
        free(parent);
        npr_adjacency_free(&a);
        return -1;
    }
    for (size_t i = 0; i < (size_t)m->face_count * 3; i++)
        used[m->indices[i]] = 1;
    for (uint32_t v = 0; v < m->vertex_count; v++)
        s.components += used[v] && find_root(parent, v) == v;

    s.signed_volume /= 6.0;
    s.edges = a.edge_count;
    s.border_edges = a.border;
    s.nonmanifold_edges = a.nonmanifold;
    for (uint32_t i = 0; i < a.edge_count; i++)
        s.misoriented_edges += (uint32_t)npr_edge_misoriented(m, &a, i);
    s.oriented = s.misoriented_edges == 0;
    s.closed = m->face_count > 0 && s.border_edges == 0 &&
               s.nonmanifold_edges == 0;
    free(used);
    free(parent);
    npr_adjacency_free(&a);
    m->stats = s;
    return 0;
}

void npr_mesh_face_normals(const npr_mesh *m, float *out)
{
    for (uint32_t f = 0; f < m->face_count; f++) {
        double n[3], len = npr_face_cross_d(m, f, n);
        int ok = !face_degenerate(m, f);
        float *o = &out[3 * f];
        for (int k = 0; k < 3; k++)
            o[k] = ok ? (float)(n[k] / len) : 0.0f;
    }
}

double npr_angle_deg(const float a[3], const float b[3])
{
    double c[3] = {(double)a[1] * b[2] - (double)a[2] * b[1],
                   (double)a[2] * b[0] - (double)a[0] * b[2],
                   (double)a[0] * b[1] - (double)a[1] * b[0]};
    double sine = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    double cosine = (double)a[0] * b[0] + (double)a[1] * b[1] +
                    (double)a[2] * b[2];
    if (sine == 0.0 && cosine == 0.0)
        return 0.0;
    return atan2(sine, cosine) * (180.0 / 3.14159265358979323846);
}

int npr_edge_misoriented(const npr_mesh *m, const npr_adjacency *a,
                         uint32_t e)
{
    const npr_edge *ed = &a->edges[e];
    if (ed->count != 2)
        return 0;
    const uint32_t *t0 = &m->indices[3 * a->faces[ed->first]];
    const uint32_t *t1 = &m->indices[3 * a->faces[ed->first + 1]];
    /* A face that has the edge runs it one way or the other. */
    return runs_forward(t0, ed->v0, ed->v1) ==
           runs_forward(t1, ed->v0, ed->v1);
}

int npr_creases_build(const npr_mesh *m, const npr_adjacency *a,
                      const float *face_normals, double degrees,
                      uint32_t **edges, uint32_t *count)
{
    *edges = NULL;
    *count = 0;
    uint32_t n = 0;
    uint32_t *list = malloc(((size_t)a->edge_count + 1) * sizeof *list);
    if (!list)
        return -1;
    for (uint32_t i = 0; i < a->edge_count; i++) {
        const npr_edge *e = &a->edges[i];
        if (e->count != 2)
            continue;
        const float *n0 = &face_normals[3 * a->faces[e->first]];
        const float *n1 = &face_normals[3 * a->faces[e->first + 1]];
        if (glm_vec3_norm2((float *)n0) == 0.0f ||
            glm_vec3_norm2((float *)n1) == 0.0f)
            continue;
        float flipped[3];
        if (npr_edge_misoriented(m, a, i)) {
            glm_vec3_negate_to((float *)n1, flipped);
            n1 = flipped;
        }
        if (npr_angle_deg(n0, n1) > degrees)
            list[n++] = i;
    }
    if (n == 0) {
        free(list);
        return 0;
    }
    *edges = list;
    *count = n;
    return 0;
}
