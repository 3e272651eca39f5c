/*
 * silhouette.tree (algorithms/silhouette_tree.h), without GL.
 *
 * Proves: the tree's silhouette set is npr_sil_exact's, compared sorted
 * edge by edge, on the sphere, torus, cube, cylinder (borders), bunny,
 * horse, bumpy-10k, the models read through assimp (cat, wuson,
 * wuson-off, cube-ply) and the flipped, slivers and fan extremes, along
 * 60 orbit, 60 dolly and 60 tour eyes, perspective and orthographic, on
 * bumpy-1m along 30 orbit, dolly and tour eyes, and from random
 * eyes inside and around the model; that the ties are kept: an eye (or an
 * orthographic direction) exactly in the plane of a cube face, taken from
 * the mesh itself, makes that face's edges silhouettes in both; that it
 * decides fewer than a fifth of bumpy-100k's edges on every orbit frame;
 * that two threads and one give the same list, element for element, in
 * every comparison above, with bumpy-100k and bumpy-1m cut into several
 * tasks (so that the second thread takes part) and the small models
 * into one; that a mesh with only border edges gives an empty tree that finds
 * nothing; and that the flat grid shows no silhouette from off its plane
 * (none of it tested) and all of its inner edges from in it.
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
#include "model.h"
#include "sil_score.h"
#include "silhouette.h"
#include "silhouette_tree.h"

/* A model with everything the tree needs, and buffers for two searches. */
typedef struct fixture {
    npr_mesh mesh;
    npr_adjacency adj;
    float *normals;
    npr_sil_mesh sil;
    npr_sil_tree *tree;
    uint32_t *found, *truth, *single;
} fixture;

static void fixture_load(fixture *x, const char *name)
{
    char err[512];
    memset(x, 0, sizeof *x);
    if (npr_model_load(name, &x->mesh, err, sizeof err) != 0)
        fail_msg("%s: %s", name, err);
    assert_int_equal(npr_adjacency_build(&x->mesh, &x->adj), 0);
    x->normals = malloc((size_t)x->mesh.face_count * 3 * sizeof(float) + 1);
    assert_non_null(x->normals);
    npr_mesh_face_normals(&x->mesh, x->normals);
    assert_int_equal(
        npr_sil_mesh_build(&x->mesh, &x->adj, x->normals, &x->sil), 0);
    x->tree = npr_sil_tree_create(&x->sil);
    assert_non_null(x->tree);
    /* Trees of 32,768 edges or more are searched by both threads. */
    uint32_t tasks = npr_sil_tree_tasks(x->tree);
    assert_true(tasks >= 1 && tasks <= 32);
    assert_int_equal(tasks > 1, x->sil.tested >= 32768);
    size_t n = (size_t)x->adj.edge_count + 1;
    x->found = malloc(n * sizeof *x->found);
    x->truth = malloc(n * sizeof *x->truth);
    x->single = malloc(n * sizeof *x->single);
    assert_non_null(x->single);
    assert_non_null(x->found);
    assert_non_null(x->truth);
}

static void fixture_free(fixture *x)
{
    npr_sil_tree_destroy(x->tree);
    npr_sil_mesh_free(&x->sil);
    npr_adjacency_free(&x->adj);
    npr_mesh_free(&x->mesh);
    free(x->normals);
    free(x->found);
    free(x->truth);
    free(x->single);
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t p = *(const uint32_t *)a, q = *(const uint32_t *)b;
    return (p > q) - (p < q);
}

/* Searches v with the tree's two threads and with one, and fails unless
 * the two lists are the same element for element, and unless their set
 * is the exact search's, naming the first difference. Returns the
 * silhouette count; *tested gets the tree's. */
static uint32_t expect_same_set(fixture *x, const char *what,
                                const npr_sil_view *v, uint32_t *tested)
{
    uint32_t t = UINT32_MAX, t1 = UINT32_MAX;
    uint32_t n = npr_sil_tree_find(x->tree, v, x->found, &t);
    npr_sil_tree_set_threads(x->tree, 1);
    uint32_t n1 = npr_sil_tree_find(x->tree, v, x->single, &t1);
    npr_sil_tree_set_threads(x->tree, 2);
    if (n1 != n || t1 != t)
        fail_msg("%s: eye (%.17g, %.17g, %.17g)%s: two threads find %u "
                 "edges (%u tested), one %u (%u)",
                 what, v->eye[0], v->eye[1], v->eye[2],
                 v->ortho ? " ortho" : "", n, t, n1, t1);
    for (uint32_t i = 0; i < n; i++)
        if (x->found[i] != x->single[i])
            fail_msg("%s: eye (%.17g, %.17g, %.17g)%s: at %u two threads "
                     "give edge %u, one %u",
                     what, v->eye[0], v->eye[1], v->eye[2],
                     v->ortho ? " ortho" : "", i, x->found[i], x->single[i]);
    uint32_t m = npr_sil_exact(&x->sil, v, x->truth);
    qsort(x->found, n, sizeof *x->found, cmp_u32);
    for (uint32_t i = 0; i < n && i < m; i++)
        if (x->found[i] != x->truth[i])
            fail_msg("%s: eye (%.17g, %.17g, %.17g)%s: edge %u of the tree "
                     "against %u of the exact set at rank %u",
                     what, v->eye[0], v->eye[1], v->eye[2],
                     v->ortho ? " ortho" : "", x->found[i], x->truth[i], i);
    if (n != m)
        fail_msg("%s: eye (%.17g, %.17g, %.17g)%s: the tree finds %u edges, "
                 "the exact search %u",
                 what, v->eye[0], v->eye[1], v->eye[2],
                 v->ortho ? " ortho" : "", n, m);
    double precision, recall;
    npr_sil_score(x->found, n, x->truth, m, &precision, &recall);
    assert_true(precision == 1.0 && recall == 1.0);
    /* Every edge found was decided, and only edges of the tree were. */
    assert_true(t >= n && t <= x->sil.tested);
    if (tested)
        *tested = t;
    return n;
}

/* `frames` eyes of each of the orbit, the dolly and the tour (`step`
 * frames of the path apart), perspective, and orthographic unless
 * persp_only. */
static void expect_exact_along(const char *name, int frames, int step,
                               int persp_only)
{
    static const npr_camera_path paths[] = {
        NPR_CAMERA_ORBIT, NPR_CAMERA_DOLLY, NPR_CAMERA_TOUR};
    fixture x;
    fixture_load(&x, name);
    uint64_t found = 0, tested = 0, count = 0;
    for (int path = 0; path < 3; path++)
        for (int ortho = 0; ortho < 2 - persp_only; ortho++)
            for (int f = 0; f < frames; f++) {
                npr_view view;
                npr_camera cam = npr_camera_on(paths[path], 1.0);
                npr_camera_eval(&cam, step * f, 1.0, 0, &view);
                npr_sil_view v;
                npr_sil_view_set(&v, view.eye, ortho);
                uint32_t t;
                found += expect_same_set(&x, name, &v, &t);
                tested += t;
                count++;
            }
    print_message("%-10s %7u edges, %6.0f silhouette and %7.0f tested a "
                  "frame, tree %zu bytes\n",
                  name, x.adj.edge_count, (double)found / count,
                  (double)tested / count, npr_sil_tree_bytes(x.tree));
    fixture_free(&x);
}

/* 60 eyes of each path, 3 frames apart, perspective and orthographic. */
static void expect_exact_along_paths(const char *name)
{
    expect_exact_along(name, 60, 3, 0);
}

static void tree_equals_exact_on_sphere_torus_cube_cylinder(void **st)
{
    (void)st;
    expect_exact_along_paths("sphere");
    expect_exact_along_paths("torus");
    expect_exact_along_paths("cube");
    expect_exact_along_paths("cylinder");
}

static void tree_equals_exact_on_bunny_horse_bumpy_10k(void **st)
{
    (void)st;
    expect_exact_along_paths("bunny");
    expect_exact_along_paths("horse");
    expect_exact_along_paths("bumpy-10k");
}

/* The models read through assimp (PLY, OBJ, OFF, STL files). */
static void tree_equals_exact_on_cat_wuson_off_ply(void **st)
{
    (void)st;
    expect_exact_along_paths("cat");
    expect_exact_along_paths("wuson");
    expect_exact_along_paths("wuson-off");
    expect_exact_along_paths("cube-ply");
}

/* The size the tree is for: 10^6 faces, 30 eyes each of the orbit, the
 * dolly and the tour, 12 frames apart, perspective. */
static void tree_equals_exact_on_bumpy_1m_orbit_and_dolly(void **st)
{
    (void)st;
    expect_exact_along("bumpy-1m", 30, 12, 1);
}

/* Flipped faces (FLIPPED edges, second normal negated), zero-area faces
 * (NONE edges) and needles, non-manifold edges (BORDER). */
static void tree_equals_exact_on_flipped_slivers_fan(void **st)
{
    (void)st;
    fixture x;
    fixture_load(&x, "flipped");
    assert_true(x.sil.misoriented > 0);
    fixture_free(&x);
    expect_exact_along_paths("flipped");
    expect_exact_along_paths("slivers");
    expect_exact_along_paths("fan");
}

/* Eyes anywhere in [-4, 4]^3, inside the model too, from a fixed linear
 * congruential sequence; and far eyes, 10^6 away. */
static void tree_equals_exact_from_random_and_far_eyes(void **st)
{
    (void)st;
    static const char *const names[] = {"bumpy-10k", "horse"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        fixture x;
        fixture_load(&x, names[i]);
        uint64_t seed = 12345;
        for (int k = 0; k < 200; k++) {
            float eye[3];
            for (int c = 0; c < 3; c++) {
                seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
                eye[c] = (float)((double)(seed >> 11) / 9007199254740992.0 *
                                     8.0 - 4.0);
            }
            if (k >= 180)
                for (int c = 0; c < 3; c++)
                    eye[c] *= 250000.0f;
            npr_sil_view v;
            npr_sil_view_set(&v, eye, k % 2);
            expect_same_set(&x, names[i], &v, NULL);
        }
        fixture_free(&x);
    }
}

/* The cube's +x face from the mesh: the largest x of any vertex, which
 * its four corners share exactly, so that an eye with that x lies exactly
 * in the plane of both of the face's triangles (their double normals are
 * (n, 0, 0) exactly): each of the face's edges is then a silhouette, the
 * tie of "<= 0". The same with an orthographic direction in the plane. */
static void eye_in_a_face_plane_keeps_the_ties_of_exact(void **st)
{
    (void)st;
    fixture x;
    fixture_load(&x, "cube");
    float c = -INFINITY;
    for (uint32_t i = 0; i < x.mesh.vertex_count; i++)
        c = x.mesh.positions[3 * i] > c ? x.mesh.positions[3 * i] : c;
    /* The edges whose both ends lie on the face: 4 sides, 1 diagonal. */
    uint32_t face_edges[8], nface = 0;
    for (uint32_t e = 0; e < x.adj.edge_count; e++) {
        const npr_edge *ed = &x.adj.edges[e];
        if (x.mesh.positions[3 * ed->v0] == c &&
            x.mesh.positions[3 * ed->v1] == c) {
            assert_true(nface < 8);
            face_edges[nface++] = e;
        }
    }
    assert_int_equal(nface, 5);
    static const float yz[][2] = {{0.0f, 0.0f}, {0.3f, 2.5f},
                                  {-2.0f, 1.0f}, {2.9f, -0.7f}};
    for (int ortho = 0; ortho < 2; ortho++)
        for (size_t k = 0; k < sizeof yz / sizeof yz[0]; k++) {
            /* Under ortho the direction (0, y, z) is in the plane's
             * direction space: x . n = 0 for the face's normals. */
            float eye[3] = {ortho ? 0.0f : c, yz[k][0], yz[k][1]};
            if (ortho && yz[k][0] == 0.0f && yz[k][1] == 0.0f)
                eye[2] = 1.0f;
            npr_sil_view v;
            npr_sil_view_set(&v, eye, ortho);
            uint32_t n = expect_same_set(&x, "cube face plane", &v, NULL);
            for (uint32_t i = 0; i < nface; i++)
                if (!bsearch(&face_edges[i], x.found, n, sizeof *x.found,
                             cmp_u32))
                    fail_msg("cube: edge %u of the +x face is not a "
                             "silhouette from (%g, %g, %g)%s",
                             face_edges[i], eye[0], eye[1], eye[2],
                             ortho ? " ortho" : "");
        }
    fixture_free(&x);
}

/* An eye exactly on a vertex: v = eye - P is zero for the edges leaving
 * it, both dot products are 0, and those edges are silhouettes. */
static void eye_on_a_vertex_keeps_the_ties_of_exact(void **st)
{
    (void)st;
    fixture x;
    fixture_load(&x, "bumpy-10k");
    for (uint32_t k = 0; k < 5; k++) {
        uint32_t e = k * (x.adj.edge_count / 5);
        while (x.sil.cls[e] != NPR_EDGE_TESTED)
            e++;
        npr_sil_view v;
        npr_sil_view_set(&v, &x.mesh.positions[3 * x.adj.edges[e].v0], 0);
        uint32_t n = expect_same_set(&x, "bumpy-10k vertex", &v, NULL);
        assert_non_null(bsearch(&e, x.found, n, sizeof *x.found, cmp_u32));
    }
    fixture_free(&x);
}

/* A property of the hierarchy, not a timing: along the orbit the tree
 * decides under a fifth of bumpy-100k's edges, on every frame. */
static void tree_tests_under_a_fifth_of_bumpy_100k_along_the_orbit(void **st)
{
    (void)st;
    fixture x;
    fixture_load(&x, "bumpy-100k");
    double worst = 0.0, sum = 0.0;
    for (int f = 0; f < 360; f += 6) {
        npr_view view;
        npr_camera cam = npr_camera_on(NPR_CAMERA_ORBIT, 1.0);
        npr_camera_eval(&cam, f, 1.0, 0, &view);
        npr_sil_view v;
        npr_sil_view_set(&v, view.eye, 0);
        uint32_t tested;
        expect_same_set(&x, "bumpy-100k", &v, &tested);
        double frac = (double)tested / x.adj.edge_count;
        worst = frac > worst ? frac : worst;
        sum += frac;
    }
    print_message("bumpy-100k: %.2f%% of the edges tested on average, "
                  "%.2f%% at most\n",
                  100.0 * sum / 60, 100.0 * worst);
    assert_true(worst < 0.2);
    fixture_free(&x);
}

/* Two triangles that share no edge: every edge is a border, nothing is
 * left for the tree, and its search finds nothing. */
static void border_only_mesh_gives_an_empty_tree_that_finds_nothing(void **st)
{
    (void)st;
    static const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0,
                                0, 0, 1, 1, 0, 1, 0, 1, 1};
    static const uint32_t idx[] = {0, 1, 2, 3, 5, 4};
    fixture x;
    memset(&x, 0, sizeof x);
    x.mesh.positions = malloc(sizeof pos);
    x.mesh.indices = malloc(sizeof idx);
    assert_non_null(x.mesh.positions);
    assert_non_null(x.mesh.indices);
    memcpy(x.mesh.positions, pos, sizeof pos);
    memcpy(x.mesh.indices, idx, sizeof idx);
    x.mesh.vertex_count = 6;
    x.mesh.face_count = 2;
    assert_int_equal(npr_adjacency_build(&x.mesh, &x.adj), 0);
    x.normals = malloc(6 * sizeof(float));
    assert_non_null(x.normals);
    npr_mesh_face_normals(&x.mesh, x.normals);
    assert_int_equal(
        npr_sil_mesh_build(&x.mesh, &x.adj, x.normals, &x.sil), 0);
    assert_int_equal(x.sil.tested, 0);
    assert_int_equal(x.sil.border_count, 6);
    x.tree = npr_sil_tree_create(&x.sil);
    assert_non_null(x.tree);
    assert_true(npr_sil_tree_bytes(x.tree) > 0);
    x.found = malloc(7 * sizeof *x.found);
    x.truth = malloc(7 * sizeof *x.truth);
    float eyes[][3] = {{0.0f, 0.0f, 3.0f}, {3.0f, 0.0f, 0.0f}};
    for (int i = 0; i < 2; i++) {
        npr_sil_view v;
        npr_sil_view_set(&v, eyes[i], i);
        uint32_t tested = 7;
        assert_int_equal(npr_sil_tree_find(x.tree, &v, x.found, &tested), 0);
        assert_int_equal(tested, 0);
        assert_int_equal(npr_sil_exact(&x.sil, &v, x.truth), 0);
    }
    fixture_free(&x);
    npr_sil_tree_destroy(NULL);
}

/* The flat grid: no silhouette seen from off its plane (the tree skips
 * it whole), every inner edge one seen from in it (all ties). */
static void flat_grid_has_no_silhouette_off_its_plane_all_in_it(void **st)
{
    (void)st;
    fixture x;
    fixture_load(&x, "grid");
    float z = x.mesh.positions[2];
    for (uint32_t i = 0; i < x.mesh.vertex_count; i++)
        assert_true(x.mesh.positions[3 * i + 2] == z);
    float off[][3] = {{0.0f, 0.0f, 3.0f}, {1.0f, 2.0f, -2.5f}};
    for (int i = 0; i < 2; i++)
        for (int ortho = 0; ortho < 2; ortho++) {
            npr_sil_view v;
            npr_sil_view_set(&v, off[i], ortho);
            uint32_t tested;
            assert_int_equal(expect_same_set(&x, "grid", &v, &tested), 0);
            assert_int_equal(tested, 0);
        }
    float in[][3] = {{3.0f, 0.5f, z}, {-0.2f, 2.7f, z}};
    for (int i = 0; i < 2; i++)
        for (int ortho = 0; ortho < 2; ortho++) {
            npr_sil_view v;
            npr_sil_view_set(&v, in[i], ortho);
            if (ortho)
                v.eye[2] = 0.0;
            assert_int_equal(expect_same_set(&x, "grid", &v, NULL),
                             x.sil.tested);
        }
    fixture_free(&x);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tree_equals_exact_on_sphere_torus_cube_cylinder),
        cmocka_unit_test(tree_equals_exact_on_bunny_horse_bumpy_10k),
        cmocka_unit_test(tree_equals_exact_on_cat_wuson_off_ply),
        cmocka_unit_test(tree_equals_exact_on_bumpy_1m_orbit_and_dolly),
        cmocka_unit_test(tree_equals_exact_on_flipped_slivers_fan),
        cmocka_unit_test(tree_equals_exact_from_random_and_far_eyes),
        cmocka_unit_test(eye_in_a_face_plane_keeps_the_ties_of_exact),
        cmocka_unit_test(eye_on_a_vertex_keeps_the_ties_of_exact),
        cmocka_unit_test(
            tree_tests_under_a_fifth_of_bumpy_100k_along_the_orbit),
        cmocka_unit_test(
            border_only_mesh_gives_an_empty_tree_that_finds_nothing),
        cmocka_unit_test(flat_grid_has_no_silhouette_off_its_plane_all_in_it),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
