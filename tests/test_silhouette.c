/*
 * The feature-edge definitions and the exact reference
 * (algorithms/silhouette.h), GL-free.
 *
 * Proves: a convex sphere's silhouette is one closed loop of edges whose
 * vertices lie within the mesh's longest edge of the analytic silhouette
 * circle; the open cylinder's borders are its two
 * rings; the cube's creases at 60, 100, 0 and 180 degrees, and crease=0
 * marks every non-coplanar edge; the eye exactly in a face's plane gives
 * the same answer in float and double; scaling by 1e-6, 1e6 and 1e-20 and
 * an exact translation by 1e5 (with the eye) leave the edge set as it was;
 * flipped faces are counted and change no silhouette or crease;
 * non-manifold edges are drawn with the borders and never tested; faces of
 * zero area take part in no test; precision and recall are counted right.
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

#include "camera.h"
#include "mesh.h"
#include "shapes.h"
#include "sil_score.h"
#include "silhouette.h"

/* A mesh with everything the silhouette code needs. */
typedef struct edged {
    npr_mesh m;
    npr_adjacency a;
    float *fn;
    npr_sil_mesh s;
    uint32_t *out;
} edged;

static void edged_build(edged *e)
{
    e->fn = malloc(((size_t)e->m.face_count * 3 + 1) * sizeof *e->fn);
    assert_non_null(e->fn);
    npr_mesh_face_normals(&e->m, e->fn);
    assert_int_equal(npr_adjacency_build(&e->m, &e->a), 0);
    assert_int_equal(npr_sil_mesh_build(&e->m, &e->a, e->fn, &e->s), 0);
    e->out = malloc(((size_t)e->a.edge_count + 1) * sizeof *e->out);
    assert_non_null(e->out);
}

static void edged_free(edged *e)
{
    npr_sil_mesh_free(&e->s);
    npr_adjacency_free(&e->a);
    npr_mesh_free(&e->m);
    free(e->fn);
    free(e->out);
}

/* The eye of orbit frame `frame`. */
static void orbit_eye(int frame, float eye[3])
{
    npr_view v;
    npr_camera cam = npr_camera_on(NPR_CAMERA_ORBIT, 7.0);
    npr_camera_eval(&cam, frame, 1.0, 0, &v);
    memcpy(eye, v.eye, sizeof(float[3]));
}

static uint32_t exact(edged *e, const float eye[3], int ortho)
{
    npr_sil_view v;
    npr_sil_view_set(&v, eye, ortho);
    return npr_sil_exact(&e->s, &v, e->out);
}

/* Every silhouette edge by brute force with the float test. */
static uint32_t brute_f(const edged *e, const float eye[3], int ortho,
                        uint32_t *out)
{
    uint32_t n = 0;
    for (uint32_t i = 0; i < e->a.edge_count; i++)
        if (npr_sil_test_f(&e->s, i, eye, ortho))
            out[n++] = i;
    return n;
}

static double edge_length(const npr_mesh *m, const npr_edge *ed)
{
    double s = 0.0;
    for (int k = 0; k < 3; k++) {
        double d = (double)m->positions[3 * ed->v0 + k] -
                   m->positions[3 * ed->v1 + k];
        s += d * d;
    }
    return sqrt(s);
}

/* The silhouette edges form one cycle: every vertex they touch has two of
 * them, and walking from one edge visits them all. */
static void assert_one_closed_loop(const edged *e, uint32_t n)
{
    uint32_t nv = e->m.vertex_count;
    uint32_t *deg = calloc(nv, sizeof *deg);
    uint32_t *nb = malloc((size_t)nv * 2 * sizeof *nb);
    assert_non_null(deg);
    assert_non_null(nb);
    for (uint32_t i = 0; i < n; i++) {
        const npr_edge *ed = &e->a.edges[e->out[i]];
        assert_true(deg[ed->v0] < 2 && deg[ed->v1] < 2);
        nb[2 * ed->v0 + deg[ed->v0]++] = ed->v1;
        nb[2 * ed->v1 + deg[ed->v1]++] = ed->v0;
    }
    uint32_t start = e->a.edges[e->out[0]].v0, prev = start;
    uint32_t at = nb[2 * start], steps = 1;
    for (uint32_t i = 0; i < nv; i++)
        if (deg[i])
            assert_int_equal(deg[i], 2);
    while (at != start) {
        uint32_t next = nb[2 * at] == prev ? nb[2 * at + 1] : nb[2 * at];
        prev = at;
        at = next;
        steps++;
        assert_true(steps <= n);
    }
    assert_int_equal(steps, n);
    free(deg);
    free(nb);
}

static void sphere_silhouette_is_one_closed_loop_near_the_circle(void **st)
{
    for (int shape = 0; shape < 2; shape++) {
        edged e = {0};
        assert_int_equal(shape ? npr_shape_icosphere(&e.m, 4)
                               : npr_shape_uv_sphere(&e.m, 32, 64),
                         0);
        edged_build(&e);
        double longest = 0.0; /* the mesh's resolution */
        for (uint32_t k = 0; k < e.a.edge_count; k++)
            longest = fmax(longest, edge_length(&e.m, &e.a.edges[k]));
        for (int frame = 0; frame < 50; frame += 7) {
            float eye[3];
            orbit_eye(frame, eye);
            uint32_t n = exact(&e, eye, 0);
            assert_true(n >= 8);
            assert_one_closed_loop(&e, n);
            /* The circle: |P| = 1 and P . eye = 1, centre eye / |eye|^2,
             * radius sqrt(1 - 1 / |eye|^2). */
            double d2 = 0.0;
            for (int k = 0; k < 3; k++)
                d2 += (double)eye[k] * eye[k];
            double radius = sqrt(1.0 - 1.0 / d2);
            for (uint32_t i = 0; i < n; i++) {
                const npr_edge *ed = &e.a.edges[e.out[i]];
                uint32_t vs[2] = {ed->v0, ed->v1};
                for (int j = 0; j < 2; j++) {
                    const float *p = &e.m.positions[3 * vs[j]];
                    double along = 0.0, off[3], r2 = 0.0;
                    for (int k = 0; k < 3; k++)
                        along += p[k] * eye[k] / sqrt(d2);
                    for (int k = 0; k < 3; k++) {
                        off[k] = p[k] - along * eye[k] / sqrt(d2);
                        r2 += off[k] * off[k];
                    }
                    double dist = hypot(along - 1.0 / sqrt(d2),
                                        sqrt(r2) - radius);
                    if (dist > longest)
                        fail_msg("shape %d frame %d: %g from the circle, "
                                 "longest edge %g", shape, frame, dist,
                                 longest);
                }
            }
        }
        edged_free(&e);
    }
}

static void open_cylinder_borders_are_its_two_rings(void **state)
{
    edged e = {0};
    assert_int_equal(npr_shape_cylinder(&e.m, 64, 8), 0);
    edged_build(&e);
    assert_int_equal(e.s.border_count, 128);
    int top = 0, bottom = 0;
    for (uint32_t i = 0; i < e.s.border_count; i++) {
        const npr_edge *ed = &e.a.edges[e.s.border[i]];
        float y0 = e.m.positions[3 * ed->v0 + 1];
        float y1 = e.m.positions[3 * ed->v1 + 1];
        assert_true(y0 == y1);
        assert_float_equal(fabsf(y0), 1.0, 1e-6);
        top += y0 > 0.0f;
        bottom += y0 < 0.0f;
    }
    assert_int_equal(top, 64);
    assert_int_equal(bottom, 64);
    /* Borders are not silhouettes, from any side. */
    float eye[3] = {0.0f, 3.0f, 0.5f};
    uint32_t n = exact(&e, eye, 0);
    for (uint32_t i = 0; i < n; i++)
        assert_int_equal(e.a.edges[e.out[i]].count, 2);
    edged_free(&e);
}

static uint32_t creases(const edged *e, double degrees)
{
    uint32_t *list = NULL, n = 0;
    assert_int_equal(npr_creases_build(&e->m, &e->a, e->fn, degrees, &list,
                                       &n),
                     0);
    free(list);
    return n;
}

static void cube_creases_follow_the_threshold(void **state)
{
    edged e = {0};
    assert_int_equal(npr_shape_cube(&e.m), 0);
    edged_build(&e);
    assert_int_equal(e.a.edge_count, 18);
    assert_int_equal(creases(&e, 60.0), 12);
    assert_int_equal(creases(&e, 89.0), 12);
    assert_int_equal(creases(&e, 100.0), 0);
    /* The 6 face diagonals join coplanar faces: never creases. */
    assert_int_equal(creases(&e, 0.0), 12);
    assert_int_equal(creases(&e, 180.0), 0);
    edged_free(&e);
}

static void crease_zero_marks_every_non_coplanar_edge(void **state)
{
    edged e = {0};
    assert_int_equal(npr_shape_icosphere(&e.m, 1), 0); /* no coplanar pair */
    edged_build(&e);
    assert_int_equal(creases(&e, 0.0), e.a.edge_count);
    assert_int_equal(creases(&e, 180.0), 0);
    edged_free(&e);
}

static void eye_in_a_face_plane_agrees_in_float_and_double(void **state)
{
    edged e = {0};
    assert_int_equal(npr_shape_cube(&e.m), 0);
    edged_build(&e);
    float xmax = -1.0f;
    for (uint32_t v = 0; v < e.m.vertex_count; v++)
        xmax = fmaxf(xmax, e.m.positions[3 * v]);
    /* In the plane of the +x face, and in the planes of +x and +y. */
    const float eyes[2][3] = {{xmax, 0.3f, 2.5f}, {xmax, xmax, 2.5f}};
    for (int i = 0; i < 2; i++) {
        npr_sil_view v;
        npr_sil_view_set(&v, eyes[i], 0);
        int in_plane = 0;
        for (uint32_t k = 0; k < e.a.edge_count; k++) {
            int d = npr_sil_test_d(&e.s, k, &v);
            assert_int_equal(npr_sil_test_f(&e.s, k, eyes[i], 0), d);
            /* The +x face's diagonal: both faces seen edge-on, dots of
             * exactly 0, so a silhouette by "<= 0". */
            const npr_edge *ed = &e.a.edges[k];
            if (e.m.positions[3 * ed->v0] == xmax &&
                e.m.positions[3 * ed->v1] == xmax && d)
                in_plane++;
        }
        assert_true(in_plane >= 1);
    }
    edged_free(&e);
}

/* Edge sets of a copy of m transformed by p' = s p + t, seen from the
 * eye transformed the same way, against the untransformed ones. */
static void assert_same_sets_after(const npr_mesh *src, double s, double t,
                                   int float_test)
{
    edged a = {0}, b = {0};
    a.m = *src;
    size_t nc = (size_t)src->vertex_count * 3;
    a.m.positions = malloc(nc * sizeof(float));
    a.m.indices = malloc((size_t)src->face_count * 3 * sizeof(uint32_t));
    b.m = a.m;
    b.m.positions = malloc(nc * sizeof(float));
    b.m.indices = malloc((size_t)src->face_count * 3 * sizeof(uint32_t));
    assert_true(a.m.positions && a.m.indices && b.m.positions &&
                b.m.indices);
    a.m.normals = b.m.normals = NULL;
    memcpy(a.m.positions, src->positions, nc * sizeof(float));
    memcpy(a.m.indices, src->indices, src->face_count * 3 * sizeof(uint32_t));
    memcpy(b.m.indices, src->indices, src->face_count * 3 * sizeof(uint32_t));
    for (size_t i = 0; i < nc; i++)
        b.m.positions[i] = (float)(src->positions[i] * s + t);
    edged_build(&a);
    edged_build(&b);
    assert_int_equal(a.a.edge_count, b.a.edge_count);
    uint32_t *other = malloc(((size_t)a.a.edge_count + 1) * sizeof *other);
    assert_non_null(other);
    for (int frame = 0; frame < 100; frame += 3) {
        float eye[3], eye_b[3];
        orbit_eye(frame, eye);
        for (int k = 0; k < 3; k++)
            eye_b[k] = (float)(eye[k] * s + t);
        uint32_t na, nb;
        if (float_test) {
            na = brute_f(&a, eye, 0, a.out);
            nb = brute_f(&b, eye_b, 0, other);
        } else {
            na = exact(&a, eye, 0);
            npr_sil_view v;
            npr_sil_view_set(&v, eye_b, 0);
            nb = npr_sil_exact(&b.s, &v, other);
        }
        if (na != nb)
            fail_msg("scale %g, float %d, frame %d: %u edges against %u", s,
                     float_test, frame, na, nb);
        assert_memory_equal(a.out, other, na * sizeof *other);
    }
    free(other);
    edged_free(&a);
    edged_free(&b);
}

static void scaled_and_translated_meshes_keep_their_edge_sets(void **st)
{
    npr_mesh m = {0};
    assert_int_equal(npr_shape_icosphere(&m, 3), 0);
    /* On a 1/128 grid, which floats near 1e5 hold exactly: then
     * (E + t) - (P + t) = E - P in float, and the translation is exact. The
     * orbit's eyes are put on the same grid. */
    for (size_t i = 0; i < (size_t)m.vertex_count * 3; i++)
        m.positions[i] = roundf(m.positions[i] * 128.0f) / 128.0f;
    for (int float_test = 0; float_test < 2; float_test++) {
        assert_same_sets_after(&m, 1e-6, 0.0, float_test);
        assert_same_sets_after(&m, 1e6, 0.0, float_test);
        /* Dot products near 1e-40: their product underflows in float,
         * which a sign comparison does not care about. */
        assert_same_sets_after(&m, 1e-20, 0.0, float_test);
    }
    npr_mesh_free(&m);
}

static void translation_by_1e5_with_the_eye_keeps_the_edge_set(void **st)
{
    npr_mesh m = {0};
    assert_int_equal(npr_shape_icosphere(&m, 3), 0);
    for (size_t i = 0; i < (size_t)m.vertex_count * 3; i++)
        m.positions[i] = roundf(m.positions[i] * 128.0f) / 128.0f;
    edged a = {0}, b = {0};
    assert_int_equal(npr_shape_icosphere(&a.m, 3), 0);
    assert_int_equal(npr_shape_icosphere(&b.m, 3), 0);
    for (size_t i = 0; i < (size_t)m.vertex_count * 3; i++) {
        a.m.positions[i] = m.positions[i];
        b.m.positions[i] = m.positions[i] + 1e5f;
        assert_true(b.m.positions[i] - 1e5f == m.positions[i]); /* exact */
    }
    edged_build(&a);
    edged_build(&b);
    uint32_t *other = malloc(((size_t)a.a.edge_count + 1) * sizeof *other);
    assert_non_null(other);
    for (int frame = 0; frame < 100; frame += 3) {
        float eye[3], eye_b[3];
        orbit_eye(frame, eye);
        for (int k = 0; k < 3; k++) {
            eye[k] = roundf(eye[k] * 128.0f) / 128.0f;
            eye_b[k] = eye[k] + 1e5f;
        }
        uint32_t na = brute_f(&a, eye, 0, a.out);
        uint32_t nb = brute_f(&b, eye_b, 0, other);
        assert_int_equal(na, nb);
        assert_memory_equal(a.out, other, na * sizeof *other);
        na = exact(&a, eye, 0);
        npr_sil_view v;
        npr_sil_view_set(&v, eye_b, 0);
        nb = npr_sil_exact(&b.s, &v, other);
        assert_int_equal(na, nb);
        assert_memory_equal(a.out, other, na * sizeof *other);
    }
    free(other);
    npr_mesh_free(&m);
    edged_free(&a);
    edged_free(&b);
}

static void flipped_faces_are_counted_and_make_no_false_silhouettes(void **s)
{
    edged good = {0}, bad = {0};
    assert_int_equal(npr_shape_icosphere(&good.m, 3), 0);
    assert_int_equal(npr_shape_extreme(&bad.m, NPR_EXTREME_FLIPPED), 0);
    edged_build(&good);
    edged_build(&bad);
    assert_int_equal(good.s.misoriented, 0);
    assert_true(bad.s.misoriented > 0);
    assert_int_equal(good.a.edge_count, bad.a.edge_count);
    uint32_t *other = malloc(((size_t)good.a.edge_count + 1) *
                             sizeof *other);
    assert_non_null(other);
    for (int frame = 0; frame < 100; frame += 9) {
        float eye[3];
        orbit_eye(frame, eye);
        for (int ortho = 0; ortho < 2; ortho++) {
            uint32_t n = exact(&good, eye, ortho);
            npr_sil_view v;
            npr_sil_view_set(&v, eye, ortho);
            assert_int_equal(npr_sil_exact(&bad.s, &v, other), n);
            assert_memory_equal(good.out, other, n * sizeof *other);
            assert_int_equal(brute_f(&bad, eye, ortho, other),
                             brute_f(&good, eye, ortho, good.out));
        }
    }
    /* Creases too: a flipped face's normal points inwards, ~180 degrees
     * from its neighbours', yet it makes none. */
    assert_int_equal(creases(&bad, 30.0), creases(&good, 30.0));
    assert_int_equal(creases(&bad, 30.0), 0);
    free(other);
    edged_free(&good);
    edged_free(&bad);
}

static void nonmanifold_edges_are_borders_never_silhouettes(void **state)
{
    edged e = {0};
    assert_int_equal(npr_shape_extreme(&e.m, NPR_EXTREME_FAN), 0);
    edged_build(&e);
    int seen = 0;
    for (uint32_t k = 0; k < e.a.edge_count; k++) {
        if (e.a.edges[k].count < 3)
            continue;
        seen++;
        assert_int_equal(e.s.cls[k], NPR_EDGE_BORDER);
        for (int frame = 0; frame < 360; frame += 5) {
            float eye[3];
            orbit_eye(frame, eye);
            npr_sil_view v;
            npr_sil_view_set(&v, eye, 0);
            assert_int_equal(npr_sil_test_d(&e.s, k, &v), 0);
            assert_int_equal(npr_sil_test_f(&e.s, k, eye, 0), 0);
        }
    }
    assert_int_equal(seen, 1);
    /* Drawn with the borders: the fins' 4 outer edges and the seam. */
    assert_int_equal(e.s.border_count, 5);
    edged_free(&e);
}

static void zero_area_faces_take_part_in_no_test(void **state)
{
    edged e = {0};
    assert_int_equal(npr_shape_extreme(&e.m, NPR_EXTREME_SLIVERS), 0);
    edged_build(&e);
    int none = 0;
    for (uint32_t k = 0; k < e.a.edge_count; k++) {
        const npr_edge *ed = &e.a.edges[k];
        if (ed->count != 2)
            continue;
        const float *n0 = &e.fn[3 * e.a.faces[ed->first]];
        const float *n1 = &e.fn[3 * e.a.faces[ed->first + 1]];
        int degenerate = (n0[0] == 0 && n0[1] == 0 && n0[2] == 0) ||
                         (n1[0] == 0 && n1[1] == 0 && n1[2] == 0);
        assert_int_equal(e.s.cls[k] == NPR_EDGE_NONE, degenerate);
        none += degenerate;
    }
    assert_true(none > 0);
    for (int frame = 0; frame < 360; frame += 10) {
        float eye[3];
        orbit_eye(frame, eye);
        uint32_t n = exact(&e, eye, 0);
        for (uint32_t i = 0; i < n; i++)
            assert_int_not_equal(e.s.cls[e.out[i]], NPR_EDGE_NONE);
    }
    edged_free(&e);
}

static void score_counts_hits_both_ways(void **state)
{
    const uint32_t truth[] = {2, 5, 7, 9};
    const uint32_t found[] = {9, 5, 11};
    double p, r;
    npr_sil_score(found, 3, truth, 4, &p, &r);
    assert_float_equal(p, 2.0 / 3.0, 1e-12);
    assert_float_equal(r, 2.0 / 4.0, 1e-12);
    npr_sil_score(NULL, 0, truth, 4, &p, &r);
    assert_float_equal(p, 1.0, 0.0);
    assert_float_equal(r, 0.0, 0.0);
    npr_sil_score(found, 3, NULL, 0, &p, &r);
    assert_float_equal(p, 0.0, 0.0);
    assert_float_equal(r, 1.0, 0.0);
    npr_sil_score(NULL, 0, NULL, 0, &p, &r);
    assert_float_equal(p, 1.0, 0.0);
    assert_float_equal(r, 1.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sphere_silhouette_is_one_closed_loop_near_the_circle),
        cmocka_unit_test(open_cylinder_borders_are_its_two_rings),
        cmocka_unit_test(cube_creases_follow_the_threshold),
        cmocka_unit_test(crease_zero_marks_every_non_coplanar_edge),
        cmocka_unit_test(eye_in_a_face_plane_agrees_in_float_and_double),
        cmocka_unit_test(scaled_and_translated_meshes_keep_their_edge_sets),
        cmocka_unit_test(translation_by_1e5_with_the_eye_keeps_the_edge_set),
        cmocka_unit_test(
            flipped_faces_are_counted_and_make_no_false_silhouettes),
        cmocka_unit_test(nonmanifold_edges_are_borders_never_silhouettes),
        cmocka_unit_test(zero_area_faces_take_part_in_no_test),
        cmocka_unit_test(score_counts_hits_both_ways),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
