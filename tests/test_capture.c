/*
 * The capture pass against cases with known answers, on llvmpipe: a still
 * camera changes nothing; a pattern fixed on the screen over a turning
 * model is all shower door; a pattern fixed on the surface is none of it
 * and flickers no more than the plain tone image does; a pattern redrawn at
 * random every frame sits in between. The reference comparison is exact
 * for a variant compared with itself only up to its supersampling.
 * nan_pixels counts exactly the pixels a shader made NaN, and none for a
 * finite one.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl_test.h"

/* Runs the capture pass of the cell `spec` in this process. */
static void capture(npr_runner *r, const char *spec, npr_cell_result *res)
{
    gl_test_capture(r, spec, res);
    assert_true(res->scored.has_flicker);
    printf("%-60s flicker %.5f static %.5f shower_door %.3f tone %.5f\n",
           spec, res->scored.flicker, res->scored.static_diff, res->scored.shower_door,
           res->scored.flicker_tone);
}

#define TURNING "model=sphere:size=128x128:camera=orbit:speed=3:light=object:" \
                "captures=8"

static void still_camera_changes_nothing(void **state)
{
    npr_cell_result r;
    capture(*state,
            "model=bunny:shade=gooch.vertex:size=128x128:camera=static:"
            "light=object:captures=6",
            &r);
    assert_true(r.scored.flicker == 0.0);
    assert_true(r.scored.static_diff == 0.0);
    assert_true(r.scored.shower_door == 0.0);
    assert_true(r.scored.flicker_tone == 0.0);
}

static void screen_pattern_on_a_turning_model_is_shower_door(void **state)
{
    npr_cell_result r;
    capture(*state, TURNING ":shade=test.screen", &r);
    assert_true(r.scored.shower_door >= 0.9);
}

static void surface_pattern_sticks_and_flickers_like_the_tone(void **state)
{
    npr_cell_result r;
    capture(*state, TURNING ":shade=test.surface", &r);
    assert_true(r.scored.shower_door <= 0.1);
    /* Both are resampling only: the pattern's and the tone's. */
    assert_true(r.scored.flicker <= 2.0 * r.scored.flicker_tone);
    assert_true(r.scored.flicker >= 0.5 * r.scored.flicker_tone);
}

static void random_pattern_is_half_and_half(void **state)
{
    npr_cell_result r;
    capture(*state, TURNING ":shade=test.random", &r);
    assert_true(r.scored.shower_door >= 0.4 && r.scored.shower_door <= 0.6);
}

static void object_light_gooch_sticks_to_the_surface(void **state)
{
    npr_cell_result r;
    capture(*state, TURNING ":shade=gooch.vertex", &r);
    assert_true(r.scored.shower_door <= 0.1);
}

static void gooch_against_its_reference_is_close_but_not_equal(void **state)
{
    npr_cell_result pixel, vertex;
    capture(*state,
            "model=sphere-16:shade=gooch.pixel:size=128x128:captures=3:ref=on",
            &pixel);
    capture(*state,
            "model=sphere-16:shade=gooch.vertex:size=128x128:captures=3:ref=on",
            &vertex);
    assert_true(pixel.scored.has_rmse_ref && vertex.scored.has_rmse_ref);
    /* Against itself supersampled, only edge pixels differ. */
    assert_true(pixel.scored.rmse_ref > 0.0 && pixel.scored.rmse_ref < 0.05);
    assert_true(pixel.scored.psnr_ref > 25.0);
    /* Per-vertex shading on a coarse sphere adds interpolation error. */
    assert_true(vertex.scored.rmse_ref > pixel.scored.rmse_ref);
    printf("rmse_ref: gooch.pixel %.5f gooch.vertex %.5f\n", pixel.scored.rmse_ref,
           vertex.scored.rmse_ref);
}

static void nan_pixels_count_what_the_shader_made_not_a_finite_number(
    void **state)
{
    /* Coverage from gooch.vertex's image: the same mesh and camera
     * rasterise to the same pixels. */
    const char *cell = "model=sphere:size=96x96:camera=static:captures=3";
    char spec[256];
    snprintf(spec, sizeof spec, "%s:shade=gooch.vertex", cell);
    npr_cell_list l = gl_test_expand(spec);
    unsigned char *px = gl_test_render(*state, &l.cells[0], 0);
    long even = 0;
    for (int y = 0; y < 96; y++)
        for (int x = 0; x < 96; x += 2) {
            const unsigned char *p = px + 4 * (96 * y + x);
            even += !(p[0] == 255 && p[1] == 255 && p[2] == 255);
        }
    free(px);
    npr_cell_list_free(&l);
    assert_true(even > 500);

    npr_cell_result r;
    gl_test_capture(*state, spec, &r);
    assert_true(r.scored.has_nan_pixels);
    assert_int_equal(r.scored.nan_pixels, 0);
    snprintf(spec, sizeof spec, "%s:shade=test.nan", cell);
    gl_test_capture(*state, spec, &r);
    assert_true(r.scored.has_nan_pixels);
    assert_int_equal(r.scored.nan_pixels, 3 * even); /* three captures */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(still_camera_changes_nothing),
        cmocka_unit_test(screen_pattern_on_a_turning_model_is_shower_door),
        cmocka_unit_test(surface_pattern_sticks_and_flickers_like_the_tone),
        cmocka_unit_test(random_pattern_is_half_and_half),
        cmocka_unit_test(object_light_gooch_sticks_to_the_surface),
        cmocka_unit_test(gooch_against_its_reference_is_close_but_not_equal),
        cmocka_unit_test(
            nan_pixels_count_what_the_shader_made_not_a_finite_number),
    };
    return cmocka_run_group_tests(tests, gl_test_group_setup,
                                  gl_test_group_teardown);
}
