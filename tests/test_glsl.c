/*
 * shade=glsl, the user's own shader files (variants/glsl.c): a pair of
 * files written from gooch.pixel's definition gives gooch.pixel's frames
 * within 1/255, also through a pass-through geometry stage, and is scored
 * against it as a gooch cell; what can be
 * wrong with a user's files (a compile or link error, a missing file, a
 * uniform the program lacks or a value that does not fit it, a harness
 * uniform of the wrong type) fails that cell's row naming the file or the
 * uniform while a good cell of the same run is ok; a path with ':' or ','
 * is refused by the parser with the reason; env.json carries each file's
 * XXH3-64.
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
#include <unistd.h>

#include <xxhash.h>

#include "cli.h"
#include "exit_codes.h"
#include "runs_csv.h"
#include "table.h"
#include "gl_test.h"
#include "cli_test.h"
#include "runs_test.h"
#include "tmp_test.h"

#define GLSL_DIR NPR_TEST_DATA "/glsl"
#define VERT GLSL_DIR "/gooch.vert"
#define FRAG GLSL_DIR "/gooch.frag"
/* colours away from gooch's defaults, so that a key that did not reach
 * the uniform (or the reference's parameter) shows */
#define COLOURS_U "u_cool=#205090:u_warm=#e0a040"
#define COLOURS "cool=#205090:warm=#e0a040"
#define VIEW "model=bunny:size=160x120:camera=orbit:frames=40"

static char tmpdir[256];

/* cell_open's error for the first cell of spec (which must fail). */
static void open_error(npr_runner *r, const char *spec, char *err, size_t n)
{
    npr_cell_list l = gl_test_expand(spec);
    npr_cell_result res;
    memset(&res, 0, sizeof res);
    npr_cell_ctx *x = npr_cell_open(r, &l.cells[0], &res);
    if (x)
        fail_msg("%s opened; it should have failed", spec);
    snprintf(err, n, "%s", res.error);
    print_message("%s\n", err);
    npr_cell_list_free(&l);
}

/* Frames 0, 13 and 29 of spec against gooch.pixel's: each channel
 * within 1/255. */
static void same_frames_as_gooch_pixel(npr_runner *r, const char *spec)
{
    npr_cell_list a = gl_test_expand(VIEW ":shade=gooch.pixel:" COLOURS);
    npr_cell_list b = gl_test_expand(spec);
    int w = 160, h = 120, worst = 0;
    long covered = 0, differ = 0;
    static const int frames[] = {0, 13, 29};
    for (size_t f = 0; f < sizeof frames / sizeof *frames; f++) {
        unsigned char *pa = gl_test_render(r, &a.cells[0], frames[f]);
        unsigned char *pb = gl_test_render(r, &b.cells[0], frames[f]);
        for (long i = 0; i < (long)w * h; i++) {
            int any = 0;
            for (int k = 0; k < 3; k++) {
                int d = abs(pa[4 * i + k] - pb[4 * i + k]);
                worst = d > worst ? d : worst;
                any |= d != 0;
            }
            differ += any;
            /* the clear is white: a shaded pixel has little red or blue */
            covered += pa[4 * i] < 250 || pa[4 * i + 2] < 250;
        }
        free(pa);
        free(pb);
    }
    print_message("%s\n  against gooch.pixel: %ld covered pixels over 3 "
                  "frames, %ld differ, largest channel difference %d/255\n",
                  spec, covered, differ, worst);
    assert_true(covered > 3000); /* the bunny is drawn, not only the clear */
    assert_true(worst <= 1);
    npr_cell_list_free(&a);
    npr_cell_list_free(&b);
}

static void gooch_pair_gives_gooch_pixel_frames(void **state)
{
    same_frames_as_gooch_pixel(*state, VIEW ":shade=glsl:vert=" VERT
                                       ":frag=" FRAG ":" COLOURS_U);
    /* and through a geometry stage that passes triangles through */
    same_frames_as_gooch_pixel(*state, VIEW ":shade=glsl:vert=" VERT
                                       ":geom=" GLSL_DIR "/pass.geom"
                                       ":frag=" GLSL_DIR "/gooch_geom.frag:"
                                       COLOURS_U);
}

static void glsl_family_gooch_is_scored_against_gooch_pixel(void **state)
{
    npr_runner *r = *state;
    npr_cell_result px, own;
    gl_test_capture(r, VIEW ":captures=3:ref=on:shade=gooch.pixel:" COLOURS,
                    &px);
    gl_test_capture(r, VIEW ":captures=3:ref=on:shade=glsl:glsl_family=gooch:"
                       "vert=" VERT ":frag=" FRAG ":" COLOURS_U, &own);
    assert_true(px.scored.has_rmse_ref && own.scored.has_rmse_ref);
    print_message("rmse_ref: gooch.pixel %.6f, glsl as gooch %.6f\n",
                  px.scored.rmse_ref, own.scored.rmse_ref);
    /* the same frames against the same reference (u_cool= and u_warm=
     * set its cool= and warm=): the same error within a level */
    assert_true(own.scored.rmse_ref < 0.05);
    assert_true(fabs(own.scored.rmse_ref - px.scored.rmse_ref) < 1.0 / 255);
    /* without a family it is judged by nothing */
    npr_cell_result none;
    gl_test_capture(r, VIEW ":captures=1:ref=on:shade=glsl:vert=" VERT
                       ":frag=" FRAG, &none);
    assert_false(none.scored.has_rmse_ref);
}

static void setup_errors_name_the_file_or_the_uniform(void **state)
{
    npr_runner *r = *state;
    char err[4096];
    open_error(r, VIEW ":shade=glsl:vert=" VERT ":frag=" GLSL_DIR
                  "/broken.frag", err, sizeof err);
    assert_non_null(strstr(err, GLSL_DIR "/broken.frag"));
    assert_non_null(strstr(err, "fragment shader does not compile"));
    assert_non_null(strstr(err, "undeclared_thing")); /* the driver's log */

    open_error(r, VIEW ":shade=glsl:vert=" VERT ":frag=" GLSL_DIR
                  "/unlinked.frag", err, sizeof err);
    assert_non_null(strstr(err, "do not link"));
    assert_non_null(strstr(err, "main")); /* the driver's log */
    assert_non_null(strstr(err, GLSL_DIR "/unlinked.frag"));

    open_error(r, VIEW ":shade=glsl:vert=" VERT ":frag=" GLSL_DIR
                  "/no-such.frag", err, sizeof err);
    assert_non_null(strstr(err, "frag=" GLSL_DIR "/no-such.frag"));
    assert_non_null(strstr(err, "No such file"));

    open_error(r, VIEW ":shade=glsl:vert=" VERT ":frag=" FRAG
                  ":u_nope=1", err, sizeof err);
    assert_non_null(strstr(err, "no uniform u_nope"));
    assert_non_null(strstr(err, "u_cool")); /* what it has */

    open_error(r, VIEW ":shade=glsl:vert=" VERT ":frag=" FRAG
                  ":u_cool=0.5", err, sizeof err);
    assert_non_null(strstr(err, "u_cool=0.5 does not fit uniform u_cool"));
    assert_non_null(strstr(err, "vec3"));

    open_error(r, VIEW ":shade=glsl:vert=" VERT ":frag=" FRAG
                  ":u_light=1/2/3", err, sizeof err);
    assert_non_null(strstr(err, "the harness sets uniform u_light"));

    open_error(r, VIEW ":shade=glsl:vert=" VERT ":frag=" GLSL_DIR
                  "/wrong_type.frag", err, sizeof err);
    assert_non_null(strstr(err, "u_light is declared vec4"));
    assert_non_null(strstr(err, "vec3"));

    open_error(r, VIEW ":shade=glsl:frag=" FRAG, err, sizeof err);
    assert_non_null(strstr(err, "needs vert=FILE and frag=FILE"));

    /* numbers joined by '/' set a vector: the three of u_cool */
    npr_cell_list l = gl_test_expand(VIEW ":shade=glsl:vert=" VERT
                                     ":frag=" FRAG ":u_cool=0.1/0.2/0.3");
    npr_cell_result res;
    npr_cell_ctx *x = gl_test_open(r, &l.cells[0], &res);
    npr_cell_close(x);
    npr_cell_list_free(&l);
}

/* The parser's error for spec (which must fail). */
static void parse_error(const char *spec, char *err, size_t n)
{
    npr_cell_list l = {0};
    assert_int_equal(npr_spec_expand(spec, NULL, "test", &l, err, n), -1);
    assert_int_equal(l.count, 0);
    print_message("%s\n", err);
    npr_cell_list_free(&l); /* the list may have grown before the error */
}

static void parse_refuses_bad_paths_and_keys_and_keeps_the_rest(void **state)
{
    (void)state;
    char err[2048], path[512], spec[1024];
    parse_error("model=bunny:shade=glsl:vert=/tmp/a:b.vert:frag=" FRAG, err,
                sizeof err);
    assert_non_null(strstr(err, "cannot contain ':' or ','"));
    assert_non_null(strstr(err, "vert="));

    /* a file whose name has a comma: not a sweep of two files */
    snprintf(path, sizeof path, "%s/a,b.vert", tmpdir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fclose(f);
    snprintf(spec, sizeof spec, "model=bunny:shade=glsl:vert=%s:frag=" FRAG,
             path);
    parse_error(spec, err, sizeof err);
    assert_non_null(strstr(err, "cannot contain ','"));
    assert_non_null(strstr(err, path));

    /* u_ keys belong to shade=glsl alone */
    parse_error("model=bunny:shade=gooch.pixel:u_cool=#ffffff", err,
                sizeof err);
    assert_non_null(strstr(err, "unknown key 'u_cool'"));
    parse_error("model=bunny:shade=glsl:vert=a:frag=b:u_tint=0.2,,0.4", err,
                sizeof err);
    parse_error("model=bunny:shade=glsl:vert=a:frag=b:u_tint=red", err,
                sizeof err);
    assert_non_null(strstr(err, "u_tint=red"));
    assert_non_null(strstr(err, "joined by '/'"));
    parse_error("model=bunny:shade=glsl:vert=a:frag=b:glsl_family=lines",
                err, sizeof err);
    assert_non_null(strstr(err, "gooch"));

    /* a relative path is made absolute; the keys come back in the spec,
     * which expands to the same cell; a sweep of u_ values is a sweep */
    char cwd[400];
    assert_non_null(getcwd(cwd, sizeof cwd));
    npr_cell_list l = gl_test_expand(
        "model=bunny:shade=glsl:vert=my.vert:frag=./my.frag:"
        "u_b=1,2:u_a=#FF0000:glsl_family=gooch");
    assert_int_equal(l.count, 2);
    char text[8192], again[8192], want[1200];
    npr_cell_params_text(&l.cells[0], text, sizeof text);
    snprintf(want, sizeof want, "vert=%s/my.vert:frag=%s/my.frag:"
             "glsl_family=gooch:u_a=#ff0000:u_b=1", cwd, cwd);
    assert_string_equal(text, want);
    npr_cell_spec_text(&l.cells[1], text, sizeof text);
    npr_cell_list m = gl_test_expand(text);
    npr_cell_spec_text(&m.cells[0], again, sizeof again);
    assert_string_equal(text, again);
    assert_non_null(strstr(again, ":u_b=2"));
    npr_cell_list_free(&m);
    npr_cell_list_free(&l);
}

/* The value of "key": "..." on env.json's shader_files line for cell and
 * file, or "" when no such line. */
static void env_hash(const char *env, long cell, const char *file, char *out,
                     size_t n)
{
    char head[700];
    snprintf(head, sizeof head, "{\"cell\": %ld, \"key\": ", cell);
    out[0] = '\0';
    for (const char *p = strstr(env, head); p; p = strstr(p + 1, head)) {
        const char *eol = strchr(p, '\n');
        const char *f = strstr(p, file);
        const char *h = strstr(p, "\"hash\": \"");
        if (f && h && (!eol || (f < eol && h < eol))) {
            snprintf(out, n, "%.16s", h + 9);
            return;
        }
    }
}

static void a_run_fails_only_the_bad_rows_and_env_names_the_hashes(
    void **state)
{
    (void)state;
    char out[512];
    snprintf(out, sizeof out, "%s/run", tmpdir);
    const char *base = "model=sphere-16:size=64x48:frames=3:warmup=0:"
                       "repeat=1:captures=0";
    char good[1024], broken[1024], missing[1024], unknown[1024], typed[1024];
    snprintf(good, sizeof good, "%s:shade=glsl:vert=%s:frag=%s", base, VERT,
             FRAG);
    snprintf(broken, sizeof broken, "%s:shade=glsl:vert=%s:frag=%s", base,
             VERT, GLSL_DIR "/broken.frag");
    snprintf(missing, sizeof missing, "%s:shade=glsl:vert=%s:frag=%s", base,
             VERT, GLSL_DIR "/gone.frag");
    snprintf(unknown, sizeof unknown, "%s:u_nope=2", good);
    snprintf(typed, sizeof typed, "%s:u_warm=1/2", good);
    assert_int_equal(CLI("run", "-b", good, "-b", broken, "-b", missing, "-b",
                         unknown, "-b", typed, "--out", out),
                     NPR_EXIT_CELLS);
    npr_table t;
    runs_test_read(out, &t);
    assert_int_equal(t.nrows, 5);
    assert_string_equal(runs_test_col(&t, 0, NPR_RUNS_COL_status), "ok");
    assert_string_equal(runs_test_col(&t, 0, NPR_RUNS_COL_shade), "glsl");
    static const char *const says[] = {
        NULL, GLSL_DIR "/broken.frag: fragment shader does not compile",
        GLSL_DIR "/gone.frag", "no uniform u_nope",
        "u_warm=1/2 does not fit uniform u_warm"};
    for (size_t i = 1; i < 5; i++) {
        const char *e = runs_test_col(&t, i, NPR_RUNS_COL_error);
        print_message("row %zu: %s\n", i + 1, e);
        assert_string_not_equal(runs_test_col(&t, i, NPR_RUNS_COL_status),
                                "ok");
        assert_non_null(strstr(e, says[i]));
    }
    npr_table_free(&t);

    /* env.json: each cell's files with the XXH3-64 of their contents */
    char path[700];
    snprintf(path, sizeof path, "%s/env.json", out);
    char *env = npr_file_slurp(path);
    assert_non_null(env);
    size_t n;
    char *src = npr_file_slurp_n(VERT, &n);
    assert_non_null(src);
    char want[17], got[32];
    snprintf(want, sizeof want, "%016llx",
             (unsigned long long)XXH3_64bits(src, n));
    free(src);
    env_hash(env, 1, VERT, got, sizeof got);
    assert_string_equal(got, want);
    env_hash(env, 4, VERT, got, sizeof got);
    assert_string_equal(got, want);
    assert_non_null(strstr(env, "{\"cell\": 3, \"key\": \"frag\", \"file\": \""
                                GLSL_DIR "/gone.frag\", \"hash\": null}"));
    free(env);
}

int main(void)
{
    if (tmp_test_make(tmpdir, sizeof tmpdir, NPR_TEST_TMP, "glsl") != 0)
        return 1;
    /* The run goes first: its cells run in processes forked from this
     * one, which must not hold a GL context yet (llvmpipe's threads do
     * not survive a fork); the other tests open one in this process. */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(
            a_run_fails_only_the_bad_rows_and_env_names_the_hashes),
        cmocka_unit_test(gooch_pair_gives_gooch_pixel_frames),
        cmocka_unit_test(glsl_family_gooch_is_scored_against_gooch_pixel),
        cmocka_unit_test(setup_errors_name_the_file_or_the_uniform),
        cmocka_unit_test(parse_refuses_bad_paths_and_keys_and_keeps_the_rest),
    };
    return tmp_test_done(tmpdir, cmocka_run_group_tests(tests,
                                                        gl_test_group_setup,
                                                        gl_test_group_teardown));
}
