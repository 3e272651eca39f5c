/*
 * silhouette.randomized (algorithms/silhouette_random.h).
 *
 * Proves: recall against npr_sil_exact of at least 0.98, averaged along
 * the orbit (and the bunny's tour), on the sphere, torus, bunny and
 * bumpy-10k, under perspective and orthographic views; that every edge
 * returned passes npr_sil_test_f and none twice; that the same seed and
 * frames give the same edges in the same order, a fresh start after reset
 * the same as a fresh object, and another seed another search; that on
 * the bunny a frame after the first tests a small fraction of the edges;
 * that small meshes and fresh starts test every edge, as jot does; that a
 * mesh without testable edges and a flat one find nothing; and what each
 * of our two additions is there for: the descent follows loops that
 * move several edges a frame, the grazing band lifts the bunny's
 * recall past 0.98 where the paper's steps alone stop short.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "camera.h"
#include "mesh.h"
#include "model.h"
#include "sil_score.h"
#include "silhouette.h"
#include "silhouette_random.h"

/* A model prepared as the harness prepares it for a line variant. */
typedef struct model {
    const char *name;
    npr_mesh mesh;
    npr_adjacency adj;
    float *normals;
    npr_sil_mesh sil;
    uint32_t *out, *truth;
    uint8_t *seen; /* per edge, for the duplicate check */
} model;

static void model_load(model *m, const char *name)
{
    char err[256];
    memset(m, 0, sizeof *m);
    m->name = name;
    if (npr_model_load(name, &m->mesh, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(npr_mesh_optimise(&m->mesh), 0);
    assert_int_equal(npr_adjacency_build(&m->mesh, &m->adj), 0);
    m->normals = malloc((size_t)m->mesh.face_count * 3 * sizeof *m->normals +
                        1);
    assert_non_null(m->normals);
    npr_mesh_face_normals(&m->mesh, m->normals);
    assert_int_equal(
        npr_sil_mesh_build(&m->mesh, &m->adj, m->normals, &m->sil), 0);
    size_t ne = (size_t)m->adj.edge_count + 1;
    m->out = malloc(ne * sizeof *m->out);
    m->truth = malloc(ne * sizeof *m->truth);
    m->seen = calloc(ne, 1);
    assert_true(m->out && m->truth && m->seen);
}

static void model_free(model *m)
{
    free(m->out);
    free(m->truth);
    free(m->seen);
    npr_sil_mesh_free(&m->sil);
    free(m->normals);
    npr_adjacency_free(&m->adj);
    npr_mesh_free(&m->mesh);
}

/* The eye of `frame` on `path`; under ortho the unit direction towards
 * the viewer (the camera looks at the origin). */
static void eye_at(npr_camera_path path, double speed, int frame, int ortho,
                   float eye[3])
{
    npr_view v;
    npr_camera cam = npr_camera_on(path, speed);
    npr_camera_eval(&cam, frame, 1.0, 0, &v);
    float len = sqrtf(v.eye[0] * v.eye[0] + v.eye[1] * v.eye[1] +
                      v.eye[2] * v.eye[2]);
    for (int k = 0; k < 3; k++)
        eye[k] = ortho ? v.eye[k] / len : v.eye[k];
}

/* One frame of r on m, checked: every edge returned passes the float test,
 * none twice. Returns the count; *tested gets the edges tested. */
static uint32_t checked_find(model *m, npr_sil_random *r, const float eye[3],
                             int ortho, int frame, uint32_t *tested)
{
    uint32_t n = npr_sil_random_find(r, eye, ortho, frame, m->out, tested);
    assert_true(n <= m->sil.tested);
    assert_true(*tested <= m->sil.tested);
    for (uint32_t i = 0; i < n; i++) {
        uint32_t e = m->out[i];
        if (e >= m->adj.edge_count || m->seen[e])
            fail_msg("%s frame %d: edge %u out of range or returned twice",
                     m->name, frame, e);
        m->seen[e] = 1;
        if (!npr_sil_test_f(&m->sil, e, eye, ortho))
            fail_msg("%s frame %d: edge %u fails npr_sil_test_f", m->name,
                     frame, e);
    }
    for (uint32_t i = 0; i < n; i++)
        m->seen[m->out[i]] = 0;
    return n;
}

/* Mean recall against npr_sil_exact over frames 0 .. frames - 1. */
static double mean_recall(model *m, npr_sil_random *r, npr_camera_path path,
                          double speed, int frames, int ortho)
{
    double sum = 0.0;
    for (int f = 0; f < frames; f++) {
        float eye[3];
        eye_at(path, speed, f, ortho, eye);
        uint32_t tested;
        uint32_t n = checked_find(m, r, eye, ortho, f, &tested);
        npr_sil_view v;
        npr_sil_view_set(&v, eye, ortho);
        uint32_t nt = npr_sil_exact(&m->sil, &v, m->truth);
        double precision, recall;
        npr_sil_score(m->out, n, m->truth, nt, &precision, &recall);
        sum += recall;
    }
    return sum / frames;
}

/* Mean recall of a fresh default search along a path. */
static double default_recall(const char *name, npr_camera_path path,
                             int ortho)
{
    model m;
    model_load(&m, name);
    npr_sil_random *r =
        npr_sil_random_create(&m.sil, NPR_SIL_RANDOM_FACTOR, 1u);
    assert_non_null(r);
    double recall = mean_recall(&m, r, path, 1.0, 360, ortho);
    npr_sil_random_destroy(r);
    model_free(&m);
    return recall;
}

static void expect_recall(const char *name, npr_camera_path path, int ortho,
                          double at_least)
{
    double recall = default_recall(name, path, ortho);
    if (!(recall >= at_least))
        fail_msg("%s (%s, %s): mean recall %.4f, want >= %.2f", name,
                 path == NPR_CAMERA_ORBIT ? "orbit" : "tour",
                 ortho ? "ortho" : "perspective", recall, at_least);
}

static void recall_along_orbit_is_at_least_098(void **state)
{
    (void)state;
    expect_recall("sphere", NPR_CAMERA_ORBIT, 0, 0.98);
    expect_recall("torus", NPR_CAMERA_ORBIT, 0, 0.98);
    expect_recall("bunny", NPR_CAMERA_ORBIT, 0, 0.98);
    expect_recall("bunny", NPR_CAMERA_TOUR, 0, 0.98);
    expect_recall("bumpy-10k", NPR_CAMERA_ORBIT, 0, 0.98);
}

static void ortho_recall_along_orbit_is_at_least_098(void **state)
{
    (void)state;
    expect_recall("sphere", NPR_CAMERA_ORBIT, 1, 0.98);
    expect_recall("torus", NPR_CAMERA_ORBIT, 1, 0.98);
    expect_recall("bumpy-10k", NPR_CAMERA_ORBIT, 1, 0.98);
}

/* Runs `frames` frames from frame `first` and keeps every answer. */
typedef struct replay {
    uint32_t *edges; /* all frames' edges, one after another */
    uint32_t count[64], tested[64];
    size_t total;
} replay;

static void record(model *m, npr_sil_random *r, int first, int frames,
                   replay *out)
{
    assert_true(frames <= 64);
    out->total = 0;
    out->edges = NULL;
    for (int i = 0; i < frames; i++) {
        float eye[3];
        eye_at(NPR_CAMERA_ORBIT, 1.0, first + i, 0, eye);
        uint32_t n =
            checked_find(m, r, eye, 0, first + i, &out->tested[i]);
        out->count[i] = n;
        out->edges = realloc(out->edges,
                             (out->total + n + 1) * sizeof *out->edges);
        assert_non_null(out->edges);
        memcpy(out->edges + out->total, m->out, n * sizeof *m->out);
        out->total += n;
    }
}

static int replays_equal(const replay *a, const replay *b, int frames)
{
    return a->total == b->total &&
           memcmp(a->count, b->count, frames * sizeof a->count[0]) == 0 &&
           memcmp(a->tested, b->tested, frames * sizeof a->tested[0]) == 0 &&
           memcmp(a->edges, b->edges, a->total * sizeof *a->edges) == 0;
}

static void same_seed_and_frames_give_identical_edges(void **state)
{
    (void)state;
    model m;
    model_load(&m, "bunny");
    replay a, b, c;
    npr_sil_random *r = npr_sil_random_create(&m.sil, 2.0, 7u);
    npr_sil_random *s = npr_sil_random_create(&m.sil, 2.0, 7u);
    npr_sil_random *t = npr_sil_random_create(&m.sil, 2.0, 8u);
    assert_true(r && s && t);
    record(&m, r, 0, 40, &a);
    record(&m, s, 0, 40, &b);
    record(&m, t, 0, 40, &c);
    assert_true(a.total > 40 * 1000); /* the bunny has ~3000 a frame */
    assert_true(replays_equal(&a, &b, 40));
    /* Another seed draws other edges: the searches part after frame 0,
     * which tests every edge whatever the seed. */
    assert_int_equal(a.tested[0], c.tested[0]);
    assert_false(replays_equal(&a, &c, 40));
    free(a.edges);
    free(b.edges);
    free(c.edges);
    npr_sil_random_destroy(r);
    npr_sil_random_destroy(s);
    npr_sil_random_destroy(t);
    model_free(&m);
}

static void reset_then_a_frame_is_a_fresh_objects_frame(void **state)
{
    (void)state;
    model m;
    model_load(&m, "bumpy-10k");
    npr_sil_random *r = npr_sil_random_create(&m.sil, 2.0, 3u);
    npr_sil_random *fresh = npr_sil_random_create(&m.sil, 2.0, 3u);
    assert_true(r && fresh);
    replay warm, a, b;
    record(&m, r, 0, 30, &warm);
    npr_sil_random_reset(r);
    record(&m, r, 30, 10, &a);
    record(&m, fresh, 30, 10, &b);
    assert_true(replays_equal(&a, &b, 10));
    /* The fresh start tested every edge; without the reset it would
     * not have. */
    assert_int_equal(a.tested[0], m.sil.tested);
    assert_true(warm.tested[29] < m.sil.tested / 2);
    free(warm.edges);
    free(a.edges);
    free(b.edges);
    npr_sil_random_destroy(r);
    npr_sil_random_destroy(fresh);
    model_free(&m);
}

static void bunny_tests_a_small_fraction_after_the_first_frame(void **state)
{
    (void)state;
    model m;
    model_load(&m, "bunny");
    npr_sil_random *r = npr_sil_random_create(&m.sil, 2.0, 1u);
    assert_non_null(r);
    assert_true(m.sil.tested > NPR_SIL_RANDOM_MIN_EDGES);
    double sum = 0.0, most = 0.0;
    for (int f = 0; f < 360; f++) {
        float eye[3];
        eye_at(NPR_CAMERA_ORBIT, 1.0, f, 0, eye);
        uint32_t tested;
        checked_find(&m, r, eye, 0, f, &tested);
        double frac = (double)tested / m.sil.tested;
        if (f == 0) {
            assert_int_equal(tested, m.sil.tested); /* a fresh start */
            continue;
        }
        sum += frac;
        most = frac > most ? frac : most;
    }
    if (!(sum / 359 < 0.2 && most < 0.25))
        fail_msg("bunny: mean tested fraction %.4f (want < 0.2), most "
                 "%.4f (want < 0.25)", sum / 359, most);
    /* Its own arrays: a 48-byte record and a few words per edge, a few
     * words per vertex. */
    size_t bytes = npr_sil_random_bytes(r);
    assert_true(bytes > 48 * (size_t)m.adj.edge_count);
    assert_true(bytes < 80 * (size_t)m.adj.edge_count);
    npr_sil_random_destroy(r);
    model_free(&m);
}

static void small_meshes_test_every_edge_every_frame(void **state)
{
    (void)state;
    model m;
    model_load(&m, "cylinder");
    assert_true(m.sil.tested < NPR_SIL_RANDOM_MIN_EDGES);
    npr_sil_random *r = npr_sil_random_create(&m.sil, 2.0, 1u);
    assert_non_null(r);
    for (int f = 0; f < 20; f++) {
        float eye[3];
        eye_at(NPR_CAMERA_ORBIT, 1.0, f, 0, eye);
        uint32_t tested;
        uint32_t n = checked_find(&m, r, eye, 0, f, &tested);
        assert_int_equal(tested, m.sil.tested);
        /* All edges in edge order: the brute-force float answer. */
        uint32_t nb = 0;
        for (uint32_t e = 0; e < m.adj.edge_count; e++)
            if (npr_sil_test_f(&m.sil, e, eye, 0))
                m.truth[nb++] = e;
        assert_int_equal(n, nb);
        assert_memory_equal(m.out, m.truth, n * sizeof *m.out);
    }
    npr_sil_random_destroy(r);
    model_free(&m);
}

static void mesh_without_testable_edges_finds_nothing(void **state)
{
    (void)state;
    /* One triangle: three border edges, nothing to test. */
    model m;
    memset(&m, 0, sizeof m);
    m.name = "one triangle";
    m.mesh.positions = malloc(9 * sizeof *m.mesh.positions);
    m.mesh.indices = malloc(3 * sizeof *m.mesh.indices);
    assert_true(m.mesh.positions && m.mesh.indices);
    const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    memcpy(m.mesh.positions, p, sizeof p);
    for (uint32_t i = 0; i < 3; i++)
        m.mesh.indices[i] = i;
    m.mesh.vertex_count = 3;
    m.mesh.face_count = 1;
    assert_int_equal(npr_adjacency_build(&m.mesh, &m.adj), 0);
    m.normals = malloc(3 * sizeof *m.normals);
    assert_non_null(m.normals);
    npr_mesh_face_normals(&m.mesh, m.normals);
    assert_int_equal(
        npr_sil_mesh_build(&m.mesh, &m.adj, m.normals, &m.sil), 0);
    assert_int_equal(m.adj.edge_count, 3);
    assert_int_equal(m.sil.tested, 0);
    m.out = malloc(4 * sizeof *m.out);
    m.truth = malloc(4 * sizeof *m.truth);
    m.seen = calloc(4, 1);
    npr_sil_random *r = npr_sil_random_create(&m.sil, 2.0, 1u);
    assert_non_null(r);
    for (int pass = 0; pass < 2; pass++) {
        npr_sil_random_set_min_edges(r, pass ? 0 : NPR_SIL_RANDOM_MIN_EDGES);
        for (int f = 0; f < 3; f++) {
            const float eye[3] = {0.2f, 0.3f, 3.0f};
            uint32_t tested = 99;
            assert_int_equal(checked_find(&m, r, eye, pass, f, &tested), 0);
            assert_int_equal(tested, 0);
        }
    }
    npr_sil_random_destroy(r);
    model_free(&m);

    /* The flat grid has testable edges, all between coplanar faces, and
     * the orbit never puts the eye in its plane: nothing either. */
    model_load(&m, "grid");
    assert_true(m.sil.tested > 0);
    r = npr_sil_random_create(&m.sil, 2.0, 1u);
    assert_non_null(r);
    npr_sil_random_set_min_edges(r, 0); /* the random path, too */
    for (int f = 0; f < 360; f += 7) {
        float eye[3];
        eye_at(NPR_CAMERA_ORBIT, 1.0, f, 0, eye);
        uint32_t tested;
        assert_int_equal(checked_find(&m, r, eye, 0, f, &tested), 0);
    }
    npr_sil_random_destroy(r);
    model_free(&m);
}

static void descent_follows_loops_that_move_several_edges_a_frame(
    void **state)
{
    (void)state;
    /* bumpy-100k's edges span about one degree of arc; at three degrees
     * of orbit a frame its bumps' silhouette loops move about three edges,
     * off all of last frame's edges, and step 1 loses them. (A smooth
     * sphere would not do: old and new contours cross, and the walk
     * starts again from where they do.) */
    model m;
    model_load(&m, "bumpy-100k");
    double recall[2];
    for (int descent = 0; descent < 2; descent++) {
        npr_sil_random *r = npr_sil_random_create(&m.sil, 2.0, 1u);
        assert_non_null(r);
        npr_sil_random_set_band(r, 0.0);
        npr_sil_random_set_descent(r, descent ? NPR_SIL_RANDOM_DESCENT : 0);
        recall[descent] = mean_recall(&m, r, NPR_CAMERA_ORBIT, 3.0, 60, 0);
        npr_sil_random_destroy(r);
    }
    if (!(recall[1] >= 0.93 && recall[1] - recall[0] > 0.05))
        fail_msg("bumpy-100k at 3 degrees a frame: recall %.4f without the "
                 "descent, %.4f with it (want >= 0.93 and 0.05 better)",
                 recall[0], recall[1]);
    model_free(&m);
}

static void band_lifts_bunny_recall_past_098(void **state)
{
    (void)state;
    model m;
    model_load(&m, "bunny");
    double recall[2];
    for (int band = 0; band < 2; band++) {
        npr_sil_random *r = npr_sil_random_create(&m.sil, 2.0, 1u);
        assert_non_null(r);
        npr_sil_random_set_band(r, band ? NPR_SIL_RANDOM_BAND : 0.0);
        recall[band] = mean_recall(&m, r, NPR_CAMERA_ORBIT, 1.0, 360, 0);
        npr_sil_random_destroy(r);
    }
    /* The paper's steps (and the descent) miss the small loops the
     * bunny's noise keeps making near its silhouette: about 5 %. */
    if (!(recall[1] >= 0.98 && recall[1] - recall[0] > 0.02))
        fail_msg("bunny orbit: recall %.4f without the band, %.4f with it "
                 "(want >= 0.98 and 0.02 better)", recall[0], recall[1]);
    model_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(recall_along_orbit_is_at_least_098),
        cmocka_unit_test(ortho_recall_along_orbit_is_at_least_098),
        cmocka_unit_test(same_seed_and_frames_give_identical_edges),
        cmocka_unit_test(reset_then_a_frame_is_a_fresh_objects_frame),
        cmocka_unit_test(bunny_tests_a_small_fraction_after_the_first_frame),
        cmocka_unit_test(small_meshes_test_every_edge_every_frame),
        cmocka_unit_test(mesh_without_testable_edges_finds_nothing),
        cmocka_unit_test(
            descent_follows_loops_that_move_several_edges_a_frame),
        cmocka_unit_test(band_lifts_bunny_recall_past_098),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
