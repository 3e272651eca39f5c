/*
 * The sampled surface distance (algorithms/mesh_distance.h).
 *
 * Proves, against answers computed here independently of the library: a
 * mesh is 0 from itself; a grid is 0.1 everywhere from itself moved 0.1
 * along its normal; a small patch on a large plane is 0 from the plane
 * but the plane far from it (max from the geometry, mean from a numerical
 * integral); the grid search equals a brute-force loop over every
 * triangle (with its own closest-point method) to 1e-9 for points inside
 * and outside random meshes with degenerate faces, and so does the whole
 * vertex-sampled distance; icosphere level 2 against level 5 is the
 * level-2 sagitta within bounds derived below; empty meshes give the
 * documented 0 and INFINITY; a seed repeats its result. It also reports
 * the measured distance of a simplified bumpy mesh next to
 * meshopt_simplify's result_error, the check the level-of-detail issue
 * asks for.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <meshoptimizer.h>

#include "mesh.h"
#include "mesh_distance.h"
#include "shapes.h"
#include "mesh_test.h"

/* ---- helpers --------------------------------------------------------- */

static void mesh_copy(npr_mesh *dst, const npr_mesh *src)
{
    mesh_from(dst, src->positions, src->vertex_count, src->indices,
              src->face_count);
}

/* x -> s x + t on every vertex. */
static void transform(npr_mesh *m, double s, const double t[3])
{
    for (uint32_t v = 0; v < m->vertex_count; v++)
        for (int d = 0; d < 3; d++) {
            float *x = &m->positions[3 * (size_t)v + d];
            *x = (float)(s * *x + t[d]);
        }
}

static void vec_sub(double r[3], const double a[3], const double b[3])
{
    for (int i = 0; i < 3; i++)
        r[i] = a[i] - b[i];
}

static double vec_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void vertex(const npr_mesh *m, uint32_t v, double out[3])
{
    for (int d = 0; d < 3; d++)
        out[d] = m->positions[3 * (size_t)v + d];
}

/* Squared distance from p to segment ab. */
static double seg2(const double p[3], const double a[3], const double b[3])
{
    double ab[3], ap[3], q[3];
    vec_sub(ab, b, a), vec_sub(ap, p, a);
    double l = vec_dot(ab, ab), t = l > 0 ? vec_dot(ap, ab) / l : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    for (int i = 0; i < 3; i++)
        q[i] = ap[i] - t * ab[i];
    return vec_dot(q, q);
}

/* Squared distance from p to triangle abc, not by Ericson's regions but
 * as the least of: the three edges, and the foot of the perpendicular on
 * the plane (from the 2x2 normal equations by Cramer's rule) when it is
 * inside. Every candidate is a point of the triangle and the nearest
 * point is one of them, so the least is exact. */
static double brute_tri2(const double p[3], const double a[3],
                         const double b[3], const double c[3])
{
    double best = fmin(seg2(p, a, b), fmin(seg2(p, b, c), seg2(p, c, a)));
    double ab[3], ac[3], ap[3], q[3];
    vec_sub(ab, b, a), vec_sub(ac, c, a), vec_sub(ap, p, a);
    double e = vec_dot(ab, ab), f = vec_dot(ab, ac), g = vec_dot(ac, ac);
    double det = e * g - f * f;
    if (!(det > 1e-12 * e * g))
        return best;
    double r1 = vec_dot(ap, ab), r2 = vec_dot(ap, ac);
    double s = (r1 * g - r2 * f) / det, t = (e * r2 - f * r1) / det;
    if (s < 0 || t < 0 || s + t > 1)
        return best;
    for (int i = 0; i < 3; i++)
        q[i] = ap[i] - s * ab[i] - t * ac[i];
    return fmin(best, vec_dot(q, q));
}

/* Distance from p to the nearest triangle of m, trying every one. */
static double brute_distance(const npr_mesh *m, const double p[3])
{
    double best = INFINITY;
    for (uint32_t f = 0; f < m->face_count; f++) {
        double a[3], b[3], c[3];
        vertex(m, m->indices[3 * f], a);
        vertex(m, m->indices[3 * f + 1], b);
        vertex(m, m->indices[3 * f + 2], c);
        best = fmin(best, brute_tri2(p, a, b, c));
    }
    return sqrt(best);
}

static double rnd(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*s >> 11) * 0x1.0p-53;
}

/* A random soup: `nv` vertices in [-1,1]^3 (a quarter of them crowded
 * near the origin, so that cells are uneven), `nf` random faces, of which
 * every 7th repeats an index, every 11th uses the midpoint of an edge
 * (collinear: zero area up to float rounding) and one is a single point. */
static void random_mesh(npr_mesh *m, uint32_t nv, uint32_t nf, uint64_t seed)
{
    float *pos = malloc((size_t)nv * 3 * sizeof *pos);
    uint32_t *idx = malloc((size_t)nf * 3 * sizeof *idx);
    assert_non_null(pos);
    assert_non_null(idx);
    for (uint32_t v = 0; v < nv; v++) {
        double s = v % 4 == 0 ? 0.05 : 1.0;
        for (int d = 0; d < 3; d++)
            pos[3 * v + d] = (float)(s * (2 * rnd(&seed) - 1));
    }
    for (uint32_t f = 0; f < nf; f++)
        for (int k = 0; k < 3; k++)
            idx[3 * f + k] = (uint32_t)(rnd(&seed) * (nv - 2));
    for (uint32_t f = 0; f < nf; f += 7)
        idx[3 * f + 2] = idx[3 * f];
    /* the last two vertices: the midpoint of vertices 0 and 1, and a
     * copy of vertex 2 */
    for (int d = 0; d < 3; d++) {
        pos[3 * (nv - 2) + d] = 0.5f * (pos[d] + pos[3 + d]);
        pos[3 * (nv - 1) + d] = pos[6 + d];
    }
    for (uint32_t f = 5; f < nf; f += 11)
        idx[3 * f] = 0, idx[3 * f + 1] = 1, idx[3 * f + 2] = nv - 2;
    idx[3] = 2, idx[4] = nv - 1, idx[5] = 2;
    mesh_from(m, pos, nv, idx, nf);
    free(pos);
    free(idx);
}

/* ---- tests ----------------------------------------------------------- */

static void mesh_is_zero_from_itself(void **st)
{
    (void)st;
    npr_mesh m;
    assert_int_equal(npr_shape_bumpy(&m, 20000), 0);
    npr_mesh_distance r;
    assert_int_equal(npr_mesh_distance_sampled(&m, &m, 20000, 1, &r), 0);
    assert_int_equal(r.samples_a, m.vertex_count + 20000ul);
    assert_int_equal(r.samples_b, m.vertex_count + 20000ul);
    /* the samples are float corners mixed in double: off their face by
     * double rounding only */
    assert_true(r.hausdorff < 1e-12);
    assert_true(r.a_to_b_mean < 1e-13 && r.b_to_a_mean < 1e-13);
    npr_mesh_free(&m);
}

static void grid_is_0_1_from_itself_moved_0_1_along_its_normal(void **st)
{
    (void)st;
    npr_mesh a, b;
    assert_int_equal(npr_shape_grid(&a, 16, 16), 0);
    mesh_copy(&b, &a);
    const double up[3] = {0, 0, 0.1};
    transform(&b, 1.0, up);
    const double want = (double)0.1f; /* what z = 0.1 is in float */
    npr_mesh_distance r;
    assert_int_equal(npr_mesh_distance_sampled(&a, &b, 5000, 7, &r), 0);
    assert_int_equal(r.samples_a, 17ul * 17ul + 5000ul);
    assert_int_equal(r.samples_b, 17ul * 17ul + 5000ul);
    assert_float_equal(r.a_to_b_max, want, 1e-12);
    assert_float_equal(r.a_to_b_mean, want, 1e-12);
    assert_float_equal(r.b_to_a_max, want, 1e-12);
    assert_float_equal(r.b_to_a_mean, want, 1e-12);
    assert_float_equal(r.hausdorff, want, 1e-12);
    npr_mesh_free(&a);
    npr_mesh_free(&b);
}

/* Distance from (x, y, 0) to the rectangle |x - cx| <= h, |y - cy| <= h
 * in z = 0. */
static double to_rect(double x, double y, double cx, double cy, double h)
{
    double dx = fmax(fabs(x - cx) - h, 0), dy = fmax(fabs(y - cy) - h, 0);
    return sqrt(dx * dx + dy * dy);
}

static void patch_is_on_the_plane_but_the_plane_is_far_from_it(void **st)
{
    (void)st;
    /* a: [0.4, 0.6] x [0.15, 0.35] in z = 0; b: [-1, 1]^2 in z = 0 */
    npr_mesh a, b;
    assert_int_equal(npr_shape_grid(&a, 4, 4), 0);
    const double to[3] = {0.5, 0.25, 0};
    transform(&a, 0.1, to);
    assert_int_equal(npr_shape_grid(&b, 8, 8), 0);
    npr_mesh_distance r;
    assert_int_equal(npr_mesh_distance_sampled(&a, &b, 100000, 3, &r), 0);
    assert_true(r.a_to_b_max < 1e-12);
    /* the farthest point of b is its corner (-1, -1), a vertex, whose
     * nearest point of a is the patch's corner (0.4, 0.15) */
    double far = sqrt(1.4 * 1.4 + 1.15 * 1.15);
    assert_float_equal(r.b_to_a_max, far, 1e-6);
    assert_float_equal(r.hausdorff, far, 1e-6);
    /* The mean over b: the midpoint rule on a 1000^2 grid of the
     * distance to the rectangle. The samples are 100,000 spread
     * systematically plus 81 vertices, so they miss it by well under
     * 0.5 percent. */
    double sum = 0;
    int n = 1000;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            sum += to_rect(-1 + (i + 0.5) * 2.0 / n, -1 + (j + 0.5) * 2.0 / n,
                           0.5, 0.25, 0.1);
    double mean = sum / ((double)n * n);
    print_message("plane to patch: mean %.6f, integral %.6f\n",
                  r.b_to_a_mean, mean);
    assert_float_equal(r.b_to_a_mean, mean, 0.005 * mean);
    npr_mesh_free(&a);
    npr_mesh_free(&b);
}

static void grid_search_equals_brute_force_on_random_meshes(void **st)
{
    (void)st;
    static const uint32_t sizes[][2] = {{12, 9}, {60, 200}, {400, 1500}};
    uint64_t seed = 99;
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        npr_mesh m;
        random_mesh(&m, sizes[s][0], sizes[s][1], 1000 + s);
        npr_nearest_grid *g = npr_nearest_grid_create(&m);
        assert_non_null(g);
        double worst = 0;
        for (int q = 0; q < 3000; q++) {
            /* inside the box, around it, and far out */
            double span = q % 3 == 0 ? 1.0 : q % 3 == 1 ? 2.5 : 40.0;
            double p[3];
            for (int d = 0; d < 3; d++)
                p[d] = span * (2 * rnd(&seed) - 1);
            if (q % 5 == 0) /* on a vertex */
                vertex(&m, (uint32_t)(rnd(&seed) * m.vertex_count), p);
            double got = npr_nearest_grid_distance(g, p);
            double want = brute_distance(&m, p);
            worst = fmax(worst, fabs(got - want));
            if (fabs(got - want) > 1e-9)
                fail_msg("mesh %zu, query %d: grid %.17g, brute force %.17g",
                         s, q, got, want);
        }
        print_message("%u faces: largest difference %.3g\n", m.face_count,
                      worst);
        npr_nearest_grid_destroy(g);
        npr_mesh_free(&m);
    }
}

/* The vertex-only sampled distance (samples = 0) against brute force. */
static void vertex_samples_equal_brute_force(void **st)
{
    (void)st;
    npr_mesh a, b;
    random_mesh(&a, 300, 700, 5);
    assert_int_equal(npr_shape_bumpy(&b, 2000), 0);
    npr_mesh_distance r;
    assert_int_equal(npr_mesh_distance_sampled(&a, &b, 0, 1, &r), 0);
    const npr_mesh *from[2] = {&a, &b}, *to[2] = {&b, &a};
    double got_max[2] = {r.a_to_b_max, r.b_to_a_max};
    double got_mean[2] = {r.a_to_b_mean, r.b_to_a_mean};
    unsigned long got_n[2] = {r.samples_a, r.samples_b};
    for (int s = 0; s < 2; s++) {
        uint8_t *used = calloc(from[s]->vertex_count, 1);
        assert_non_null(used);
        for (size_t i = 0; i < (size_t)from[s]->face_count * 3; i++)
            used[from[s]->indices[i]] = 1;
        double max = 0, sum = 0;
        unsigned long n = 0;
        for (uint32_t v = 0; v < from[s]->vertex_count; v++) {
            if (!used[v])
                continue;
            double p[3];
            vertex(from[s], v, p);
            double d = brute_distance(to[s], p);
            max = fmax(max, d), sum += d, n++;
        }
        free(used);
        assert_int_equal(got_n[s], n);
        assert_float_equal(got_max[s], max, 1e-9);
        assert_float_equal(got_mean[s], sum / (double)n, 1e-9);
    }
    npr_mesh_free(&a);
    npr_mesh_free(&b);
}

/* max over faces of 1 - (distance from the origin to the face's plane):
 * how far the flat faces sink below the unit sphere. */
static double sagitta(const npr_mesh *m)
{
    double worst = 0;
    for (uint32_t f = 0; f < m->face_count; f++) {
        double a[3], b[3], c[3], ab[3], ac[3];
        vertex(m, m->indices[3 * f], a);
        vertex(m, m->indices[3 * f + 1], b);
        vertex(m, m->indices[3 * f + 2], c);
        vec_sub(ab, b, a), vec_sub(ac, c, a);
        double n[3] = {ab[1] * ac[2] - ab[2] * ac[1],
                       ab[2] * ac[0] - ab[0] * ac[2],
                       ab[0] * ac[1] - ab[1] * ac[0]};
        worst = fmax(worst, 1 - fabs(vec_dot(n, a)) / sqrt(vec_dot(n, n)));
    }
    return worst;
}

/* Why the bounds. L2's vertices are among L5's, so the convex L2 lies
 * inside the convex L5, and both inside the unit ball. Above: from any
 * point of either surface, the ray towards the origin meets the other
 * surface within 1 - min(plane distance of L2) = s2. Below: L5 holds the
 * ball of radius 1 - s5, so the point of L2 nearest the origin (the foot
 * on its deepest face) is at least s2 - s5 from L5's surface; the samples
 * on that face (about 625 of them, some 0.008 apart) fall short of the
 * foot, where the gap shrinks only as the square of the offset
 * (0.008^2 / 2 = 3e-5): 1e-4 more covers it. And 1e-6 for float
 * positions. */
static void icosphere_2_against_5_is_the_level_2_sagitta(void **st)
{
    (void)st;
    npr_mesh a, b;
    assert_int_equal(npr_shape_icosphere(&a, 2), 0);
    assert_int_equal(npr_shape_icosphere(&b, 5), 0);
    double s2 = sagitta(&a), s5 = sagitta(&b);
    npr_mesh_distance r;
    assert_int_equal(npr_mesh_distance_sampled(&a, &b, 200000, 11, &r), 0);
    print_message("level 2 sagitta %.6f, level 5 %.6f; measured: 2->5 "
                  "%.6f, 5->2 %.6f, hausdorff %.6f\n",
                  s2, s5, r.a_to_b_max, r.b_to_a_max, r.hausdorff);
    assert_true(r.hausdorff <= s2 + 1e-6);
    assert_true(r.hausdorff >= s2 - s5 - 1e-4 - 1e-6);
    assert_true(r.a_to_b_max >= s2 - s5 - 1e-4 - 1e-6);
    npr_mesh_free(&a);
    npr_mesh_free(&b);
}

static void empty_meshes_are_0_apart_and_infinitely_far_from_others(void **st)
{
    (void)st;
    npr_mesh e, g;
    mesh_from(&e, NULL, 0, NULL, 0);
    assert_int_equal(npr_shape_grid(&g, 2, 2), 0);
    npr_mesh_distance r;
    assert_int_equal(npr_mesh_distance_sampled(&e, &e, 100, 1, &r), 0);
    assert_true(r.hausdorff == 0 && r.a_to_b_mean == 0 && r.b_to_a_mean == 0);
    assert_int_equal(r.samples_a + r.samples_b, 0);
    assert_int_equal(npr_mesh_distance_sampled(&e, &g, 100, 1, &r), 0);
    assert_int_equal(r.samples_a, 0);
    assert_true(r.a_to_b_max == 0 && r.a_to_b_mean == 0);
    assert_int_equal(r.samples_b, 9 + 100);
    assert_true(isinf(r.b_to_a_max) && isinf(r.b_to_a_mean));
    assert_true(isinf(r.hausdorff));
    npr_nearest_grid *ge = npr_nearest_grid_create(&e);
    assert_non_null(ge);
    const double p[3] = {0, 0, 0};
    assert_true(isinf(npr_nearest_grid_distance(ge, p)));
    npr_nearest_grid_destroy(ge);
    npr_mesh_free(&e);
    npr_mesh_free(&g);
}

static void zero_area_faces_are_segments_and_points(void **st)
{
    (void)st;
    /* a segment from (0,0,0) to (2,0,0) (faces 0 and 1, collinear and
     * repeated) and a point at (0,0,3) (face 2) */
    static const float pos[] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 0, 3};
    static const uint32_t idx[] = {0, 1, 2, 0, 2, 2, 3, 3, 3};
    npr_mesh m;
    mesh_from(&m, pos, 4, idx, 3);
    npr_nearest_grid *g = npr_nearest_grid_create(&m);
    assert_non_null(g);
    const double p1[3] = {1.5, 2, 0}, p2[3] = {-3, 0, 4}, p3[3] = {0, 0, 2};
    assert_float_equal(npr_nearest_grid_distance(g, p1), 2.0, 1e-12);
    assert_float_equal(npr_nearest_grid_distance(g, p2), sqrt(10), 1e-12);
    assert_float_equal(npr_nearest_grid_distance(g, p3), 1.0, 1e-12);
    npr_nearest_grid_destroy(g);
    /* no area: its vertices are its only samples */
    npr_mesh d;
    assert_int_equal(npr_shape_grid(&d, 2, 2), 0);
    npr_mesh_distance r;
    assert_int_equal(npr_mesh_distance_sampled(&m, &d, 1000, 1, &r), 0);
    assert_int_equal(r.samples_a, 4);
    assert_float_equal(r.a_to_b_max, 3.0, 1e-12); /* (0,0,3) */
    assert_float_equal(r.b_to_a_max, sqrt(2), 1e-12); /* (-1,+-1) to 0 */
    npr_mesh_free(&m);
    npr_mesh_free(&d);
}

static void same_seed_repeats_and_another_differs(void **st)
{
    (void)st;
    npr_mesh a, b;
    assert_int_equal(npr_shape_icosphere(&a, 1), 0);
    assert_int_equal(npr_shape_bumpy(&b, 1000), 0);
    npr_mesh_distance r1, r2, r3;
    assert_int_equal(npr_mesh_distance_sampled(&a, &b, 3000, 5, &r1), 0);
    assert_int_equal(npr_mesh_distance_sampled(&a, &b, 3000, 5, &r2), 0);
    assert_int_equal(npr_mesh_distance_sampled(&a, &b, 3000, 6, &r3), 0);
    assert_memory_equal(&r1, &r2, sizeof r1);
    assert_true(r1.a_to_b_mean != r3.a_to_b_mean);
    npr_mesh_free(&a);
    npr_mesh_free(&b);
}

/* The level-of-detail issue's check: meshopt_simplify's result_error
 * (relative to meshopt_simplifyScale) next to the measured distance. Only
 * reported and sanity-checked: result_error is a quadric estimate at the
 * collapsed vertices, not a bound on the surfaces' distance. */
static void simplified_bumpy_reports_distance_next_to_result_error(void **st)
{
    (void)st;
    npr_mesh full, lod;
    assert_int_equal(npr_shape_bumpy(&full, 100000), 0);
    mesh_copy(&lod, &full);
    size_t ic = (size_t)full.face_count * 3;
    float err = 0;
    size_t n = meshopt_simplify(lod.indices, full.indices, ic, full.positions,
                                full.vertex_count, 3 * sizeof(float),
                                ic / 20, 1.0f, 0, &err);
    lod.face_count = (uint32_t)(n / 3);
    double scale = meshopt_simplifyScale(full.positions, full.vertex_count,
                                         3 * sizeof(float));
    npr_mesh_distance r;
    assert_int_equal(npr_mesh_distance_sampled(&full, &lod, 200000, 1, &r),
                     0);
    print_message("bumpy %u -> %u faces: result_error %.6f x scale %.4f = "
                  "%.6f; measured hausdorff %.6f (full->lod %.6f, lod->full "
                  "%.6f), means %.6f, %.6f\n",
                  full.face_count, lod.face_count, err, scale, err * scale,
                  r.hausdorff, r.a_to_b_max, r.b_to_a_max, r.a_to_b_mean,
                  r.b_to_a_mean);
    assert_true(lod.face_count < full.face_count / 10);
    assert_true(r.hausdorff > 0 && r.hausdorff < 0.1);
    assert_true(r.a_to_b_mean < r.a_to_b_max);
    npr_mesh_free(&full);
    npr_mesh_free(&lod);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(mesh_is_zero_from_itself),
        cmocka_unit_test(grid_is_0_1_from_itself_moved_0_1_along_its_normal),
        cmocka_unit_test(patch_is_on_the_plane_but_the_plane_is_far_from_it),
        cmocka_unit_test(grid_search_equals_brute_force_on_random_meshes),
        cmocka_unit_test(vertex_samples_equal_brute_force),
        cmocka_unit_test(icosphere_2_against_5_is_the_level_2_sagitta),
        cmocka_unit_test(
            empty_meshes_are_0_apart_and_infinitely_far_from_others),
        cmocka_unit_test(zero_area_faces_are_segments_and_points),
        cmocka_unit_test(same_seed_repeats_and_another_differs),
        cmocka_unit_test(
            simplified_bumpy_reports_distance_next_to_result_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
