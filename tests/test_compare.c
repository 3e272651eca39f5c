/*
 * `nprbench compare` on constructed run directories whose answers are
 * known: identical frame times are within noise, a 20% slowdown with
 * little noise is a significant regression whose interval holds +0.2, a
 * 20% speed-up an improvement, a large but noisy change no-change; cells
 * are matched by spec whatever their order, cells in one run only are
 * reported missing, runs without frames.csv fall back to ft_median_ms;
 * the exit status follows --fail-on-regression and bad input; stderr says
 * where the runs' env.json differ and when every cell moved the same way,
 * and not when cells moved both ways. Also
 * env.json, the other file that describes a run: it parses as JSON,
 * whatever bytes the command line holds.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "compare.h"
#include "csv.h"
#include "env.h"
#include "runs_csv.h"

static char root[64];

/* ---- building run directories ----------------------------------------- */

typedef struct fake_cell {
    int number;
    const char *spec, *model, *status, *error;
    double ft_median_ms;
} fake_cell;

static void path_in(char *out, size_t n, const char *dir, const char *file)
{
    snprintf(out, n, "%s/%s/%s", root, dir, file);
}

static void make_dir(const char *dir)
{
    char p[256];
    snprintf(p, sizeof p, "%s/%s", root, dir);
    if (mkdir(p, 0777) != 0 && errno != EEXIST)
        fail_msg("mkdir %s: %s", p, strerror(errno));
}

/* runs.csv with the real header, so the columns are those runs write. */
static void write_runs(const char *dir, const fake_cell *c, int n)
{
    char p[256];
    path_in(p, sizeof p, dir, "runs.csv");
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    assert_int_equal(npr_runs_csv_header(f), 0);
    for (int i = 0; i < n; i++) {
        char num[16], med[32];
        const char *v[NPR_RUNS_COLUMN_COUNT] = {0};
        snprintf(num, sizeof num, "%d", c[i].number);
        snprintf(med, sizeof med, "%.4f", c[i].ft_median_ms);
        v[NPR_RUNS_COL_cell] = num;
        v[NPR_RUNS_COL_model] = c[i].model;
        v[NPR_RUNS_COL_shade] = "gooch.vertex";
        v[NPR_RUNS_COL_lines] = "none";
        v[NPR_RUNS_COL_spec] = c[i].spec;
        v[NPR_RUNS_COL_status] = c[i].status;
        v[NPR_RUNS_COL_error] = c[i].error;
        if (strcmp(c[i].status, "ok") == 0)
            v[NPR_RUNS_COL_ft_median_ms] = med;
        assert_int_equal(npr_csv_write_row(f, v, NPR_RUNS_COLUMN_COUNT), 0);
    }
    fclose(f);
}

static FILE *open_frames(const char *dir, int reversed_columns)
{
    char p[256];
    path_in(p, sizeof p, dir, "frames.csv");
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    /* compare reads columns by name: one run writes them back to front */
    fputs(reversed_columns ? "ms,frame,repetition,cell\n"
                           : "cell,repetition,frame,ms\n",
          f);
    return f;
}

static void put_frame(FILE *f, int reversed, int cell, int rep, int frame,
                      double ms)
{
    if (reversed)
        fprintf(f, "%.6f,%d,%d,%d\n", ms, frame, rep, cell);
    else
        fprintf(f, "%d,%d,%d,%.6f\n", cell, rep, frame, ms);
}

static double uniform01(uint64_t *s)
{
    *s = *s * 6364136223846793005u + 1442695040888963407u;
    return (double)(*s >> 11) / 9007199254740992.0;
}

/* 3 repetitions of 100 frames: scale * (10 ms +- 0.1 ms), from seed. */
static void put_cell_frames(FILE *f, int reversed, int cell, double scale,
                            uint64_t seed)
{
    for (int rep = 0; rep < 3; rep++)
        for (int fr = 0; fr < 100; fr++)
            put_frame(f, reversed, cell, rep, fr,
                      scale * (10.0 + 0.2 * (uniform01(&seed) - 0.5)));
}

#define SAME "model=sphere:shade=gooch.vertex:size=64x64"
#define SLOWER "model=torus:shade=gooch.vertex:size=64x64"
#define FASTER "model=cube:shade=gooch.vertex:size=64x64"
#define NOISY "model=cone:shade=gooch.vertex:size=64x64"
#define BROKEN "model=broken.obj:shade=gooch.vertex"
#define ONLY_BASE "model=sphere:shade=gooch.vertex:size=32x32"
#define ONLY_NEW "model=sphere:shade=gooch.vertex:size=128x128"
#define DUPE "model=tetra:shade=gooch.vertex"

/* base/ and new/ hold the same specs under other cell numbers and in
 * another order, so matching by position would pair the wrong cells. */
static void build_runs(void)
{
    const fake_cell base[] = {
        {1, SAME, "sphere", "ok", "", 10.0},
        {2, SLOWER, "torus", "ok", "", 10.0},
        {3, FASTER, "cube", "ok", "", 10.0},
        {4, NOISY, "cone", "ok", "", 10.0},
        {5, BROKEN, "broken.obj", "ok", "", 10.0},
        {6, ONLY_BASE, "sphere", "ok", "", 10.0},
        {7, DUPE, "tetra", "ok", "", 10.0},
        {8, DUPE, "tetra", "ok", "", 10.0},
    };
    const fake_cell new_[] = {
        {1, ONLY_NEW, "sphere", "ok", "", 10.0},
        {2, FASTER, "cube", "ok", "", 8.0},
        {3, SLOWER, "torus", "ok", "", 12.0},
        {4, SAME, "sphere", "ok", "", 10.0},
        {5, NOISY, "cone", "ok", "", 10.5},
        {6, BROKEN, "broken.obj", "error", "broken.obj: no faces", 0.0},
        {7, DUPE, "tetra", "ok", "", 10.0},
        {8, DUPE, "tetra", "ok", "", 12.0},
    };
    make_dir("base");
    make_dir("new");
    write_runs("base", base, 8);
    write_runs("new", new_, 8);

    FILE *f = open_frames("base", 0);
    put_cell_frames(f, 0, 1, 1.0, 11);
    put_cell_frames(f, 0, 2, 1.0, 12);
    put_cell_frames(f, 0, 3, 1.0, 13);
    /* large spread, 5% shift of the median, nothing significant */
    const double noisy_base[] = {8, 9, 10, 11, 12};
    const double noisy_new[] = {8, 9, 10.5, 11, 12};
    for (int i = 0; i < 5; i++)
        put_frame(f, 0, 4, 0, i, noisy_base[i]);
    put_cell_frames(f, 0, 5, 1.0, 15);
    put_cell_frames(f, 0, 6, 1.0, 16);
    put_cell_frames(f, 0, 7, 1.0, 17);
    put_cell_frames(f, 0, 8, 1.0, 18);
    /* a cell runs.csv does not hold (an interrupted run): skipped */
    put_cell_frames(f, 0, 9, 5.0, 19);
    fclose(f);

    f = open_frames("new", 1);
    put_cell_frames(f, 1, 1, 1.0, 21);
    put_cell_frames(f, 1, 2, 0.8, 22); /* FASTER: 20% less time */
    put_cell_frames(f, 1, 3, 1.2, 23); /* SLOWER: 20% more time */
    put_cell_frames(f, 1, 4, 1.0, 11); /* SAME: the very same frames */
    for (int i = 0; i < 5; i++)
        put_frame(f, 1, 5, 0, i, noisy_new[i]);
    put_cell_frames(f, 1, 7, 1.0, 17); /* first DUPE: same */
    put_cell_frames(f, 1, 8, 1.2, 28); /* second DUPE: slower */
    fclose(f);

    /* Runs without frames.csv, and a runs.csv of fewer columns in another
     * order (read by name). */
    make_dir("fb_base");
    make_dir("fb_new");
    char p[256];
    path_in(p, sizeof p, "fb_base", "runs.csv");
    f = fopen(p, "w");
    assert_non_null(f);
    fputs("status,ft_median_ms,spec,cell,model\n"
          "ok,10.0," SLOWER ",1,torus\n"
          "ok,10.0," SAME ",2,sphere\n",
          f);
    fclose(f);
    path_in(p, sizeof p, "fb_new", "runs.csv");
    f = fopen(p, "w");
    assert_non_null(f);
    fputs("spec,cell,status,ft_median_ms\n"
          SLOWER ",1,ok,12.0\n" SAME ",2,ok,10.1\n",
          f);
    fclose(f);
}

static int setup(void **state)
{
    snprintf(root, sizeof root, "/tmp/nprbench-test-compare-XXXXXX");
    if (!mkdtemp(root))
        return -1;
    build_runs();
    return 0;
}

static int teardown(void **state)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
    return system(cmd) == 0 ? 0 : -1;
}

/* ---- running compare and reading compare.csv ------------------------- */

/* npr_compare_main on the NULL-terminated arguments, with stderr kept in
 * errbuf (when not NULL). */
static int compare(char *errbuf, size_t n, ...)
{
    char *argv[16];
    int argc = 0;
    va_list ap;
    va_start(ap, n);
    for (const char *a; (a = va_arg(ap, const char *)) != NULL;)
        argv[argc++] = (char *)a;
    va_end(ap);

    char errpath[128];
    snprintf(errpath, sizeof errpath, "%s/stderr.txt", root);
    fflush(stdout);
    fflush(stderr);
    int saved = dup(2), fd = open(errpath, O_WRONLY | O_CREAT | O_TRUNC,
                                  0666);
    assert_true(saved >= 0 && fd >= 0);
    dup2(fd, 2);
    close(fd);
    int rc = npr_compare_main(argc, argv);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);

    FILE *f = fopen(errpath, "r");
    assert_non_null(f);
    char tmp[2048];
    size_t got = fread(tmp, 1, sizeof tmp - 1, f);
    tmp[got] = '\0';
    fclose(f);
    fputs(tmp, stderr); /* still shown in the test's log */
    if (errbuf)
        snprintf(errbuf, n, "%s", tmp);
    return rc;
}

static void dir_path(char *out, size_t n, const char *dir)
{
    snprintf(out, n, "%s/%s", root, dir);
}

typedef struct table {
    char **header;
    int nh, n;
    char **row[32];
    int nf[32];
} table;

static void table_load(table *t, const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        fail_msg("cannot read %s", path);
    memset(t, 0, sizeof *t);
    t->nh = npr_csv_read_row(f, &t->header);
    assert_int_equal(t->nh, 12);
    while (t->n < 32 && (t->nf[t->n] = npr_csv_read_row(f, &t->row[t->n])) >
                            0)
        t->n++;
    fclose(f);
}

static void table_free(table *t)
{
    npr_csv_free_row(t->header, t->nh);
    for (int i = 0; i < t->n; i++)
        npr_csv_free_row(t->row[i], t->nf[i]);
}

/* Field `col` of the k-th (0-based) row whose spec is `spec`. */
static const char *get_k(const table *t, const char *spec, int k,
                         const char *col)
{
    int c = -1;
    for (int i = 0; i < t->nh; i++)
        if (strcmp(t->header[i], col) == 0)
            c = i;
    if (c < 0)
        fail_msg("compare.csv has no column %s", col);
    for (int i = 0; i < t->n; i++)
        if (strcmp(t->row[i][0], spec) == 0 && k-- == 0)
            return t->row[i][c];
    fail_msg("compare.csv has no row for %s", spec);
    return NULL;
}

static const char *get(const table *t, const char *spec, const char *col)
{
    return get_k(t, spec, 0, col);
}

static double num(const table *t, const char *spec, const char *col)
{
    const char *s = get(t, spec, col);
    if (!s[0])
        fail_msg("%s of %s is empty", col, spec);
    return strtod(s, NULL);
}

/* compare on root's run directories base and new, written to root's
 * `file`, read back into t; compare must exit 0. */
static void compare_into(table *t, const char *base, const char *new_,
                         const char *file)
{
    char b[128], n[128], out[160];
    dir_path(b, sizeof b, base);
    dir_path(n, sizeof n, new_);
    snprintf(out, sizeof out, "%s/%s", root, file);
    assert_int_equal(compare(NULL, 0, b, n, "--out", out, NULL), 0);
    table_load(t, out);
}

static void compare_base_new(table *t)
{
    compare_into(t, "base", "new", "new/compare.csv");
}

/* ---- the verdicts ----------------------------------------------------- */

static void identical_frame_times_are_within_noise(void **state)
{
    table t;
    compare_base_new(&t);
    assert_string_equal(get(&t, SAME, "verdict"), "within-noise");
    assert_true(num(&t, SAME, "change") == 0.0);
    assert_true(num(&t, SAME, "p_value") == 1.0);
    assert_true(num(&t, SAME, "change_ci_lo") <= 0.0);
    assert_true(num(&t, SAME, "change_ci_hi") >= 0.0);
    assert_string_equal(get(&t, SAME, "model"), "sphere");
    assert_string_equal(get(&t, SAME, "shade"), "gooch.vertex");
    assert_string_equal(get(&t, SAME, "lines"), "none");
    table_free(&t);
}

static void twenty_percent_slower_is_a_significant_regression(void **state)
{
    table t;
    compare_base_new(&t);
    assert_string_equal(get(&t, SLOWER, "verdict"), "regressed");
    double change = num(&t, SLOWER, "change");
    double lo = num(&t, SLOWER, "change_ci_lo");
    double hi = num(&t, SLOWER, "change_ci_hi");
    assert_true(fabs(change - 0.2) < 0.01);
    assert_true(lo <= change && change <= hi);
    assert_true(lo < 0.2 && 0.2 < hi);
    assert_true(num(&t, SLOWER, "p_value") < 0.05);
    /* the base median is ~10 ms, the new ~12 */
    assert_true(fabs(num(&t, SLOWER, "base_median_ms") - 10.0) < 0.05);
    assert_true(fabs(num(&t, SLOWER, "new_median_ms") - 12.0) < 0.05);
    assert_string_equal(get(&t, SLOWER, "note"), "");
    table_free(&t);
}

static void twenty_percent_faster_is_an_improvement(void **state)
{
    table t;
    compare_base_new(&t);
    assert_string_equal(get(&t, FASTER, "verdict"), "improved");
    double change = num(&t, FASTER, "change");
    assert_true(fabs(change + 0.2) < 0.01);
    assert_true(num(&t, FASTER, "change_ci_lo") <= change &&
                change <= num(&t, FASTER, "change_ci_hi"));
    assert_true(num(&t, FASTER, "p_value") < 0.05);
    table_free(&t);
}

/* 8 9 10 11 12 against 8 9 10.5 11 12: the median moves 5%, past the
 * noise threshold, but the samples are all but the same: p ~ 0.9. */
static void a_large_change_lost_in_spread_is_no_change(void **state)
{
    table t;
    compare_base_new(&t);
    assert_string_equal(get(&t, NOISY, "verdict"), "no-change");
    assert_true(fabs(num(&t, NOISY, "change") - 0.05) < 1e-9);
    assert_true(num(&t, NOISY, "p_value") >= 0.05);
    table_free(&t);
}

static void cells_in_one_run_only_are_reported_missing(void **state)
{
    table t;
    compare_base_new(&t);
    assert_string_equal(get(&t, ONLY_NEW, "verdict"), "missing-in-base");
    assert_string_equal(get(&t, ONLY_BASE, "verdict"), "missing-in-new");
    assert_string_equal(get(&t, ONLY_NEW, "base_median_ms"), "");
    assert_true(fabs(num(&t, ONLY_NEW, "new_median_ms") - 10.0) < 0.05);
    assert_string_equal(get(&t, ONLY_NEW, "change"), "");
    assert_string_equal(get(&t, ONLY_NEW, "p_value"), "");
    /* every cell of both runs has its row: 8 specs + 1 + 1 */
    assert_int_equal(t.n, 9);
    table_free(&t);
}

static void a_failed_cell_is_not_compared_and_says_why(void **state)
{
    table t;
    compare_base_new(&t);
    assert_string_equal(get(&t, BROKEN, "verdict"), "not-compared");
    assert_non_null(strstr(get(&t, BROKEN, "note"), "new"));
    assert_non_null(strstr(get(&t, BROKEN, "note"), "no faces"));
    assert_string_equal(get(&t, BROKEN, "change"), "");
    table_free(&t);
}

/* Two cells with one spec in each run: first pairs with first. */
static void duplicate_specs_pair_in_order(void **state)
{
    table t;
    compare_base_new(&t);
    assert_string_equal(get_k(&t, DUPE, 0, "verdict"), "within-noise");
    assert_string_equal(get_k(&t, DUPE, 1, "verdict"), "regressed");
    table_free(&t);
}

static void without_frames_csv_change_comes_from_ft_median(void **state)
{
    table t;
    compare_into(&t, "fb_base", "fb_new", "fallback.csv");
    assert_string_equal(get(&t, SLOWER, "verdict"), "regressed");
    assert_true(fabs(num(&t, SLOWER, "change") - 0.2) < 1e-9);
    assert_string_equal(get(&t, SLOWER, "p_value"), "");
    assert_string_equal(get(&t, SLOWER, "change_ci_lo"), "");
    assert_non_null(strstr(get(&t, SLOWER, "note"), "ft_median_ms"));
    assert_string_equal(get(&t, SLOWER, "model"), "torus");
    /* 10.0 -> 10.1: 1%, below the default 2% */
    assert_string_equal(get(&t, SAME, "verdict"), "within-noise");
    table_free(&t);

    /* a wider threshold takes the 20% in too */
    char b[128], n[128], out[128];
    dir_path(b, sizeof b, "fb_base");
    dir_path(n, sizeof n, "fb_new");
    snprintf(out, sizeof out, "%s/fallback.csv", root);
    assert_int_equal(compare(NULL, 0, b, n, "--out", out, "--noise", "25",
                             "--fail-on-regression", NULL),
                     0);
    table_load(&t, out);
    assert_string_equal(get(&t, SLOWER, "verdict"), "within-noise");
    table_free(&t);
}

/* save= and cell_timeout= change nothing timed: cells that differ only
 * there are one cell (20% slower: regressed), and a cell that differs in
 * size= is still another one. */
static void save_and_cell_timeout_do_not_keep_cells_apart(void **state)
{
    (void)state;
#define SV_BASE "model=sphere:shade=gooch.vertex:save=none:cell_timeout=120"
#define SV_NEW "model=sphere:shade=gooch.vertex:save=first:cell_timeout=60"
#define SV_OTHER "model=sphere:shade=gooch.vertex:size=32x32:save=first"
    const fake_cell base[] = {{1, SV_BASE, "sphere", "ok", "", 10.0}};
    const fake_cell new_[] = {{1, SV_NEW, "sphere", "ok", "", 12.0},
                              {2, SV_OTHER, "sphere", "ok", "", 10.0}};
    make_dir("sv_base");
    make_dir("sv_new");
    write_runs("sv_base", base, 1);
    write_runs("sv_new", new_, 2);
    table t;
    compare_into(&t, "sv_base", "sv_new", "save.csv");
    assert_string_equal(get(&t, SV_NEW, "verdict"), "regressed");
    assert_true(fabs(num(&t, SV_NEW, "change") - 0.2) < 1e-9);
    assert_string_equal(get(&t, SV_OTHER, "verdict"), "missing-in-base");
    table_free(&t);
}

static void fail_on_regression_exits_1_only_when_a_cell_regressed(
    void **state)
{
    char b[128], n[128], out[128];
    dir_path(b, sizeof b, "base");
    dir_path(n, sizeof n, "new");
    snprintf(out, sizeof out, "%s/gate.csv", root);
    assert_int_equal(compare(NULL, 0, b, n, "--out", out,
                             "--fail-on-regression", NULL),
                     NPR_COMPARE_EXIT_REGRESSED);
    /* a run against itself: nothing regressed */
    assert_int_equal(compare(NULL, 0, b, b, "--out", out,
                             "--fail-on-regression", NULL),
                     0);
    table t;
    table_load(&t, out);
    for (int i = 0; i < t.n; i++) {
        const char *v = t.row[i][10];
        assert_true(strcmp(v, "within-noise") == 0 ||
                    strcmp(v, "not-compared") == 0);
    }
    table_free(&t);
    /* without the flag a regression still exits 0 */
    assert_int_equal(compare(NULL, 0, b, n, "--out", out, NULL), 0);
}

static void write_env(const char *dir, const char *revision,
                      const char *lp_threads)
{
    char p[256];
    path_in(p, sizeof p, dir, "env.json");
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fprintf(f, "{\n  \"backend\": \"egl-surfaceless\",\n"
               "  \"gl_renderer\": \"llvmpipe (LLVM 15.0.6, 256 bits)\",\n"
               "  \"environment\": {\"LP_NUM_THREADS\": %s, "
               "\"GALLIUM_DRIVER\": null},\n"
               "  \"git_revision\": \"%s\",\n  \"hostname\": \"vm\"\n}\n",
            lp_threads, revision);
    fclose(f);
}

/* Every cell 10% slower, and env.json differing in the build and in
 * llvmpipe's threads: compare says both on stderr, and says nothing of a
 * shared shift when cells moved both ways (base against new). */
static void a_shift_every_cell_shares_and_env_differences_are_said(
    void **state)
{
    static const char *const specs[] = {SAME, SLOWER, FASTER, NOISY, DUPE};
    fake_cell base[5], new_[5];
    make_dir("shift_base");
    make_dir("shift_new");
    FILE *fb = open_frames("shift_base", 0), *fn = open_frames("shift_new", 0);
    for (int i = 0; i < 5; i++) {
        base[i] = (fake_cell){i + 1, specs[i], "m", "ok", "", 10.0};
        new_[i] = (fake_cell){i + 1, specs[i], "m", "ok", "", 11.0};
        put_cell_frames(fb, 0, i + 1, 1.0, 40 + (uint64_t)i);
        /* the same frames, each 10% longer */
        put_cell_frames(fn, 0, i + 1, 1.1, 40 + (uint64_t)i);
    }
    fclose(fb);
    fclose(fn);
    write_runs("shift_base", base, 5);
    write_runs("shift_new", new_, 5);
    write_env("shift_base", "aaaa", "null");
    write_env("shift_new", "bbbb", "\"0\"");

    char b[128], n[128], out[160], err[2048];
    dir_path(b, sizeof b, "shift_base");
    dir_path(n, sizeof n, "shift_new");
    snprintf(out, sizeof out, "%s/compare.csv", n);
    assert_int_equal(compare(err, sizeof err, b, n, NULL), 0);
    assert_non_null(strstr(err, "git_revision is aaaa in BASE but bbbb in "
                                "NEW"));
    assert_non_null(strstr(err, "LP_NUM_THREADS is null in BASE but 0 in "
                                "NEW"));
    assert_null(strstr(err, "hostname")); /* the same in both */
    assert_non_null(strstr(err, "5 of 5 compared cells are slower by the "
                                "noise threshold or more (median change "
                                "+10.0%)"));

    /* Mixed changes (base/new: 3 slower, 1 faster, 2 alike): no shift,
     * and runs without env.json are said to be so. */
    dir_path(b, sizeof b, "base");
    dir_path(n, sizeof n, "new");
    snprintf(out, sizeof out, "%s/compare-mixed.csv", n);
    assert_int_equal(compare(err, sizeof err, b, n, "--out", out, NULL), 0);
    assert_null(strstr(err, "compared cells are"));
    assert_non_null(strstr(err, "has no env.json"));
}

static void a_missing_dir_or_bad_argument_exits_2(void **state)
{
    char b[128], missing[128], err[2048];
    dir_path(b, sizeof b, "base");
    dir_path(missing, sizeof missing, "no-such-run");
    assert_int_equal(compare(err, sizeof err, b, missing, NULL), 2);
    /* the message names the file it could not read */
    assert_non_null(strstr(err, "no-such-run/runs.csv"));
    assert_int_equal(compare(err, sizeof err, missing, b, NULL), 2);
    assert_non_null(strstr(err, "no-such-run/runs.csv"));
    assert_int_equal(compare(NULL, 0, b, NULL), 2);
    assert_int_equal(compare(NULL, 0, NULL), 2);
    assert_int_equal(compare(NULL, 0, b, b, b, NULL), 2);
    assert_int_equal(compare(NULL, 0, b, b, "--bogus", NULL), 2);
    assert_int_equal(compare(err, sizeof err, b, b, "--noise", "abc", NULL),
                     2);
    assert_non_null(strstr(err, "--noise abc"));
    assert_int_equal(compare(NULL, 0, b, b, "--noise", NULL), 2);
    assert_int_equal(compare(NULL, 0, "--help", NULL), 0);
}

static void a_malformed_frames_csv_exits_2_naming_the_row(void **state)
{
    make_dir("bad");
    char p[256], d[128], b[128], err[2048];
    path_in(p, sizeof p, "bad", "runs.csv");
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs("cell,spec,status,ft_median_ms\n1," SAME ",ok,10\n", f);
    fclose(f);
    path_in(p, sizeof p, "bad", "frames.csv");
    f = fopen(p, "w");
    assert_non_null(f);
    fputs("cell,repetition,frame,ms\n1,0,0,10.0\n1,0,1,fast\n", f);
    fclose(f);
    dir_path(d, sizeof d, "bad");
    dir_path(b, sizeof b, "base");
    assert_int_equal(compare(err, sizeof err, b, d, NULL), 2);
    assert_non_null(strstr(err, "frames.csv: row 3"));
    assert_non_null(strstr(err, "'fast'"));
}

static void verdict_precedence_is_noise_then_p_then_sign(void **state)
{
    /* |change| below noise wins even with a tiny p */
    assert_int_equal(npr_compare_verdict(0.01, 1e-9, 0.02),
                     NPR_VERDICT_WITHIN_NOISE);
    assert_int_equal(npr_compare_verdict(-0.019, 0.0, 0.02),
                     NPR_VERDICT_WITHIN_NOISE);
    assert_int_equal(npr_compare_verdict(0.3, 0.05, 0.02),
                     NPR_VERDICT_NO_CHANGE);
    assert_int_equal(npr_compare_verdict(0.3, 0.049, 0.02),
                     NPR_VERDICT_REGRESSED);
    assert_int_equal(npr_compare_verdict(-0.3, 0.049, 0.02),
                     NPR_VERDICT_IMPROVED);
    /* no p-value: the threshold alone */
    assert_int_equal(npr_compare_verdict(0.02, NAN, 0.02),
                     NPR_VERDICT_REGRESSED);
    assert_int_equal(npr_compare_verdict(0.0, NAN, 0.0),
                     NPR_VERDICT_NO_CHANGE);
    assert_string_equal(npr_verdict_names[NPR_VERDICT_MISSING_IN_BASE],
                        "missing-in-base");
}

/* ---- env.json --------------------------------------------------------- */

static void env_json_parses_and_escapes_any_command_line(void **state)
{
    char path[128], script[128], cmd[512];
    snprintf(path, sizeof path, "%s/env.json", root);
    snprintf(script, sizeof script, "%s/check_env.py", root);
    char *argv[] = {"nprbench", "run", "a\"b\\c\nd\te\x01" "f",
                    "caf\xc3\xa9", "bad\xff" "byte", NULL};
    char start[NPR_ENV_TIME_LEN];
    npr_env_format_time(1714566896, start);
    assert_string_equal(start, "2024-05-01T12:34:56Z");
    npr_env_info info = {
        .backend = "egl-surfaceless",
        .gl_renderer = "llvmpipe (LLVM 15.0.6, 256 bits)",
        .argc = 5,
        .argv = argv,
        .start_time = start,
        .malloc_tuning = "mmap_threshold=33554432",
    };
    setenv("LP_NUM_THREADS", "3", 1);
    unsetenv("GALLIUM_DRIVER");
    assert_int_equal(npr_env_write(path, &info), 0);

    FILE *f = fopen(script, "w");
    assert_non_null(f);
    fputs("import json, sys\n"
          "d = json.load(open(sys.argv[1], encoding='utf-8'))\n"
          "assert d['command_line'] == ['nprbench', 'run', "
          "'a\"b\\\\c\\nd\\te\\x01f', 'caf\\u00e9', 'bad\\ufffdbyte'], "
          "d['command_line']\n"
          "assert d['environment'] == {'LP_NUM_THREADS': '3', "
          "'GALLIUM_DRIVER': None}, d['environment']\n"
          "assert d['gl_vendor'] is None and d['gl_version'] is None\n"
          "assert d['backend'] == 'egl-surfaceless'\n"
          "assert isinstance(d['cpu_count'], int) and d['cpu_count'] >= 1\n"
          "assert d['git_dirty'] in (True, False, None)\n"
          "r = d['git_revision']\n"
          "assert r == 'unknown' or (len(r) == 40 and "
          "all(c in '0123456789abcdef' for c in r)), r\n",
          f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "python3 '%s' '%s'", script, path);
    assert_int_equal(system(cmd), 0);

    /* and by substring, the values as written */
    f = fopen(path, "r");
    assert_non_null(f);
    char text[8192];
    size_t got = fread(text, 1, sizeof text - 1, f);
    text[got] = '\0';
    fclose(f);
    assert_non_null(strstr(text, "\"start_time\": \"2024-05-01T12:34:56Z\""));
    assert_non_null(strstr(text, "\"a\\\"b\\\\c\\nd\\te\\u0001f\""));
    assert_non_null(strstr(text, "\"bad\\ufffdbyte\""));
    assert_non_null(strstr(text, "\"caf\xc3\xa9\""));
    assert_non_null(strstr(text, "\"GALLIUM_DRIVER\": null"));
    assert_non_null(strstr(text, "\"build_type\": \"" NPR_BUILD_TYPE "\""));
    assert_non_null(strstr(text, "\"compiler\": \"" NPR_COMPILER "\""));
    assert_non_null(strstr(text, "\"hostname\": \""));
    unsetenv("LP_NUM_THREADS");
}

static void env_json_of_a_zero_info_writes_nulls(void **state)
{
    char path[128], cmd[256];
    snprintf(path, sizeof path, "%s/env0.json", root);
    npr_env_info info = {0};
    assert_int_equal(npr_env_write(path, &info), 0);
    snprintf(cmd, sizeof cmd,
             "python3 -c 'import json,sys; d = json.load(open(sys.argv[1]));"
             " assert d[\"backend\"] is None and d[\"command_line\"] == []'"
             " '%s'", path);
    assert_int_equal(system(cmd), 0);
    /* an unwritable path fails with errno */
    snprintf(path, sizeof path, "%s/no-such-dir/env.json", root);
    assert_int_equal(npr_env_write(path, &info), -1);
    assert_int_equal(errno, ENOENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(identical_frame_times_are_within_noise),
        cmocka_unit_test(twenty_percent_slower_is_a_significant_regression),
        cmocka_unit_test(twenty_percent_faster_is_an_improvement),
        cmocka_unit_test(a_large_change_lost_in_spread_is_no_change),
        cmocka_unit_test(cells_in_one_run_only_are_reported_missing),
        cmocka_unit_test(a_failed_cell_is_not_compared_and_says_why),
        cmocka_unit_test(save_and_cell_timeout_do_not_keep_cells_apart),
        cmocka_unit_test(duplicate_specs_pair_in_order),
        cmocka_unit_test(without_frames_csv_change_comes_from_ft_median),
        cmocka_unit_test(
            fail_on_regression_exits_1_only_when_a_cell_regressed),
        cmocka_unit_test(
            a_shift_every_cell_shares_and_env_differences_are_said),
        cmocka_unit_test(a_missing_dir_or_bad_argument_exits_2),
        cmocka_unit_test(a_malformed_frames_csv_exits_2_naming_the_row),
        cmocka_unit_test(verdict_precedence_is_noise_then_p_then_sign),
        cmocka_unit_test(env_json_parses_and_escapes_any_command_line),
        cmocka_unit_test(env_json_of_a_zero_info_writes_nulls),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
