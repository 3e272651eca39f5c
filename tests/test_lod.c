/*
 * Level of detail by pixel error (harness/lod.h): the level lod=auto
 * picks is the one the projected-error rule predicts, the silhouette of a
 * simplified sphere moves by no more than the tolerance allows, and
 * lod=path changes level where the rule says along camera=dolly, and not
 * back and forth.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl_test.h"
#include "lod.h"
#include "mesh.h"
#include "model.h"

static const double tan_half = 0.41421356237309503; /* tan 22.5 degrees */

/* The bounding box's largest side, as meshoptimizer measures errors. */
static double extent_of(const npr_mesh *m)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY};
    double hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t v = 0; v < m->vertex_count; v++)
        for (int a = 0; a < 3; a++) {
            lo[a] = fmin(lo[a], m->positions[3 * v + a]);
            hi[a] = fmax(hi[a], m->positions[3 * v + a]);
        }
    return fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
}

/* The level the rule predicts, worked out here from its definition: the
 * coarsest k whose target error 0.1 * 2^(-k/2) of the extent spans at
 * most lod_px pixels at the sphere's nearest point, d - 1 from the eye. */
static int predicted_level(double lod_px, double d, int height, double ext)
{
    double pixel = 2.0 * (d - 1.0) * tan_half / height;
    for (int k = 0; k < NPR_LOD_FULL; k++)
        if (0.1 * pow(2.0, -0.5 * k) * ext / pixel <= lod_px)
            return k;
    return NPR_LOD_FULL;
}

static void prepare(npr_runner *r, const char *spec, npr_cell_result *res)
{
    npr_cell_list l = gl_test_expand(spec);
    memset(res, 0, sizeof *res);
    if (npr_cell_prepare(r, &l.cells[0], res) != 0)
        fail_msg("%s: %s", spec, res->error);
    npr_cell_list_free(&l);
}

static void auto_picks_the_level_the_rule_predicts(void **state)
{
    static const char *const models[] = {"icosphere-3", "icosphere-5",
                                         "sphere"};
    static const struct { double d; int h; double px; } views[] = {
        {3.0, 256, 0.5}, {3.0, 1024, 0.5}, {6.0, 512, 0.5},
        {2.2, 2048, 0.5}, {3.0, 512, 2.0}, {8.0, 128, 4.0},
    };
    int simplified = 0, kept = 0;
    for (size_t m = 0; m < sizeof models / sizeof *models; m++) {
        npr_mesh full;
        char err[256];
        assert_int_equal(npr_model_load(models[m], &full, err, sizeof err),
                         0);
        double ext = extent_of(&full);
        for (size_t v = 0; v < sizeof views / sizeof *views; v++) {
            int k = predicted_level(views[v].px, views[v].d, views[v].h, ext);
            /* What that level is: the full mesh simplified to its target
             * error (opt=none keeps the loader's vertex order, so the
             * harness simplifies the same input). */
            unsigned faces = full.face_count;
            double reached = 0.0;
            if (k < NPR_LOD_FULL) {
                npr_mesh lv;
                assert_int_equal(npr_mesh_simplify_to_error(
                                     &full, 0.1 * pow(2.0, -0.5 * k), &lv,
                                     &reached),
                                 0);
                faces = lv.face_count;
                npr_mesh_free(&lv);
            }
            char spec[256];
            snprintf(spec, sizeof spec, "model=%s:shade=gooch.vertex:"
                     "camera=static:distance=%g:size=%dx%d:lod=auto:"
                     "lod_px=%g:opt=none:captures=0", models[m], views[v].d,
                     views[v].h, views[v].h, views[v].px);
            npr_cell_result res;
            prepare(*state, spec, &res);
            assert_true(res.has_lod);
            char want[32];
            snprintf(want, sizeof want, "%u", faces);
            assert_string_equal(res.lod_levels, want);
            assert_int_equal(res.faces, faces);
            assert_true(fabs(res.lod_error - reached) <= 1e-12);
            /* The reached error is within the tolerance, in pixels. */
            assert_true(res.lod_px <= views[v].px);
            assert_true(fabs(res.lod_units - reached * ext) <= 1e-9);
            simplified += faces < full.face_count;
            kept += faces == full.face_count;
        }
        npr_mesh_free(&full);
    }
    /* Both sides of the rule are exercised: meshes it simplifies, and
     * views where no coarser level holds. */
    assert_true(simplified >= 6);
    assert_true(kept >= 1);
}

/* meshoptimizer 0.18's reached error is a quadric estimate at the
 * vertices; the sampled Hausdorff distance (algorithms/mesh_distance.h)
 * is measured beside it. Here (lod=auto, 512x512, 2 px) it came out 1.6
 * (sphere) to 2.6 (bunny) times the estimate; at 0.5 px, 2.1 on the
 * bunny and 3.5 on bumpy-1m;
 * the test allows the estimate to fall short by up to 8 times, and never
 * to exceed the distance by more than half (an estimate above the real
 * error would only waste triangles, but a gap that wide would mean one of
 * the two is measured wrong). */
static void hausdorff_is_measured_next_to_the_estimate(void **state)
{
    static const char *const models[] = {"sphere", "icosphere-5", "bunny",
                                         "bumpy-100k", "torus"};
    for (size_t m = 0; m < sizeof models / sizeof *models; m++) {
        char spec[256];
        snprintf(spec, sizeof spec, "model=%s:shade=gooch.vertex:"
                 "size=512x512:lod=auto:lod_px=2:captures=0", models[m]);
        npr_cell_result res;
        prepare(*state, spec, &res);
        assert_true(res.has_lod);
        assert_false(isnan(res.lod_hausdorff));
        double ratio = res.lod_hausdorff / res.lod_units;
        print_message("%-12s %s faces: meshoptimizer %.3g, sampled "
                      "Hausdorff %.3g units (%.2fx)\n", models[m],
                      res.lod_levels, res.lod_units, res.lod_hausdorff, ratio);
        assert_true(res.lod_units > 0.0);
        assert_true(ratio >= 0.5);
        assert_true(ratio <= 8.0);
    }
}

/* The pure rule: the chain's steps and the pixel size. */
static void the_chain_and_the_pixel_rule(void **state)
{
    assert_true(npr_lod_level_error(0) == 0.1);
    assert_true(fabs(npr_lod_level_error(2) - 0.05) < 1e-15);
    assert_true(npr_lod_level_error(NPR_LOD_FULL) == 0.0);
    for (int k = 0; k < NPR_LOD_FULL; k++) {
        double e = npr_lod_level_error(k);
        assert_int_equal(npr_lod_level_for(e), k); /* exactly at a step */
        assert_int_equal(npr_lod_level_for(e * 0.999), k + 1);
    }
    assert_int_equal(npr_lod_level_for(1.0), 0);
    assert_int_equal(npr_lod_level_for(0.0), NPR_LOD_FULL);
    /* 45 degrees over 512 rows, 2 units away from the nearest point. */
    assert_true(fabs(npr_lod_pixel_units(0, 3.0, 512) -
                     4.0 * tan_half / 512) < 1e-15);
    /* ortho: the view height at the origin, 2 d tan 22.5. */
    assert_true(fabs(npr_lod_pixel_units(1, 3.0, 512) -
                     6.0 * tan_half / 512) < 1e-15);
}

/* A distance wandering by +-5% about one level's limit: lod=path takes
 * the finer level when the coarser one breaks the rule, and does not go
 * back for a wander smaller than the hysteresis. */
static void path_step_does_not_flip_on_a_wander(void **state)
{
    npr_lod_rule r = {.lod_px = 0.5, .ortho = 0, .height = 512,
                      .extent = 2.0};
    /* The distance at which level 10 spans exactly lod_px (8.7). */
    double e = npr_lod_level_error(10) * r.extent;
    double d0 = 1.0 + e * 512 / (2.0 * tan_half * r.lod_px);
    assert_int_equal(npr_lod_level_at(&r, d0 * 1.001), 10);
    assert_int_equal(npr_lod_level_at(&r, d0 * 0.95), 11);
    int k = npr_lod_path_step(&r, -1, d0 * 1.05);
    assert_int_equal(k, 10);
    k = npr_lod_path_step(&r, k, d0 * 0.95);
    assert_int_equal(k, 11); /* finer at once */
    int switches = 0;
    for (int i = 0; i < 100; i++) {
        int next = npr_lod_path_step(&r, k, d0 * (i & 1 ? 0.95 : 1.05));
        switches += next != k;
        k = next;
    }
    assert_int_equal(switches, 0);
    assert_int_equal(k, 11);
    /* Far enough out, the coarser level holds even at lod_px / 1.25. */
    double far = 1.0 + (d0 - 1.0) * NPR_LOD_HYSTERESIS * 1.01;
    assert_int_equal(npr_lod_path_step(&r, 11, far), 10);
}

/* The dolly's distance at frame i (harness/camera.c, speed 1). */
static double dolly(int i)
{
    return 3.0 + 0.8 * sin(2.0 * i * 3.14159265358979323846 / 180.0);
}

static void path_changes_level_where_the_rule_says(void **state)
{
    npr_cell_list l = gl_test_expand("model=sphere:shade=gooch.vertex:"
                                     "camera=dolly:size=128x128:lod=path:"
                                     "lod_px=0.5:captures=0");
    npr_cell_result res;
    npr_cell_ctx *x = gl_test_open(*state, &l.cells[0], &res);
    npr_mesh full;
    char err[256];
    assert_int_equal(npr_model_load("sphere", &full, err, sizeof err), 0);
    npr_lod_rule r = {.lod_px = 0.5, .ortho = 0, .height = 128,
                      .extent = extent_of(&full)};
    npr_mesh_free(&full);
    int prev = -1, changes = 0, lo = NPR_LOD_FULL, hi = 0;
    for (int i = 0; i < 360; i++) { /* two swings of the dolly */
        npr_cell_frame(x, i);
        int k = npr_cell_level(x);
        double d = dolly(i);
        /* The rule holds at every frame. */
        assert_true(npr_lod_level_px(&r, k, d) <= r.lod_px);
        if (prev >= 0 && k != prev) {
            changes++;
            double step = dolly(i) - dolly(i - 1);
            if (k > prev) { /* finer: the coarser one broke the rule, */
                assert_true(npr_lod_level_px(&r, prev, d) > r.lod_px);
                assert_true(step < 0.0); /* as the eye came closer */
            } else { /* coarser: it holds with the hysteresis' margin */
                assert_true(npr_lod_level_px(&r, k, d) <=
                            r.lod_px / NPR_LOD_HYSTERESIS);
                assert_true(step > 0.0);
            }
        }
        prev = k;
        lo = k < lo ? k : lo;
        hi = k > hi ? k : hi;
    }
    /* The path reaches more than one level, and every change follows the
     * eye's direction: two swings, out and back through each step. */
    assert_true(hi > lo);
    assert_true(changes >= 2 * (hi - lo));
    assert_true(changes <= 4 * (hi - lo) + 1);
    npr_cell_close(x);
    npr_cell_list_free(&l);
}

/* 1 where the frame is not the white background. */
static unsigned char *surface_mask(npr_runner *r, const char *spec, int w,
                                   int h, unsigned *faces)
{
    npr_cell_list l = gl_test_expand(spec);
    npr_cell_result res;
    npr_cell_ctx *x = gl_test_open(r, &l.cells[0], &res);
    unsigned char *rgba = malloc((size_t)w * h * 4);
    unsigned char *mask = malloc((size_t)w * h);
    assert_non_null(rgba);
    assert_non_null(mask);
    *faces = res.faces;
    npr_cell_frame(x, 0);
    npr_cell_read_rgba(x, rgba);
    for (int i = 0; i < w * h; i++)
        mask[i] = rgba[4 * i] != 255 || rgba[4 * i + 1] != 255 ||
                  rgba[4 * i + 2] != 255;
    free(rgba);
    npr_cell_close(x);
    npr_cell_list_free(&l);
    return mask;
}

/* The pixels of m on its outline: in the mask, with a 4-neighbour out. */
static int outline(const unsigned char *m, int w, int h, int *xy)
{
    int n = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            if (!m[y * w + x])
                continue;
            int edge = x == 0 || y == 0 || x == w - 1 || y == h - 1 ||
                       !m[y * w + x - 1] || !m[y * w + x + 1] ||
                       !m[(y - 1) * w + x] || !m[(y + 1) * w + x];
            if (edge) {
                xy[2 * n] = x;
                xy[2 * n + 1] = y;
                n++;
            }
        }
    return n;
}

/* The farthest any outline pixel of a lies from b's outline, in pixels. */
static double outline_distance(const int *a, int na, const int *b, int nb)
{
    double most = 0.0;
    for (int i = 0; i < na; i++) {
        double best = INFINITY;
        for (int j = 0; j < nb; j++) {
            double dx = a[2 * i] - b[2 * j], dy = a[2 * i + 1] - b[2 * j + 1];
            best = fmin(best, dx * dx + dy * dy);
        }
        most = fmax(most, sqrt(best));
    }
    return most;
}

static void sphere_outline_moves_within_the_tolerance(void **state)
{
    enum { W = 256, H = 256 };
    static const double tolerances[] = {0.5, 2.0, 4.0};
    const char *base = "model=sphere:shade=gooch.vertex:camera=static:"
                       "distance=2.5:size=256x256:captures=0";
    char spec[256];
    snprintf(spec, sizeof spec, "%s:lod=1", base);
    unsigned full_faces, faces;
    unsigned char *full = surface_mask(*state, spec, W, H, &full_faces);
    int *a = malloc(sizeof(int) * 2 * W * H);
    int *b = malloc(sizeof(int) * 2 * W * H);
    assert_non_null(a);
    assert_non_null(b);
    int na = outline(full, W, H, a);
    assert_true(na > 100);
    for (size_t t = 0; t < sizeof tolerances / sizeof *tolerances; t++) {
        snprintf(spec, sizeof spec, "%s:lod=auto:lod_px=%g", base,
                 tolerances[t]);
        unsigned char *lod = surface_mask(*state, spec, W, H, &faces);
        assert_true(faces < full_faces); /* the level is simplified */
        int nb = outline(lod, W, H, b);
        double ab = outline_distance(a, na, b, nb);
        double ba = outline_distance(b, nb, a, na);
        print_message("lod_px=%g: %u of %u faces; the outline moved "
                      "%.2f px (full to level), %.2f px (level to full)\n",
                      tolerances[t], faces, full_faces, ab, ba);
        assert_true(ab <= tolerances[t] + 1.0);
        assert_true(ba <= tolerances[t] + 1.0);
        free(lod);
    }
    free(full);
    free(a);
    free(b);
}

static void lod_words_parse_and_bad_ones_are_named(void **state)
{
    npr_cell_list l = gl_test_expand("model=sphere:lod=auto,path,0.25,1");
    assert_int_equal(l.count, 4);
    assert_int_equal(l.cells[0].opts.lod_mode, NPR_LOD_AUTO);
    assert_int_equal(l.cells[1].opts.lod_mode, NPR_LOD_PATH);
    assert_int_equal(l.cells[2].opts.lod_mode, NPR_LOD_FRACTION);
    assert_true(l.cells[2].opts.lod == 0.25);
    assert_true(l.cells[0].opts.lod == 1.0);
    assert_true(l.cells[0].opts.lod_px == 0.5);
    char spec[2048];
    npr_cell_spec_text(&l.cells[0], spec, sizeof spec);
    assert_non_null(strstr(spec, ":lod=auto:"));
    assert_null(strstr(spec, "lod_px=")); /* at its default: left out */
    npr_cell_list_free(&l);
    l = gl_test_expand("model=sphere:lod=auto:lod_px=2");
    npr_cell_spec_text(&l.cells[0], spec, sizeof spec);
    assert_non_null(strstr(spec, ":lod_px=2"));
    npr_cell_list_free(&l);
    npr_cell_list bad = {0};
    char err[1024] = "";
    assert_int_equal(npr_spec_expand("model=sphere:lod=fast", NULL, "t",
                                     &bad, err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "fast"));
    assert_non_null(strstr(err, "auto|path"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_chain_and_the_pixel_rule),
        cmocka_unit_test(path_step_does_not_flip_on_a_wander),
        cmocka_unit_test(lod_words_parse_and_bad_ones_are_named),
        cmocka_unit_test(auto_picks_the_level_the_rule_predicts),
        cmocka_unit_test(hausdorff_is_measured_next_to_the_estimate),
        cmocka_unit_test(path_changes_level_where_the_rule_says),
        cmocka_unit_test(sphere_outline_moves_within_the_tolerance),
    };
    return cmocka_run_group_tests(tests, gl_test_group_setup,
                                  gl_test_group_teardown);
}
