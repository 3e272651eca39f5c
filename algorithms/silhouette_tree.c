/*
 * silhouette.tree (silhouette_tree.h): the search tree of Sander, Gu,
 * Gortler, Hoppe and Snyder, "Silhouette clipping", SIGGRAPH 2000,
 * section 4: a hierarchy over the edges whose nodes carry anchored cones,
 * so that a node whose faces all face the eye, or all face away from it,
 * is skipped whole.
 *
 * Where this differs from the paper:
 *   - Leaves are runs of consecutive edges (the forward edges of one
 *     vertex, or of two neighbouring vertices, at most LEAF_EDGES), so
 *     that the data npr_sil_test_d reads for a leaf lies together in
 *     memory; the tree above them is binary, built top down by median
 *     splits on the runs' mean normal and position, not by the paper's
 *     bottom-up cost-driven clustering.
 *   - The cone axis is the mean normal or, in small nodes, the centre of
 *     the normals' bounding box if that is narrower; the apexes lie on the
 *     axis through the centre of the node's bounding box: a
 *     one-dimensional version of the paper's small linear program for the
 *     apex.
 *   - Siblings are stored together and tested at once; the search is
 *     depth first with a few nodes asked for from memory ahead, then
 *     decides its candidates, prefetching ahead.
 *   - A leaf's edges are decided from the tree's own copy of what
 *     npr_sil_test_d reads of them (leaf_edge: v0, and the two faces'
 *     double normals, the second negated on a FLIPPED edge), one cache
 *     line an edge, the leaves' edges one after another in the order the
 *     search meets the leaves, where npr_sil_test_d reads six arrays for
 *     an edge, three of them at random. edge_test (silhouette_tree_find.c)
 *     is npr_sil_test_d's arithmetic, operation for operation (negating a
 *     normal negates the dot product exactly, and its sign), and the
 *     files are compiled without contraction into fused multiply-adds
 *     (CMakeLists.txt), so that its signs are npr_sil_test_d's, bit for
 *     bit.
 *   - The node test is the paper's, made conservative for floating point.
 *   - The search is cut into subtrees that two threads share (make_tasks,
 *     npr_sil_tree_find), each writing to its own slice of the output.
 *
 * The node test. A node stands for the pairs (m, p) of its edges: for
 * each edge and each of its two faces, m = n / |n| for the face normal n
 * that npr_sil_test_d uses (normals_d, negated for the second face of a
 * FLIPPED edge) and p the edge's v0, the point npr_sil_test_d measures
 * from. With the unit axis a, the front apex o and the back apex
 * o + dt a, the node stores values with
 *     m . a >= cos_a > 0,   |m - (m . a) a| <= sin_a,
 *     m . (p - o) <= 0,   dt <= m . (p - o) / (m . a)     for every pair.
 * For the eye x write q = x - o, h = q . a and rho = |q x a|. Splitting q
 * along a, for h >= 0
 *     m . (x - p) >= m . q >= h cos_a - rho sin_a =: LB,
 * and likewise for h <= dt, m . (x - p) <= (h - dt) cos_a + rho sin_a =:
 * UB. LB > 0 (which needs h > 0) puts the eye in the front cone (apex o,
 * axis a, half-angle 90 degrees less the normals'), where every face of
 * the node is in front; UB < 0 is the back cone. Under an orthographic
 * view x is the direction and o and dt drop out: LB = h cos_a - rho sin_a.
 *
 * The rounding bound. Let u = 2^-53. npr_sil_test_d computes
 * fl(fl(x - p) . n), which differs from (x - p) . n by at most
 * gamma_4 |x - p| |n| (gamma_4 = 4u / (1 - 4u) < 4.5e-16; gamma_3 for the
 * orthographic x . n; fused multiply-adds only round less), so its sign
 * is the true one when m . (x - p) > gamma_4 |x - p|. The stored values
 * are exact numbers for which the inequalities above hold exactly
 * (node_bound's slacks cover the float normals of the build and every
 * rounding there), and pair_skipped (silhouette_tree_find.c) evaluates LB
 * and UB in double from them with an error below 20 u (|q| + R), where
 * the tree's R bounds |p - o| + |dt| over every node, so that
 * |x - p| <= |q| + R. A node is skipped only when
 *     LB > EPS (|q|_1 + R)   or   UB < -EPS (|q|_1 + R),   EPS = 1e-9,
 * more than 10^5 times both errors together: then every sign
 * npr_sil_test_d computes below the node is strictly the same, s0 s1 = 1,
 * and it would return 0 for every edge there. An eye in a face's plane or
 * at a vertex makes LB <= 0 <= UB for the nodes holding that face: they
 * are searched, and npr_sil_test_d decides, ties included.
 */
/* madvise and MADV_HUGEPAGE are not POSIX. */
#define _DEFAULT_SOURCE
#include "silhouette_tree.h"
#include "silhouette_tree_impl.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "check.h"

/* A leaf is one run of at most LEAF_EDGES consecutive edges (edge order
 * is memory order). 4 keeps most leaves to one vertex's forward edges:
 * on bumpy-1m that tests 0.75% of the edges a frame where 8 tests 1.2%,
 * for twice the nodes, and searches 7-17% faster. */
#define LEAF_EDGES 4
/* Nodes of at most this many edges also try the normals' box centre as
 * their axis; above, the mean normal alone does as well (and the build
 * saves a third). */
#define TWO_AXES_EDGES 64
/* Weight of the position (unit sphere) against the mean normal sum
 * (length up to 2) in the split key. The edges tested on bumpy-1m along
 * the orbit move by under 1% between 0.3 and 2. */
#define POSITION_WEIGHT 1.0f
/* Cones wider than acos(MIN_COS) are not stored (their apexes would go
 * far away): such a node is always searched. */
#define MIN_COS 1e-3
/* A node as the builder makes it; the search reads them in pairs. */
typedef struct node {
    float o[3];     /* apex of the front cone */
    float dt;       /* the back apex is o + dt / |A| * A; dt scaled by |A| */
    int16_t a[3];   /* axis A: AXIS_SCALE * unit, rounded */
    uint16_t cos_a; /* TRIG_SCALE * cos, rounded down; 0: never skipped */
    uint16_t sin_a; /* TRIG_SCALE * sin, rounded up */
    uint16_t count; /* leaf: its edge count; INNER for an inner node */
    uint32_t link;  /* leaf: its first leaf_edge; inner: the left child,
                       the right is link + 1 */
} node;

/* A leaf to be: edges first .. first + count - 1, all TESTED or FLIPPED,
 * and its split key (normal sum, weighted mean position). */
typedef struct run {
    float key[6];
    uint32_t first, count;
} run;

/* What a parent takes from its children: exact to merge. */
typedef struct agg {
    double sum[3];           /* of the unit normals */
    double nmin[3], nmax[3]; /* their bounding box */
    double bmin[3], bmax[3]; /* of the points p */
    uint32_t edges;
} agg;

typedef struct builder {
    const npr_sil_mesh *s;
    float *pairs; /* 9 per edge of the tree, by edge: its v0 and its two
                     unit normals as npr_sil_test_d orients them (the
                     second negated on a FLIPPED edge), rounded to float
                     within 1.2e-7 of the exact n / |n| */
    run *runs;
    node *nodes;
    uint32_t count, cap; /* nodes used, allocated */
    leaf_edge *edges;    /* the tree's, filled leaf by leaf */
    uint32_t nedges, edge_cap; /* used, allocated */
    double r;
} builder;

static int in_tree(const npr_sil_mesh *s, uint32_t e)
{
    return s->cls[e] == NPR_EDGE_TESTED || s->cls[e] == NPR_EDGE_FLIPPED;
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static float round_down(double x)
{
    float f = (float)x;
    return (double)f > x ? nextafterf(f, -INFINITY) : f;
}

/* Edge e's pairs: p its v0, m[0] and m[1] its faces' unit normals. */
static void edge_pairs(const builder *b, uint32_t e, double p[3],
                       double m[2][3])
{
    const float *x = &b->pairs[9 * (size_t)e];
    for (int k = 0; k < 3; k++) {
        p[k] = x[k];
        m[0][k] = x[3 + k];
        m[1][k] = x[6 + k];
    }
}

/* Cuts the tree's edges into runs: the forward edges of one vertex (edges
 * are sorted by v0), joined with the next vertex's while that vertex is a
 * neighbour and the run stays within LEAF_EDGES, so that a leaf is a small
 * patch and its data lies together in memory. Returns the run count. */
static uint32_t make_runs(builder *b)
{
    const npr_sil_mesh *s = b->s;
    const npr_edge *ed = s->adj->edges;
    uint32_t ne = s->adj->edge_count, n = 0, e = 0;
    while (e < ne) {
        if (!in_tree(s, e)) {
            e++;
            continue;
        }
        uint32_t first = e, count = 0;
        while (e < ne && in_tree(s, e) && count < LEAF_EDGES) {
            uint32_t g = e;
            while (g < ne && in_tree(s, g) && ed[g].v0 == ed[e].v0)
                g++;
            if (count > 0) { /* join only a neighbour that fits */
                int linked = 0;
                for (uint32_t i = first; i < e && !linked; i++)
                    linked = ed[i].v1 == ed[e].v0;
                if (!linked || count + (g - e) > LEAF_EDGES)
                    break;
            } else if (g - e > LEAF_EDGES) {
                g = e + LEAF_EDGES; /* a vertex of high valence */
            }
            count += g - e;
            e = g;
        }
        run *r = &b->runs[n++];
        r->first = first;
        r->count = count;
        double nsum[3] = {0, 0, 0}, psum[3] = {0, 0, 0};
        for (uint32_t i = first; i < first + count; i++) {
            double p[3], m[2][3];
            edge_pairs(b, i, p, m);
            for (int k = 0; k < 3; k++) {
                nsum[k] += m[0][k] + m[1][k];
                psum[k] += p[k];
            }
        }
        for (int k = 0; k < 3; k++) {
            r->key[k] = (float)(nsum[k] / count);
            r->key[3 + k] = POSITION_WEIGHT * (float)(psum[k] / count);
        }
    }
    return n;
}

/* Fills nd's cones (not link or count) for runs [lo, hi), whose normal sum
 * and bounding boxes g holds, around whichever of two axes gives the
 * narrower cone: the mean normal, or the centre of the normals' box
 * (nearer the smallest cone's axis when the normals are unevenly spread).
 * All the bounds below are against the exact
 * m = n / |n| and the exact axis A / |A|; the float normals err by
 * 1.2e-7, the rest by a few u:
 *   cos_a: the least m . a computed, less 1e-6, rounded down;
 *   sin_a: sqrt(1 - cos_a^2) + 1e-8, rounded up;
 *   the front apex o = c + T a, c the box's centre, T the largest
 *     r = m . (p - c) / (m . a) computed, plus er = 1e-6 (D + |r|max) /
 *     cos_a (the error of r is under 2e-7 (D + |r|) / cos_a, D =
 *     max |p - c|), plus eo / cos_a for the rounding of o to float (eo =
 *     2.4e-7 (|c|max + |T|) > sqrt(3) 2^-24 times that): then
 *     m . (p - o) = (r - T) m . a - m . (o - c - T a) < 0 for every pair;
 *   dt = the least r - T, less er, eo / cos_a and 1e-6 of itself (for
 *     the scaling by |A|), rounded down;
 *   R >= D + |T| + eo + |dt|.
 * A node with a child that is never skipped is not given cones either
 * (its normals include that child's, so its cone could hardly be
 * narrower): that saves the build a pass over the top of the tree. */
static void node_bound(builder *b, uint32_t lo, uint32_t hi, const agg *g,
                       int children_cullable, node *nd)
{
    memset(nd->o, 0, sizeof nd->o);
    memset(nd->a, 0, sizeof nd->a);
    nd->dt = 0.0f;
    nd->cos_a = nd->sin_a = 0;
    double A[2][3], ax[2][3], alen[2], c[3];
    int alive[2] = {1, 1};
    for (int k = 0; k < 3; k++)
        c[k] = 0.5 * (g->bmin[k] + g->bmax[k]);
    for (int j = 0; j < 2; j++) {
        double u[3];
        for (int k = 0; k < 3; k++)
            u[k] = j == 0 ? g->sum[k] : 0.5 * (g->nmin[k] + g->nmax[k]);
        double len = sqrt(dot3(u, u));
        for (int k = 0; k < 3; k++)
            A[j][k] = len > 0.0 ? (int16_t)lrint(u[k] / len * AXIS_SCALE) : 0;
        alen[j] = sqrt(dot3(A[j], A[j]));
        alive[j] = children_cullable && alen[j] > 0.5 * AXIS_SCALE &&
                   (j == 0 || g->edges <= TWO_AXES_EDGES);
        for (int k = 0; k < 3; k++)
            ax[j][k] = alive[j] ? A[j][k] / alen[j] : 0.0;
    }
    if (!alive[0] && !alive[1])
        return;

    double cm[2] = {1.0, 1.0}, tx[2] = {-INFINITY, -INFINITY};
    double tn[2] = {INFINITY, INFINITY}, dc = 0.0;
    for (uint32_t i = lo; i < hi; i++)
        for (uint32_t e = b->runs[i].first;
             e < b->runs[i].first + b->runs[i].count; e++) {
            double p[3], m[2][3], d[3];
            edge_pairs(b, e, p, m);
            for (int k = 0; k < 3; k++)
                d[k] = p[k] - c[k];
            double dd = dot3(d, d);
            dc = dd > dc ? dd : dc;
            for (int j = 0; j < 2; j++) {
                if (!alive[j])
                    continue;
                for (int f = 0; f < 2; f++) {
                    double ma = dot3(m[f], ax[j]);
                    if (!(ma > MIN_COS)) {
                        alive[j] = 0;
                        break;
                    }
                    cm[j] = ma < cm[j] ? ma : cm[j];
                    double r = dot3(m[f], d) / ma;
                    tx[j] = r > tx[j] ? r : tx[j];
                    tn[j] = r < tn[j] ? r : tn[j];
                }
            }
            if (!alive[0] && !alive[1])
                return; /* cos_a stays 0: never skipped */
        }
    int j = alive[0] && (!alive[1] || cm[0] >= cm[1]) ? 0 : 1;
    double cmin = cm[j], tmax = tx[j], tmin = tn[j];
    double cos_a = cmin - 1e-6;
    if (!(cos_a > MIN_COS))
        return;
    double sin_a = sqrt(1.0 - cos_a * cos_a) + 1e-8;
    dc = sqrt(dc) * (1.0 + 1e-9);
    double rmax = fabs(tmax) > fabs(tmin) ? fabs(tmax) : fabs(tmin);
    double er = 1e-6 * (dc + rmax) / cos_a;
    double t0 = tmax + er, cmax = 0.0;
    for (int k = 0; k < 3; k++)
        cmax = fabs(c[k]) > cmax ? fabs(c[k]) : cmax;
    double eo = 2.4e-7 * (cmax + fabs(t0));
    double t = t0 + eo / cos_a;
    double dt = tmin - er - t - eo / cos_a;
    dt -= 1e-6 * fabs(dt);
    for (int k = 0; k < 3; k++) {
        nd->o[k] = (float)(c[k] + t * ax[j][k]);
        nd->a[k] = (int16_t)A[j][k];
    }
    nd->dt = round_down(dt * alen[j]);
    nd->cos_a = (uint16_t)floor(cos_a * TRIG_SCALE);
    nd->sin_a = (uint16_t)ceil(sin_a * TRIG_SCALE);
    /* |q|_1 <= |x|_1 + |o|_1: the margin can be one number a frame. */
    double r = (dc + fabs(t) + eo + fabs(dt) + fabs(nd->o[0]) +
                fabs(nd->o[1]) + fabs(nd->o[2])) * (1.0 + 1e-6);
    b->r = r > b->r ? r : b->r;
}

/* Rearranges runs [lo, hi) so that [lo, mid) have key k <= every key k
 * of [mid, hi): quickselect with a three-way partition, which stays
 * linear when many keys are equal (flat regions share one normal). */
static void select_mid(run *it, uint32_t lo, uint32_t hi, uint32_t mid,
                       int k)
{
    while (hi - lo > 1) {
        float x = it[lo].key[k], y = it[lo + (hi - lo) / 2].key[k];
        float z = it[hi - 1].key[k];
        float pivot = x < y ? (y < z ? y : (x < z ? z : x))
                            : (x < z ? x : (y < z ? z : y));
        /* [lo, lt) < pivot, [lt, i) == pivot, [gt, hi) > pivot */
        uint32_t lt = lo, i = lo, gt = hi;
        while (i < gt) {
            float v = it[i].key[k];
            if (v < pivot) {
                run tmp = it[i];
                it[i++] = it[lt];
                it[lt++] = tmp;
            } else if (v > pivot) {
                run tmp = it[i];
                it[i] = it[--gt];
                it[gt] = tmp;
            } else {
                i++;
            }
        }
        if (mid < lt)
            hi = lt;
        else if (mid >= gt)
            lo = gt;
        else
            return;
    }
}

/* The copy of edge e (TESTED or FLIPPED) that the search decides it on. */
static void leaf_edge_fill(const npr_sil_mesh *s, uint32_t e, leaf_edge *x)
{
    const double *n0 = &s->normals_d[3 * s->faces[2 * e]];
    const double *n1 = &s->normals_d[3 * s->faces[2 * e + 1]];
    double flip = s->cls[e] == NPR_EDGE_FLIPPED ? -1.0 : 1.0;
    for (int k = 0; k < 3; k++) {
        x->n0[k] = n0[k];
        x->n1[k] = flip * n1[k];
        x->p[k] = s->mesh->positions[3 * s->adj->edges[e].v0 + k];
    }
    x->edge = e;
}

/* The search's arrays, on 2 MB pages where the system gives them: its
 * 19,000 scattered cache lines a frame (bumpy-1m) lie in 160 MB, which
 * with 4 KB pages is as many page-table walks, mostly from DRAM, after
 * llvmpipe's frame; 80 large pages stay in the TLB. Freed with free(). */
static void *search_alloc(size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    enum { LARGE = 2u << 20 };
    if (bytes >= LARGE) {
        size_t n = (bytes + LARGE - 1) / LARGE * LARGE;
        void *p = aligned_alloc(LARGE, n);
        if (p)
            (void)madvise(p, n, MADV_HUGEPAGE); /* a hint: may fail */
        return p;
    }
#endif
    return aligned_alloc(64, (bytes + 63) / 64 * 64);
}

/* Two consecutive nodes, from the array sized for them in advance. */
static uint32_t new_pair(builder *b)
{
    NPR_CHECK(b->cap - b->count >= 2, "node array full (%u of %u)",
              (unsigned)b->count, (unsigned)b->cap);
    b->count += 2;
    return b->count - 2;
}

/* Builds the subtree of runs [lo, hi) into node `self`, children first:
 * their sums and boxes merge into g. */
static void build(builder *b, uint32_t self, uint32_t lo, uint32_t hi,
                 int depth, agg *g)
{
    NPR_CHECK(depth < MAX_DEPTH, "tree deeper than %d", MAX_DEPTH);
    node nd;
    int cullable = 1;
    memset(g, 0, sizeof *g);
    for (int k = 0; k < 3; k++) {
        g->bmin[k] = g->nmin[k] = INFINITY;
        g->bmax[k] = g->nmax[k] = -INFINITY;
    }
    if (hi - lo == 1) {
        const run *r = &b->runs[lo];
        for (uint32_t e = r->first; e < r->first + r->count; e++) {
            double p[3], m[2][3];
            edge_pairs(b, e, p, m);
            for (int k = 0; k < 3; k++) {
                g->sum[k] += m[0][k] + m[1][k];
                g->bmin[k] = p[k] < g->bmin[k] ? p[k] : g->bmin[k];
                g->bmax[k] = p[k] > g->bmax[k] ? p[k] : g->bmax[k];
                for (int f = 0; f < 2; f++) {
                    double x = m[f][k];
                    g->nmin[k] = x < g->nmin[k] ? x : g->nmin[k];
                    g->nmax[k] = x > g->nmax[k] ? x : g->nmax[k];
                }
            }
        }
        g->edges = r->count;
        NPR_CHECK(r->count <= b->edge_cap - b->nedges,
                  "leaf edges full (%u of %u)", (unsigned)b->nedges,
                  (unsigned)b->edge_cap);
        nd.link = b->nedges;
        nd.count = (uint16_t)r->count;
        for (uint32_t e = r->first; e < r->first + r->count; e++)
            leaf_edge_fill(b->s, e, &b->edges[b->nedges++]);
    } else {
        float kmin[6], kmax[6];
        for (int k = 0; k < 6; k++) {
            kmin[k] = INFINITY;
            kmax[k] = -INFINITY;
        }
        for (uint32_t i = lo; i < hi; i++)
            for (int k = 0; k < 6; k++) {
                float x = b->runs[i].key[k];
                kmin[k] = x < kmin[k] ? x : kmin[k];
                kmax[k] = x > kmax[k] ? x : kmax[k];
            }
        int split = 0;
        for (int k = 1; k < 6; k++)
            if (kmax[k] - kmin[k] > kmax[split] - kmin[split])
                split = k;
        uint32_t mid = lo + (hi - lo) / 2, child = new_pair(b);
        select_mid(b->runs, lo, hi, mid, split);
        agg l, r;
        build(b, child, lo, mid, depth + 1, &l);
        build(b, child + 1, mid, hi, depth + 1, &r);
        for (int k = 0; k < 3; k++) {
            g->sum[k] = l.sum[k] + r.sum[k];
            g->bmin[k] = l.bmin[k] < r.bmin[k] ? l.bmin[k] : r.bmin[k];
            g->bmax[k] = l.bmax[k] > r.bmax[k] ? l.bmax[k] : r.bmax[k];
            g->nmin[k] = l.nmin[k] < r.nmin[k] ? l.nmin[k] : r.nmin[k];
            g->nmax[k] = l.nmax[k] > r.nmax[k] ? l.nmax[k] : r.nmax[k];
        }
        g->edges = l.edges + r.edges;
        cullable = b->nodes[child].cos_a != 0 &&
                   b->nodes[child + 1].cos_a != 0;
        nd.link = child;
        nd.count = INNER;
    }
    node_bound(b, lo, hi, g, cullable, &nd);
    b->nodes[self] = nd;
}

/* The nodes as the search reads them: siblings 2i and 2i + 1 in pair i,
 * an inner node's link turned into the index of the pair below. */
static void store_pairs(const node *nodes, uint32_t count, pair *out)
{
    for (uint32_t i = 0; i < count; i++) {
        const node *nd = &nodes[i];
        pair *p = &out[i / 2];
        int c = i % 2;
        p->ox[c] = nd->o[0];
        p->oy[c] = nd->o[1];
        p->oz[c] = nd->o[2];
        p->dt[c] = nd->dt;
        p->ax[c] = nd->a[0];
        p->ay[c] = nd->a[1];
        p->az[c] = nd->a[2];
        p->cos_a[c] = nd->cos_a;
        p->sin_a[c] = nd->sin_a;
        p->count[c] = nd->count;
        p->link[c] = nd->count == INNER ? nd->link / 2 : nd->link;
    }
}

/* Edges under node c of pair p. */
static uint32_t subtree_edges(const pair *pairs, uint32_t p, int c)
{
    const pair *pr = &pairs[p];
    if (pr->count[c] != INNER)
        return pr->count[c];
    return subtree_edges(pairs, pr->link[c], 0) +
           subtree_edges(pairs, pr->link[c], 1);
}

/* Cuts the tree into tasks (TASKS_MAX's comment), in left-to-right
 * order, each a whole subtree. The nodes above them are not tested:
 * exactness does not need them (each node's test stands alone), and on a
 * closed mesh they see normals all round, so node_bound gives most of
 * them no cones and they would never be skipped anyway. */
static void make_tasks(npr_sil_tree *t)
{
    t->task_count = 0;
    if (t->node_count == 0)
        return;
    t->tasks[0] = (task){.pair = 0, .child = 0,
                         .edges = subtree_edges(t->pairs, 0, 0)};
    t->task_count = 1;
    while (t->task_count < TASKS_MAX) {
        uint32_t big = UINT32_MAX;
        for (uint32_t k = 0; k < t->task_count; k++) {
            const task *tk = &t->tasks[k];
            if (t->pairs[tk->pair].count[tk->child] == INNER &&
                tk->edges >= 2 * TASK_MIN_EDGES &&
                (big == UINT32_MAX || tk->edges > t->tasks[big].edges))
                big = k;
        }
        if (big == UINT32_MAX)
            break;
        const task *tb = &t->tasks[big];
        uint32_t below = t->pairs[tb->pair].link[tb->child];
        memmove(&t->tasks[big + 2], &t->tasks[big + 1],
                (t->task_count - big - 1) * sizeof *t->tasks);
        for (int c = 0; c < 2; c++)
            t->tasks[big + c] = (task){.pair = below, .child = (uint32_t)c,
                                       .edges = subtree_edges(t->pairs,
                                                              below, c)};
        t->task_count++;
    }
    uint32_t off = 0;
    for (uint32_t k = 0; k < t->task_count; k++) {
        t->tasks[k].off = off;
        off += t->tasks[k].edges;
    }
    NPR_CHECK(off == t->edge_count, "tasks hold %u of the tree's %u edges",
              (unsigned)off, (unsigned)t->edge_count);
}

npr_sil_tree *npr_sil_tree_create(const npr_sil_mesh *s)
{
    NPR_CHECK(s && s->mesh && s->adj && s->cls && s->faces && s->normals_d,
              "npr_sil_tree_create needs the mesh's edge classes, faces "
              "and double normals");
    npr_sil_tree *t = calloc(1, sizeof *t);
    builder b = {.s = s};
    b.pairs = malloc((9 * (size_t)s->adj->edge_count + 1) * sizeof *b.pairs);
    b.runs = malloc(((size_t)s->tested + 1) * sizeof *b.runs);
    if (!t || !b.pairs || !b.runs)
        goto fail;
    t->s = s;
    for (uint32_t e = 0; e < s->adj->edge_count; e++) {
        if (!in_tree(s, e))
            continue;
        float *x = &b.pairs[9 * (size_t)e];
        memcpy(x, &s->mesh->positions[3 * s->adj->edges[e].v0],
               3 * sizeof *x);
        for (int j = 0; j < 2; j++) {
            const double *n = &s->normals_d[3 * s->faces[2 * e + j]];
            double len = sqrt(dot3(n, n));
            if (j == 1 && s->cls[e] == NPR_EDGE_FLIPPED)
                len = -len;
            for (int k = 0; k < 3; k++)
                x[3 + 3 * j + k] = (float)(n[k] / len);
        }
    }
    uint32_t runs = make_runs(&b);
    if (runs > UINT32_MAX / 2) /* node indices would not fit */
        goto fail;
    if (runs > 0) {
        /* A root pair and a pair under each of the runs - 1 inner nodes. */
        b.cap = 2 * runs;
        b.nodes = malloc((size_t)b.cap * sizeof *b.nodes);
        t->pairs = search_alloc((size_t)runs * sizeof *t->pairs);
        b.edges = t->edges =
            search_alloc((size_t)s->tested * sizeof *t->edges);
        b.edge_cap = s->tested;
        if (!b.nodes || !t->pairs || !t->edges)
            goto fail;
        agg g;
        uint32_t root = new_pair(&b);
        build(&b, root, 0, runs, 0, &g);
        memset(&b.nodes[root + 1], 0, sizeof *b.nodes); /* empty leaf */
        assert(b.count == b.cap);
        store_pairs(b.nodes, b.count, t->pairs);
    }
    t->node_count = b.count;
    t->edge_count = b.nedges;
    t->r = b.r;
    t->threads = 2;
    make_tasks(t);
    if (t->task_count > 1)
        npr_sil_tree_worker_start(t);
    free(b.nodes);
    free(b.runs);
    free(b.pairs);
    return t;
fail:
    free(b.nodes);
    free(b.runs);
    free(b.pairs);
    npr_sil_tree_destroy(t);
    return NULL;
}

void npr_sil_tree_destroy(npr_sil_tree *t)
{
    if (!t)
        return;
    npr_sil_tree_worker_stop(t);
    free(t->pairs);
    free(t->edges);
    free(t);
}

uint32_t npr_sil_tree_tasks(const npr_sil_tree *t)
{
    return t->task_count ? t->task_count : 1;
}

size_t npr_sil_tree_bytes(const npr_sil_tree *t)
{
    return sizeof *t + (size_t)t->node_count / 2 * sizeof *t->pairs +
           (size_t)t->edge_count * sizeof *t->edges;
}
