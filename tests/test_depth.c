/*
 * Near and far planes (issue 9, "Numerical extremes"): the near= and far=
 * keys, and the depth-resolution warning.
 *
 * Proves: with near=1e-4 and far=100 (a ratio of 1e6) a shaded line cell
 * hides every line the automatic planes hide (no line pixel more than a
 * pixel from theirs; outlines up to a pixel thicker) and its row has no
 * warning; across a sweep of planes the warning is given exactly where
 * the depth step at the model's back passes 0.02 units, no hidden line
 * shows short of it, and they do at steps near a unit; near=1e-6 and
 * far=1000 (1e9) warns, naming the resolution and both planes, after any
 * warning already there; far <= near is a parse error naming both; the
 * default keys build the same planes, pixels and (empty) warning.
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

#include "camera.h"
#include "gl.h"
#include "gl_test.h"

/* The torus from camera=static: part of its inner silhouette lies behind
 * its near side, so some of its lines are hidden lines. Magenta lines:
 * gooch shading never makes that colour. */
#define TORUS_LINES                                                          \
    "model=torus:size=256x256:camera=static:captures=0:"                     \
    "lines=silhouette.cached:crease=180:color=#ff00ff"
#define TORUS TORUS_LINES ":shade=gooch.vertex"

enum { W = 256, H = 256 };

static int is_line(const unsigned char *p)
{
    return p[0] == 255 && p[1] == 0 && p[2] == 255;
}

/* Frame 0 of the first cell of spec, as RGBA; its row's warning into
 * warning (512 bytes). */
static unsigned char *render(npr_runner *r, const char *spec, char *warning)
{
    npr_cell_list l = gl_test_expand(spec);
    npr_cell_result res;
    npr_cell_ctx *x = gl_test_open(r, &l.cells[0], &res);
    unsigned char *px = malloc((size_t)npr_cell_width(x) *
                               (size_t)npr_cell_height(x) * 4);
    assert_non_null(px);
    npr_cell_frame(x, 0);
    npr_cell_sync(x);
    npr_cell_read_rgba(x, px);
    npr_cell_close(x);
    snprintf(warning, 512, "%s", res.warning);
    npr_cell_list_free(&l);
    return px;
}

static long count_lines(const unsigned char *px)
{
    long n = 0;
    for (long i = 0; i < (long)W * H; i++)
        n += is_line(&px[4 * i]);
    return n;
}

/* Pixels that are line pixels in one image and not in the other. */
static long line_diff(const unsigned char *a, const unsigned char *b)
{
    long n = 0;
    for (long i = 0; i < (long)W * H; i++)
        n += is_line(&a[4 * i]) != is_line(&b[4 * i]);
    return n;
}

/* 1 when img has a line pixel within one pixel (Chebyshev) of (x, y). */
static int line_near(const unsigned char *img, int x, int y)
{
    for (int dy = -1; dy <= 1; dy++)
        for (int dx = -1; dx <= 1; dx++) {
            int u = x + dx, v = y + dy;
            if (u >= 0 && v >= 0 && u < W && v < H &&
                is_line(&img[4 * ((long)v * W + u)]))
                return 1;
        }
    return 0;
}

/* Line pixels of either image with no line pixel of the other within one
 * pixel: lines that appear or vanish, not lines a pixel thicker. */
static long line_diff_apart(const unsigned char *a, const unsigned char *b)
{
    long n = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            long i = (long)y * W + x;
            n += (is_line(&a[4 * i]) && !line_near(b, x, y)) ||
                 (is_line(&b[4 * i]) && !line_near(a, x, y));
        }
    return n;
}

static void ratio_1e6_hides_the_same_lines_without_warning(void **state)
{
    char w_auto[512], w_planes[512], w_xray[512];
    unsigned char *ref = render(*state, TORUS, w_auto);
    unsigned char *planes = render(*state, TORUS ":near=1e-4:far=100",
                                   w_planes);
    unsigned char *xray = render(*state, TORUS_LINES ":shade=none", w_xray);
    long n = count_lines(ref), diff = line_diff(ref, planes);
    long apart = line_diff_apart(ref, planes);
    long hidden = count_lines(xray) - n;
    double step = npr_camera_depth_step(0, 1e-4, 100, 4.0,
                                        NPR_TARGET_DEPTH_BITS);
    printf("near=1e-4 far=100: depth step %.4g at the back; %ld line "
           "pixels, %ld hidden by the surface; %ld differ (%.2f%%), %ld of "
           "them more than 1 px from a line of the other image\n",
           step, n, hidden, diff, 100.0 * diff / n, apart);
    /* The view has hidden lines to get wrong. */
    assert_true(hidden > n / 2);
    /* None of them shows: no line pixel lies more than a pixel from the
     * automatic planes' lines. The pixels that differ (9.7% measured) are
     * outlines up to a pixel thicker: the offset's one depth step is
     * 0.0095 units here against 2.5e-7 with the automatic planes, about a
     * pixel's footprint at 256x256, so more of an outline's inner half
     * clears the surface (algorithms/lines.h). Bounded at 15%. */
    assert_int_equal(apart, 0);
    assert_true(diff <= n * 15 / 100);
    assert_string_equal(w_planes, "");
    assert_string_equal(w_auto, "");
    free(ref);
    free(planes);
    free(xray);
}

/* Sweeps the planes past the warning's threshold (0.02 units, in
 * harness/runner.c): the cells whose depth step passes it are the ones
 * that warn, below it no line pixel lies more than a pixel from the
 * automatic planes' lines, and with steps near a unit hidden lines do
 * show. Prints the table the threshold was chosen from. */
static void lines_agree_wherever_no_warning_is_given(void **state)
{
    static const char *const planes[] = {
        "near=1e-3:far=100",  "near=3e-4:far=100",  "near=1e-4:far=100",
        "near=3e-5:far=100",  "near=1e-5:far=100",  "near=3e-6:far=100",
        "near=1e-6:far=100",  "near=1e-4:far=1000", "near=1e-6:far=1000",
        "near=1e-4:far=4.05", "near=1.95:far=1e6", "near=1e-5:far=4.05",
        "near=3e-6:far=4.05", "near=1e-7:far=4.05","near=1e-8:far=4.05",
        "projection=ortho:near=1e-4:far=100",
        "projection=ortho:near=1e-4:far=1e6",
    };
    char warning[512];
    unsigned char *ref = render(*state, TORUS, warning);
    unsigned char *ref_ortho = render(*state, TORUS ":projection=ortho",
                                      warning);
    for (size_t i = 0; i < sizeof planes / sizeof *planes; i++) {
        char spec[512];
        snprintf(spec, sizeof spec, "%s:%s", TORUS, planes[i]);
        npr_cell_list l = gl_test_expand(spec);
        const npr_cell *c = &l.cells[0];
        int ortho = (int)c->key[NPR_KEY_PROJECTION].i;
        double step = npr_camera_depth_step(ortho, c->key[NPR_KEY_NEAR].f,
                                            c->key[NPR_KEY_FAR].f, 4.0,
                                            NPR_TARGET_DEPTH_BITS);
        npr_cell_list_free(&l);
        unsigned char *px = render(*state, spec, warning);
        const unsigned char *base = ortho ? ref_ortho : ref;
        long n = count_lines(base), diff = line_diff(base, px);
        long apart = line_diff_apart(base, px);
        printf("%-36s step %9.3g: %5ld of %ld line pixels differ (%6.2f%%)"
               ", %ld more than 1 px from a line of the other%s\n",
               planes[i], step, diff, n, 100.0 * diff / n, apart,
               warning[0] ? ", warns" : "");
        /* The warning is given exactly past its threshold; short of it
         * no hidden line shows; at 1e9 they do. */
        assert_int_equal(warning[0] != 0, step > 0.02);
        if (!warning[0])
            assert_int_equal(apart, 0);
        if (step > 0.5)
            assert_true(apart > 0);
        free(px);
    }
    free(ref);
    free(ref_ortho);
}

static void ratio_1e9_warns_naming_resolution_and_planes(void **state)
{
    char warning[512];
    unsigned char *px = render(*state, TORUS ":near=1e-6:far=1000", warning);
    printf("warning: %s\n", warning);
    /* 4^2 (1000 - 1e-6) / (1000 1e-6 2^24) at the torus's back. */
    assert_non_null(strstr(warning, "depth buffer resolves only 0.954 units "
                                    "at the model's back (near=1e-06, "
                                    "far=1000, 24-bit depth): hidden lines "
                                    "may show through"));
    free(px);
}

static void warning_follows_an_existing_one(void **state)
{
    char warning[512];
    unsigned char *px = render(*state,
                               "model=flipped:size=64x64:camera=static:"
                               "captures=0:shade=gooch.vertex:"
                               "lines=silhouette.cached:near=1e-6:far=1000",
                               warning);
    printf("warning: %s\n", warning);
    assert_non_null(strstr(warning, "wound opposite ways"));
    assert_non_null(strstr(warning, "; depth buffer resolves only "));
    free(px);
}

static void far_not_beyond_near_is_an_error_naming_both(void **state)
{
    (void)state;
    static const struct {
        const char *spec, *message;
    } bad[] = {
        {"model=sphere:near=5:far=5", "near=5 and far=5: the far plane must "
                                      "lie beyond the near one"},
        {"model=sphere:near=10:far=0.5", "near=10 and far=0.5"},
        /* An automatic far of the dolly's nearest view: 2.2 + 1.05. */
        {"model=sphere:camera=dolly:near=3.5",
         "near=3.5 and far=0 (automatic, from 3.25)"},
        {"model=sphere:far=1.5", "near=0 (automatic, up to 1.95) and "
                                 "far=1.5"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        npr_cell_list l = {0};
        char err[1024] = "";
        assert_int_equal(npr_spec_expand(bad[i].spec, NULL, "test", &l, err,
                                         sizeof err),
                         -1);
        printf("%s -> %s\n", bad[i].spec, err);
        assert_non_null(strstr(err, bad[i].message));
        assert_int_equal(l.count, 0);
        npr_cell_list_free(&l);
    }
    /* Negative planes are the parser's: 0 already means automatic. */
    npr_cell_list l = {0};
    char err[1024] = "";
    assert_int_equal(npr_spec_expand("near=-1", NULL, "test", &l, err,
                                     sizeof err),
                     -1);
    assert_non_null(strstr(err, "near"));
    npr_cell_list_free(&l);
}

static void default_planes_are_the_automatic_ones(void **state)
{
    /* The keys at 0 build the planes as before them: distance -+ 1.05 ... */
    npr_view v;
    mat4 proj;
    npr_camera cam = npr_camera_on(NPR_CAMERA_STATIC, 1.0);
    npr_camera_eval_planes(&cam, 0, 1.5, 0, 0.0, 0.0, &v);
    glm_perspective(45.0f * (float)(3.14159265358979323846 / 180.0), 1.5f,
                    (float)(3.0 - 1.05), (float)(3.0 + 1.05), proj);
    assert_memory_equal(v.proj, proj, sizeof proj);
    assert_true(v.near == (float)1.95 && v.far == (float)4.05);
    /* ... so spelling them out changes no pixel, and nothing warns. */
    char w0[512], w1[512];
    unsigned char *a = render(*state, TORUS, w0);
    unsigned char *b = render(*state, TORUS ":near=0:far=0", w1);
    assert_memory_equal(a, b, (size_t)W * H * 4);
    assert_string_equal(w0, "");
    assert_string_equal(w1, "");
    free(a);
    free(b);
}

static void planes_inside_the_model_warn_that_they_cut_it(void **state)
{
    char warning[512];
    unsigned char *px = render(*state, TORUS ":near=2.5", warning);
    printf("warning: %s\n", warning);
    assert_non_null(strstr(warning, "near=2.5, far=0 cut into the model"));
    free(px);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ratio_1e6_hides_the_same_lines_without_warning),
        cmocka_unit_test(lines_agree_wherever_no_warning_is_given),
        cmocka_unit_test(ratio_1e9_warns_naming_resolution_and_planes),
        cmocka_unit_test(warning_follows_an_existing_one),
        cmocka_unit_test(far_not_beyond_near_is_an_error_naming_both),
        cmocka_unit_test(default_planes_are_the_automatic_ones),
        cmocka_unit_test(planes_inside_the_model_warn_that_they_cut_it),
    };
    return cmocka_run_group_tests(tests, gl_test_group_setup,
                                  gl_test_group_teardown);
}
