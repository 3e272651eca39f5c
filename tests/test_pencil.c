/*
 * The pencil variants on llvmpipe (variants/pencil_*.c).
 *
 * Proves: pencil.bins and pencil.shader put at least 99.5% of the
 * surface's pixels in the same band; every variant runs with every swap=
 * and space= on EGL and on OSMesa and draws strokes on the surface only;
 * swap=random never gives a band the texture it had the frame before,
 * replays the same choices after a jump, and keeps texture 0 under
 * swap=none or with one texture; the anchored fit recovers an exact zoom
 * (an orthographic dolly) and stays the identity for a still camera;
 * strokes=fewer than levels is an error naming both, and so are textures
 * past the memory cap; gpu_bytes counts the textures.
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

#include "gl_test.h"
#include "pencil_common.h"

static int is_background(const unsigned char *p)
{
    return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

static void bins_and_shader_choose_the_same_band(void **state)
{
    static const char *const models[] = {"bunny", "sphere", "torus"};
    static const int levels[] = {2, 4, 8};
    for (int m = 0; m < 3; m++)
        for (int li = 0; li < 3; li++) {
            char a[256], b[256];
            const char *common = "size=384x384:camera=orbit:show=level:"
                                 "swap=none:textures=1";
            snprintf(a, sizeof a, "model=%s:shade=pencil.bins:levels=%d:%s",
                     models[m], levels[li], common);
            snprintf(b, sizeof b, "model=%s:shade=pencil.shader:levels=%d:%s",
                     models[m], levels[li], common);
            npr_cell_list la = gl_test_expand(a), lb = gl_test_expand(b);
            unsigned char *pa = gl_test_render(*state, &la.cells[0], 40);
            unsigned char *pb = gl_test_render(*state, &lb.cells[0], 40);
            long covered = 0, same = 0, only_one = 0;
            for (size_t i = 0; i < 384u * 384u; i++) {
                int ba = !is_background(pa + 4 * i),
                    bb = !is_background(pb + 4 * i);
                if (ba && bb) {
                    covered++;
                    same += pa[4 * i] == pb[4 * i];
                } else if (ba || bb) {
                    only_one++;
                }
            }
            double agree = (double)same / (double)covered;
            print_message("%s levels=%d: %ld pixels, %.4f%% in the same "
                          "band, %ld covered by one only\n", models[m],
                          levels[li], covered, 100.0 * agree, only_one);
            assert_true(covered > 5000);
            assert_true(agree >= 0.995);
            /* The cut faces cover what the whole faces did. */
            assert_true(only_one <= covered / 1000);
            free(pa);
            free(pb);
            npr_cell_list_free(&la);
            npr_cell_list_free(&lb);
        }
}

static void every_variant_swap_and_space_runs_on_both_backends(void **state)
{
    static const char *const variants[] = {"pencil.bins", "pencil.shader",
                                           "pencil.tam"};
    static const char *const spaces[] = {"screen", "object", "anchored"};
    static const char *const swaps[] = {"none", "random"};
    static const char *const backends[] = {"egl", "osmesa"};
    for (int b = 0; b < 2; b++)
        for (int v = 0; v < 3; v++)
            for (int sp = 0; sp < 3; sp++)
                for (int sw = 0; sw < 2; sw++) {
                    char spec[256];
                    snprintf(spec, sizeof spec,
                             "model=sphere:shade=%s:space=%s:swap=%s:"
                             "backend=%s:size=128x128:texsize=64:"
                             "strokes=16",
                             variants[v], spaces[sp], swaps[sw], backends[b]);
                    npr_cell_list l = gl_test_expand(spec);
                    unsigned char *px = gl_test_render(*state, &l.cells[0], 3);
                    /* Ink on the surface, paper around it: some pixel
                     * darker than the lightest band's paper, and the
                     * corners untouched. */
                    int dark = 0;
                    for (size_t i = 0; i < 128u * 128u; i++)
                        dark += px[4 * i] < 128;
                    assert_true(dark > 20);
                    assert_true(is_background(px));
                    assert_true(is_background(px + 4 * (128 * 128 - 1)));
                    free(px);
                    npr_cell_list_free(&l);
                }
}

/* Opens the first cell of spec; its pencil state is *p. */
static npr_cell_ctx *open_pencil(npr_runner *r, const char *spec,
                                 npr_cell_list *l, npr_pencil **p)
{
    *l = gl_test_expand(spec);
    npr_cell_result res;
    npr_cell_ctx *x = gl_test_open(r, &l->cells[0], &res);
    /* pencil.shader's state is the npr_pencil itself. */
    *p = npr_cell_state(x, NPR_KIND_SHADE);
    return x;
}

static void random_swap_changes_every_band_every_frame_and_replays(
    void **state)
{
    npr_cell_list l;
    npr_pencil *p;
    npr_cell_ctx *x = open_pencil(*state, "model=sphere:shade=pencil.shader:"
                                  "textures=5:swap=random:levels=8:"
                                  "size=64x64:texsize=32:strokes=16",
                                  &l, &p);
    int seen[200][8];
    int used[8][5] = {{0}};
    for (int f = 0; f < 200; f++) {
        npr_cell_frame(x, f);
        for (int k = 0; k < 8; k++) {
            seen[f][k] = p->choice[k];
            assert_true(p->choice[k] >= 0 && p->choice[k] < 5);
            used[k][p->choice[k]]++;
            if (f > 0)
                assert_int_not_equal(seen[f][k], seen[f - 1][k]);
        }
    }
    /* Every texture serves every band, about evenly (200 frames / 5). */
    for (int k = 0; k < 8; k++)
        for (int j = 0; j < 5; j++)
            assert_true(used[k][j] > 20 && used[k][j] < 60);
    /* Back to frame 0, then a jump forward: the same choices. */
    static const int replay[] = {0, 1, 2, 150, 151, 37, 199};
    for (int i = 0; i < 7; i++) {
        npr_cell_frame(x, replay[i]);
        assert_memory_equal(p->choice, seen[replay[i]], 8 * sizeof(int));
    }
    npr_cell_close(x);
    npr_cell_list_free(&l);

    static const char *const fixed[] = {"textures=5:swap=none",
                                        "textures=1:swap=random"};
    for (int i = 0; i < 2; i++) {
        char spec[256];
        snprintf(spec, sizeof spec, "model=sphere:shade=pencil.shader:%s:"
                 "size=64x64:texsize=32:strokes=16", fixed[i]);
        x = open_pencil(*state, spec, &l, &p);
        for (int f = 0; f < 10; f++) {
            npr_cell_frame(x, f);
            for (int k = 0; k < p->levels; k++)
                assert_int_equal(p->choice[k], 0);
        }
        npr_cell_close(x);
        npr_cell_list_free(&l);
    }
}

static void anchored_fit_recovers_an_orthographic_zoom(void **state)
{
    npr_cell_list l;
    npr_pencil *p;
    /* Orthographic dolly: the view height follows the distance, so the
     * image zooms about its centre by d(f-1)/d(f) a frame, exactly a
     * similarity. */
    npr_cell_ctx *x = open_pencil(*state, "model=sphere:shade=pencil.shader:"
                                  "space=anchored:camera=dolly:"
                                  "projection=ortho:speed=3:size=200x100:"
                                  "texsize=32:strokes=16",
                                  &l, &p);
    for (int f = 0; f <= 20; f++)
        npr_cell_frame(x, f);
    npr_view v0, v20;
    npr_camera dolly = npr_camera_on(NPR_CAMERA_DOLLY, 3.0);
    npr_camera_eval(&dolly, 0, 2.0, 1, &v0);
    npr_camera_eval(&dolly, 20, 2.0, 1, &v20);
    double zoom = (double)v0.distance / v20.distance;
    print_message("zoom %.6f, fitted %.6f %+.6fi, b = %.4f %+.4fi\n", zoom,
                  p->anchor_a[0], p->anchor_a[1], p->anchor_b[0],
                  p->anchor_b[1]);
    assert_true(fabs(p->anchor_a[0] - zoom) < 1e-4 * zoom);
    assert_true(fabs(p->anchor_a[1]) < 1e-4);
    /* about the image's centre (100, 50): centre = a centre + b */
    assert_true(fabs(p->anchor_b[0] - 100.0 * (1.0 - zoom)) < 1e-2);
    assert_true(fabs(p->anchor_b[1] - 50.0 * (1.0 - zoom)) < 1e-2);
    npr_cell_close(x);
    npr_cell_list_free(&l);

    x = open_pencil(*state, "model=bunny:shade=pencil.shader:space=anchored:"
                    "camera=static:size=128x128:texsize=32:strokes=16", &l, &p);
    for (int f = 0; f < 30; f++)
        npr_cell_frame(x, f);
    assert_true(fabs(p->anchor_a[0] - 1.0) < 1e-6);
    assert_true(fabs(p->anchor_a[1]) < 1e-6);
    assert_true(fabs(p->anchor_b[0]) < 1e-4 && fabs(p->anchor_b[1]) < 1e-4);
    npr_cell_close(x);
    npr_cell_list_free(&l);
}

/* The cell of spec fails to open with a message holding a and b. */
static void assert_setup_error(npr_runner *r, const char *spec,
                               const char *a, const char *b)
{
    npr_cell_list l = gl_test_expand(spec);
    npr_cell_result res;
    memset(&res, 0, sizeof res);
    npr_cell_ctx *x = npr_cell_open(r, &l.cells[0], &res);
    assert_null(x);
    if (!strstr(res.error, a) || !strstr(res.error, b))
        fail_msg("%s: the error names not both %s and %s: %s", spec, a, b,
                 res.error);
    npr_cell_list_free(&l);
}

static void fewer_strokes_than_levels_is_an_error_naming_both(void **state)
{
    assert_setup_error(*state, "model=sphere:shade=pencil.shader:levels=8:"
                       "strokes=4:size=64x64", "strokes=4", "levels=8");
}

static void textures_beyond_the_cap_are_an_error_naming_the_sizes(
    void **state)
{
    /* 16 x 16 layers of 4096^2 with mip levels: 5.3 GiB */
    assert_setup_error(*state, "model=sphere:shade=pencil.tam:levels=16:"
                       "textures=16:texsize=4096:size=64x64",
                       "texsize=4096", "5.3 GiB");
}

static void gpu_bytes_count_every_texture(void **state)
{
    npr_cell_list l;
    npr_pencil *p;
    npr_cell_ctx *x = open_pencil(*state, "model=sphere:shade=pencil.shader:"
                                  "levels=4:textures=5:texsize=64:"
                                  "size=64x64",
                                  &l, &p);
    assert_int_equal(npr_pencil_gpu_bytes(p), 4u * 5u * 64u * 64u);
    npr_cell_close(x);
    npr_cell_list_free(&l);
    /* Filtered spaces add the mip chain: 64, 32, ..., 1. */
    x = open_pencil(*state, "model=sphere:shade=pencil.shader:levels=4:"
                    "textures=1:texsize=64:space=object:size=64x64",
                    &l, &p);
    size_t chain = 0;
    for (int s = 64; s >= 1; s /= 2)
        chain += (size_t)s * (size_t)s;
    assert_int_equal(npr_pencil_gpu_bytes(p), 4u * chain);
    npr_cell_close(x);
    npr_cell_list_free(&l);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bins_and_shader_choose_the_same_band),
        cmocka_unit_test(every_variant_swap_and_space_runs_on_both_backends),
        cmocka_unit_test(
            random_swap_changes_every_band_every_frame_and_replays),
        cmocka_unit_test(anchored_fit_recovers_an_orthographic_zoom),
        cmocka_unit_test(fewer_strokes_than_levels_is_an_error_naming_both),
        cmocka_unit_test(
            textures_beyond_the_cap_are_an_error_naming_the_sizes),
        cmocka_unit_test(gpu_bytes_count_every_texture),
    };
    return cmocka_run_group_tests(tests, gl_test_group_setup,
                                  gl_test_group_teardown);
}
