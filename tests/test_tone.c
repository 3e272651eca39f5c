/*
 * Cool-to-warm and cartoon shading (issue 5), on the CPU and on llvmpipe.
 *
 * Proves: the band rule puts a tone exactly on a threshold in the upper
 * band, 0 in the first and 1 in the last, and clamps n.l; formula=gooch98
 * gives the paper's k_cool and k_warm; colour lists parse, keep their
 * count and reject a count other than levels=; the tone suite parses and
 * builds no adjacency; levels=1 is one flat colour; levels=256 with the
 * gooch ramp matches gooch.pixel within 1/255 per channel; the light along
 * and perpendicular to a cube face gives the expected band at the face's
 * centre pixel; a mesh with degenerate faces renders no black pixel, and
 * zero vertex normals shade as n.l = 0; and
 * cel.pixel's band boundaries on the sphere lie within one pixel of the
 * analytic iso-lines of n.l (cel.texture's wander further on a coarse
 * sphere).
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

#include "cel.h"
#include "cel_common.h"
#include "gl.h"
#include "gooch.h"
#include "gooch_common.h"
#include "mesh.h"
#include "mesh_gl.h"
#include "model.h"
#include "runner.h"
#include "spec.h"

#include "gl_test.h"



/* `levels` distinct, non-black colours joined by '+': band k is
 * (20 + 29k, 230 - 29k, 128). */
static void distinct_colors(int levels, char *buf, size_t n)
{
    size_t used = 0;
    for (int k = 0; k < levels; k++)
        used += (size_t)snprintf(buf + used, n - used, "%s#%02x%02x80",
                                 k ? "+" : "", 20 + 29 * k, 230 - 29 * k);
}

/* The band of an RGBA pixel painted with distinct_colors, or -1. */
static int band_of(const unsigned char *p, int levels)
{
    for (int k = 0; k < levels; k++)
        if (p[0] == 20 + 29 * k && p[1] == 230 - 29 * k && p[2] == 128)
            return k;
    return -1;
}

static int is_background(const unsigned char *p)
{
    return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

/* ---- the band rule, on the CPU ---- */

static void tone_on_a_threshold_is_in_the_upper_band(void **state)
{
    for (int levels = 1; levels <= NPR_CEL_MAX_LEVELS; levels++)
        for (int k = 0; k < levels; k++) {
            double t = (double)k / levels;
            assert_int_equal(npr_cel_level_of_tone(t, levels), k);
            if (k > 0) /* just below the threshold: the band under it */
                assert_int_equal(
                    npr_cel_level_of_tone(nextafter(t, 0.0), levels), k - 1);
        }
}

static void tone_ends_and_out_of_range_n_dot_l_clamp(void **state)
{
    static const int ls[] = {1, 2, 3, 4, 7, 8, 255, 256};
    for (size_t i = 0; i < sizeof ls / sizeof ls[0]; i++) {
        int L = ls[i];
        assert_int_equal(npr_cel_level_of_tone(0.0, L), 0);
        assert_int_equal(npr_cel_level_of_tone(1.0, L), L - 1);
        assert_int_equal(npr_cel_level(-1.0, L), 0);
        assert_int_equal(npr_cel_level(-7.5, L), 0);
        assert_int_equal(npr_cel_level(1.0, L), L - 1);   /* along n */
        assert_int_equal(npr_cel_level(1.0001, L), L - 1);
        assert_int_equal(npr_cel_level(1e300, L), L - 1);
        /* Perpendicular: t = 1/2 exactly, the threshold L/2 for even L. */
        assert_int_equal(npr_cel_level(0.0, L), L / 2);
        assert_int_equal(npr_cel_level(NAN, L), L / 2);
    }
}

/* ---- parameters ---- */

static void gooch98_gives_the_papers_cool_and_warm(void **state)
{
    npr_cell_list l =
        gl_test_expand("model=sphere:shade=gooch.pixel:formula=gooch98:"
                       "kd=#ff8000:b=0.5:y=0.3:alpha=0.25:beta=0.5");
    const npr_cell *c = &l.cells[0];
    float cool[3], warm[3];
    npr_gooch_params_colors(c->variant[NPR_KIND_SHADE],
                            c->params[NPR_KIND_SHADE], cool, warm);
    const double kd[3] = {1.0, 128.0 / 255.0, 0.0};
    const double want_cool[3] = {0.25 * kd[0], 0.25 * kd[1], 0.5};
    const double want_warm[3] = {0.3 + 0.5 * kd[0], 0.3 + 0.5 * kd[1], 0.0};
    for (int k = 0; k < 3; k++) {
        assert_float_equal(cool[k], want_cool[k], 1e-6);
        assert_float_equal(warm[k], want_warm[k], 1e-6);
    }
    npr_cell_list_free(&l);

    /* Paper defaults, white kd: (0.2, 0.2, 0.6) to (1.0, 1.0, 0.6). */
    l = gl_test_expand("model=sphere:shade=gooch.vertex:formula=gooch98");
    npr_gooch_params_colors(l.cells[0].variant[NPR_KIND_SHADE],
                            l.cells[0].params[NPR_KIND_SHADE], cool, warm);
    assert_float_equal(cool[0], 0.2, 1e-6);
    assert_float_equal(cool[2], 0.6, 1e-6);
    assert_float_equal(warm[1], 1.0, 1e-6);
    assert_float_equal(warm[2], 0.6, 1e-6);
    npr_cell_list_free(&l);

    /* formula=simple is cool= and warm= as given. */
    l = gl_test_expand(
        "model=sphere:shade=gooch.vertex:cool=#000000:warm=#ffffff");
    npr_gooch_params_colors(l.cells[0].variant[NPR_KIND_SHADE],
                            l.cells[0].params[NPR_KIND_SHADE], cool, warm);
    assert_true(cool[0] == 0.0f && warm[0] == 1.0f);
    npr_cell_list_free(&l);
}

static void color_lists_parse_with_plus_and_keep_their_count(void **state)
{
    static const npr_param_def d = {"colors", NPR_PARAM_COLOR_LIST, "none",
                                    0, 0, NULL, ""};
    npr_value v;
    char err[512];
    float rgb[4][3];
    assert_int_equal(npr_param_parse(&d, "#FF0000+#00ff80+#0000Ff", &v, err,
                                     sizeof err), 0);
    assert_int_equal(v.i, 3);
    assert_string_equal(v.text, "#ff0000+#00ff80+#0000ff");
    assert_int_equal(npr_param_color_list(&v, rgb, 4), 3);
    assert_true(rgb[0][0] == 1.0f && rgb[0][1] == 0.0f);
    assert_float_equal(rgb[1][2], 128.0 / 255.0, 1e-7);
    assert_true(rgb[2][2] == 1.0f);
    assert_int_equal(npr_param_color_list(&v, rgb, 2), 2);

    assert_int_equal(npr_param_parse(&d, "none", &v, err, sizeof err), 0);
    assert_int_equal(v.i, 0);
    assert_int_equal(npr_param_color_list(&v, rgb, 4), 0);

    static const char *const bad[] = {"", "#ff0000+", "+#ff0000",
                                      "#ff000+#00ff00", "#ff0000 #00ff00",
                                      "#gg0000", "red"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(npr_param_parse(&d, bad[i], &v, err, sizeof err), -1);
        assert_non_null(strstr(err, "colors"));
    }
    /* 32 colours fill the value's text; 33 do not fit. */
    char list[400];
    distinct_colors(8, list, sizeof list);
    char many[400];
    snprintf(many, sizeof many, "%s+%s+%s+%s", list, list, list, list);
    assert_int_equal(npr_param_parse(&d, many, &v, err, sizeof err), 0);
    assert_int_equal(v.i, NPR_COLOR_LIST_MAX);
    strcat(many, "+#123456");
    assert_int_equal(npr_param_parse(&d, many, &v, err, sizeof err), -1);
}

static void a_color_count_other_than_levels_is_an_error_naming_both(
    void **state)
{
    npr_cell_list l = gl_test_expand("model=sphere:shade=cel.pixel:levels=4:"
                             "colors=#ff0000+#00ff00+#0000ff");
    float palette[NPR_CEL_MAX_LEVELS][3];
    char err[512] = "";
    assert_int_equal(npr_cel_params_palette(l.cells[0].variant[NPR_KIND_SHADE],
                                            l.cells[0].params[NPR_KIND_SHADE],
                                            palette, err, sizeof err), -1);
    print_message("%s\n", err);
    assert_non_null(strstr(err, "colors= lists 3 colours"));
    assert_non_null(strstr(err, "levels=4"));
    npr_cell_list_free(&l);
}

static void tone_suite_parses_and_builds_no_adjacency(void **state)
{
    npr_cell_list l = {0};
    char err[1024] = "";
    if (npr_suite_load(NPR_SOURCE_DIR "/harness/suites/tone.suite", NULL, &l,
                       err, sizeof err) != 0)
        fail_msg("%s", err);
    int seen[4] = {0};
    static const char *const names[] = {"gooch.vertex", "gooch.pixel",
                                        "cel.texture", "cel.pixel"};
    for (size_t i = 0; i < l.count; i++) {
        const npr_variant *v = l.cells[i].variant[NPR_KIND_SHADE];
        assert_non_null(v);
        assert_null(l.cells[i].variant[NPR_KIND_LINES]);
        assert_int_equal(v->needs & (NPR_NEED_ADJACENCY | NPR_NEED_CREASES),
                         0);
        assert_int_equal(l.cells[i].key[NPR_KEY_REF].i, 1);
        for (int k = 0; k < 4; k++)
            seen[k] += strcmp(v->name, names[k]) == 0;
    }
    print_message("tone.suite: %zu cells (gooch.vertex %d, gooch.pixel %d, "
                  "cel.texture %d, cel.pixel %d)\n", l.count, seen[0],
                  seen[1], seen[2], seen[3]);
    for (int k = 0; k < 4; k++)
        assert_true(seen[k] > 0);
    npr_cell_list_free(&l);
}

/* ---- on llvmpipe ---- */

static void one_level_is_one_flat_colour(void **state)
{
    static const char *const specs[] = {
        "model=bunny:shade=cel.texture:levels=1:size=256x256:camera=static",
        "model=bunny:shade=cel.pixel:levels=1:size=256x256:camera=static",
    };
    for (int s = 0; s < 2; s++) {
        npr_cell_list l = gl_test_expand(specs[s]);
        unsigned char *px = gl_test_render(*state, &l.cells[0], 0);
        long covered = 0, off = 0;
        const unsigned char *first = NULL;
        for (long i = 0; i < 256L * 256; i++) {
            const unsigned char *p = px + 4 * i;
            if (is_background(p))
                continue;
            covered++;
            if (!first)
                first = p;
            off += memcmp(p, first, 3) != 0;
        }
        print_message("%s: %ld px covered, %ld differ from #%02x%02x%02x\n",
                      specs[s], covered, off, first[0], first[1], first[2]);
        assert_true(covered > 10000);
        assert_int_equal(off, 0);
        /* mix(shadow, base, 1/2) of #4e2b11 and #e07a30, rounded. */
        assert_int_equal(first[0], (int)((0x4e + 0xe0) / 2.0 + 0.5));
        assert_int_equal(first[1], (int)((0x2b + 0x7a) / 2.0 + 0.5));
        free(px);
        npr_cell_list_free(&l);
    }
}

/* Band k of 256 is mix(cool, warm, (k + 0.5) / 256), at most half a band
 * (|warm - cool| / 512 < 0.5/255) from the smooth mix(cool, warm, t) that
 * gooch.pixel computes; its texel is rounded to 8 bits (another half
 * step), so the two real values differ by under one step and their 8-bit
 * framebuffer values by at most one: |cel - gooch| <= 1/255. */
static void levels_256_match_smooth_gooch_within_one_step(void **state)
{
    static const char *const models[] = {"bunny", "sphere-16"};
    for (int m = 0; m < 2; m++) {
        char a[256], b[256];
        snprintf(a, sizeof a, "model=%s:shade=gooch.pixel:size=256x256:"
                 "camera=static:cool=#3045b5:warm=#f2c84b", models[m]);
        snprintf(b, sizeof b, "model=%s:shade=cel.pixel:levels=256:"
                 "size=256x256:camera=static:shadow=#3045b5:base=#f2c84b",
                 models[m]);
        npr_cell_list la = gl_test_expand(a), lb = gl_test_expand(b);
        unsigned char *pa = gl_test_render(*state, &la.cells[0], 0);
        unsigned char *pb = gl_test_render(*state, &lb.cells[0], 0);
        int worst = 0;
        long at_one = 0, covered = 0;
        for (long i = 0; i < 256L * 256; i++) {
            covered += !is_background(pa + 4 * i);
            int px_worst = 0;
            for (int k = 0; k < 3; k++) {
                int d = abs(pa[4 * i + k] - pb[4 * i + k]);
                px_worst = d > px_worst ? d : px_worst;
            }
            worst = px_worst > worst ? px_worst : worst;
            at_one += px_worst == 1;
        }
        print_message("%s: levels=256 vs gooch.pixel: max %d/255, %ld of %ld "
                      "covered px off by 1/255\n", models[m], worst, at_one,
                      covered);
        assert_true(covered > 10000);
        assert_true(worst <= 1);
        free(pa);
        free(pb);
        npr_cell_list_free(&la);
        npr_cell_list_free(&lb);
    }
}

/* The cube's +z face, seen from the static camera (azimuth 30, elevation
 * 10 degrees), lit exactly along its normal (0,0,1) and exactly across it
 * (1,0,0) (npr_cel_level(1) and npr_cel_level(0) are checked on the CPU
 * above). The welded cube shares its 8 corners, so what reaches the face's
 * centre is not the face normal but the vertex normals interpolated along
 * the face's diagonal (the edge its two triangles share, through the
 * centre): the mean m of the two corners' area-weighted normals, computed
 * here from the mesh itself. cel.pixel's band is that of
 * normalize(m).l, cel.texture's that of m.l (the mean of the corners'
 * n.l, since the tone is linear). The expectations are checked to lie off
 * every threshold by more than the half pixel between the pixel centre and
 * the face's centre can move them. */
static void cube_face_centre_normal(double mean[3])
{
    npr_mesh m = {0};
    char err[512];
    if (npr_model_load("cube", &m, err, sizeof err) != 0 ||
        npr_mesh_vertex_normals(&m) != 0)
        fail_msg("cube: %s", err);
    uint32_t tri[2][3];
    int n = 0;
    float *fn = malloc(sizeof(float) * 3 * m.face_count);
    assert_non_null(fn);
    npr_mesh_face_normals(&m, fn);
    for (uint32_t f = 0; f < m.face_count && n < 2; f++)
        if (fn[3 * f + 2] > 0.999f)
            memcpy(tri[n++], &m.indices[3 * f], sizeof tri[0]);
    free(fn);
    assert_int_equal(n, 2);
    int shared = 0;
    mean[0] = mean[1] = mean[2] = 0.0;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            if (tri[0][a] == tri[1][b]) {
                for (int k = 0; k < 3; k++)
                    mean[k] += 0.5 * m.normals[3 * tri[0][a] + k];
                shared++;
            }
    assert_int_equal(shared, 2);
    npr_mesh_free(&m);
}

/* Distance of tone t from the nearest band threshold k/L, 0 < k < L (0
 * and 1 are ends, not thresholds). */
static double threshold_margin(double t, int L)
{
    double k = floor(t * L + 0.5);
    k = k < 1 ? 1 : k > L - 1 ? L - 1 : k;
    return L > 1 ? fabs(t - k / L) : 1.0;
}

static void light_along_and_across_a_cube_face_gives_the_expected_band(
    void **state)
{
    static const int ls[] = {3, 5};
    static const char *const shades[] = {"cel.pixel", "cel.texture"};
    const float lights[2][3] = {{0, 0, 1}, {1, 0, 0}};
    const double r3 = 1.0 / sqrt(3.0); /* the face's half-width */
    double m[3];
    cube_face_centre_normal(m);
    double len = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    for (int s = 0; s < 2; s++)
        for (size_t li = 0; li < 2; li++) {
            int L = ls[li];
            char colors[400], spec[600];
            distinct_colors(L, colors, sizeof colors);
            snprintf(spec, sizeof spec, "model=cube:shade=%s:levels=%d:"
                     "colors=%s:size=128x128:camera=static", shades[s], L,
                     colors);
            npr_cell_list l = gl_test_expand(spec);
            const npr_cell *c = &l.cells[0];
            const npr_variant *v = c->variant[NPR_KIND_SHADE];
            npr_cell_result res;
            npr_cell_ctx *x = gl_test_open(*state, c, &res);
            npr_frame f;
            npr_cell_frame_info(x, 0, &f);
            /* The face's centre (0, 0, 1/sqrt 3) in pixels. */
            vec4 p = {0.0f, 0.0f, (float)r3, 1.0f}, q;
            glm_mat4_mulv(f.mvp, p, q);
            int px = (int)floor((q[0] / q[3] * 0.5 + 0.5) * 128);
            int py = (int)floor((q[1] / q[3] * 0.5 + 0.5) * 128);
            npr_scene scene = {.variant = v,
                               .gpu = npr_cell_gpu_mesh(x),
                               .params = c->params[NPR_KIND_SHADE],
                               .width = 128, .height = 128};
            void *vs;
            char err[512];
            if (v->setup(&scene, &vs, err, sizeof err) != 0)
                fail_msg("%s", err);
            for (int li2 = 0; li2 < 2; li2++) {
                unsigned char rgba[128 * 128 * 4];
                npr_cell_frame(x, 0);
                gl.Clear(GL_DEPTH_BUFFER_BIT);
                npr_cell_apply_state(x);
                glm_vec3_copy((float *)lights[li2], f.light);
                v->draw(vs, &f);
                npr_cell_sync(x);
                npr_cell_read_rgba(x, rgba);
                int got = band_of(rgba + 4 * (py * 128 + px), L);
                const float *lv = lights[li2];
                double n_dot_l = m[0] * lv[0] + m[1] * lv[1] + m[2] * lv[2];
                if (s == 0)
                    n_dot_l /= len;
                int want = npr_cel_level(n_dot_l, L);
                assert_true(threshold_margin(0.5 * (1.0 + n_dot_l), L) > 0.02);
                print_message("%s levels=%d light (%g,%g,%g): centre pixel "
                              "(%d,%d) band %d, expected %d (n.l %.4f, "
                              "%.3f from a threshold)\n", shades[s], L,
                              lv[0], lv[1], lv[2], px, py, got, want, n_dot_l,
                              threshold_margin(0.5 * (1.0 + n_dot_l), L));
                assert_int_equal(got, want);
            }
            v->teardown(vs);
            npr_cell_close(x);
            npr_cell_list_free(&l);
        }
}

static void degenerate_faces_render_no_black_pixel(void **state)
{
    static const char *const specs[] = {
        "model=slivers:shade=cel.pixel:size=256x256:camera=orbit:speed=45",
        "model=slivers:shade=cel.texture:size=256x256:camera=orbit:speed=45",
        "model=slivers:shade=cel.pixel:levels=256:size=256x256:"
        "camera=orbit:speed=45",
    };
    for (int s = 0; s < 3; s++) {
        npr_cell_list l = gl_test_expand(specs[s]);
        for (int frame = 0; frame < 8; frame += 2) {
            unsigned char *px = gl_test_render(*state, &l.cells[0], frame);
            long covered = 0, black = 0;
            for (long i = 0; i < 256L * 256; i++) {
                const unsigned char *p = px + 4 * i;
                covered += !is_background(p);
                black += p[0] == 0 && p[1] == 0 && p[2] == 0;
            }
            assert_true(covered > 5000);
            assert_int_equal(black, 0);
            free(px);
        }
        print_message("%s: 4 frames, no black pixel\n", specs[s]);
        npr_cell_list_free(&l);
    }
}

/* The harness never hands a variant a zero vertex normal (a vertex on
 * degenerate faces only gets its direction from the origin), so this
 * builds one: two triangles whose every vertex normal is (0,0,0), uploaded
 * by hand and drawn by each cel variant. The band rule counts a zero
 * normal as n.l = 0 in both (cel.pixel: length 0 is tested before the
 * divide; cel.texture: dot(0, l) = 0), so every covered pixel is band
 * npr_cel_level(0, L), never NaN, black or background. */
static void zero_vertex_normals_shade_as_perpendicular(void **state)
{
    static const char *const shades[] = {"cel.pixel", "cel.texture"};
    float pos[] = {-0.5f, -0.5f, 0.0f, 0.5f, -0.5f, 0.0f,
                   0.5f,  0.5f,  0.0f, -0.5f, 0.5f, 0.0f};
    float nrm[12] = {0};
    uint32_t idx[] = {0, 1, 2, 0, 2, 3};
    npr_mesh m = {.positions = pos, .normals = nrm, .indices = idx,
                  .vertex_count = 4, .face_count = 2};
    for (int s = 0; s < 2; s++) {
        enum { L = 3, W = 128 };
        char colors[400], spec[600];
        distinct_colors(L, colors, sizeof colors);
        snprintf(spec, sizeof spec, "model=sphere-16:shade=%s:levels=%d:"
                 "colors=%s:size=%dx%d:camera=static", shades[s], L, colors,
                 W, W);
        npr_cell_list l = gl_test_expand(spec);
        const npr_cell *c = &l.cells[0];
        const npr_variant *v = c->variant[NPR_KIND_SHADE];
        npr_cell_result res;
        npr_cell_ctx *x = gl_test_open(*state, c, &res);
        npr_gpu_mesh g;
        assert_int_equal(npr_gpu_mesh_create(&g, &m, 1, NPR_GPU_FLOAT), 0);
        npr_scene scene = {.variant = v, .gpu = &g,
                           .params = c->params[NPR_KIND_SHADE],
                           .width = W, .height = W};
        void *vs;
        char err[512];
        if (v->setup(&scene, &vs, err, sizeof err) != 0)
            fail_msg("%s", err);
        npr_frame f;
        npr_cell_frame_info(x, 0, &f);
        npr_cell_frame(x, 0); /* binds and clears the target */
        gl.ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        npr_cell_apply_state(x);
        gl.Disable(GL_CULL_FACE);
        v->draw(vs, &f);
        npr_cell_sync(x);
        static unsigned char rgba[W * W * 4];
        npr_cell_read_rgba(x, rgba);
        v->teardown(vs);
        npr_gpu_mesh_destroy(&g);
        npr_cell_close(x);
        long covered = 0, other = 0;
        int want = npr_cel_level(0.0, L);
        for (long i = 0; i < (long)W * W; i++) {
            if (is_background(rgba + 4 * i))
                continue;
            covered++;
            other += band_of(rgba + 4 * i, L) != want;
        }
        print_message("%s, zero vertex normals: %ld px covered, %ld not band "
                      "%d\n", shades[s], covered, other, want);
        assert_true(covered > 1000);
        assert_int_equal(other, 0);
        npr_cell_list_free(&l);
    }
}

/* Renders the sphere at the static camera with light=camera and counts
 * the pixels whose band differs from the analytic band of the true sphere
 * under that pixel's centre, and of those the ones with no analytic band
 * change within their 8-neighbourhood. */
static void sphere_band_errors(npr_runner *r, const char *model,
                               const char *shade, int L, long *wrong,
                               long *far, int *worst)
{
    enum { W = 256 };
    char colors[400], spec[600];
    distinct_colors(L, colors, sizeof colors);
    /* The light of the figures in docs/tone.md: mostly
     * towards the viewer, where the bands lie across the sphere's face
     * (the default light since lies well to the side). */
    snprintf(spec, sizeof spec, "model=%s:shade=%s:levels=%d:colors=%s:"
             "size=%dx%d:camera=static:light=camera:"
             "light_azimuth=-16.699244:light_elevation=25.590373", model,
             shade, L, colors, W, W);
    npr_cell_list l = gl_test_expand(spec);
    const npr_cell *c = &l.cells[0];
    npr_cell_result res;
    npr_cell_ctx *x = gl_test_open(r, c, &res);
    npr_frame f;
    npr_cell_frame_info(x, 0, &f);
    unsigned char *px = malloc(W * W * 4);
    int *ana = malloc(sizeof(int) * W * W);
    assert_true(px && ana);
    npr_cell_frame(x, 0);
    npr_cell_sync(x);
    npr_cell_read_rgba(x, px);
    npr_cell_close(x);

    mat4 inv;
    glm_mat4_inv(f.mvp, inv);
    for (int y = 0; y < W; y++)
        for (int xx = 0; xx < W; xx++) {
            double ndc[2] = {(xx + 0.5) / W * 2.0 - 1.0,
                             (y + 0.5) / W * 2.0 - 1.0};
            double e[2][3];
            for (int z = 0; z < 2; z++) {
                vec4 a = {(float)ndc[0], (float)ndc[1], z ? 1.0f : -1.0f,
                          1.0f}, b;
                glm_mat4_mulv(inv, a, b);
                for (int k = 0; k < 3; k++)
                    e[z][k] = b[k] / b[3];
            }
            double d[3], o[3];
            for (int k = 0; k < 3; k++) {
                o[k] = e[0][k];
                d[k] = e[1][k] - e[0][k];
            }
            /* |o + s d| = 1, nearest root. */
            double A = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            double B = 2 * (o[0] * d[0] + o[1] * d[1] + o[2] * d[2]);
            double C = o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - 1.0;
            double disc = B * B - 4 * A * C;
            if (disc < 0) {
                ana[y * W + xx] = -1;
                continue;
            }
            double sr = (-B - sqrt(disc)) / (2 * A), ndl = 0;
            for (int k = 0; k < 3; k++)
                ndl += (o[k] + sr * d[k]) * f.light[k];
            ana[y * W + xx] = npr_cel_level(ndl, L);
        }
    *wrong = *far = 0;
    *worst = 0;
    for (int y = 1; y < W - 1; y++)
        for (int xx = 1; xx < W - 1; xx++) {
            int a = ana[y * W + xx];
            const unsigned char *p = px + 4 * (y * W + xx);
            int edge = 0; /* within a pixel of either silhouette */
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++)
                    edge |= ana[(y + dy) * W + xx + dx] < 0 ||
                            is_background(px + 4 * ((y + dy) * W + xx + dx));
            if (edge)
                continue;
            int got = band_of(p, L);
            assert_true(got >= 0);
            if (got == a)
                continue;
            (*wrong)++;
            int near = 0;
            for (int dy = -1; dy <= 1 && !near; dy++)
                for (int dx = -1; dx <= 1 && !near; dx++) {
                    int q = ana[(y + dy) * W + xx + dx];
                    near = q >= 0 && q != a;
                }
            *far += !near;
            /* How far the band edge wandered: the Chebyshev distance to
             * the nearest pixel of another analytic band. */
            int d = 1;
            for (int found = near; !found && d < W; d += !found) {
                for (int dy = -d; dy <= d && !found; dy++)
                    for (int dx = -d; dx <= d && !found; dx++) {
                        int yy = y + dy, xq = xx + dx;
                        if (yy < 0 || yy >= W || xq < 0 || xq >= W)
                            continue;
                        int q = ana[yy * W + xq];
                        found = q >= 0 && q != a;
                    }
            }
            *worst = d > *worst ? d : *worst;
        }
    free(px);
    free(ana);
    npr_cell_list_free(&l);
}

/* Pixels within one pixel of the silhouette (of the rendered or of the
 * analytic sphere) are left out: there the inscribed polygon and the true
 * sphere differ in coverage, and a grazing ray meets them at points far
 * apart, which is geometry, not the band rule. */
static void sphere_bands_lie_within_one_pixel_of_the_iso_lines(void **state)
{
    long wrong, far;
    int worst;
    for (int L = 4; L <= 8; L += 4) {
        sphere_band_errors(*state, "sphere", "cel.pixel", L, &wrong, &far,
                           &worst);
        print_message("cel.pixel sphere levels=%d: %ld px in another band "
                      "than the analytic one, %ld more than 1 px from an "
                      "iso-line (worst %d px)\n", L, wrong, far, worst);
        assert_int_equal(far, 0);
    }
    /* The per-vertex tone on the 16x32 sphere: its edges wander further
     * than the per-fragment band's on the same mesh. */
    long twrong, tfar;
    int tworst;
    sphere_band_errors(*state, "sphere-16", "cel.texture", 8, &twrong, &tfar,
                       &tworst);
    sphere_band_errors(*state, "sphere-16", "cel.pixel", 8, &wrong, &far,
                       &worst);
    print_message("sphere-16 levels=8: cel.texture %ld px wrong, %ld more "
                  "than 1 px off (worst %d px); cel.pixel %ld, %ld (worst %d "
                  "px)\n", twrong, tfar, tworst, wrong, far, worst);
    assert_true(twrong > wrong);
    assert_true(tworst > worst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tone_on_a_threshold_is_in_the_upper_band),
        cmocka_unit_test(tone_ends_and_out_of_range_n_dot_l_clamp),
        cmocka_unit_test(gooch98_gives_the_papers_cool_and_warm),
        cmocka_unit_test(color_lists_parse_with_plus_and_keep_their_count),
        cmocka_unit_test(
            a_color_count_other_than_levels_is_an_error_naming_both),
        cmocka_unit_test(tone_suite_parses_and_builds_no_adjacency),
        cmocka_unit_test(one_level_is_one_flat_colour),
        cmocka_unit_test(levels_256_match_smooth_gooch_within_one_step),
        cmocka_unit_test(
            light_along_and_across_a_cube_face_gives_the_expected_band),
        cmocka_unit_test(degenerate_faces_render_no_black_pixel),
        cmocka_unit_test(zero_vertex_normals_shade_as_perpendicular),
        cmocka_unit_test(sphere_bands_lie_within_one_pixel_of_the_iso_lines),
    };
    return cmocka_run_group_tests(tests, gl_test_group_setup,
                                       gl_test_group_teardown);
}
