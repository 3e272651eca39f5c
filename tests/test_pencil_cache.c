/*
 * pencil.bins against test.pencil_2004, the variant as it was before it
 * kept its bins between frames (variants/pencil_bins.c says what changed:
 * the bins re-made only when the light moves in object space, one
 * interleaved vertex buffer, 16-bit indices where they fit, and each cut
 * edge's new vertex shared by its faces where the old code gave each face
 * its own copy).
 *
 * Proves: every frame pencil.bins draws is byte-identical to the old
 * code's, along an orbit and a dolly, at 2, 4 and 8 levels, with the light
 * fixed to the model (light=object: binned once, never again) and to the
 * camera (light=camera: re-binned each frame), frame after frame in one
 * cell and after jumps back and forward along the path, on the bunny and
 * (a second mesh) the torus, and at 16 levels, where the bunny's vertices
 * and the shared cut points number over 65536 (32-bit indices; at 2 to 8
 * levels they fit 16 bits).
 *
 * The reference is the old code itself, kept as a test-only variant,
 * rather than checksums of frames the old build drew: llvmpipe's output
 * may change with Mesa's version, and the two variants drawn by the same
 * driver in the same process differ only by the change under test.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl_test.h"

enum { SIDE = 256 };

/* Frames along the path in this order: a run forward, a jump back to
 * frame 0 (the light of an earlier frame again), a jump forward. */
static const int path_frames[] = {0, 1, 2, 3, 4, 5, 6, 7, 0, 25, 26, 3};
enum { PATH_FRAMES = sizeof path_frames / sizeof path_frames[0] };

/* Draws path_frames with the first cell of spec in one open cell, each
 * read back; returns them one after another (the caller frees). */
static unsigned char *draw_frames(npr_runner *r, const char *spec)
{
    npr_cell_list l = gl_test_expand(spec);
    npr_cell_result res;
    npr_cell_ctx *x = gl_test_open(r, &l.cells[0], &res);
    size_t frame_bytes = (size_t)SIDE * SIDE * 4;
    unsigned char *px = malloc(frame_bytes * PATH_FRAMES);
    assert_non_null(px);
    for (int i = 0; i < PATH_FRAMES; i++) {
        npr_cell_frame(x, path_frames[i]);
        npr_cell_sync(x);
        npr_cell_read_rgba(x, px + frame_bytes * (size_t)i);
    }
    assert_int_equal(gl.GetError(), GL_NO_ERROR);
    npr_cell_close(x);
    npr_cell_list_free(&l);
    return px;
}

static long surface_pixels(const unsigned char *px)
{
    long n = 0;
    for (size_t i = 0; i < (size_t)SIDE * SIDE; i++)
        n += !(px[4 * i] == 255 && px[4 * i + 1] == 255 &&
               px[4 * i + 2] == 255);
    return n;
}

static void check(npr_runner *r, const char *model, const char *camera,
                  const char *light, int levels)
{
    char common[256], a[320], b[320];
    snprintf(common, sizeof common,
             "model=%s:size=%dx%d:camera=%s:speed=3:light=%s:levels=%d",
             model, SIDE, SIDE, camera, light, levels);
    snprintf(a, sizeof a, "%s:shade=test.pencil_2004", common);
    snprintf(b, sizeof b, "%s:shade=pencil.bins", common);
    unsigned char *old = draw_frames(r, a);
    unsigned char *now = draw_frames(r, b);
    size_t frame_bytes = (size_t)SIDE * SIDE * 4;
    for (int i = 0; i < PATH_FRAMES; i++) {
        const unsigned char *po = old + frame_bytes * (size_t)i;
        const unsigned char *pn = now + frame_bytes * (size_t)i;
        long differ = 0;
        for (size_t j = 0; j < frame_bytes; j++)
            differ += po[j] != pn[j];
        if (differ)
            fail_msg("%s camera=%s light=%s levels=%d: frame %d (path "
                     "frame %d) differs in %ld bytes", model, camera, light,
                     levels, i, path_frames[i], differ);
        /* Not a blank frame that any two variants would agree on. */
        assert_true(surface_pixels(pn) > SIDE * SIDE / 20);
    }
    /* The path moves: the frames compared are not one frame repeated. */
    assert_true(memcmp(now, now + frame_bytes * 7, frame_bytes) != 0);
    print_message("%s camera=%s light=%s levels=%d: %d frames "
                  "byte-identical\n", model, camera, light, levels,
                  PATH_FRAMES);
    free(old);
    free(now);
}

static void frames_match_the_old_code_with_the_light_on_the_model(
    void **state)
{
    static const int levels[] = {2, 4, 8};
    for (int i = 0; i < 3; i++) {
        check(*state, "bunny", "orbit", "object", levels[i]);
        check(*state, "bunny", "dolly", "object", levels[i]);
    }
}

static void frames_match_the_old_code_with_the_light_on_the_camera(
    void **state)
{
    static const int levels[] = {2, 4, 8};
    for (int i = 0; i < 3; i++) {
        check(*state, "bunny", "orbit", "camera", levels[i]);
        check(*state, "bunny", "dolly", "camera", levels[i]);
    }
}

static void frames_match_the_old_code_past_16_bit_indices(void **state)
{
    check(*state, "bunny", "orbit", "camera", 16);
    check(*state, "bunny", "dolly", "object", 16);
}

static void frames_match_the_old_code_on_a_second_mesh(void **state)
{
    check(*state, "torus", "orbit", "camera", 4);
    check(*state, "torus", "dolly", "object", 8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(
            frames_match_the_old_code_with_the_light_on_the_model),
        cmocka_unit_test(
            frames_match_the_old_code_with_the_light_on_the_camera),
        cmocka_unit_test(frames_match_the_old_code_past_16_bit_indices),
        cmocka_unit_test(frames_match_the_old_code_on_a_second_mesh),
    };
    return cmocka_run_group_tests(tests, gl_test_group_setup,
                                  gl_test_group_teardown);
}
