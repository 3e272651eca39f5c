/*
 * Sampled surface distance (mesh_distance.h), after Cignoni, Rocchini and
 * Scopigno, "Metro: measuring error on simplified surfaces", Computer
 * Graphics Forum 17(2), 1998: the one-sided distance from surface A to B
 * is estimated by sampling A and taking, for each sample, the distance to
 * the nearest point of B; the symmetric Hausdorff distance is the larger
 * of the two one-sided maxima. Metro samples vertices, edges and faces;
 * here vertices and faces (area-proportional, systematic).
 *
 * No library Debian ships does this: meshoptimizer 0.18 has no distance
 * query and assimp none, hence this file.
 *
 * The nearest-point query. The target's triangles are binned into a
 * uniform grid, each into every cell its bounding box overlaps. A query
 * starts at the cell holding the point (clamped into the grid) and scans
 * rings of cells (the cells at Chebyshev distance r from it) outward,
 * skipping cells and rows of cells whose box is farther than the best
 * distance found. Every triangle with a point inside the block of rings
 * 0..r has been tested by then, so once the distance from the point to
 * the cells outside that block is at least the best, nothing left can
 * beat it: the search is exact, not approximate. (Cell numbers come from
 * one rounded division and the block's walls from one rounded product, so
 * "exact" is up to a relative error of a few units of double rounding.)
 *
 * The point-triangle distance is the closest point on a triangle of
 * Ericson, "Real-Time Collision Detection" (2005), section 5.1.5, by
 * Voronoi regions of vertices, edges and face, in double. Its regions come
 * from differences of products whose error grows as the triangle thins, so
 * slivers (and zero-area faces) use instead the smallest of the distances
 * to the three edges and, when the point projects inside, to the plane:
 * slower, but its inside test errs only within rounding of an edge, where
 * both answers agree.
 *
 * The grid's size. Cells are about twice the side of a square of the mean
 * face area, so a cell of a surface holds a few triangles; but at most
 * CELLS_PER_FACE cells a face (a closed surface's grid is mostly empty
 * cells, whose count grows as faces^1.5) and at most ITEMS_PER_FACE
 * cell entries a face (long slivers span many cells): past either the
 * cells grow until both hold.
 */
#include "mesh_distance.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rng.h"

#define CELLS_PER_FACE 4
#define ITEMS_PER_FACE 12
/* A triangle is a sliver when |ab x ac|^2 <= SLIVER * (longest edge)^4,
 * i.e. its height is below about 1e-3 of its longest edge: Ericson's
 * barycentric ratios there lose up to DBL_EPSILON / SLIVER of the edge. */
#define SLIVER 1e-6

struct npr_nearest_grid {
    double lo[3];     /* the low corner of cell (0, 0, 0) */
    double cell;      /* the cells' side */
    double inv_cell;  /* 1 / cell */
    int n[3];         /* cells along x, y and z */
    uint32_t *start;  /* cell c holds items[start[c] .. start[c + 1] - 1] */
    uint32_t *items;  /* triangle numbers, cell after cell */
    float *corners;   /* 9 floats a triangle: its three corners */
    uint8_t *sliver;  /* 1: use the fallback, not Ericson's regions */
    uint32_t tri_count;
};

/* ---- small vector helpers, in double ------------------------------- */

static void sub3(double r[3], const double a[3], const double b[3])
{
    r[0] = a[0] - b[0], r[1] = a[1] - b[1], r[2] = a[2] - b[2];
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(double r[3], const double a[3], const double b[3])
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

/* |ap - v ab - w ac|^2: the distance from p to a + v ab + w ac, computed
 * from a rather than as p minus that point, which would cancel. */
static double off2(const double ap[3], const double ab[3], double v,
                   const double ac[3], double w)
{
    double d[3];
    for (int i = 0; i < 3; i++)
        d[i] = ap[i] - v * ab[i] - w * ac[i];
    return dot3(d, d);
}

/* num / den for a ratio in [0, 1] whose den is 0 only in rounding's
 * corner cases (a zero-length edge): 0 there, never NaN. */
static double ratio(double num, double den)
{
    return den > 0.0 ? num / den : 0.0;
}

/* ---- point-triangle distance --------------------------------------- */

/* Squared distance from p to triangle abc: Ericson 5.1.5, region by
 * region (ap, bp and cp are p's offsets from the corners). -1 when the
 * face region's denominator is not positive, which rounding alone can
 * cause: the caller then asks sliver_dist2. */
static double ericson_dist2(const double p[3], const double a[3],
                            const double b[3], const double c[3])
{
    double ab[3], ac[3], ap[3], bp[3], cp[3];
    sub3(ab, b, a), sub3(ac, c, a), sub3(ap, p, a);
    double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0)
        return dot3(ap, ap); /* vertex a */
    sub3(bp, p, b);
    double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
    if (d3 >= 0.0 && d4 <= d3)
        return dot3(bp, bp); /* vertex b */
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
        return off2(ap, ab, ratio(d1, d1 - d3), ac, 0.0); /* edge ab */
    sub3(cp, p, c);
    double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
    if (d6 >= 0.0 && d5 <= d6)
        return dot3(cp, cp); /* vertex c */
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
        return off2(ap, ab, 0.0, ac, ratio(d2, d2 - d6)); /* edge ac */
    double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
        /* edge bc: b + w (c - b) = a + (1 - w) ab + w ac */
        double w = ratio(d4 - d3, (d4 - d3) + (d5 - d6));
        return off2(ap, ab, 1.0 - w, ac, w);
    }
    double den = va + vb + vc; /* > 0 but where rounding upsets regions */
    if (!(den > 0.0))
        return -1.0;
    return off2(ap, ab, vb / den, ac, vc / den); /* face */
}

/* Squared distance from p to segment ab (a point when a == b). */
static double segment_dist2(const double p[3], const double a[3],
                            const double b[3])
{
    double ab[3], ap[3];
    sub3(ab, b, a), sub3(ap, p, a);
    double t = ratio(dot3(ap, ab), dot3(ab, ab));
    t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
    return off2(ap, ab, t, ab, 0.0);
}

/* 1 when q (in the plane of abc, normal n) is on the inner side of edge
 * ab, ties included. */
static int inside_edge(const double a[3], const double b[3],
                       const double q[3], const double n[3])
{
    double ab[3], aq[3], c[3];
    sub3(ab, b, a), sub3(aq, q, a), cross3(c, ab, aq);
    return dot3(c, n) >= 0.0;
}

/* Squared distance from p to a sliver or zero-area triangle: the nearest
 * edge, or the plane when p projects inside. */
static double sliver_dist2(const double p[3], const double a[3],
                           const double b[3], const double c[3])
{
    double best = segment_dist2(p, a, b);
    double e = segment_dist2(p, b, c);
    best = e < best ? e : best;
    e = segment_dist2(p, c, a);
    best = e < best ? e : best;
    double ab[3], ac[3], ap[3], n[3], q[3];
    sub3(ab, b, a), sub3(ac, c, a), sub3(ap, p, a), cross3(n, ab, ac);
    double nn = dot3(n, n);
    if (!(nn > 0.0))
        return best;
    double h = dot3(ap, n) / nn; /* p = q + h n */
    for (int i = 0; i < 3; i++)
        q[i] = p[i] - h * n[i];
    if (inside_edge(a, b, q, n) && inside_edge(b, c, q, n) &&
        inside_edge(c, a, q, n)) {
        double plane = h * h * nn;
        best = plane < best ? plane : best;
    }
    return best;
}

static void corners_d(const float *f, double a[3], double b[3], double c[3])
{
    for (int i = 0; i < 3; i++)
        a[i] = f[i], b[i] = f[3 + i], c[i] = f[6 + i];
}

static double triangle_dist2(const npr_nearest_grid *g, uint32_t t,
                             const double p[3])
{
    double a[3], b[3], c[3];
    corners_d(&g->corners[9 * (size_t)t], a, b, c);
    double d2 = g->sliver[t] ? -1.0 : ericson_dist2(p, a, b, c);
    return d2 >= 0.0 ? d2 : sliver_dist2(p, a, b, c);
}

static int is_sliver(const double a[3], const double b[3], const double c[3])
{
    double ab[3], ac[3], bc[3], n[3];
    sub3(ab, b, a), sub3(ac, c, a), sub3(bc, c, b), cross3(n, ab, ac);
    double l = dot3(ab, ab);
    l = dot3(ac, ac) > l ? dot3(ac, ac) : l;
    l = dot3(bc, bc) > l ? dot3(bc, bc) : l;
    return !(dot3(n, n) > SLIVER * l * l);
}

/* ---- building the grid --------------------------------------------- */

/* The cell along axis d that holds coordinate x, clamped into the grid
 * (NaN to cell 0). Monotonic in x, so a triangle's points lie in cells
 * between those of its bounding box's corners. */
static int cell_of(const npr_nearest_grid *g, int d, double x)
{
    double t = floor((x - g->lo[d]) * g->inv_cell);
    if (!(t > 0.0))
        return 0;
    if (t >= (double)(g->n[d] - 1))
        return g->n[d] - 1;
    return (int)t;
}

/* The cells triangle t's bounding box overlaps: lo[d] .. hi[d]. */
static void tri_cells(const npr_nearest_grid *g, uint32_t t, int lo[3],
                      int hi[3])
{
    const float *f = &g->corners[9 * (size_t)t];
    for (int d = 0; d < 3; d++) {
        float mn = f[d], mx = f[d];
        for (int k = 1; k < 3; k++) {
            mn = f[3 * k + d] < mn ? f[3 * k + d] : mn;
            mx = f[3 * k + d] > mx ? f[3 * k + d] : mx;
        }
        lo[d] = cell_of(g, d, mn), hi[d] = cell_of(g, d, mx);
    }
}

/* Copies m's corners, flags slivers, and finds the bounding box and the
 * total area. */
static void load_triangles(npr_nearest_grid *g, const npr_mesh *m,
                           double hi[3], double *area)
{
    *area = 0.0;
    for (int d = 0; d < 3; d++)
        g->lo[d] = INFINITY, hi[d] = -INFINITY;
    for (uint32_t t = 0; t < g->tri_count; t++) {
        float *f = &g->corners[9 * (size_t)t];
        for (int k = 0; k < 3; k++) {
            uint32_t v = m->indices[3 * (size_t)t + k];
            NPR_CHECK(v < m->vertex_count, "face %u uses vertex %u of %u",
                      t, v, m->vertex_count);
            for (int d = 0; d < 3; d++) {
                float x = m->positions[3 * (size_t)v + d];
                NPR_CHECK(isfinite(x), "vertex %u is not finite", v);
                f[3 * k + d] = x;
                g->lo[d] = x < g->lo[d] ? x : g->lo[d];
                hi[d] = x > hi[d] ? x : hi[d];
            }
        }
        double a[3], b[3], c[3], n[3];
        corners_d(f, a, b, c);
        g->sliver[t] = (uint8_t)is_sliver(a, b, c);
        *area += 0.5 * npr_face_cross_d(m, t, n);
    }
}

/* Cells along each axis for cell side h; returns their product (in
 * double: it may be far beyond any integer before h is settled). */
static double cells_for(npr_nearest_grid *g, const double hi[3], double h)
{
    double total = 1.0;
    for (int d = 0; d < 3; d++) {
        double k = floor((hi[d] - g->lo[d]) / h) + 1.0;
        g->n[d] = k < (double)INT32_MAX ? (int)k : INT32_MAX;
        total *= k;
    }
    g->cell = h, g->inv_cell = 1.0 / h;
    return total;
}

/* Cell entries the triangles would make at the current size, stopping
 * once past limit. */
static double items_for(const npr_nearest_grid *g, double limit)
{
    double total = 0.0;
    for (uint32_t t = 0; t < g->tri_count && total <= limit; t++) {
        int lo[3], hi[3];
        tri_cells(g, t, lo, hi);
        total += (double)(hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) *
                 (hi[2] - lo[2] + 1);
    }
    return total;
}

/* Picks the cell side (see the file's comment); returns the cell count. */
static size_t size_grid(npr_nearest_grid *g, const double hi[3],
                        double area)
{
    double faces = (double)g->tri_count, extent = 0.0;
    for (int d = 0; d < 3; d++)
        extent = fmax(extent, hi[d] - g->lo[d]);
    double h = 2.0 * sqrt(area / faces);
    /* no area (all faces degenerate) or a side lost to rounding */
    if (!(h > extent * 1e-9) || !isfinite(h))
        h = extent > 0.0 ? extent / cbrt(faces) : 1.0;
    double max_cells = CELLS_PER_FACE * faces + 64.0;
    double max_items = fmin(ITEMS_PER_FACE * faces + 4096.0,
                            (double)UINT32_MAX - 1.0);
    while (cells_for(g, hi, h) > max_cells)
        h *= 1.25;
    while (items_for(g, max_items) > max_items)
        cells_for(g, hi, h *= 1.25);
    return (size_t)g->n[0] * (size_t)g->n[1] * (size_t)g->n[2];
}

static size_t cell_index(const npr_nearest_grid *g, int i, int j, int k)
{
    return ((size_t)k * (size_t)g->n[1] + (size_t)j) * (size_t)g->n[0] +
           (size_t)i;
}

/* Calls back for each cell triangle t overlaps: counting, then filling. */
static void bin_triangles(npr_nearest_grid *g, size_t cells, int fill)
{
    for (uint32_t t = 0; t < g->tri_count; t++) {
        int lo[3], hi[3];
        tri_cells(g, t, lo, hi);
        for (int k = lo[2]; k <= hi[2]; k++)
            for (int j = lo[1]; j <= hi[1]; j++)
                for (int i = lo[0]; i <= hi[0]; i++) {
                    size_t c = cell_index(g, i, j, k);
                    if (fill)
                        g->items[g->start[c]++] = t;
                    else
                        g->start[c + 1]++;
                }
    }
    if (fill) { /* each start[c] now holds start[c + 1]: shift back */
        memmove(g->start + 1, g->start, cells * sizeof *g->start);
        g->start[0] = 0;
    }
}

/* Counting sort of the cell entries into start and items. */
static int fill_grid(npr_nearest_grid *g, size_t cells)
{
    g->start = calloc(cells + 1, sizeof *g->start);
    if (!g->start)
        return -1;
    bin_triangles(g, cells, 0);
    for (size_t c = 0; c < cells; c++)
        g->start[c + 1] += g->start[c];
    g->items = malloc(((size_t)g->start[cells] + 1) * sizeof *g->items);
    if (!g->items)
        return -1;
    bin_triangles(g, cells, 1);
    return 0;
}

npr_nearest_grid *npr_nearest_grid_create(const npr_mesh *m)
{
    NPR_CHECK(m != NULL, "no mesh");
    npr_nearest_grid *g = calloc(1, sizeof *g);
    if (!g)
        return NULL;
    g->tri_count = m->face_count;
    if (g->tri_count == 0)
        return g; /* answers INFINITY */
    g->corners = malloc((size_t)g->tri_count * 9 * sizeof *g->corners);
    g->sliver = malloc(g->tri_count);
    if (!g->corners || !g->sliver)
        goto fail;
    double hi[3], area;
    load_triangles(g, m, hi, &area);
    size_t cells = size_grid(g, hi, area);
    if (fill_grid(g, cells) != 0)
        goto fail;
    return g;
fail:
    npr_nearest_grid_destroy(g);
    return NULL;
}

void npr_nearest_grid_destroy(npr_nearest_grid *g)
{
    if (!g)
        return;
    free(g->start);
    free(g->items);
    free(g->corners);
    free(g->sliver);
    free(g);
}

/* ---- the query ----------------------------------------------------- */

typedef struct query {
    const npr_nearest_grid *g;
    double p[3];
    int c[3];    /* the cell the rings are centred on */
    double best; /* squared distance to the nearest triangle so far */
} query;

/* Squared distance along axis d from p to the slab of cell i. */
static double axis_gap2(const query *q, int d, int i)
{
    double lo = q->g->lo[d] + i * q->g->cell;
    double gap = lo - q->p[d];
    if (gap <= 0.0)
        gap = q->p[d] - (lo + q->g->cell);
    return gap > 0.0 ? gap * gap : 0.0;
}

static void scan_cell(query *q, int i, int j, int k, double gap_jk)
{
    if (gap_jk + axis_gap2(q, 0, i) >= q->best)
        return;
    const npr_nearest_grid *g = q->g;
    size_t c = cell_index(g, i, j, k);
    for (uint32_t e = g->start[c]; e < g->start[c + 1]; e++) {
        double d2 = triangle_dist2(g, g->items[e], q->p);
        q->best = d2 < q->best ? d2 : q->best;
    }
}

static int clamp_lo(int x) { return x < 0 ? 0 : x; }
static int clamp_hi(int x, int n) { return x > n - 1 ? n - 1 : x; }

/* Scans the cells at Chebyshev distance r from q->c, row by row along x:
 * a row at distance r in y or z is scanned whole, any other row at its
 * two ends only. A row already farther than the best is skipped. */
static void scan_ring(query *q, int r)
{
    const int *c = q->c, *n = q->g->n;
    int i0 = c[0] - r, i1 = c[0] + r;
    for (int k = clamp_lo(c[2] - r); k <= clamp_hi(c[2] + r, n[2]); k++) {
        double gk = axis_gap2(q, 2, k);
        if (gk >= q->best)
            continue;
        for (int j = clamp_lo(c[1] - r); j <= clamp_hi(c[1] + r, n[1]);
             j++) {
            double gjk = gk + axis_gap2(q, 1, j);
            if (gjk >= q->best)
                continue;
            if (abs(k - c[2]) == r || abs(j - c[1]) == r) {
                for (int i = clamp_lo(i0); i <= clamp_hi(i1, n[0]); i++)
                    scan_cell(q, i, j, k, gjk);
                continue;
            }
            if (i0 >= 0)
                scan_cell(q, i0, j, k, gjk);
            if (i1 < n[0])
                scan_cell(q, i1, j, k, gjk);
        }
    }
}

/* Distance from p to the nearest cell outside the block of rings 0..r;
 * INFINITY when the block covers the grid. */
static double outside_gap(const query *q, int r)
{
    const npr_nearest_grid *g = q->g;
    double gap = INFINITY;
    for (int d = 0; d < 3; d++) {
        if (q->c[d] + r + 1 < g->n[d]) {
            double wall = g->lo[d] + (q->c[d] + r + 1) * g->cell;
            gap = fmin(gap, fmax(wall - q->p[d], 0.0));
        }
        if (q->c[d] - r - 1 >= 0) {
            double wall = g->lo[d] + (q->c[d] - r) * g->cell;
            gap = fmin(gap, fmax(q->p[d] - wall, 0.0));
        }
    }
    return gap;
}

double npr_nearest_grid_distance(const npr_nearest_grid *g, const double p[3])
{
    NPR_CHECK(isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]),
              "query point is not finite");
    if (g->tri_count == 0)
        return INFINITY;
    query q = {g, {p[0], p[1], p[2]}, {0, 0, 0}, INFINITY};
    for (int d = 0; d < 3; d++)
        q.c[d] = cell_of(g, d, p[d]);
    for (int r = 0;; r++) {
        scan_ring(&q, r);
        double gap = outside_gap(&q, r);
        if (gap == INFINITY || gap * gap >= q.best)
            break;
    }
    return sqrt(q.best);
}

/* ---- sampling ------------------------------------------------------ */

typedef struct side {
    const npr_nearest_grid *target;
    double max, sum;
    unsigned long count;
} side;

static void measure(side *s, const double p[3])
{
    double d = npr_nearest_grid_distance(s->target, p);
    s->max = d > s->max ? d : s->max;
    s->sum += d;
    s->count++;
}

/* Every vertex a face of m uses, in vertex order. */
static int sample_vertices(const npr_mesh *m, side *s)
{
    uint8_t *used = calloc((size_t)m->vertex_count + 1, 1);
    if (!used)
        return -1;
    for (size_t i = 0; i < (size_t)m->face_count * 3; i++) {
        NPR_CHECK(m->indices[i] < m->vertex_count,
                  "face %zu uses vertex %u of %u", i / 3, m->indices[i],
                  m->vertex_count);
        used[m->indices[i]] = 1;
    }
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        if (!used[v])
            continue;
        const float *x = &m->positions[3 * (size_t)v];
        double p[3] = {x[0], x[1], x[2]};
        measure(s, p);
    }
    free(used);
    return 0;
}

/* A point uniform in face f: (1 - sqrt r1) a + sqrt r1 (1 - r2) b +
 * sqrt r1 r2 c (Osada, Funkhouser, Chazelle, Dobkin, "Shape
 * distributions", ACM TOG 21(4), 2002, section 4.2). */
static void sample_in_face(const npr_mesh *m, uint32_t f, uint64_t *rng,
                           side *s)
{
    double s1 = sqrt(npr_splitmix64_unit(rng)), r2 = npr_splitmix64_unit(rng);
    double w[3] = {1.0 - s1, s1 * (1.0 - r2), s1 * r2}, p[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++) {
        const float *x = &m->positions[3 * (size_t)m->indices[3 * (size_t)f + k]];
        for (int d = 0; d < 3; d++)
            p[d] += w[k] * x[d];
    }
    measure(s, p);
}

/* `count` points by systematic sampling along the faces' running area:
 * the points at (i + u) * total / count for one uniform u, so each face
 * gets its share of count rounded up or down, in face order. */
static void sample_faces(const npr_mesh *m, unsigned long count,
                         uint64_t *rng, side *s)
{
    double total = 0.0, n[3];
    for (uint32_t f = 0; f < m->face_count; f++)
        total += npr_face_cross_d(m, f, n);
    if (!(total > 0.0) || count == 0)
        return;
    double step = total / (double)count, u = npr_splitmix64_unit(rng), run = 0.0;
    unsigned long i = 0;
    uint32_t last = 0; /* the last face with area, for rounding's leftovers */
    for (uint32_t f = 0; f < m->face_count && i < count; f++) {
        double a = npr_face_cross_d(m, f, n);
        if (!(a > 0.0))
            continue;
        run += a, last = f;
        while (i < count && ((double)i + u) * step < run)
            sample_in_face(m, f, rng, s), i++;
    }
    for (; i < count; i++)
        sample_in_face(m, last, rng, s);
}

/* The samples of `from` against the grid over the other mesh. */
static int one_side(const npr_mesh *from, const npr_mesh *to,
                    unsigned long samples, uint64_t seed, side *s)
{
    memset(s, 0, sizeof *s);
    if (from->face_count == 0)
        return 0; /* no surface, no samples */
    npr_nearest_grid *g = npr_nearest_grid_create(to);
    if (!g)
        return -1;
    s->target = g;
    uint64_t rng = seed;
    int rc = sample_vertices(from, s);
    if (rc == 0)
        sample_faces(from, samples, &rng, s);
    npr_nearest_grid_destroy(g);
    return rc;
}

int npr_mesh_distance_sampled(const npr_mesh *a, const npr_mesh *b,
                              unsigned long samples, unsigned seed,
                              npr_mesh_distance *out)
{
    NPR_CHECK(a && b && out, "mesh distance without meshes or result");
    memset(out, 0, sizeof *out);
    side ab, ba;
    /* two streams from one seed */
    uint64_t s0 = (uint64_t)seed * 2u, s1 = (uint64_t)seed * 2u + 1u;
    if (one_side(a, b, samples, s0, &ab) != 0 ||
        one_side(b, a, samples, s1, &ba) != 0)
        return -1;
    out->a_to_b_max = ab.max;
    out->a_to_b_mean = ab.count ? ab.sum / (double)ab.count : 0.0;
    out->b_to_a_max = ba.max;
    out->b_to_a_mean = ba.count ? ba.sum / (double)ba.count : 0.0;
    out->hausdorff = fmax(ab.max, ba.max);
    out->samples_a = ab.count;
    out->samples_b = ba.count;
    return 0;
}
