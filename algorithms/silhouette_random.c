/*
 * The randomized silhouette search of Markosian, Kowalski, Trychin,
 * Bourdev, Goldstein, Hughes, "Real-time nonphotorealistic rendering",
 * SIGGRAPH 97, section 3, in the form the jot library runs it (BMESH::
 * get_sil_strips): re-test last frame's silhouette edges, test a few
 * random edges, walk along the silhouette from every edge found; all
 * edges when there is nothing to go on or the mesh is small. Two
 * additions of ours, each of which can be turned off, are described in
 * silhouette_random.h: the descent from lost edges and the grazing band.
 */
#include "silhouette_random.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rng.h"

/* What testing an edge and walking on from it read, in one place: the
 * view vector's end (v0's position), both face normals with n1 negated on
 * a FLIPPED edge, the two vertices, and the generation that last tested
 * it. npr_sil_test_f reads the same values from five arrays (class,
 * vertex, faces, two normals), each reached at random in a search, so a
 * test there costs five cache misses and here one or two. Negating n1
 * beforehand gives exactly the test's sign flip: negation commutes with
 * rounding, so d . (-n1) is -(d . n1) bit for bit. 48 bytes an edge. */
typedef struct edge_rec {
    float p[3], n0[3], n1[3];
    uint32_t v0, v1;
    uint32_t gen;
} edge_rec;

struct npr_sil_random {
    const npr_sil_mesh *s;
    uint32_t *testable;   /* the TESTED and FLIPPED edges, in edge order */
    uint32_t n_testable;
    struct vert {         /* together, as a walk reads them together */
        uint32_t start;   /* vertex v's testable edges: vedges[vert[v].
                             start .. vert[v + 1].start - 1] */
        uint32_t gen;     /* the generation that last tested around it */
    } *vert;
    uint32_t *vedges;
    edge_rec *rec;        /* per edge; filled for the testable ones */
    uint32_t *prev;       /* last frame's silhouette edges */
    uint32_t n_prev;
    uint32_t gen;
    uint32_t samples;     /* random tests per frame */
    unsigned seed;
    double mean_turn;     /* mean |n0 - n1| over the testable edges */
    float band2;          /* (band * mean_turn)^2: npr_sil_random_set_band */
    int descent;          /* npr_sil_random_set_descent */
    uint32_t min_edges;   /* npr_sil_random_set_min_edges */
};

/* The second face's normal as the test sees it: negated on a FLIPPED
 * edge, so that n0 and n1 are comparable. */
static void second_normal(const npr_sil_mesh *s, uint32_t e, float n1[3])
{
    const float *n = &s->normals[3 * s->faces[2 * e + 1]];
    float sign = s->cls[e] == NPR_EDGE_FLIPPED ? -1.0f : 1.0f;
    for (int k = 0; k < 3; k++)
        n1[k] = sign * n[k];
}

npr_sil_random *npr_sil_random_create(const npr_sil_mesh *s, double factor,
                                      unsigned seed)
{
    NPR_CHECK(s && s->mesh && s->adj, "npr_sil_random_create needs the mesh "
              "and its adjacency");
    assert(factor >= 0.0);
    const npr_adjacency *a = s->adj;
    uint32_t nv = s->mesh->vertex_count, ne = a->edge_count;
    npr_sil_random *r = calloc(1, sizeof *r);
    if (!r)
        return NULL;
    r->s = s;
    r->seed = seed;
    r->testable = malloc(((size_t)s->tested + 1) * sizeof *r->testable);
    r->vert = calloc((size_t)nv + 1, sizeof *r->vert);
    r->vedges = malloc((2 * (size_t)s->tested + 1) * sizeof *r->vedges);
    r->rec = calloc((size_t)ne + 1, sizeof *r->rec);
    r->prev = malloc(((size_t)s->tested + 1) * sizeof *r->prev);
    if (!r->testable || !r->vert || !r->vedges || !r->rec || !r->prev) {
        npr_sil_random_destroy(r);
        return NULL;
    }
    /* Vertex -> testable edges as compressed rows: count, prefix-sum,
     * fill. Only testable edges can be silhouettes, so neither the
     * sampling nor the walk needs any other. */
    double turn = 0.0;
    for (uint32_t e = 0; e < ne; e++) {
        uint8_t c = s->cls[e];
        if (c != NPR_EDGE_TESTED && c != NPR_EDGE_FLIPPED)
            continue;
        /* testable and prev hold s->tested, vedges twice that. */
        NPR_CHECK(r->n_testable < s->tested, "more testable edges than the "
                  "%u the classification counted", (unsigned)s->tested);
        r->testable[r->n_testable++] = e;
        r->vert[a->edges[e].v0 + 1].start++;
        r->vert[a->edges[e].v1 + 1].start++;
        edge_rec *q = &r->rec[e];
        const float *n0 = &s->normals[3 * s->faces[2 * e]];
        float n1[3];
        second_normal(s, e, n1);
        memcpy(q->p, &s->mesh->positions[3 * a->edges[e].v0], sizeof q->p);
        memcpy(q->n0, n0, sizeof q->n0);
        memcpy(q->n1, n1, sizeof q->n1);
        q->v0 = a->edges[e].v0;
        q->v1 = a->edges[e].v1;
        double d2 = 0.0;
        for (int k = 0; k < 3; k++)
            d2 += ((double)n0[k] - n1[k]) * ((double)n0[k] - n1[k]);
        turn += sqrt(d2);
    }
    assert(r->n_testable == s->tested);
    for (uint32_t v = 0; v < nv; v++)
        r->vert[v + 1].start += r->vert[v].start;
    for (uint32_t i = 0; i < r->n_testable; i++) {
        uint32_t e = r->testable[i];
        /* gen serves as the fill cursor here; zeroed below. */
        uint32_t v0 = a->edges[e].v0, v1 = a->edges[e].v1;
        r->vedges[r->vert[v0].start + r->vert[v0].gen++] = e;
        r->vedges[r->vert[v1].start + r->vert[v1].gen++] = e;
    }
    for (uint32_t v = 0; v <= nv; v++)
        r->vert[v].gen = 0;
    r->mean_turn = r->n_testable ? turn / r->n_testable : 0.0;
    double want = ceil(factor * sqrt((double)r->n_testable));
    r->samples = r->n_testable == 0           ? 0
                 : want > (double)UINT32_MAX ? UINT32_MAX
                                             : (uint32_t)want;
    npr_sil_random_set_band(r, NPR_SIL_RANDOM_BAND);
    npr_sil_random_set_descent(r, NPR_SIL_RANDOM_DESCENT);
    npr_sil_random_set_min_edges(r, NPR_SIL_RANDOM_MIN_EDGES);
    return r;
}

void npr_sil_random_destroy(npr_sil_random *r)
{
    if (!r)
        return;
    free(r->testable);
    free(r->vert);
    free(r->vedges);
    free(r->rec);
    free(r->prev);
    free(r);
}

void npr_sil_random_reset(npr_sil_random *r)
{
    NPR_CHECK(r, "no search state");
    r->n_prev = 0;
}

void npr_sil_random_set_band(npr_sil_random *r, double band)
{
    NPR_CHECK(r, "no search state");
    assert(band >= 0.0);
    r->band2 = (float)(band * r->mean_turn * band * r->mean_turn);
}

void npr_sil_random_set_descent(npr_sil_random *r, int steps)
{
    NPR_CHECK(r, "no search state");
    assert(steps >= 0);
    r->descent = steps;
}

void npr_sil_random_set_min_edges(npr_sil_random *r, uint32_t min_edges)
{
    NPR_CHECK(r, "no search state");
    r->min_edges = min_edges;
}

/* One frame's search. Silhouettes fill out from the front; band edges
 * (non-silhouettes near grazing, walked on like silhouettes) fill it from
 * the back, which is free: an edge is tested once, so the two never meet
 * within the edge_count entries out holds. */
typedef struct search {
    npr_sil_random *r;
    const float *eye;
    int ortho;
    uint32_t gen;
    uint32_t *out;
    uint32_t n_out;
    uint32_t *band_end; /* band edges are band_end[-1], band_end[-2], ... */
    uint32_t n_band;
    uint32_t n_tested;
    float band2;        /* r->band2, or 0 where there is no walk */
} search;

/* cos^2 of the angle between the view vector of edge e (the one
 * npr_sil_test_f uses) and a face normal, the smaller of its two faces':
 * 0 where a face is seen exactly edge-on, 1 where it faces the eye
 * square on. */
static float grazing2(const search *q, uint32_t e)
{
    const edge_rec *r = &q->r->rec[e];
    float d[3];
    for (int k = 0; k < 3; k++)
        d[k] = q->ortho ? q->eye[k] : q->eye[k] - r->p[k];
    float a0 = d[0] * r->n0[0] + d[1] * r->n0[1] + d[2] * r->n0[2];
    float a1 = d[0] * r->n1[0] + d[1] * r->n1[1] + d[2] * r->n1[2];
    float dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    float m = a0 * a0 < a1 * a1 ? a0 * a0 : a1 * a1;
    return dd > 0.0f ? m / dd : 0.0f;
}

static int sign_f(float x) { return (x > 0.0f) - (x < 0.0f); }

/* npr_sil_test_f on the edge's record: the same operations on the same
 * values, so the same answer. */
static int is_silhouette(const search *q, const edge_rec *r)
{
    float d[3];
    for (int k = 0; k < 3; k++)
        d[k] = q->ortho ? q->eye[k] : q->eye[k] - r->p[k];
    int s0 = sign_f(d[0] * r->n0[0] + d[1] * r->n0[1] + d[2] * r->n0[2]);
    int s1 = sign_f(d[0] * r->n1[0] + d[1] * r->n1[1] + d[2] * r->n1[2]);
    return s0 * s1 <= 0;
}

/* Tests edge e, once per frame: a silhouette joins out, a near-grazing
 * non-silhouette the band. Returns 1 for a newly found silhouette. */
static int test_edge(search *q, uint32_t e)
{
    edge_rec *rec = &q->r->rec[e];
    if (rec->gen == q->gen)
        return 0;
    rec->gen = q->gen;
    q->n_tested++;
    if (is_silhouette(q, rec)) {
        q->out[q->n_out++] = e;
        return 1;
    }
    if (q->band2 > 0.0f && grazing2(q, e) < q->band2) {
        q->n_band++;
        q->band_end[-(ptrdiff_t)q->n_band] = e;
    }
    return 0;
}

/* Tests every testable edge around vertex v, once per frame. Returns the
 * number of silhouettes it found. */
static uint32_t test_around(search *q, uint32_t v)
{
    npr_sil_random *r = q->r;
    if (r->vert[v].gen == q->gen)
        return 0;
    r->vert[v].gen = q->gen;
    uint32_t found = 0;
    for (uint32_t i = r->vert[v].start; i < r->vert[v + 1].start; i++)
        found += (uint32_t)test_edge(q, r->vedges[i]);
    return found;
}

/* Step 3: from every silhouette (and band) edge not walked from yet, test
 * the edges around both its ends; what they find joins the queues, so the
 * walk follows each chain until it closes or ends. */
static void walk(search *q, uint32_t *sil_done, uint32_t *band_done)
{
    const edge_rec *rec = q->r->rec;
    while (*sil_done < q->n_out || *band_done < q->n_band) {
        uint32_t e = *sil_done < q->n_out
                         ? q->out[(*sil_done)++]
                         : q->band_end[-(ptrdiff_t)++(*band_done)];
        test_around(q, rec[e].v0);
        test_around(q, rec[e].v1);
    }
}

/* From edge e, a silhouette last frame and not now, go downhill in
 * grazing2 from vertex to vertex, testing around each, until a silhouette
 * turns up (the walk then follows it), the way is known ground (a vertex
 * already tested around this frame), no neighbour is more grazing, or
 * `steps` vertices are spent. */
static void descend(search *q, uint32_t e, int steps)
{
    npr_sil_random *r = q->r;
    uint32_t v = r->rec[e].v0;
    float here = grazing2(q, e);
    for (; steps > 0; steps--) {
        if (r->vert[v].gen == q->gen || test_around(q, v) > 0)
            return;
        uint32_t best = UINT32_MAX;
        for (uint32_t i = r->vert[v].start; i < r->vert[v + 1].start; i++) {
            float g = grazing2(q, r->vedges[i]);
            if (g < here) {
                here = g;
                best = r->vedges[i];
            }
        }
        if (best == UINT32_MAX)
            return;
        v = r->rec[best].v0 == v ? r->rec[best].v1 : r->rec[best].v0;
    }
}

uint32_t npr_sil_random_find(npr_sil_random *r, const float eye[3], int ortho,
                             int frame, uint32_t *out, uint32_t *tested)
{
    NPR_CHECK(r && eye && out, "npr_sil_random_find needs its state, the eye "
              "and room for the edges");
    const npr_adjacency *a = r->s->adj;
    if (++r->gen == 0) { /* 2^32 frames: start the stamps over */
        for (size_t e = 0; e <= a->edge_count; e++)
            r->rec[e].gen = 0;
        for (size_t v = 0; v <= r->s->mesh->vertex_count; v++)
            r->vert[v].gen = 0;
        r->gen = 1;
    }
    int all = r->n_prev == 0 || r->n_testable < r->min_edges;
    search q = {r, eye, ortho, r->gen, out, 0, out + a->edge_count, 0, 0,
                all ? 0.0f : r->band2};

    if (all) {
        /* jot's rule: nothing to go on, or too few edges to gain from
         * chance, so test them all. */
        for (uint32_t i = 0; i < r->n_testable; i++)
            test_edge(&q, r->testable[i]);
    } else {
        /* (1) Temporal coherence: last frame's silhouette edges. Those
         * lost are kept, at the front of prev, for the descent. */
        uint32_t n_lost = 0;
        for (uint32_t i = 0; i < r->n_prev; i++)
            if (!test_edge(&q, r->prev[i]))
                r->prev[n_lost++] = r->prev[i];

        /* (2) Random edges, a pure function of (seed, frame, k): the
         * counter key + (k + 1) gamma through splitmix64's finaliser. */
        uint64_t key = npr_mix64(((uint64_t)r->seed << 32) ^ (uint32_t)frame);
        for (uint32_t k = 0; k < r->samples; k++) {
            uint64_t x = npr_mix64(key + (k + 1) * NPR_SPLITMIX64_GAMMA);
            /* Lemire's multiply-shift maps the top 32 bits onto [0, n). */
            uint32_t i = (uint32_t)(((x >> 32) * r->n_testable) >> 32);
            test_edge(&q, r->testable[i]);
        }

        /* (3) Spatial coherence, then the lost edges' descents, each
         * followed by the walk so that later descents stop on its
         * ground. */
        uint32_t sil_done = 0, band_done = 0;
        walk(&q, &sil_done, &band_done);
        for (uint32_t i = 0; r->descent > 0 && i < n_lost; i++) {
            descend(&q, r->prev[i], r->descent);
            walk(&q, &sil_done, &band_done);
        }
    }

    memcpy(r->prev, out, (size_t)q.n_out * sizeof *out);
    r->n_prev = q.n_out;
    if (tested)
        *tested = q.n_tested;
    return q.n_out;
}

size_t npr_sil_random_bytes(const npr_sil_random *r)
{
    NPR_CHECK(r, "no search state");
    size_t nv = r->s->mesh->vertex_count, ne = r->s->adj->edge_count;
    size_t nt = r->n_testable;
    return sizeof *r + (nt + 1) * sizeof *r->testable +
           (nv + 1) * sizeof *r->vert + (2 * nt + 1) * sizeof *r->vedges +
           (ne + 1) * sizeof *r->rec + (nt + 1) * sizeof *r->prev;
}
