/*
 * Plugins (include/nprbench/plugin.h, harness/plugin.h), through the real
 * binary: the sample plugin of examples/plugin/ built out of tree against
 * an install of this build (CMake's find_package, and pkg-config), run
 * and drawn; a plugin variant of the gooch family scored against
 * gooch.pixel; and the plugins nprbench must refuse (another ABI
 * version, a name taken, a constructor that aborts) or survive (a crash
 * in setup fails its row only). The test plugins are tests/plugin_ok.c
 * and tests/plugin_bad.c, built against the public header alone.
 */
/* realpath() is an XSI extension. */
#define _XOPEN_SOURCE 700
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include <nprbench/plugin.h>

#include "image.h"
#include "runs_test.h"
#include "tmp_test.h"

static char tmp[4096];

/* Runs cmd through the shell with stderr joined to stdout; the output
 * goes into out (n bytes), the exit status is returned (-1: not run). */
static int run(const char *cmd, char *out, size_t n)
{
    char full[16384];
    snprintf(full, sizeof full, "%s 2>&1", cmd);
    FILE *p = popen(full, "r");
    if (!p)
        return -1;
    size_t got = fread(out, 1, n - 1, p);
    out[got] = '\0';
    int st = pclose(p);
    print_message("$ %s\n%s", cmd, out);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char out[1 << 16];

/* The row of runs.csv (sorted by cell) whose shade= is name. */
static size_t row_of(const npr_table *t, const char *name)
{
    for (size_t r = 0; r < t->nrows; r++)
        if (strcmp(t->rows[r][NPR_RUNS_COL_shade], name) == 0)
            return r;
    fail_msg("no row of shade=%s", name);
    return 0;
}

static void real(const char *path, char *buf)
{
    assert_non_null(realpath(path, buf));
}

/* The sample plugin, as the README tells a user to build it: an install
 * of this build into a prefix, then examples/plugin configured and built
 * against it with find_package(nprbench); also once with the pkg-config
 * line of its comment. Its variant runs, draws a shaded sphere (not the
 * background), and the row and env.json name the file. */
static void sample_plugin_builds_out_of_tree_and_draws(void **state)
{
    (void)state;
    char cmd[8192], so[PATH_MAX];
    snprintf(cmd, sizeof cmd,
             "cmake --install '%s' --prefix '%s/prefix' --component dev && "
             "cmake -S '%s/examples/plugin' -B '%s/sample' "
             "-DCMAKE_PREFIX_PATH='%s/prefix' -DCMAKE_BUILD_TYPE=Release && "
             "cmake --build '%s/sample'",
             NPR_BUILD_DIR, tmp, NPR_SOURCE, tmp, tmp, tmp);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    /* the header installed is the whole interface: nothing internal */
    snprintf(cmd, sizeof cmd, "ls -R '%s/prefix/include'", tmp);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    assert_non_null(strstr(out, "plugin.h"));
    assert_null(strstr(out, "variant.h"));
    /* pkg-config's route, from the same install */
    snprintf(cmd, sizeof cmd,
             "PKG_CONFIG_PATH=\"$(dirname \"$(find '%s/prefix' -name "
             "nprbench.pc)\")\" && export PKG_CONFIG_PATH && "
             "cc -O2 -Wall -Wextra -Werror -shared -fPIC "
             "$(pkg-config --cflags nprbench) -o '%s/pc_hemi.so' "
             "'%s/examples/plugin/hemi.c'",
             tmp, tmp, NPR_SOURCE);
    assert_int_equal(run(cmd, out, sizeof out), 0);

    snprintf(so, sizeof so, "%s/sample/example_hemi.so", tmp);
    snprintf(cmd, sizeof cmd,
             "'%s' run --plugin '%s' -b "
             "'model=sphere:shade=example.hemi:frames=10:captures=1:"
             "size=128x128:repeat=1' --out '%s/run_sample'",
             NPR_BINARY, so, tmp);
    assert_int_equal(run(cmd, out, sizeof out), 0);

    char dir[4200], path[4400], want[PATH_MAX];
    snprintf(dir, sizeof dir, "%s/run_sample", tmp);
    npr_table t;
    runs_test_read(dir, &t);
    assert_int_equal(t.nrows, 1);
    assert_string_equal(runs_test_col(&t, 0, NPR_RUNS_COL_status), "ok");
    real(so, want);
    assert_string_equal(runs_test_col(&t, 0, NPR_RUNS_COL_plugin), want);
    assert_true(atof(runs_test_col(&t, 0, NPR_RUNS_COL_fps)) > 0);
    npr_table_free(&t);

    /* env.json: the file's path and a 16-digit hash */
    snprintf(cmd, sizeof cmd, "grep -o '\"plugins\": \\[{\"path\": "
             "\"[^\"]*\", \"xxh3\": \"[0-9a-f]\\{16\\}\"}\\]' '%s/env.json'",
             dir);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    assert_non_null(strstr(out, want));

    /* The capture: the sphere covers a good part of the frame, and its
     * shading runs from the ground colour to the sky's. */
    snprintf(path, sizeof path, "%s/frames/cell-001/capture-0000.png", dir);
    int w, h;
    unsigned char *rgba;
    char err[512];
    assert_int_equal(npr_image_read_rgba(path, &w, &h, &rgba, err,
                                         sizeof err), 0);
    long covered = 0;
    int lo = 255, hi = 0;
    for (long i = 0; i < (long)w * h; i++) {
        const unsigned char *p = rgba + 4 * i;
        if (memcmp(p, rgba, 3) == 0)
            continue; /* the background, as in the corner */
        covered++;
        lo = p[2] < lo ? p[2] : lo;
        hi = p[2] > hi ? p[2] : hi;
    }
    free(rgba);
    print_message("covered %ld of %d pixels, blue %d..%d\n", covered, w * h,
                  lo, hi);
    assert_true(covered > (long)w * h / 5);
    assert_true(hi - lo > 100);
}

/* A plugin variant that names the gooch family is scored against the
 * family's reference, gooch.pixel at 4x4 supersampling, and since it
 * draws what gooch.pixel draws, its rmse_ref is gooch.pixel's own. In
 * the same run, a plugin variant that crashes in setup fails its own
 * row, which says so and names the plugin, and the run goes on. */
static void plugin_family_scores_and_a_setup_crash_fails_its_row(void **st)
{
    (void)st;
    char cmd[8192], dir[4200], want[PATH_MAX];
    snprintf(dir, sizeof dir, "%s/run_ok", tmp);
    snprintf(cmd, sizeof cmd,
             "'%s' run --plugin '%s' -b 'model=sphere:shade=test.plugin_gooch,"
             "test.plugin_setup_crash,gooch.pixel:ref=on:frames=5:captures=2:"
             "size=128x128:repeat=1:warmup=0' --out '%s'",
             NPR_BINARY, PLUGIN_OK, dir);
    assert_int_equal(run(cmd, out, sizeof out), 1); /* a cell failed */
    npr_table t;
    runs_test_read(dir, &t);
    assert_int_equal(t.nrows, 3);
    real(PLUGIN_OK, want);

    size_t g = row_of(&t, "test.plugin_gooch");
    assert_string_equal(runs_test_col(&t, g, NPR_RUNS_COL_status), "ok");
    assert_string_equal(runs_test_col(&t, g, NPR_RUNS_COL_plugin), want);
    size_t b = row_of(&t, "gooch.pixel");
    assert_string_equal(runs_test_col(&t, b, NPR_RUNS_COL_status), "ok");
    assert_string_equal(runs_test_col(&t, b, NPR_RUNS_COL_plugin), "");
    const char *rmse = runs_test_col(&t, g, NPR_RUNS_COL_rmse_ref);
    print_message("rmse_ref: plugin %s, gooch.pixel %s\n", rmse,
                  runs_test_col(&t, b, NPR_RUNS_COL_rmse_ref));
    assert_true(atof(rmse) > 0); /* filled: the edges' supersampling */
    assert_string_equal(rmse, runs_test_col(&t, b, NPR_RUNS_COL_rmse_ref));

    size_t c = row_of(&t, "test.plugin_setup_crash");
    assert_string_equal(runs_test_col(&t, c, NPR_RUNS_COL_status), "crashed");
    const char *e = runs_test_col(&t, c, NPR_RUNS_COL_error);
    assert_non_null(strstr(e, "signal 11"));
    assert_non_null(strstr(e, "test.plugin_setup_crash"));
    assert_non_null(strstr(e, want));
    npr_table_free(&t);
}

/* Another ABI version is refused naming the file and both versions; the
 * command goes on without it. */
static void another_abi_is_refused_naming_both_versions(void **state)
{
    (void)state;
    char cmd[8192], want[PATH_MAX + 64];
    snprintf(cmd, sizeof cmd, "'%s' list variants --plugin '%s'", NPR_BINARY,
             PLUGIN_BAD_ABI);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    real(PLUGIN_BAD_ABI, want);
    assert_non_null(strstr(out, want));
    snprintf(want, sizeof want, "built for plugin ABI %d, but this nprbench "
             "loads ABI %d", NPR_PLUGIN_ABI + 1, NPR_PLUGIN_ABI);
    assert_non_null(strstr(out, want));
    assert_null(strstr(out, "test.plugin_refused:"));
    assert_non_null(strstr(out, "gooch.vertex:"));
}

/* A name taken by a built-in, and by a plugin loaded before (the same
 * library under another file name, as NPR_PLUGIN_PATH finds it), is
 * refused naming the file and the name. */
static void a_taken_name_is_refused_naming_file_and_name(void **state)
{
    (void)state;
    char cmd[8192], want[PATH_MAX + 128], copy[4200];
    snprintf(copy, sizeof copy, "%s/path", tmp);
    snprintf(cmd, sizeof cmd, "mkdir -p '%s' && cp '%s' '%s/again.so'", copy,
             PLUGIN_OK, copy);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    snprintf(cmd, sizeof cmd, "NPR_PLUGIN_PATH='/nonexistent:%s' '%s' list "
             "variants --plugin '%s' --plugin '%s'", copy, NPR_BINARY,
             PLUGIN_DUP, PLUGIN_OK);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    char real_dup[PATH_MAX], real_copy[PATH_MAX];
    real(PLUGIN_DUP, real_dup);
    snprintf(want, sizeof want, "plugin %s: the variant name gooch.vertex "
             "is taken (by a built-in variant)", real_dup);
    assert_non_null(strstr(out, want));
    snprintf(want, sizeof want, "%s/again.so", copy);
    real(want, real_copy);
    snprintf(want, sizeof want, "plugin %s: the variant name "
             "test.plugin_gooch is taken (by a plugin loaded before)",
             real_copy);
    assert_non_null(strstr(out, want));
    /* the first one's variants are listed, once */
    const char *first = strstr(out, "  test.plugin_gooch:");
    assert_non_null(first);
    assert_null(strstr(first + 1, "  test.plugin_gooch:"));

    /* NPR_PLUGIN_PATH alone loads the directory's *.so */
    snprintf(cmd, sizeof cmd, "NPR_PLUGIN_PATH='%s' '%s' list variants",
             copy, NPR_BINARY);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    assert_non_null(strstr(out, "  test.plugin_gooch:"));
}

/* A plugin that aborts as it opens is refused with the signal, and the
 * run goes on with the built-in cells. */
static void a_crash_on_load_is_refused_and_the_run_goes_on(void **state)
{
    (void)state;
    char cmd[8192], dir[4200], want[PATH_MAX + 64];
    snprintf(dir, sizeof dir, "%s/run_ctor", tmp);
    snprintf(cmd, sizeof cmd,
             "'%s' run --plugin '%s' -b 'model=sphere:shade=gooch.vertex:"
             "frames=3:captures=0:size=64x64:repeat=1:warmup=0' --out '%s'",
             NPR_BINARY, PLUGIN_CTOR, dir);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    real(PLUGIN_CTOR, want);
    assert_non_null(strstr(out, want));
    assert_non_null(strstr(out, "crashed while being opened and checked "
                                "(signal 6"));
    npr_table t;
    runs_test_read(dir, &t);
    assert_int_equal(t.nrows, 1);
    assert_string_equal(runs_test_col(&t, 0, NPR_RUNS_COL_status), "ok");
    npr_table_free(&t);
    /* and `list` lists the built-ins as ever */
    snprintf(cmd, sizeof cmd, "'%s' list variants --plugin '%s'", NPR_BINARY,
             PLUGIN_CTOR);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    assert_non_null(strstr(out, "gooch.vertex:"));
}

/* `nprbench view --plugin` shows a plugin variant as it shows a built-in
 * (under Xvfb, as test_view does; skipped in a build without the viewer):
 * the viewer's script dumps a frame of test.plugin_gooch, then switches
 * to gooch.pixel, whose shading it copies, and dumps the same view. The
 * two frames agree, and the model covers a good part of them. */
static void the_viewer_shows_a_plugin_variant(void **state)
{
    (void)state;
#ifdef NPR_XVFB_RUN
    char cmd[8192], script[4200], png[2][4200];
    snprintf(script, sizeof script, "%s/view.script", tmp);
    for (int k = 0; k < 2; k++)
        snprintf(png[k], sizeof png[k], "%s/view-%d.png", tmp, k);
    FILE *f = fopen(script, "w");
    assert_non_null(f);
    fprintf(f, "5 key h\n10 dump %s\n11 set shade=gooch.pixel\n"
            "20 dump %s\n21 quit\n", png[0], png[1]);
    fclose(f);
    snprintf(cmd, sizeof cmd,
             "%s -a -s '-screen 0 1024x768x24' '%s' view --plugin '%s' "
             "--size 256x256 --out '%s' --script '%s' "
             "'model=sphere:shade=test.plugin_gooch'",
             NPR_XVFB_RUN, NPR_BINARY, PLUGIN_OK, tmp, script);
    assert_int_equal(run(cmd, out, sizeof out), 0);
    int w[2], h[2];
    unsigned char *rgba[2];
    char err[512];
    for (int k = 0; k < 2; k++)
        assert_int_equal(npr_image_read_rgba(png[k], &w[k], &h[k], &rgba[k],
                                             err, sizeof err), 0);
    assert_int_equal(w[0], w[1]);
    assert_int_equal(h[0], h[1]);
    long covered = 0, differ = 0;
    for (long i = 0; i < (long)w[0] * h[0]; i++) {
        covered += memcmp(rgba[0] + 4 * i, rgba[0], 3) != 0;
        for (int c = 0; c < 3; c++)
            differ += abs(rgba[0][4 * i + c] - rgba[1][4 * i + c]) > 1;
    }
    free(rgba[0]);
    free(rgba[1]);
    print_message("the viewer's frame: %ld of %d pixels covered, %ld "
                  "channels off gooch.pixel's by more than 1\n", covered,
                  w[0] * h[0], differ);
    assert_true(covered > (long)w[0] * h[0] / 10);
    assert_int_equal(differ, 0);
#else
    skip();
#endif
}

int main(void)
{
    if (tmp_test_make(tmp, sizeof tmp, NPR_TEST_TMP, "plugin") != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sample_plugin_builds_out_of_tree_and_draws),
        cmocka_unit_test(plugin_family_scores_and_a_setup_crash_fails_its_row),
        cmocka_unit_test(another_abi_is_refused_naming_both_versions),
        cmocka_unit_test(a_taken_name_is_refused_naming_file_and_name),
        cmocka_unit_test(a_crash_on_load_is_refused_and_the_run_goes_on),
        cmocka_unit_test(the_viewer_shows_a_plugin_variant),
    };
    return tmp_test_done(tmp, cmocka_run_group_tests(tests, NULL, NULL));
}
