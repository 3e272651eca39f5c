/*
 * End-to-end rendering through the runner, on llvmpipe (no GPU needed).
 *
 * Proves: the analytic sphere covers the analytically projected disc;
 * the bunny covers a plausible share of its bounding-sphere disc and never
 * more; the centre pixel carries exactly the Gooch colour of the sphere
 * point facing the eye, for a camera-fixed and a world-fixed light; EGL
 * surfaceless and OSMesa render the same image; MSAA renders and resolves
 * with the same coverage; opt=overdraw and opt=packed render the cache
 * order's coverage, colours within a step or two; a cell with a missing
 * model fails with the file named and the runner goes on to the next
 * cell.
 *
 * One runner for the whole file (contexts are slow to create on
 * llvmpipe); every test builds its own cells, so they stay independent.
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
#include <unistd.h>

#include "camera.h"
#include "gooch.h"
#include "image.h"
#include "mesh_gl.h"
#include "runner.h"
#include "spec.h"
#include "gl_test.h"

static const double pi = 3.14159265358979323846;
/* camera.h: every path has a 45 degree vertical field of view. */
static const double fov_y = 45.0 * 3.14159265358979323846 / 180.0;



/* Opens the cell, draws frame 0, syncs, reads it back (rows bottom first)
 * and closes. Returns the pixels (caller frees); fails the test with the
 * runner's message if the cell does not open. */
static unsigned char *render(npr_runner *r, const npr_cell *c,
                             npr_cell_result *res)
{
    npr_cell_ctx *x = gl_test_open(r, c, res);
    int w = (int)c->key[NPR_KEY_SIZE].i, h = (int)c->key[NPR_KEY_SIZE].j;
    unsigned char *px = malloc((size_t)w * (size_t)h * 4);
    assert_non_null(px);
    npr_cell_frame(x, 0);
    npr_cell_sync(x);
    npr_cell_read_rgba(x, px);
    npr_cell_close(x);
    return px;
}

/* Pixels differing from the white the runner clears to. */
static long coverage(const unsigned char *px, int w, int h)
{
    long n = 0;
    for (long i = 0; i < (long)w * h; i++)
        n += px[4 * i] != 255 || px[4 * i + 1] != 255 || px[4 * i + 2] != 255;
    return n;
}

/* Pixels with a channel off by more than `fail` (in [0,1]). */
static long pixels_differing(const unsigned char *a, const unsigned char *b,
                             int w, int h, double fail)
{
    long n = 0;
    for (long i = 0; i < (long)w * h; i++) {
        int bad = 0;
        for (int k = 0; k < 4; k++)
            bad |= abs(a[4 * i + k] - b[4 * i + k]) > fail * 255.0;
        n += bad;
    }
    return n;
}

/* NDC radius of the silhouette of a sphere of radius `radius` centred on
 * the view axis at distance d: its angular radius is asin(radius / d), and
 * NDC y = tan(angle) / tan(fov_y / 2) (x the same on a square target). */
static double disc_ndc_radius(double radius, double d)
{
    return tan(asin(radius / d)) / tan(fov_y / 2.0);
}

/* The static camera's distance, from the camera module itself. */
static double static_distance(void)
{
    npr_view v;
    npr_camera cam = npr_camera_on(NPR_CAMERA_STATIC, 1.0);
    npr_camera_eval(&cam, 0, 1.0, 0, &v);
    return v.distance;
}

/* Pixel centres inside the centred disc of NDC radius r: the most pixels
 * anything inside that disc can cover without multisampling. */
static long pixel_centres_in_disc(double r, int w, int h)
{
    long n = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double u = (x + 0.5) / w * 2.0 - 1.0;
            double v = (y + 0.5) / h * 2.0 - 1.0;
            n += u * u + v * v <= r * r;
        }
    return n;
}

static void sphere_coverage_matches_projected_disc(void **state)
{
    npr_runner *r = *state;
    npr_cell_list l = gl_test_expand(
        "model=sphere:shade=gooch.vertex:size=256x256:camera=static");
    const npr_cell *c = &l.cells[0];
    int w = (int)c->key[NPR_KEY_SIZE].i, h = (int)c->key[NPR_KEY_SIZE].j;
    npr_cell_result res;
    unsigned char *px = render(r, c, &res);
    assert_true(res.cull); /* the sphere is closed and oriented */

    double d = static_distance();
    assert_float_equal(d, 3.0, 1e-6);
    double rn = disc_ndc_radius(1.0, d);
    double disc = pi * (rn * w / 2.0) * (rn * h / 2.0);
    long cov = coverage(px, w, h);
    double rel = (cov - disc) / disc;
    print_message("sphere 256x256: coverage %ld px, analytic disc %.1f px "
                  "(NDC radius %.5f), relative difference %+.3f%%\n", cov,
                  disc, rn, 100.0 * rel);
    /* Tolerance 2%. The 64x128 UV sphere is inscribed in the unit sphere
     * and contains the sphere through its faces' planes, of radius at
     * least cos(pi/128) cos(pi/128) > 0.9993 (half a band in latitude, half
     * a segment in longitude), so its silhouette lies between discs whose
     * areas differ by under 0.2%. Point-sampled rasterisation adds at most
     * about half a pixel along the ~690-pixel circumference, under 1% of
     * ~37,500 pixels. 2% covers both with margin, and is still far below
     * what a wrong projection (fov, aspect, distance) would give: 5% of
     * fov alone moves the area by about 10%. */
    assert_true(fabs(rel) <= 0.02);
    /* And never larger than the sphere's own disc can be. */
    assert_true(cov <= pixel_centres_in_disc(rn, w, h));
    free(px);
    npr_cell_list_free(&l);
}

static void bunny_coverage_is_a_share_of_its_bounding_disc(void **state)
{
    npr_runner *r = *state;
    npr_cell_list l = gl_test_expand(
        "model=bunny:shade=gooch.vertex:size=512x512:camera=static");
    const npr_cell *c = &l.cells[0];
    int w = (int)c->key[NPR_KEY_SIZE].i, h = (int)c->key[NPR_KEY_SIZE].j;
    npr_cell_result res;
    unsigned char *px = render(r, c, &res);
    assert_int_equal(res.vertices, 34835);
    assert_int_equal(res.faces, 69666);

    double rn = disc_ndc_radius(1.0, static_distance());
    double disc = pi * (rn * w / 2.0) * (rn * h / 2.0);
    long bound = pixel_centres_in_disc(rn, w, h);
    long cov = coverage(px, w, h);
    print_message("bunny 512x512: coverage %ld px = %.1f%% of the bounding "
                  "disc (%.0f px; %ld pixel centres)\n", cov,
                  100.0 * cov / disc, disc, bound);
    /* Normalised into the unit sphere, the bunny projects inside its disc:
     * no pixel centre outside it can be covered. */
    assert_true(cov <= bound);
    /* Measured: 41.3% of the disc from the static camera (llvmpipe, Mesa
     * 22.3). A bunny is far from filling its bounding sphere (ears, the
     * space under its chin and tail), but from any side it covers well over
     * a third of the disc; 35% catches a model drawn too small, half
     * culled, or clipped by near/far, without depending on pixel-exact
     * rasterisation. */
    assert_true(cov > 0.35 * disc);
    free(px);
    npr_cell_list_free(&l);
}

/* The centre pixel of the static sphere against npr_gooch_color for the
 * visible point, normal = normalize(eye). Returns n.l. */
static double check_centre_colour(npr_runner *r, const char *spec)
{
    npr_cell_list l = gl_test_expand(spec);
    const npr_cell *c = &l.cells[0];
    int w = (int)c->key[NPR_KEY_SIZE].i, h = (int)c->key[NPR_KEY_SIZE].j;
    npr_cell_result res;
    unsigned char *px = render(r, c, &res);

    npr_view v;
    npr_camera cam = npr_cell_camera(c);
    npr_camera_eval(&cam, 0, (double)w / h, 0, &v);
    double n[3], len = 0.0, ndotl = 0.0;
    for (int k = 0; k < 3; k++)
        len += (double)v.eye[k] * v.eye[k];
    for (int k = 0; k < 3; k++)
        n[k] = v.eye[k] / sqrt(len);
    float light[3];
    npr_cell_light(c, 0, light);
    for (int k = 0; k < 3; k++)
        ndotl += n[k] * light[k];

    const npr_variant *shade = c->variant[NPR_KIND_SHADE];
    const float *cool =
        npr_variant_param(shade, c->params[NPR_KIND_SHADE], "cool")->rgb;
    const float *warm =
        npr_variant_param(shade, c->params[NPR_KIND_SHADE], "warm")->rgb;
    double want[3];
    npr_gooch_color(cool, warm, ndotl, want);

    /* The exact centre is the corner the four middle pixels share; their
     * centres are half a pixel off axis each way (normals about 4.6 mrad
     * off n, colour up to half a step off), and their mean cancels that
     * to first order. */
    double got[3] = {0.0, 0.0, 0.0};
    for (int y = h / 2 - 1; y <= h / 2; y++)
        for (int x = w / 2 - 1; x <= w / 2; x++)
            for (int k = 0; k < 3; k++)
                got[k] += px[4 * ((size_t)y * w + x) + k] / 4.0;
    print_message("light=%s: n.l %.4f, want %.1f %.1f %.1f, got %.2f %.2f "
                  "%.2f (of 255)\n", c->key[NPR_KEY_LIGHT].text, ndotl,
                  want[0] * 255, want[1] * 255, want[2] * 255, got[0],
                  got[1], got[2]);
    /* 2/255: half a step of 8-bit rounding, the vertex normals' deviation
     * from the exact normal (about 5e-4 rad at this latitude) and Gouraud
     * interpolation across a 0.05 rad triangle each add well under one
     * step. */
    for (int k = 0; k < 3; k++)
        assert_true(fabs(got[k] / 255.0 - want[k]) <= 2.0 / 255.0);
    free(px);
    npr_cell_list_free(&l);
    return ndotl;
}

static void centre_pixel_is_gooch_colour_of_eye_facing_point(void **state)
{
    npr_runner *r = *state;
    double cam = check_centre_colour(
        r, "model=sphere:shade=gooch.vertex:size=256x256:camera=static:"
           "light=camera");
    double world = check_centre_colour(
        r, "model=sphere:shade=gooch.vertex:size=256x256:camera=static:"
           "light=world");
    /* A camera-fixed light sits at the default light_azimuth=-75 and
     * light_elevation=30 in view space, and the point facing the eye has
     * view-space normal +z: n.l = cos 30 cos 75, whatever the camera
     * does. */
    const double deg = 3.14159265358979323846 / 180.0;
    assert_float_equal(cam, cos(30.0 * deg) * cos(75.0 * deg), 1e-5);
    /* The world-fixed light does not turn with the camera (30 degrees of
     * azimuth, 10 of elevation), so the two must differ visibly. */
    assert_true(fabs(cam - world) > 0.1);
    /* light_azimuth= and light_elevation= turn it about the viewer: head
     * on, n.l = 1 at the centre; 60 degrees to the side, cos 60 = 0.5;
     * 60 up and 60 to the side, cos 60 cos 60. */
    assert_float_equal(check_centre_colour(
                           r, "model=sphere:shade=gooch.vertex:size=256x256:"
                              "camera=static:light_azimuth=0:"
                              "light_elevation=0"),
                       1.0, 1e-5);
    assert_float_equal(check_centre_colour(
                           r, "model=sphere:shade=gooch.vertex:size=256x256:"
                              "camera=static:light_azimuth=60:"
                              "light_elevation=0"),
                       0.5, 1e-3);
    assert_float_equal(check_centre_colour(
                           r, "model=sphere:shade=gooch.vertex:size=256x256:"
                              "camera=static:light_azimuth=-60:"
                              "light_elevation=60"),
                       0.25, 1e-3);
}

static void egl_surfaceless_and_osmesa_render_the_same_image(void **state)
{
    npr_runner *r = *state;
    npr_cell_list l = gl_test_expand(
        "model=bunny:shade=gooch.vertex:size=256x256:camera=orbit:"
        "backend=egl-surfaceless,osmesa");
    assert_int_equal(l.count, 2);
    int w = (int)l.cells[0].key[NPR_KEY_SIZE].i;
    int h = (int)l.cells[0].key[NPR_KEY_SIZE].j;
    npr_cell_result ra, rb;
    unsigned char *a = render(r, &l.cells[0], &ra);
    unsigned char *b = render(r, &l.cells[1], &rb);
    assert_string_equal(ra.backend, "egl-surfaceless");
    assert_string_equal(rb.backend, "osmesa");

    npr_image_diff diff;
    if (npr_image_compare(a, b, w, h, 0.1, &diff) != 0)
        fail_msg("npr_image_compare failed: the images differ by more than "
                 "0.1 somewhere (%ld pixels), or could not be compared",
                 pixels_differing(a, b, w, h, 0.1));
    print_message("egl-surfaceless vs osmesa: max error %.5f, mean %.2e, "
                  "%lld pixels over 0.1, coverage %ld vs %ld\n",
                  diff.max_error, diff.mean_error, diff.fail_count,
                  coverage(a, w, h), coverage(b, w, h));
    /* Both are the same llvmpipe of the same Mesa behind different window
     * system glue, rendering into our own FBO: the only licit difference
     * is rounding (a step of 8-bit output) or a rasterisation rule; a
     * pixel off by more than 0.1 would mean a different image. */
    assert_true(diff.max_error <= 2.0 / 255.0);
    assert_int_equal(diff.fail_count, 0);
    assert_true(coverage(a, w, h) > 0);
    free(a);
    free(b);
    npr_cell_list_free(&l);
}

/* The packed formats' integers are GL's signed normalised ones
 * (c / (2^(bits-1) - 1)), clamped, with x, y, z in the low 30 bits. */
static void packed_normal_is_gl_int_2_10_10_10_rev(void **state)
{
    (void)state;
    assert_int_equal(npr_snorm(1.0f, 10), 511);
    assert_int_equal(npr_snorm(-1.0f, 10), -511);
    assert_int_equal(npr_snorm(2.0f, 16), 32767);
    assert_int_equal(npr_snorm(-1.0f, 16), -32767);
    assert_int_equal(npr_snorm(0.25f, 10), 128); /* 127.75 */
    const float x[3] = {1, 0, 0}, y[3] = {0, -1, 0}, z[3] = {0, 0, 0.25f};
    assert_int_equal(npr_pack_normal(x), 511u);
    assert_int_equal(npr_pack_normal(y), (uint32_t)(1024 - 511) << 10);
    assert_int_equal(npr_pack_normal(z), 128u << 20);
}

/* opt=overdraw reorders triangles only: the same triangles, depth-tested,
 * cover the same pixels; in some other frames of the orbit llvmpipe
 * rounds one pixel a step the other way, so a step is allowed.
 * opt=packed quantises normals only
 * (positions stay floats): the same coverage, colours within a few steps.
 * opt=packed16 quantises positions too: a silhouette pixel may flip. */
static void opt_orders_and_packed_formats_render_as_documented(void **state)
{
    npr_runner *r = *state;
    npr_cell_list l = gl_test_expand(
        "model=bunny:shade=gooch.vertex:size=256x256:camera=orbit:"
        "opt=cache,overdraw,packed,packed16");
    assert_int_equal(l.count, 4);
    int w = (int)l.cells[0].key[NPR_KEY_SIZE].i;
    int h = (int)l.cells[0].key[NPR_KEY_SIZE].j;
    npr_cell_result res[4];
    unsigned char *px[4];
    for (int i = 0; i < 4; i++)
        px[i] = render(r, &l.cells[i], &res[i]);
    long cov = coverage(px[0], w, h);
    assert_true(cov > 0);
    npr_image_diff diff;
    npr_image_compare(px[0], px[1], w, h, 0.1, &diff);
    print_message("overdraw: max error %.5f, %lld pixels over 0.1\n",
                  diff.max_error, diff.fail_count);
    assert_int_equal(coverage(px[1], w, h), cov);
    assert_true(diff.max_error <= 1.0 / 255.0);
    assert_int_equal(coverage(px[2], w, h), cov);
    npr_image_compare(px[0], px[2], w, h, 0.1, &diff);
    print_message("packed: max error %.5f, mean %.2e; packed16 coverage %ld "
                  "of %ld\n", diff.max_error, diff.mean_error,
                  coverage(px[3], w, h), cov);
    /* A 10-bit normal is within 1/1022 a component: n.l moves by under
     * 0.003, under one 8-bit step of the cool-to-warm ramp, plus one step
     * of rounding. It does change something (else this proves nothing). */
    assert_true(diff.max_error > 0.0);
    assert_true(diff.max_error <= 2.0 / 255.0);
    assert_int_equal(diff.fail_count, 0);
    /* 16-bit positions move a vertex by under 2e-5 of the model's radius:
     * at most a few silhouette pixels of 256x256 change coverage. */
    assert_true(labs(coverage(px[3], w, h) - cov) <= 16);
    for (int i = 0; i < 4; i++)
        free(px[i]);
    npr_cell_list_free(&l);
}

static void msaa_renders_with_the_same_coverage(void **state)
{
    npr_runner *r = *state;
    npr_cell_list l = gl_test_expand(
        "model=sphere:shade=gooch.vertex:size=256x256:camera=static:"
        "samples=0,4");
    assert_int_equal(l.count, 2);
    assert_int_equal(l.cells[1].key[NPR_KEY_SAMPLES].i, 4);
    int w = (int)l.cells[0].key[NPR_KEY_SIZE].i;
    int h = (int)l.cells[0].key[NPR_KEY_SIZE].j;
    npr_cell_result r0, r4;
    unsigned char *a = render(r, &l.cells[0], &r0);
    unsigned char *b = render(r, &l.cells[1], &r4);
    long c0 = coverage(a, w, h), c4 = coverage(b, w, h);

    /* Resolving happened: silhouette pixels are blends of shade and
     * white, which a single-sample image never has. Counted here rather
     * than with npr_image_compare, which (OpenImageIO 2.4 sets
     * CompareResults.error whenever a pixel fails) returns -1 for images
     * that differ. */
    long differ = pixels_differing(a, b, w, h, 0.1);
    print_message("sphere 256x256: coverage %ld px (samples=0), %ld px "
                  "(samples=4), %+.3f%%; %ld pixels differ by over 0.1\n",
                  c0, c4, 100.0 * (c4 - c0) / c0, differ);
    assert_true(differ > 0);
    /* A pixel counts as covered when any of its 4 samples is, so MSAA can
     * only add a thin ring (a fraction of a pixel along the ~690-pixel
     * silhouette, about 1% of the disc at most); 2% as asked. */
    assert_true(fabs((double)(c4 - c0)) <= 0.02 * c0);
    free(a);
    free(b);
    npr_cell_list_free(&l);
}

static void missing_model_fails_naming_file_and_next_cell_runs(void **state)
{
    npr_runner *r = *state;
    char dir[64], missing[128], spec[512];
    snprintf(dir, sizeof dir, "/tmp/npr_test_render_XXXXXX");
    assert_non_null(mkdtemp(dir));
    snprintf(missing, sizeof missing, "%s/no-such-model.obj", dir);

    snprintf(spec, sizeof spec, "model=%s:shade=gooch.vertex:size=64x64:"
             "camera=static", missing);
    npr_cell_list l = gl_test_expand(spec);
    npr_cell_result res;
    memset(&res, 0, sizeof res);
    assert_null(npr_cell_open(r, &l.cells[0], &res));
    print_message("%s\n", res.error);
    assert_non_null(strstr(res.error, missing));
    npr_cell_list_free(&l);

    /* The timing loop over a sweep: the missing model's cell fails, the
     * sphere's after it still runs and times its frames. */
    snprintf(spec, sizeof spec, "model=%s,sphere:shade=gooch.vertex:"
             "size=64x64:camera=static:frames=3:warmup=1:repeat=2",
             missing);
    l = gl_test_expand(spec);
    assert_int_equal(l.count, 2);
    npr_cell_result t[2];
    for (int i = 0; i < 2; i++)
        npr_cell_time(r, &l.cells[i], &t[i], NULL, NULL);
    assert_false(t[0].ok);
    assert_non_null(strstr(t[0].error, missing));
    assert_true(t[1].ok);
    assert_string_equal(t[1].error, "");
    assert_int_equal(t[1].frame_count, 6);
    assert_int_equal(t[1].repeats, 2);
    assert_true(t[1].fps > 0.0);
    for (int i = 0; i < 2; i++)
        npr_cell_result_free(&t[i]);
    npr_cell_list_free(&l);

    /* And a plain render afterwards is unaffected. */
    l = gl_test_expand(
        "model=sphere:shade=gooch.vertex:size=64x64:camera=static");
    unsigned char *px = render(r, &l.cells[0], &res);
    assert_true(coverage(px, 64, 64) > 0);
    free(px);
    npr_cell_list_free(&l);
    assert_int_equal(rmdir(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sphere_coverage_matches_projected_disc),
        cmocka_unit_test(bunny_coverage_is_a_share_of_its_bounding_disc),
        cmocka_unit_test(centre_pixel_is_gooch_colour_of_eye_facing_point),
        cmocka_unit_test(egl_surfaceless_and_osmesa_render_the_same_image),
        cmocka_unit_test(msaa_renders_with_the_same_coverage),
        cmocka_unit_test(packed_normal_is_gl_int_2_10_10_10_rev),
        cmocka_unit_test(opt_orders_and_packed_formats_render_as_documented),
        cmocka_unit_test(missing_model_fails_naming_file_and_next_cell_runs),
    };
    return cmocka_run_group_tests(tests, gl_test_group_setup,
                                       gl_test_group_teardown);
}
