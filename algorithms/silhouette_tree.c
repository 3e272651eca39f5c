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
 *     an edge, three of them at random. edge_test below is
 *     npr_sil_test_d's arithmetic, operation for operation (negating a
 *     normal negates the dot product exactly, and its sign), and both
 *     files are compiled without contraction into fused multiply-adds
 *     (CMakeLists.txt), so that its signs are npr_sil_test_d's, bit for
 *     bit.
 *   - The node test is the paper's, made conservative for floating point.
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
 * rounding there), and node_skipped evaluates LB and UB in double from
 * them with an error below 20 u (|q| + R), where the tree's R bounds
 * |p - o| + |dt| over every node, so that |x - p| <= |q| + R. A node is
 * skipped only when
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

#include <assert.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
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
/* The relative margin of a skip; see the bound above. */
#define EPS 1e-9
/* Cones wider than acos(MIN_COS) are not stored (their apexes would go
 * far away): such a node is always searched. */
#define MIN_COS 1e-3
/* The axis is stored as int16 (AXIS_SCALE times the unit vector), cos and
 * sin as uint16 in units of 1 / TRIG_SCALE. */
#define AXIS_SCALE 32767.0
#define AXIS_NORM_MAX 32768.0 /* >= |A| after rounding */
#define TRIG_SCALE 65535.0
/* node.count of an inner node. */
#define INNER UINT16_MAX
/* Enough for any tree of median splits on 2^32 runs. */
#define MAX_DEPTH 64
/* The search is cut into at most TASKS_MAX subtrees (tasks), the largest
 * split in two while it has at least 2 TASK_MIN_EDGES edges: bumpy-1m's
 * 1.5 million edges make 32 tasks of 44,000-50,000, bumpy-100k's 150,000
 * make 8, and a tree under 32,768 edges is one task, searched on the
 * calling thread alone (a wake-up costs more than its search). Two
 * threads take tasks as they finish them, so 32 for 2 balances the
 * silhouette, not the edges. */
#define TASKS_MAX 32
#define TASK_MIN_EDGES 16384u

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

/* What npr_sil_test_d reads of one edge of the tree: one cache line. */
typedef struct leaf_edge {
    double n0[3]; /* normals_d of its first face */
    double n1[3]; /* of its second, negated on a FLIPPED edge */
    float p[3];   /* its v0, as the mesh holds it */
    uint32_t edge;
} leaf_edge;
_Static_assert(sizeof(leaf_edge) == 64, "a leaf edge is one cache line");

/* Two siblings as the search reads them, member by member so that both
 * are tested at once: 64 bytes, one cache line (the array is aligned). */
typedef struct pair {
    float ox[2], oy[2], oz[2], dt[2];
    int16_t ax[2], ay[2], az[2];
    uint16_t cos_a[2], sin_a[2];
    uint16_t count[2];
    uint32_t link[2]; /* leaf: its first leaf_edge; inner: the pair
                         below */
} pair;
_Static_assert(sizeof(pair) == 64, "a pair is one cache line");

/* The subtree under node `child` of pair `pair`; the task writes its
 * candidates to out[off] on, off being the edges of the tasks before it,
 * so that no task can reach the next one's slice. */
typedef struct task {
    uint32_t pair, child, edges, off;
} task;

struct job;

/* The second thread and its handoff. gen, quit and job are the mutex's;
 * next is (generation << 32) | the next task to take, done the tasks
 * finished in this generation. */
typedef struct worker {
    pthread_t thread;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    uint32_t gen;
    int quit;
    struct job *job;
    _Atomic uint64_t next;
    _Atomic uint32_t done;
} worker;

struct npr_sil_tree {
    const npr_sil_mesh *s;
    pair *pairs;         /* pairs[0] holds the root and an empty leaf */
    leaf_edge *edges;    /* the leaves' edges, leaf after leaf */
    uint32_t node_count, edge_count;
    double r;            /* >= R + |o|_1 in every node (R: |p - o| +
                            |dt| there), for the margin */
    task tasks[TASKS_MAX];
    uint32_t task_count;
    int threads;         /* 1 or 2 (npr_sil_tree_set_threads) */
    worker *w;           /* NULL: one task, or no thread could start */
};

static void worker_start(npr_sil_tree *t);
static void worker_stop(npr_sil_tree *t);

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
 * order, each a whole subtree: the nodes above them are not tested (they
 * can only skip what their subtrees' roots would, less often: a node's
 * normals include its children's). */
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
        uint32_t below = t->pairs[t->tasks[big].pair].link[t->tasks[big].child];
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
        worker_start(t);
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
    worker_stop(t);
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

/* EPS (|q|_1 + R) of the file's comment, scaled as node_skipped's LB and
 * UB are (by TRIG_SCALE |A|), bounded for every node at once:
 * |q|_1 <= |x|_1 + |o|_1. */
static double frame_margin(const npr_sil_tree *t, const npr_sil_view *v)
{
    double x1 = fabs(v->eye[0]) + fabs(v->eye[1]) + fabs(v->eye[2]);
    return EPS * AXIS_NORM_MAX * TRIG_SCALE *
           (x1 + (v->ortho ? 0.0 : t->r)) * (1.0 + 1e-6);
}

#if defined(__GNUC__)
#define PREFETCH(p) __builtin_prefetch(p)
#else
#define PREFETCH(p) ((void)(p))
#endif

/* The walk is depth first, but keeps up to LAG sibling pairs asked for
 * from memory before it tests them: memory latency, not arithmetic,
 * bounds the search. Past STACK_SOFT pending pairs it takes the newest
 * at once, a plain depth-first step, which grows the stack by at most one
 * per level of the tree (and the tree has fewer than MAX_DEPTH): so
 * STACK_CAP is never passed. The second pass asks for the leaf_edge of
 * the candidate AHEAD. */
#define LAG 16
#define STACK_SOFT 256
#define STACK_CAP (STACK_SOFT + 2 * MAX_DEPTH + 2)
#define AHEAD 16

/* With GCC or Clang the two siblings are tested in one pass of two-wide
 * vectors; the scalar loop below is the same arithmetic (and is what
 * NPR_SIL_TREE_SCALAR builds, to test it). */
#if defined(__GNUC__) && !defined(NPR_SIL_TREE_SCALAR)
typedef double v2d __attribute__((vector_size(16)));
typedef float v2f __attribute__((vector_size(8)));
typedef int16_t v2s __attribute__((vector_size(4)));
typedef uint16_t v2u __attribute__((vector_size(4)));
typedef int64_t v2l __attribute__((vector_size(16)));

static v2d v2d_f(const float *x)
{
    v2f v;
    memcpy(&v, x, sizeof v);
    return __builtin_convertvector(v, v2d);
}

static v2d v2d_s(const int16_t *x)
{
    v2s v;
    memcpy(&v, x, sizeof v);
    return __builtin_convertvector(v, v2d);
}

static v2d v2d_u(const uint16_t *x)
{
    v2u v;
    memcpy(&v, x, sizeof v);
    return __builtin_convertvector(v, v2d);
}

/* Bit c set when node c of the pair is skipped: every face below it is
 * strictly on one side of the eye, by the margin of the file's comment
 * (frame_margin). persp is 0 under an orthographic view (o and dt drop
 * out), else 1. The comparison is squared, z > sin_a rho as z^2 >
 * sin_a^2 rho^2 for z > 0, which moves the bound by a relative 6 u at
 * most. A node without cones (cos_a 0, o and dt 0) gets z = -margin: it
 * is never skipped. */
static unsigned pair_skipped(const pair *p, const double e[3], double persp,
                             double margin)
{
    v2d q0 = e[0] - persp * v2d_f(p->ox);
    v2d q1 = e[1] - persp * v2d_f(p->oy);
    v2d q2 = e[2] - persp * v2d_f(p->oz);
    v2d dt = persp * v2d_f(p->dt);
    v2d a0 = v2d_s(p->ax), a1 = v2d_s(p->ay), a2 = v2d_s(p->az);
    v2d cs = v2d_u(p->cos_a), sn = v2d_u(p->sin_a);
    v2d h = q0 * a0 + q1 * a1 + q2 * a2;
    v2d x0 = q1 * a2 - q2 * a1;
    v2d x1 = q2 * a0 - q0 * a2;
    v2d x2 = q0 * a1 - q1 * a0;
    v2d front = h * cs - margin, back = (dt - h) * cs - margin;
    v2l pick = front > back;
    v2d z = (v2d)((pick & (v2l)front) | (~pick & (v2l)back));
    v2l yes = (z > 0.0) & (z * z > sn * sn * (x0 * x0 + x1 * x1 + x2 * x2));
    return (unsigned)(yes[0] & 1) | (unsigned)(yes[1] & 2);
}
#else
static unsigned pair_skipped(const pair *p, const double e[3], double persp,
                             double margin)
{
    unsigned yes = 0;
    for (int c = 0; c < 2; c++) {
        double q0 = e[0] - persp * p->ox[c], q1 = e[1] - persp * p->oy[c];
        double q2 = e[2] - persp * p->oz[c], dt = persp * p->dt[c];
        double a0 = p->ax[c], a1 = p->ay[c], a2 = p->az[c];
        double cs = p->cos_a[c], sn = p->sin_a[c];
        double h = q0 * a0 + q1 * a1 + q2 * a2;
        double x0 = q1 * a2 - q2 * a1;
        double x1 = q2 * a0 - q0 * a2;
        double x2 = q0 * a1 - q1 * a0;
        double front = h * cs - margin, back = (dt - h) * cs - margin;
        double z = front > back ? front : back;
        if (z > 0.0 && z * z > sn * sn * (x0 * x0 + x1 * x1 + x2 * x2))
            yes |= 1u << c;
    }
    return yes;
}
#endif

/* npr_sil_test_d on the edge x copies, operation for operation: 1 when
 * its faces' signs differ or one is 0. */
static int edge_test(const leaf_edge *x, const npr_sil_view *v)
{
    double d[3];
    for (int k = 0; k < 3; k++)
        d[k] = v->ortho ? v->eye[k] : v->eye[k] - (double)x->p[k];
    double a = d[0] * x->n0[0] + d[1] * x->n0[1] + d[2] * x->n0[2];
    double b = d[0] * x->n1[0] + d[1] * x->n1[1] + d[2] * x->n1[2];
    int s0 = (a > 0.0) - (a < 0.0), s1 = (b > 0.0) - (b < 0.0);
    return s0 * s1 <= 0;
}

/* Tests the nodes of the sibling pair at p that `mask` names (bit c for
 * node c): pushes the pairs below nodes that are not skipped, appends the
 * leaf_edge indices of leaves that are not. */
static void visit_pair(const npr_sil_tree *t, const npr_sil_view *v,
                       double persp, double margin, uint32_t p,
                       unsigned mask, uint32_t *stack, uint32_t *sp,
                       uint32_t *out, uint32_t *cand)
{
    const pair *pr = &t->pairs[p];
    unsigned skipped = pair_skipped(pr, v->eye, persp, margin);
    for (int c = 0; c < 2; c++) {
        if ((skipped & (1u << c)) || !(mask & (1u << c)))
            continue;
        if (pr->count[c] == INNER) {
            NPR_CHECK(*sp < STACK_CAP, "traversal stack full (%d)", STACK_CAP);
            stack[(*sp)++] = pr->link[c];
        } else {
            for (uint32_t j = 0; j < pr->count[c]; j++)
                out[*cand + j] = pr->link[c] + j;
            *cand += pr->count[c];
        }
    }
}

/* One find: what every task reads, and what each writes of its own. */
typedef struct job {
    const npr_sil_tree *t;
    const npr_sil_view *v;
    uint32_t *out;
    double margin, persp;
    uint32_t cand[TASKS_MAX];  /* task k's candidates */
    uint32_t found[TASKS_MAX]; /* its silhouette edges, at out[off] on */
} job;

/* Task k: the subtree's leaves that are not skipped, depth first with
 * the FIFO of prefetched pairs, their leaf_edge indices into out[] from
 * the task's offset on; then npr_sil_test_d's test on each, the edges
 * found kept in place at the front of the slice. */
static void run_task(job *j, uint32_t k)
{
    const npr_sil_tree *t = j->t;
    const npr_sil_view *v = j->v;
    const task *tk = &t->tasks[k];
    uint32_t *out = j->out + tk->off, cand = 0;
    uint32_t stack[STACK_CAP], sp = 0;
    uint32_t fifo[LAG], head = 0, len = 0;
    visit_pair(t, v, j->persp, j->margin, tk->pair, 1u << tk->child, stack,
               &sp, out, &cand);
    for (;;) {
        uint32_t p;
        if (sp > STACK_SOFT) {
            p = stack[--sp];
        } else {
            while (len < LAG && sp > 0) {
                uint32_t q = stack[--sp];
                PREFETCH(&t->pairs[q]);
                fifo[(head + len++) % LAG] = q;
            }
            if (len == 0)
                break;
            p = fifo[head];
            head = (head + 1) % LAG;
            len--;
        }
        visit_pair(t, v, j->persp, j->margin, p, 3u, stack, &sp, out,
                   &cand);
    }
    uint32_t n = 0;
    for (uint32_t i = 0; i < cand; i++) {
        if (i + AHEAD < cand)
            PREFETCH(&t->edges[out[i + AHEAD]]);
        const leaf_edge *x = &t->edges[out[i]];
        if (edge_test(x, v))
            out[n++] = x->edge;
    }
    j->cand[k] = cand;
    j->found[k] = n;
}

/* Takes tasks of generation gen from w->next and runs them until none is
 * left; a claim fails once the generation has moved on, so a thread that
 * comes late to a find never touches the next one's job. */
static void take_tasks(worker *w, job *j, uint32_t gen, uint32_t tasks)
{
    for (;;) {
        uint64_t cur = atomic_load_explicit(&w->next, memory_order_relaxed);
        do {
            if ((uint32_t)(cur >> 32) != gen || (uint32_t)cur >= tasks)
                return;
        } while (!atomic_compare_exchange_weak_explicit(
            &w->next, &cur, cur + 1, memory_order_acquire,
            memory_order_relaxed));
        run_task(j, (uint32_t)cur);
        atomic_fetch_add_explicit(&w->done, 1, memory_order_release);
    }
}

/* The second thread: sleeps on the condition variable until a find
 * publishes a new generation, then takes that find's tasks. */
static void *worker_main(void *arg)
{
    npr_sil_tree *t = arg;
    worker *w = t->w;
    uint32_t seen = 0;
    pthread_mutex_lock(&w->mu);
    for (;;) {
        while (w->gen == seen && !w->quit)
            pthread_cond_wait(&w->cv, &w->mu);
        if (w->quit)
            break;
        seen = w->gen;
        job *j = w->job;
        pthread_mutex_unlock(&w->mu);
        take_tasks(w, j, seen, t->task_count);
        pthread_mutex_lock(&w->mu);
    }
    pthread_mutex_unlock(&w->mu);
    return NULL;
}

static void worker_start(npr_sil_tree *t)
{
    worker *w = calloc(1, sizeof *w);
    if (!w)
        return;
    atomic_init(&w->next, 0);
    atomic_init(&w->done, 0);
    if (pthread_mutex_init(&w->mu, NULL) != 0) {
        free(w);
        return;
    }
    if (pthread_cond_init(&w->cv, NULL) != 0) {
        pthread_mutex_destroy(&w->mu);
        free(w);
        return;
    }
    t->w = w;
    if (pthread_create(&w->thread, NULL, worker_main, t) != 0) {
        pthread_cond_destroy(&w->cv);
        pthread_mutex_destroy(&w->mu);
        free(w);
        t->w = NULL;
    }
}

static void worker_stop(npr_sil_tree *t)
{
    worker *w = t->w;
    if (!w)
        return;
    pthread_mutex_lock(&w->mu);
    w->quit = 1;
    pthread_mutex_unlock(&w->mu);
    pthread_cond_signal(&w->cv);
    pthread_join(w->thread, NULL);
    pthread_cond_destroy(&w->cv);
    pthread_mutex_destroy(&w->mu);
    free(w);
    t->w = NULL;
}

#if defined(__x86_64__) || defined(__i386__)
#define CPU_RELAX() __builtin_ia32_pause()
#else
#define CPU_RELAX() ((void)0)
#endif

void npr_sil_tree_set_threads(npr_sil_tree *t, int threads)
{
    NPR_CHECK(t && (threads == 1 || threads == 2),
              "npr_sil_tree_set_threads takes 1 or 2 threads, not %d",
              threads);
    t->threads = threads;
}

uint32_t npr_sil_tree_find(const npr_sil_tree *t, const npr_sil_view *v,
                           uint32_t *out, uint32_t *tested)
{
    job j = {.t = t, .v = v, .out = out, .margin = frame_margin(t, v),
             .persp = v->ortho ? 0.0 : 1.0};
    uint32_t tasks = t->task_count;
    worker *w = t->w;
    if (tasks > 1 && w && t->threads == 2) {
        /* Publish the job under the mutex (the worker reads it there with
         * the generation), start the worker, and take tasks alongside. */
        pthread_mutex_lock(&w->mu);
        uint32_t gen = ++w->gen;
        w->job = &j;
        atomic_store_explicit(&w->done, 0, memory_order_relaxed);
        atomic_store_explicit(&w->next, (uint64_t)gen << 32,
                              memory_order_relaxed);
        pthread_mutex_unlock(&w->mu);
        pthread_cond_signal(&w->cv);
        take_tasks(w, &j, gen, tasks);
        /* The worker's last task is short; it is not worth a sleep. */
        while (atomic_load_explicit(&w->done, memory_order_acquire) < tasks)
            CPU_RELAX();
    } else {
        for (uint32_t k = 0; k < tasks; k++)
            run_task(&j, k);
    }
    /* The slices' silhouette edges, one after another in task order: the
     * list does not depend on which thread ran which task. */
    uint32_t n = 0, cand = 0;
    for (uint32_t k = 0; k < tasks; k++) {
        memmove(&out[n], &out[t->tasks[k].off],
                (size_t)j.found[k] * sizeof *out);
        n += j.found[k];
        cand += j.cand[k];
    }
    if (tested)
        *tested = cand;
    return n;
}
