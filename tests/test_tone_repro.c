/*
 * Pencil accuracy as tone reproduction (results/tone_repro.h).
 *
 * Proves, without GL: normalised convolution matches a brute-force 2-D
 * sum and lets no background into the surface; the filter width
 * attenuates a sine at the densest default stroke spacing to at most
 * 1/255, and half a pixel less would not; Spearman's rank correlation
 * with ties; an image that is the tone scores tone_err 0 and tone_rank 1,
 * the tonal art map's ink map applied to the tone scores tone_err_abs 0,
 * a constant image scores an empty rank and the standard deviation of the
 * filtered tone, an inverted tone scores rank -1 and the constant image's
 * error, and tone_err never exceeds tone_err_abs.
 * With GL (llvmpipe): the capture pass's target tone is (1 + n.l)/2 of the
 * sphere's own normal; on the sphere, with the filter fixed, levels=8
 * scores a lower tone_err than levels=2 for every pencil variant;
 * with light=object pencil.shader's tone_rank is above 0.5 at levels 2, 4
 * and 8; and the columns stay empty for gooch, with lines, and ref=off.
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

#include "capture.h"
#include "gl.h"
#include "pencil_common.h"
#include "pencil_tex.h"
#include "runner.h"
#include "spec.h"
#include "tone_repro.h"

#include "gl_test.h"

#include "near_test.h"

#define W 64
#define H 48
#define N (W * H)

/* A lit sphere of radius 20 pixels, centred off the middle so that the
 * image edge cuts it: mask and target tone (1 + n.l)/2, light towards
 * (0.3, 0.5, 0.81). */
static void sphere_scene(unsigned char *mask, float *tone)
{
    const double l[3] = {0.3, 0.5, 0.8124}, r = 20.0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            double dx = (x + 0.5 - 40.0) / r, dy = (y + 0.5 - 18.0) / r;
            double d2 = dx * dx + dy * dy;
            int i = y * W + x;
            mask[i] = d2 < 1.0;
            double dz = mask[i] ? sqrt(1.0 - d2) : 0.0;
            tone[i] = mask[i] ? (float)(0.5 * (1.0 + dx * l[0] + dy * l[1] +
                                               dz * l[2]))
                              : 0.0f;
        }
}

static void test_filter_matches_brute_force(void **state)
{
    (void)state;
    static unsigned char mask[N];
    static float v[N];
    static double out[N];
    uint32_t s = 12345;
    for (int i = 0; i < N; i++) {
        s = s * 1664525u + 1013904223u;
        v[i] = (float)((s >> 8) & 0xffff) / 65535.0f;
        mask[i] = ((s >> 28) & 3) != 0;
    }
    const double sigma = 1.5;
    assert_int_equal(npr_tone_filter(v, mask, W, H, sigma, out), 0);
    int r = (int)ceil(3.0 * sigma);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            int i = y * W + x;
            if (!mask[i]) {
                assert_true(out[i] == 0.0);
                continue;
            }
            double num = 0.0, den = 0.0;
            for (int dy = -r; dy <= r; dy++)
                for (int dx = -r; dx <= r; dx++) {
                    int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= W || yy >= H ||
                        !mask[yy * W + xx])
                        continue;
                    double g = exp(-(dx * dx + dy * dy) /
                                   (2.0 * sigma * sigma));
                    num += g * v[yy * W + xx];
                    den += g;
                }
            assert_near(out[i], num / den, 1e-12);
        }
}

/* A flat value on the surface stays that value to rounding, whatever lies
 * beside it off the surface. */
static void test_filter_keeps_background_out(void **state)
{
    (void)state;
    static unsigned char mask[N];
    static float tone[N], v[N];
    static double out[N];
    sphere_scene(mask, tone);
    for (int i = 0; i < N; i++)
        v[i] = mask[i] ? 0.3f : 1.0f;
    assert_int_equal(npr_tone_filter(v, mask, W, H, NPR_TONE_SIGMA_PX, out),
                     0);
    for (int i = 0; i < N; i++)
        assert_near(out[i], mask[i] ? (double)0.3f : 0.0, 1e-15);
}

/* The amplitude a horizontal sine of period p keeps through the filter,
 * measured on a 256-pixel band away from the image's edges. */
static double sine_gain(double p, double sigma)
{
    enum { SW = 256, SH = 64 };
    static float v[SW * SH];
    static unsigned char mask[SW * SH];
    static double out[SW * SH];
    for (int y = 0; y < SH; y++)
        for (int x = 0; x < SW; x++) {
            v[y * SW + x] = (float)sin(6.283185307179586 * (y + 0.5) / p);
            mask[y * SW + x] = 1;
        }
    assert_int_equal(npr_tone_filter(v, mask, SW, SH, sigma, out), 0);
    double peak = 0.0;
    for (int y = 16; y < SH - 16; y++)
        peak = fmax(peak, fabs(out[y * SW + 100]));
    return peak;
}

/* The width is the least in half pixels that blurs the densest default
 * strokes (the darkest band's: texsize / strokes pixels apart in screen
 * space) to a tone: their spacing's sine keeps at most 1/255. */
static void test_filter_width_blurs_densest_strokes(void **state)
{
    (void)state;
    int texsize = atoi(npr_pencil_params[npr_param_find(npr_pencil_params,
                                                        "texsize")].def);
    int strokes = atoi(npr_pencil_params[npr_param_find(npr_pencil_params,
                                                        "strokes")].def);
    double p = (double)texsize / strokes;
    double g = sine_gain(p, NPR_TONE_SIGMA_PX);
    double g_less = sine_gain(p, NPR_TONE_SIGMA_PX - 0.5);
    /* the continuous Gaussian's gain, exp(-2 pi^2 sigma^2 / p^2) */
    double want = exp(-2.0 * 9.869604401089358 * NPR_TONE_SIGMA_PX *
                      NPR_TONE_SIGMA_PX / (p * p));
    assert_true(g <= 1.0 / 255.0);
    assert_true(g_less > 1.0 / 255.0);
    assert_near(g, want, 0.5 * want + 1e-4);
}

static void test_spearman_with_ties(void **state)
{
    (void)state;
    const double x[] = {1, 2, 2, 3}, y[] = {10, 30, 20, 40};
    double rho;
    assert_int_equal(npr_spearman(x, y, 4, &rho), 0);
    /* ranks 1, 2.5, 2.5, 4 against 1, 3, 2, 4 */
    assert_near(rho, 4.5 / sqrt(4.5 * 5.0), 1e-15);
    const double c[] = {5, 5, 5, 5};
    assert_int_equal(npr_spearman(c, y, 4, &rho), 1);
    assert_int_equal(npr_spearman(x, y, 1, &rho), 1);
}

/* The filtered tone's mean and standard deviation over S, from the
 * filter alone. */
static void filtered_tone_stats(const float *tone, const unsigned char *mask,
                                double *mean, double *sd)
{
    static double tf[N];
    assert_int_equal(
        npr_tone_filter(tone, mask, W, H, NPR_TONE_SIGMA_PX, tf), 0);
    double s = 0.0, ss = 0.0;
    long n = 0;
    for (int i = 0; i < N; i++)
        if (mask[i]) {
            s += tf[i];
            n++;
        }
    *mean = s / n;
    for (int i = 0; i < N; i++)
        if (mask[i])
            ss += (tf[i] - *mean) * (tf[i] - *mean);
    *sd = sqrt(ss / n);
}

static npr_tone_score score_of(const float *lum, const float *tone,
                               const unsigned char *mask)
{
    npr_tone_score sc;
    assert_int_equal(npr_tone_score_image(lum, tone, mask, W, H,
                                          NPR_TONE_SIGMA_PX, &sc),
                     0);
    return sc;
}

static void test_known_answers(void **state)
{
    (void)state;
    static unsigned char mask[N];
    static float tone[N], lum[N];
    sphere_scene(mask, tone);
    double mean, sd;
    filtered_tone_stats(tone, mask, &mean, &sd);
    assert_true(sd > 0.05); /* the scene has a tone to reproduce */

    /* the tone itself */
    npr_tone_score a = score_of(tone, tone, mask);
    assert_near(a.err, 0.0, 1e-12);
    assert_true(a.has_rank);
    assert_near(a.rank, 1.0, 1e-12);
    assert_near(a.slope, 1.0, 1e-9);
    assert_near(a.intercept, 0.0, 1e-9);
    long inside = 0;
    for (int i = 0; i < N; i++)
        inside += mask[i];
    assert_int_equal(a.pixels, inside);

    /* the ink map applied to the tone */
    for (int i = 0; i < N; i++)
        lum[i] = (float)npr_tam_luminance(tone[i]);
    npr_tone_score b = score_of(lum, tone, mask);
    assert_near(b.err_abs, 0.0, 1e-6); /* lum is a float */
    assert_near(b.err, 0.0, 1e-6);
    assert_near(b.slope, 1.0 / 0.85, 1e-5);
    assert_true(a.err_abs > 0.01); /* the tone as luminance is too light */

    /* a constant image */
    for (int i = 0; i < N; i++)
        lum[i] = 0.6f;
    npr_tone_score c = score_of(lum, tone, mask);
    assert_false(c.has_rank);
    assert_near(c.err, sd, 1e-12);
    assert_near(c.slope, 0.0, 0.0);
    assert_near(c.intercept, mean, 1e-12);

    /* the tone inverted */
    for (int i = 0; i < N; i++)
        lum[i] = 1.0f - tone[i];
    npr_tone_score d = score_of(lum, tone, mask);
    assert_true(d.has_rank);
    assert_near(d.rank, -1.0, 1e-9);
    assert_near(d.slope, 0.0, 0.0);
    assert_near(d.err, c.err, 1e-12);
}

/* Noise over the tone: the fit can only do better than the fixed map. */
static void test_fit_never_worse_than_ink_map(void **state)
{
    (void)state;
    static unsigned char mask[N];
    static float tone[N], lum[N];
    sphere_scene(mask, tone);
    uint32_t s = 7;
    for (int k = 0; k < 5; k++) {
        for (int i = 0; i < N; i++) {
            s = s * 1664525u + 1013904223u;
            double noise = ((s >> 8) & 0xffff) / 65535.0 - 0.5;
            lum[i] = (float)(0.2 * k + 0.5 * tone[i] + 0.3 * noise);
        }
        npr_tone_score sc = score_of(lum, tone, mask);
        assert_true(sc.err <= sc.err_abs + 1e-15);
        assert_true(sc.slope > 0.0);
        assert_true(sc.has_rank && sc.rank > 0.5);
    }
    memset(mask, 0, sizeof mask);
    npr_tone_score e;
    assert_int_equal(npr_tone_score_image(lum, tone, mask, W, H,
                                          NPR_TONE_SIGMA_PX, &e),
                     1);
    assert_int_equal(e.pixels, 0);
}

/* ---- GL: the capture pass ---- */

/* The target tone at the sphere's visible pixels against (1 + n.l)/2 of
 * the analytic normal there (its object-space position, the unit sphere's
 * normal): within the faceting of the mesh's 16,128 faces. */
static void test_target_tone_is_the_spheres(void **state)
{
    npr_runner *r = *state;
    npr_cell_list l = gl_test_expand(
        "model=sphere:shade=pencil.shader:light=object:size=128x128:"
        "frames=1:warmup=0:repeat=1");
    npr_cell_result res;
    npr_cell_ctx *x = gl_test_open(r, &l.cells[0], &res);
    npr_surface_pass pass;
    char err[512];
    assert_int_equal(npr_surface_pass_open(&pass, 128, 128, err, sizeof err),
                     0);
    enum { P = 128 * 128 };
    float *pos = malloc(4 * P * sizeof *pos), *depth = malloc(P * 4);
    float *rgba = malloc(4 * P * sizeof *rgba), *tone = malloc(P * 4);
    assert_non_null(pos);
    assert_non_null(depth);
    assert_non_null(rgba);
    assert_non_null(tone);
    npr_frame f;
    npr_cell_frame_info(x, 17, &f);
    npr_surface_pass_run(&pass, x, &f, pos, depth, NULL);
    npr_surface_pass_tone(&pass, x, &f, rgba, tone);
    long covered = 0;
    double worst = 0.0;
    for (int i = 0; i < P; i++) {
        if (pos[4 * i + 3] != 1.0f)
            continue;
        double len = sqrt(pos[4 * i] * pos[4 * i] +
                          pos[4 * i + 1] * pos[4 * i + 1] +
                          pos[4 * i + 2] * pos[4 * i + 2]);
        double nl = (pos[4 * i] * f.light[0] + pos[4 * i + 1] * f.light[1] +
                     pos[4 * i + 2] * f.light[2]) / len;
        worst = fmax(worst, fabs(tone[i] - 0.5 * (1.0 + nl)));
        covered++;
    }
    assert_true(covered > 3000);
    if (!(worst < 2e-3))
        fail_msg("target tone off the sphere's by %g", worst);
    assert_int_equal(gl.GetError(), GL_NO_ERROR);
    free(pos);
    free(depth);
    free(rgba);
    free(tone);
    npr_surface_pass_close(&pass);
    npr_cell_close(x);
    npr_cell_list_free(&l);
}

static void tone_of(npr_runner *r, const char *variant, int levels,
                    npr_cell_result *res)
{
    char spec[512];
    snprintf(spec, sizeof spec,
             "model=sphere:shade=%s:levels=%d:light=object:size=256x256:"
             "camera=orbit:frames=1:warmup=0:repeat=1:captures=4:ref=on",
             variant, levels);
    gl_test_capture(r, spec, res);
    if (!res->scored.has_tone_err)
        fail_msg("%s: no tone score", spec);
}

static void test_more_levels_lower_tone_err(void **state)
{
    static const char *const variants[] = {"pencil.bins", "pencil.shader",
                                           "pencil.tam"};
    for (int v = 0; v < 3; v++) {
        npr_cell_result two, eight;
        tone_of(*state, variants[v], 2, &two);
        tone_of(*state, variants[v], 8, &eight);
        if (!(eight.scored.tone_err < two.scored.tone_err))
            fail_msg("%s: tone_err %.6f at levels=8, %.6f at levels=2",
                     variants[v], eight.scored.tone_err, two.scored.tone_err);
        assert_true(eight.scored.tone_err <= eight.scored.tone_err_abs);
    }
}

static void test_shader_orders_the_tone(void **state)
{
    static const int levels[] = {2, 4, 8};
    for (int k = 0; k < 3; k++) {
        npr_cell_result res;
        tone_of(*state, "pencil.shader", levels[k], &res);
        assert_true(res.scored.has_tone_rank);
        if (!(res.scored.tone_rank > 0.5))
            fail_msg("levels=%d: tone_rank %.4f", levels[k], res.scored.tone_rank);
        assert_true(res.scored.tone_slope > 0.0);
    }
}

static void test_no_target_tone_no_columns(void **state)
{
    static const char *const specs[] = {
        "model=sphere:shade=gooch.vertex:ref=on",
        "model=sphere:shade=pencil.shader:lines=silhouette.cached:ref=on",
        "model=sphere:shade=pencil.shader:ref=off",
    };
    for (int k = 0; k < 3; k++) {
        char spec[256];
        snprintf(spec, sizeof spec, "%s:size=96x96:frames=1:warmup=0:"
                 "repeat=1:captures=2", specs[k]);
        npr_cell_result res;
        gl_test_capture(*state, spec, &res);
        assert_int_equal(res.captures, 2);
        assert_false(res.scored.has_tone_err);
        assert_false(res.scored.has_tone_rank);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_filter_matches_brute_force),
        cmocka_unit_test(test_filter_keeps_background_out),
        cmocka_unit_test(test_filter_width_blurs_densest_strokes),
        cmocka_unit_test(test_spearman_with_ties),
        cmocka_unit_test(test_known_answers),
        cmocka_unit_test(test_fit_never_worse_than_ink_map),
        cmocka_unit_test(test_target_tone_is_the_spheres),
        cmocka_unit_test(test_more_levels_lower_tone_err),
        cmocka_unit_test(test_shader_orders_the_tone),
        cmocka_unit_test(test_no_target_tone_no_columns),
    };
    return cmocka_run_group_tests(tests, gl_test_group_setup,
                                  gl_test_group_teardown);
}
