/*
 * Face binning and splitting at tone-band boundaries: the 2004 program's
 * pencil shading, CPU half (see pencil_bins.h).
 */
#include "pencil_bins.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cel.h"
#include "check.h"

double npr_bins_boundary(int k, int levels)
{
    return (float)((double)k / levels);
}

int npr_bins_band(float t, int levels)
{
    int k = npr_cel_level_of_tone(t, levels);
    /* A float boundary that rounded below k/L takes the tone up. */
    if (k + 1 < levels && (double)t >= npr_bins_boundary(k + 1, levels))
        k++;
    return k;
}

/* The end of corner c's edge other than corner c itself. */
static uint32_t next_corner(const npr_mesh *m, size_t c)
{
    return m->indices[c - c % 3 + (c % 3 + 1) % 3];
}

/* Numbers m's edges (vertex pairs, either way round) and fills
 * b->face_edge. Each vertex has a run of slots, one per corner whose edge
 * it is the lower end of; an edge takes the first slot of its lower end's
 * run that is empty or already holds its upper end, so a face's edge is
 * found by a scan of a few slots. Returns 0 or -1 (memory). */
static int number_edges(npr_bins *b, const npr_mesh *m)
{
    size_t nf = m->face_count, nv = m->vertex_count;
    uint32_t *run = calloc(nv + 1, sizeof *run);
    uint32_t *upper = malloc((3 * nf + 1) * sizeof *upper);
    uint32_t *id = malloc((3 * nf + 1) * sizeof *id);
    b->face_edge = malloc((3 * nf + 1) * sizeof *b->face_edge);
    int rc = -1;
    if (!run || !upper || !id || !b->face_edge)
        goto done;
    for (size_t c = 0; c < 3 * nf; c++) {
        uint32_t i = m->indices[c], j = next_corner(m, c);
        run[(i < j ? i : j) + 1]++;
    }
    for (size_t v = 0; v < nv; v++)
        run[v + 1] += run[v];
    memset(upper, 0xff, (3 * nf + 1) * sizeof *upper);
    uint32_t edges = 0;
    for (size_t c = 0; c < 3 * nf; c++) {
        uint32_t i = m->indices[c], j = next_corner(m, c);
        uint32_t lo = i < j ? i : j, hi = i < j ? j : i;
        uint32_t r = run[lo];
        /* The run has a slot for this corner, so the scan stops in it. */
        while (upper[r] != UINT32_MAX && upper[r] != hi)
            r++;
        if (upper[r] == UINT32_MAX) {
            upper[r] = hi;
            id[r] = edges++;
        }
        b->face_edge[c] = id[r];
    }
    b->edge_count = edges;
    b->edge_cut = malloc(((size_t)edges + 1) * sizeof *b->edge_cut);
    rc = b->edge_cut ? 0 : -1;
done:
    free(run);
    free(upper);
    free(id);
    return rc;
}

int npr_bins_init(npr_bins *b, const npr_mesh *m, int levels)
{
    NPR_CHECK(levels >= 1 && levels <= NPR_BINS_MAX_LEVELS,
              "pencil bins levels %d", levels);
    memset(b, 0, sizeof *b);
    b->levels = levels;
    b->vertex_count = m->vertex_count;
    b->tone = malloc(((size_t)m->vertex_count + 1) * sizeof *b->tone);
    b->band = malloc((size_t)m->vertex_count + 1);
    if (!b->tone || !b->band || number_edges(b, m) != 0) {
        npr_bins_free(b);
        return -1;
    }
    /* Most faces of a smooth mesh lie in one band: start each bin at an
     * even share of the faces and let the splits grow what they need. */
    for (int k = 0; k < levels; k++) {
        b->bin_cap[k] = 3 * ((size_t)m->face_count / (size_t)levels + 16);
        b->bin[k] = malloc(b->bin_cap[k] * sizeof *b->bin[k]);
        if (!b->bin[k]) {
            npr_bins_free(b);
            return -1;
        }
    }
    return 0;
}

void npr_bins_free(npr_bins *b)
{
    free(b->tone);
    free(b->band);
    free(b->face_edge);
    free(b->edge_cut);
    for (int k = 0; k < NPR_BINS_MAX_LEVELS; k++)
        free(b->bin[k]);
    free(b->new_pos);
    free(b->new_nrm);
    free(b->new_tone);
    free(b->new_edge);
    memset(b, 0, sizeof *b);
}

void npr_bins_tones(npr_bins *b, const npr_mesh *m, const float l[3])
{
    const float *restrict n = m->normals;
    float *restrict t = b->tone;
    float lx = l[0], ly = l[1], lz = l[2];
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        float x = 0.5f * (1.0f + n[3 * v] * lx + n[3 * v + 1] * ly +
                          n[3 * v + 2] * lz);
        /* As the shaders: a NaN goes to 0, not through. */
        t[v] = x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;
    }
}

static int grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap)
        return 0;
    size_t c = *cap ? *cap : 64;
    while (c < need)
        c *= 2;
    void *q = realloc(*p, c * elem);
    if (!q)
        return -1;
    *p = q;
    *cap = c;
    return 0;
}

static int grow_new(npr_bins *b, size_t need)
{
    if (need <= b->new_cap)
        return 0;
    size_t c = b->new_cap ? b->new_cap : 256;
    while (c < need)
        c *= 2;
    float *p = realloc(b->new_pos, c * 3 * sizeof *p);
    if (p)
        b->new_pos = p;
    float *n = realloc(b->new_nrm, c * 3 * sizeof *n);
    if (n)
        b->new_nrm = n;
    float *t = realloc(b->new_tone, c * sizeof *t);
    if (t)
        b->new_tone = t;
    uint32_t *e = realloc(b->new_edge, c * 2 * sizeof *e);
    if (e)
        b->new_edge = e;
    if (!p || !n || !t || !e)
        return -1;
    b->new_cap = c;
    return 0;
}

/* A vertex of a face's boundary ring: its index (a mesh vertex or a new
 * one) and its tone, exact for new vertices (the boundary itself). */
typedef struct ring_vertex {
    uint32_t index;
    double tone;
} ring_vertex;

/* The point of edge (i, j) at tone c, c strictly between their tones,
 * appended as a new vertex. i < j whichever way the face runs, so the
 * edge's other face computes the same bits. */
static uint32_t cut_edge(npr_bins *b, const npr_mesh *m, uint32_t i,
                         uint32_t j, double c)
{
    if (i > j) {
        uint32_t s = i;
        i = j;
        j = s;
    }
    double ti = b->tone[i], tj = b->tone[j];
    double s = (c - ti) / (tj - ti);
    const float *pi = m->positions + 3 * (size_t)i;
    const float *pj = m->positions + 3 * (size_t)j;
    const float *ni = m->normals + 3 * (size_t)i;
    const float *nj = m->normals + 3 * (size_t)j;
    uint32_t k = b->new_count++;
    double n[3], len = 0.0;
    for (int a = 0; a < 3; a++) {
        b->new_pos[3 * k + a] = (float)(pi[a] + s * ((double)pj[a] - pi[a]));
        n[a] = ni[a] + s * ((double)nj[a] - ni[a]);
        len += n[a] * n[a];
    }
    len = len > 0.0 ? 1.0 / sqrt(len) : 0.0;
    for (int a = 0; a < 3; a++)
        b->new_nrm[3 * k + a] = (float)(n[a] * len);
    b->new_tone[k] = (float)c;
    b->new_edge[2 * k] = i;
    b->new_edge[2 * k + 1] = j;
    return b->vertex_count + k;
}

static int push(npr_bins *b, int k, uint32_t i0, uint32_t i1, uint32_t i2)
{
    if (b->bin_len[k] + 3 > b->bin_cap[k] &&
        grow((void **)&b->bin[k], &b->bin_cap[k], b->bin_len[k] + 3,
             sizeof *b->bin[k]) != 0)
        return -1;
    uint32_t *o = b->bin[k] + b->bin_len[k];
    o[0] = i0;
    o[1] = i1;
    o[2] = i2;
    b->bin_len[k] += 3;
    return 0;
}

/* Splits face f (corners v = m's indices of f), whose bands run from lo
 * to hi > lo. */
static int split_face(npr_bins *b, const npr_mesh *m, size_t f, int lo,
                      int hi)
{
    const int L = b->levels;
    const uint32_t *v = m->indices + 3 * f;
    ring_vertex ring[3 + 3 * NPR_BINS_MAX_LEVELS];
    int n = 0;
    if (grow_new(b, b->new_count + 3 * (size_t)(hi - lo)) != 0)
        return -1;
    /* Walk the face's vertices; between two neighbours, a new vertex at
     * every boundary strictly between their tones, in walking order. */
    for (int e = 0; e < 3; e++) {
        uint32_t a = v[e], c = v[(e + 1) % 3];
        double ta = b->tone[a], tc = b->tone[c];
        ring[n++] = (ring_vertex){a, ta};
        if (b->copy_cuts) {
            /* The 2004 program's own copies, made in walking order. */
            if (ta < tc) {
                for (int k = lo + 1; k <= hi; k++) {
                    double t = npr_bins_boundary(k, L);
                    if (t > ta && t < tc)
                        ring[n++] =
                            (ring_vertex){cut_edge(b, m, a, c, t), t};
                }
            } else if (ta > tc) {
                for (int k = hi; k > lo; k--) {
                    double t = npr_bins_boundary(k, L);
                    if (t > tc && t < ta)
                        ring[n++] =
                            (ring_vertex){cut_edge(b, m, a, c, t), t};
                }
            }
            continue;
        }
        if (ta == tc)
            continue;
        /* The edge's boundaries, in rising tone k0 .. k1: those strictly
         * between its end tones, which the face's lo .. hi always hold. */
        double tlo = ta < tc ? ta : tc, thi = ta < tc ? tc : ta;
        int k0 = lo + 1, k1 = hi;
        while (k0 <= hi && !(npr_bins_boundary(k0, L) > tlo))
            k0++;
        while (k1 >= k0 && !(npr_bins_boundary(k1, L) < thi))
            k1--;
        if (k1 < k0)
            continue;
        uint32_t *cut = &b->edge_cut[b->face_edge[3 * f + e]];
        if (*cut == UINT32_MAX) {
            /* The edge's first face makes its cuts, in rising tone
             * whichever way the face walks it. */
            *cut = b->vertex_count + b->new_count;
            for (int k = k0; k <= k1; k++)
                cut_edge(b, m, a, c, npr_bins_boundary(k, L));
        }
        if (ta < tc)
            for (int k = k0; k <= k1; k++)
                ring[n++] = (ring_vertex){*cut + (uint32_t)(k - k0),
                                          npr_bins_boundary(k, L)};
        else
            for (int k = k1; k >= k0; k--)
                ring[n++] = (ring_vertex){*cut + (uint32_t)(k - k0),
                                          npr_bins_boundary(k, L)};
    }
    /* Band k's piece: the ring's vertices with tones in [k/L, (k+1)/L], in
     * ring order (the piece is convex and its vertices lie on the face's
     * boundary), fanned. */
    for (int k = lo; k <= hi; k++) {
        double t0 = npr_bins_boundary(k, L),
               t1 = npr_bins_boundary(k + 1, L);
        uint32_t piece[3 + 3 * NPR_BINS_MAX_LEVELS];
        int np = 0;
        for (int r = 0; r < n; r++)
            if (ring[r].tone >= t0 && ring[r].tone <= t1)
                piece[np++] = ring[r].index;
        for (int r = 1; r + 1 < np; r++)
            if (push(b, k, piece[0], piece[r], piece[r + 1]) != 0)
                return -1;
    }
    return 0;
}

int npr_bins_build(npr_bins *b, const npr_mesh *m)
{
    NPR_CHECK(m->normals && m->vertex_count == b->vertex_count,
              "bins built for %u vertices, mesh has %u%s", b->vertex_count,
              m->vertex_count, m->normals ? "" : " and no normals");
    const int L = b->levels;
    const float *restrict t = b->tone;
    /* The band of each vertex once, then each face from its corners'. */
    uint8_t *restrict band = b->band;
    for (uint32_t i = 0; i < m->vertex_count; i++)
        band[i] = (uint8_t)npr_bins_band(t[i], L);
    for (int k = 0; k < L; k++)
        b->bin_len[k] = 0;
    b->new_count = 0;
    b->split_faces = 0;
    if (!b->copy_cuts)
        memset(b->edge_cut, 0xff, (size_t)b->edge_count * sizeof *b->edge_cut);
    int rc = 0;
    for (uint32_t f = 0; f < m->face_count && rc == 0; f++) {
        const uint32_t *v = m->indices + 3 * (size_t)f;
        int k0 = band[v[0]], k1 = band[v[1]], k2 = band[v[2]];
        if (k0 == k1 && k1 == k2) {
            rc = push(b, k0, v[0], v[1], v[2]);
            continue;
        }
        int lo = k0 < k1 ? (k0 < k2 ? k0 : k2) : (k1 < k2 ? k1 : k2);
        int hi = k0 > k1 ? (k0 > k2 ? k0 : k2) : (k1 > k2 ? k1 : k2);
        /* A face whose brightest corner sits exactly on band hi's lower
         * boundary only touches band hi: no piece for it. */
        float tmax = t[v[0]] > t[v[1]] ? t[v[0]] : t[v[1]];
        tmax = tmax > t[v[2]] ? tmax : t[v[2]];
        if ((double)tmax == npr_bins_boundary(hi, L))
            hi--;
        if (lo == hi) {
            rc = push(b, lo, v[0], v[1], v[2]);
            continue;
        }
        b->split_faces++;
        rc = split_face(b, m, f, lo, hi);
    }
    return rc;
}
