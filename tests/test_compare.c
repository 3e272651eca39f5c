/*
 * `nprbench compare` on constructed run directories whose answers are
 * known from how they were built. The repetition is the unit: every
 * repetition 10% slower with little spread is a regression whose interval
 * holds +10%; identical repetitions are within noise; 3 repetitions a side
 * give no interval; frames tightly clustered inside repetitions that vary
 * (which a test over frames calls a change) give no confident verdict;
 * --normalize takes cells relative to the shift they share and still
 * finds the one cell that moved more; a no-change says how many
 * repetitions would tell. Also: cells are matched by spec whatever their
 * order and whatever their save=, cell_timeout=, base=, target= and
 * repeat_max=; cells in one run only are reported missing; runs without
 * frames.csv fall back to ft_median_ms; the exit status follows
 * --fail-on-regression and bad input; stderr says where the runs'
 * env.json differ and when every cell moved the same way; the table
 * labels cells instead of printing specs. And env.json, the other file
 * that describes a run: it parses as JSON, whatever bytes the command
 * line holds.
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
#include "stats.h"
#include "table.h"
#include "tmp_test.h"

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

/* nreps repetitions (numbered from 1, as runs number them) of nframes
 * frames each, repetition r's frames spread uniformly over rep_ms[r] * (1
 * +- fspread / 2); each frame also goes to keep[] when keep is not NULL. */
static void put_reps(FILE *f, int rev, int cell, const double *rep_ms,
                     int nreps, int nframes, double fspread, uint64_t seed,
                     double *keep)
{
    for (int r = 0; r < nreps; r++)
        for (int fr = 0; fr < nframes; fr++) {
            double ms = rep_ms[r] * (1.0 + fspread * (uniform01(&seed) - 0.5));
            if (keep)
                *keep++ = ms;
            put_frame(f, rev, cell, r + 1, fr, ms);
        }
}

enum { REPS = 6 };

/* nreps repetitions of 20 frames: scale * 10 ms, each repetition's level
 * within +-0.25% and its frames within +-1% of it, from seed. */
static void put_cell_frames_n(FILE *f, int rev, int cell, double scale,
                              uint64_t seed, int nreps)
{
    double rep[64];
    for (int r = 0; r < nreps; r++)
        rep[r] = scale * 10.0 * (1.0 + 0.005 * (uniform01(&seed) - 0.5));
    put_reps(f, rev, cell, rep, nreps, 20, 0.02, seed, NULL);
}

static void put_cell_frames(FILE *f, int rev, int cell, double scale,
                            uint64_t seed)
{
    put_cell_frames_n(f, rev, cell, scale, seed, REPS);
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
        {3, SLOWER, "torus", "ok", "", 11.0},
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

    /* Repetitions spread over +-20%, NEW's 5% slower than BASE's in
     * another order: a change past the noise threshold that the spread
     * hides. Their frames are tight. */
    const double noisy_base[REPS] = {8, 9, 10, 11, 12, 9.5};
    const double noisy_new[REPS] = {11.55, 8.4, 12.6, 9.975, 10.5, 9.45};

    FILE *f = open_frames("base", 0);
    put_cell_frames(f, 0, 1, 1.0, 11);
    put_cell_frames(f, 0, 2, 1.0, 12);
    put_cell_frames(f, 0, 3, 1.0, 13);
    put_reps(f, 0, 4, noisy_base, REPS, 20, 0.002, 14, NULL);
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
    put_cell_frames(f, 1, 3, 1.1, 23); /* SLOWER: 10% more time */
    put_cell_frames(f, 1, 4, 1.0, 11); /* SAME: the very same frames */
    put_reps(f, 1, 5, noisy_new, REPS, 20, 0.002, 25, NULL);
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
    if (tmp_test_make(root, sizeof root, "/tmp", "nprbench-test-compare"))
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

static char out_text[32768]; /* the last compare's stdout */

static void slurp(const char *path, char *buf, size_t n)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    size_t got = fread(buf, 1, n - 1, f);
    buf[got] = '\0';
    fclose(f);
}

/* npr_compare_main on the NULL-terminated arguments, with stderr kept in
 * errbuf (when not NULL) and stdout in out_text. */
static int compare(char *errbuf, size_t n, ...)
{
    char *argv[16];
    int argc = 0;
    va_list ap;
    va_start(ap, n);
    for (const char *a; (a = va_arg(ap, const char *)) != NULL;)
        argv[argc++] = (char *)a;
    va_end(ap);

    char errpath[128], outpath[128];
    snprintf(errpath, sizeof errpath, "%s/stderr.txt", root);
    snprintf(outpath, sizeof outpath, "%s/stdout.txt", root);
    fflush(stdout);
    fflush(stderr);
    int saved_err = dup(2), saved_out = dup(1);
    int fd = open(errpath, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    int fo = open(outpath, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    assert_true(saved_err >= 0 && saved_out >= 0 && fd >= 0 && fo >= 0);
    dup2(fd, 2);
    dup2(fo, 1);
    close(fd);
    close(fo);
    int rc = npr_compare_main(argc, argv);
    fflush(stderr);
    fflush(stdout);
    dup2(saved_err, 2);
    dup2(saved_out, 1);
    close(saved_err);
    close(saved_out);

    char tmp[4096];
    slurp(errpath, tmp, sizeof tmp);
    slurp(outpath, out_text, sizeof out_text);
    fputs(out_text, stdout); /* still shown in the test's log */
    fputs(tmp, stderr);
    if (errbuf)
        snprintf(errbuf, n, "%s", tmp);
    return rc;
}

static void dir_path(char *out, size_t n, const char *dir)
{
    snprintf(out, n, "%s/%s", root, dir);
}

enum { NCOLS = 17, MAXROWS = 32 };

typedef struct table {
    char **header;
    int nh, n;
    char **row[MAXROWS];
    int nf[MAXROWS];
} table;

static void table_load(table *t, const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        fail_msg("cannot read %s", path);
    memset(t, 0, sizeof *t);
    t->nh = npr_csv_read_row(f, &t->header);
    assert_int_equal(t->nh, NCOLS);
    while (t->n < MAXROWS &&
           (t->nf[t->n] = npr_csv_read_row(f, &t->row[t->n])) > 0)
        t->n++;
    fclose(f);
}

static void table_free(table *t)
{
    npr_csv_free_row(t->header, t->nh);
    for (int i = 0; i < t->n; i++)
        npr_csv_free_row(t->row[i], t->nf[i]);
}

static int col_of(const table *t, const char *col)
{
    for (int i = 0; i < t->nh; i++)
        if (strcmp(t->header[i], col) == 0)
            return i;
    fail_msg("compare.csv has no column %s", col);
    return -1;
}

/* Field `col` of the k-th (0-based) row whose spec is `spec`. */
static const char *get_k(const table *t, const char *spec, int k,
                         const char *col)
{
    int c = col_of(t, col);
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
 * `file`, read back into t; compare must exit 0. extra: one more
 * argument, or NULL. */
static void compare_into_with(table *t, const char *base, const char *new_,
                              const char *file, const char *extra)
{
    char b[128], n[128], out[160];
    dir_path(b, sizeof b, base);
    dir_path(n, sizeof n, new_);
    snprintf(out, sizeof out, "%s/%s", root, file);
    assert_int_equal(compare(NULL, 0, b, n, "--out", out, extra, NULL), 0);
    table_load(t, out);
}

static void compare_into(table *t, const char *base, const char *new_,
                         const char *file)
{
    compare_into_with(t, base, new_, file, NULL);
}

static void compare_base_new(table *t)
{
    compare_into(t, "base", "new", "new/compare.csv");
}

/* A verdict that claims nothing: the data cannot tell, or the change is
 * too small to matter. */
static int not_confident(const char *verdict)
{
    return strcmp(verdict, "no-change") == 0 ||
           strcmp(verdict, "within-noise") == 0;
}

/* ---- the verdicts ----------------------------------------------------- */

static void identical_repetitions_are_within_noise(void **state)
{
    table t;
    compare_base_new(&t);
    assert_string_equal(get(&t, SAME, "verdict"), "within-noise");
    assert_true(fabs(num(&t, SAME, "change")) < 1e-9);
    double lo = num(&t, SAME, "change_ci_lo"), hi = num(&t, SAME,
                                                        "change_ci_hi");
    assert_true(lo <= 0.0 && 0.0 <= hi);
    assert_true(lo >= -0.02 && hi <= 0.02);
    assert_true(num(&t, SAME, "p_value") >= 0.05);
    assert_true(num(&t, SAME, "base_reps") == REPS);
    assert_true(num(&t, SAME, "new_reps") == REPS);
    assert_string_equal(get(&t, SAME, "normalized"), "0");
    assert_string_equal(get(&t, SAME, "model"), "sphere");
    assert_string_equal(get(&t, SAME, "shade"), "gooch.vertex");
    assert_string_equal(get(&t, SAME, "lines"), "none");
    table_free(&t);
}

static void every_repetition_ten_percent_slower_is_a_regression(void **state)
{
    table t;
    compare_base_new(&t);
    assert_string_equal(get(&t, SLOWER, "verdict"), "regressed");
    double change = num(&t, SLOWER, "change");
    double lo = num(&t, SLOWER, "change_ci_lo");
    double hi = num(&t, SLOWER, "change_ci_hi");
    assert_true(lo <= change && change <= hi);
    assert_true(lo > 0.0);
    assert_true(0.08 <= lo && hi <= 0.12);
    assert_true(num(&t, SLOWER, "p_value") < 0.05);
    /* medians of the repetition medians: ~10 ms and ~11 */
    assert_true(fabs(num(&t, SLOWER, "base_median_ms") - 10.0) < 0.05);
    assert_true(fabs(num(&t, SLOWER, "new_median_ms") - 11.0) < 0.06);
    assert_string_equal(get(&t, SLOWER, "note"), "");
    assert_string_equal(get(&t, SLOWER, "reps_needed"), "");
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
    assert_true(num(&t, FASTER, "change_ci_hi") < -0.02);
    assert_true(num(&t, FASTER, "p_value") < 0.05);
    table_free(&t);
}

/* Repetitions over +-20%, NEW 5% slower: past the noise threshold, but
 * the spread cannot tell; the note says how many repetitions would, the
 * same number as the reps_needed column, more than there are. */
static void a_change_lost_in_spread_says_how_many_reps_would_tell(
    void **state)
{
    table t;
    compare_base_new(&t);
    assert_string_equal(get(&t, NOISY, "verdict"), "no-change");
    double lo = num(&t, NOISY, "change_ci_lo");
    double hi = num(&t, NOISY, "change_ci_hi");
    assert_true(lo < -0.02 && hi > 0.02);
    double need = num(&t, NOISY, "reps_needed");
    assert_true(need > REPS);
    char want[64];
    snprintf(want, sizeof want, "about %s a side would tell",
             get(&t, NOISY, "reps_needed"));
    assert_non_null(strstr(get(&t, NOISY, "note"), want));
    assert_non_null(strstr(get(&t, NOISY, "note"), "cannot tell"));
    table_free(&t);
}

/* 3 repetitions a side, 10% slower with no spread to speak of: still no
 * interval, and the note says why in numbers. */
static void three_repetitions_a_side_give_no_interval(void **state)
{
#define FEW "model=sphere:shade=gooch.vertex:size=96x96"
    const fake_cell base[] = {{1, FEW, "sphere", "ok", "", 10.0}};
    const fake_cell new_[] = {{1, FEW, "sphere", "ok", "", 11.0}};
    make_dir("few_base");
    make_dir("few_new");
    write_runs("few_base", base, 1);
    write_runs("few_new", new_, 1);
    FILE *f = open_frames("few_base", 0);
    put_cell_frames_n(f, 0, 1, 1.0, 31, 3);
    fclose(f);
    f = open_frames("few_new", 0);
    put_cell_frames_n(f, 0, 1, 1.1, 32, 3);
    fclose(f);
    table t;
    compare_into(&t, "few_base", "few_new", "few.csv");
    assert_string_equal(get(&t, FEW, "verdict"), "no-change");
    assert_string_equal(get(&t, FEW, "change_ci_lo"), "");
    assert_string_equal(get(&t, FEW, "change_ci_hi"), "");
    assert_string_equal(get(&t, FEW, "p_value"), "");
    assert_true(fabs(num(&t, FEW, "change") - 0.1) < 0.01);
    assert_true(num(&t, FEW, "base_reps") == 3);
    assert_true(num(&t, FEW, "new_reps") == 3);
    char want[128];
    snprintf(want, sizeof want,
             "too few repetitions for a 95%% interval: 3 and 3, needs %zu a "
             "side", npr_unpaired_min_n(NPR_LEVEL));
    assert_non_null(strstr(get(&t, FEW, "note"), want));
    assert_true(num(&t, FEW, "reps_needed") >=
                (double)npr_unpaired_min_n(NPR_LEVEL));
    table_free(&t);
}

/* Frames within each repetition within +-0.05%, repetitions over +-10%,
 * NEW's 4% slower: a test over frames (600 against 600) rejects, one over
 * repetitions cannot tell. */
static void tight_frames_in_varying_repetitions_are_not_a_verdict(
    void **state)
{
#define DRIFT "model=sphere:shade=gooch.vertex:size=80x80"
    const double rb[REPS] = {9.0, 9.5, 10.0, 10.5, 11.0, 9.7};
    double rn[REPS];
    const double shape[REPS] = {0.92, 1.08, 0.97, 1.02, 1.06, 0.95};
    for (int r = 0; r < REPS; r++)
        rn[r] = 10.4 * shape[r];
    enum { FR = 100 };
    static double fb[REPS * FR], fn[REPS * FR];
    const fake_cell base[] = {{1, DRIFT, "sphere", "ok", "", 10.0}};
    const fake_cell new_[] = {{1, DRIFT, "sphere", "ok", "", 10.4}};
    make_dir("drift_base");
    make_dir("drift_new");
    write_runs("drift_base", base, 1);
    write_runs("drift_new", new_, 1);
    FILE *f = open_frames("drift_base", 0);
    put_reps(f, 0, 1, rb, REPS, FR, 0.001, 41, fb);
    fclose(f);
    f = open_frames("drift_new", 0);
    put_reps(f, 0, 1, rn, REPS, FR, 0.001, 42, fn);
    fclose(f);

    /* what a comparison over frames would have said */
    double u, p_frames;
    assert_int_equal(npr_mann_whitney_u(fn, REPS * FR, fb, REPS * FR, &u,
                                        &p_frames),
                     0);
    assert_true(p_frames < 0.05);

    table t;
    compare_into(&t, "drift_base", "drift_new", "drift.csv");
    const char *v = get(&t, DRIFT, "verdict");
    assert_string_equal(v, "no-change");
    assert_true(num(&t, DRIFT, "p_value") >= 0.05);
    assert_true(num(&t, DRIFT, "change_ci_lo") < 0.0);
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
    assert_true(num(&t, ONLY_NEW, "new_reps") == REPS);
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

/* The terminal table names cells by their labels (what sets each apart),
 * not by the whole spec, which stays in compare.csv. */
static void the_table_labels_cells_instead_of_printing_specs(void **state)
{
    table t;
    compare_base_new(&t);
    assert_null(strstr(out_text, SLOWER));
    assert_null(strstr(out_text, SAME));
    assert_non_null(strstr(out_text, "model=torus"));
    assert_non_null(strstr(out_text, "regressed"));
    assert_string_equal(get(&t, SLOWER, "spec"), SLOWER);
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

/* save=, cell_timeout=, ratio_base=, target= and repeat_max= change
 * nothing timed: cells that differ only there are one cell (20% slower:
 * regressed), a run from before ratio_base=, target= and repeat_max= existed
 * matches one after, and a cell that differs in size= is still another
 * one. */
static void untimed_keys_do_not_keep_cells_apart(void **state)
{
    (void)state;
#define SV_BASE "model=sphere:shade=gooch.vertex:save=none:cell_timeout=120"
#define SV_NEW                                                               \
    "model=sphere:shade=gooch.vertex:save=first:cell_timeout=60:"            \
    "ratio_base=auto:target=3:repeat_max=30"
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
                     NPR_EXIT_REGRESSED);
    /* a run against itself: nothing regressed or improved */
    assert_int_equal(compare(NULL, 0, b, b, "--out", out,
                             "--fail-on-regression", NULL),
                     0);
    table t;
    table_load(&t, out);
    int c = col_of(&t, "verdict");
    for (int i = 0; i < t.n; i++) {
        const char *v = t.row[i][c];
        assert_true(not_confident(v) || strcmp(v, "not-compared") == 0);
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
 * llvmpipe's threads: compare says both on stderr, names the shift as one
 * the cells share, and says nothing of a shared shift when cells moved
 * both ways (base against new). */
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

    char b[128], n[128], out[160], err[4096];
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
                                "noise threshold or more: a shift the cells "
                                "share (median change +10.0%)"));
    assert_non_null(strstr(err, "A change every cell shares is more often "
                                "the machine's speed than the variants"));

    /* Mixed changes (base/new: 3 slower, 1 faster, 2 alike): no shift,
     * and runs without env.json are said to be so. */
    dir_path(b, sizeof b, "base");
    dir_path(n, sizeof n, "new");
    snprintf(out, sizeof out, "%s/compare-mixed.csv", n);
    assert_int_equal(compare(err, sizeof err, b, n, "--out", out, NULL), 0);
    assert_null(strstr(err, "compared cells are"));
    assert_non_null(strstr(err, "has no env.json"));
}

/* 20 cells: 19 of them 10% slower in NEW, one 30% slower. Without
 * --normalize every one regressed; with it, the shared shift is near
 * +10%, the one cell is still regressed (about 18% beyond the others) and
 * the rest claim nothing. */
static void normalize_finds_the_cell_that_moved_beyond_the_shared_shift(
    void **state)
{
    enum { K = 20 };
    static char specs[K][80];
    fake_cell base[K], new_[K];
    make_dir("norm_base");
    make_dir("norm_new");
    FILE *fb = open_frames("norm_base", 0), *fn = open_frames("norm_new", 0);
    for (int i = 0; i < K; i++) {
        snprintf(specs[i], sizeof specs[i],
                 "model=sphere:shade=gooch.vertex:size=%dx%d", 64 + 8 * i,
                 64 + 8 * i);
        base[i] = (fake_cell){i + 1, specs[i], "sphere", "ok", "", 10.0};
        new_[i] = (fake_cell){i + 1, specs[i], "sphere", "ok", "", 11.0};
        put_cell_frames(fb, 0, i + 1, 1.0, 60 + (uint64_t)i);
        put_cell_frames(fn, 0, i + 1, i == K - 1 ? 1.3 : 1.1,
                        80 + (uint64_t)i);
    }
    fclose(fb);
    fclose(fn);
    write_runs("norm_base", base, K);
    write_runs("norm_new", new_, K);

    table t;
    compare_into(&t, "norm_base", "norm_new", "raw.csv");
    for (int i = 0; i < K; i++) {
        assert_string_equal(get(&t, specs[i], "verdict"), "regressed");
        assert_string_equal(get(&t, specs[i], "normalized"), "0");
    }
    table_free(&t);

    char b[128], n[128], out[160], err[4096];
    dir_path(b, sizeof b, "norm_base");
    dir_path(n, sizeof n, "norm_new");
    snprintf(out, sizeof out, "%s/norm.csv", root);
    assert_int_equal(compare(err, sizeof err, b, n, "--out", out,
                             "--normalize", NULL),
                     0);
    table_load(&t, out);
    assert_string_equal(get(&t, specs[K - 1], "verdict"), "regressed");
    assert_true(num(&t, specs[K - 1], "change_ci_lo") > 0.02);
    assert_true(fabs(num(&t, specs[K - 1], "raw_change") - 0.3) < 0.01);
    for (int i = 0; i < K - 1; i++) {
        assert_true(not_confident(get(&t, specs[i], "verdict")));
        assert_string_equal(get(&t, specs[i], "normalized"), "1");
        double lo = num(&t, specs[i], "change_ci_lo");
        double hi = num(&t, specs[i], "change_ci_hi");
        double c = num(&t, specs[i], "change");
        assert_true(lo <= c && c <= hi);
        assert_true(fabs(num(&t, specs[i], "raw_change") - 0.1) < 0.01);
    }
    table_free(&t);

    /* the shared shift, as stderr and stdout state it */
    const char *at = strstr(err, "the cells share a shift of ");
    assert_non_null(at);
    double shared = strtod(at + strlen("the cells share a shift of "), NULL);
    assert_true(fabs(shared - 10.0) < 1.0);
    assert_non_null(strstr(err, "tau = "));
    at = strstr(out_text, "shift the cells share, ");
    assert_non_null(at);
    shared = strtod(at + strlen("shift the cells share, "), NULL);
    assert_true(fabs(shared - 10.0) < 1.0);
    assert_non_null(strstr(out_text, "tau "));
}

static void a_missing_dir_or_bad_argument_exits_2(void **state)
{
    char b[128], missing[128], err[4096];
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
    assert_non_null(strstr(out_text, "Hodges-Lehmann"));
}

static void a_malformed_frames_csv_exits_2_naming_the_row(void **state)
{
    make_dir("bad");
    char p[256], d[128], b[128], err[4096];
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
    assert_non_null(strstr(err, "frames.csv: line 3"));
    assert_non_null(strstr(err, "'fast'"));
}

/* path holding text, read back as a table: returns npr_table_read's
 * status, the rows into *rows. */
static int read_text(const char *name, const char *text, size_t *rows,
                     char *err, size_t errlen)
{
    make_dir("torn");
    char p[256];
    path_in(p, sizeof p, "torn", name);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    npr_table t;
    int rc = npr_table_read(p, &t, err, errlen);
    *rows = t.nrows;
    npr_table_free(&t);
    return rc;
}

/* A torn last line (no newline, or too few fields at the end: what a
 * killed or full-disk writer leaves) is left out and the whole rows kept;
 * a bad line elsewhere, or a last line with too many fields, is still an
 * error naming the row. */
static void a_torn_last_line_is_left_out_and_the_rest_kept(void **state)
{
    (void)state;
    char err[512];
    size_t rows;
    assert_int_equal(read_text("a.csv", "a,b,c\n1,2,3\n4,5,6\n7,8", &rows,
                               err, sizeof err), 0);
    assert_int_equal(rows, 2);
    assert_int_equal(read_text("b.csv", "a,b,c\n1,2,3\n4,5", &rows, err,
                               sizeof err), 0);
    assert_int_equal(rows, 1);
    /* too few fields but its newline written: still the file's end */
    assert_int_equal(read_text("c.csv", "a,b,c\n1,2,3\n4,\n", &rows, err,
                               sizeof err), 0);
    assert_int_equal(rows, 1);
    /* whole fields but no newline: the last field may be cut */
    assert_int_equal(read_text("d.csv", "a,b,c\n1,2,3\n4,5,6", &rows, err,
                               sizeof err), 0);
    assert_int_equal(rows, 1);
    /* an unclosed quote at the end */
    assert_int_equal(read_text("e.csv", "a,b,c\n1,2,3\n4,\"x", &rows, err,
                               sizeof err), 0);
    assert_int_equal(rows, 1);
    /* a blank last line is no tear: nothing left out */
    assert_int_equal(read_text("h.csv", "a,b,c\n1,2,3\n4,5,6\n\n", &rows,
                               err, sizeof err), 0);
    assert_int_equal(rows, 2);
    /* a short line in the middle is an error */
    assert_int_equal(read_text("f.csv", "a,b,c\n1,2\n4,5,6\n", &rows, err,
                               sizeof err), -1);
    assert_non_null(
        strstr(err, "f.csv: line 2: 2 fields, but the header has 3"));
    /* too many fields at the end is no tear */
    assert_int_equal(read_text("g.csv", "a,b,c\n1,2,3\n4,5,6,7\n", &rows,
                               err, sizeof err), -1);
    assert_non_null(strstr(err, "g.csv: line 3: 4 fields"));
}

static void verdict_needs_the_test_and_the_whole_interval(void **state)
{
    /* rejected, and all of the interval past the threshold */
    assert_int_equal(npr_compare_verdict(0.03, 0.05, 0.01, 0.02),
                     NPR_VERDICT_REGRESSED);
    assert_int_equal(npr_compare_verdict(-0.05, -0.03, 0.01, 0.02),
                     NPR_VERDICT_IMPROVED);
    /* not rejected: cannot tell, however far the interval */
    assert_int_equal(npr_compare_verdict(0.03, 0.05, 0.05, 0.02),
                     NPR_VERDICT_NO_CHANGE);
    /* rejected, but the interval reaches inside the threshold */
    assert_int_equal(npr_compare_verdict(0.01, 0.05, 0.001, 0.02),
                     NPR_VERDICT_NO_CHANGE);
    /* the whole interval inside: too small to matter, even if real */
    assert_int_equal(npr_compare_verdict(0.005, 0.015, 1e-6, 0.02),
                     NPR_VERDICT_WITHIN_NOISE);
    assert_int_equal(npr_compare_verdict(-0.02, 0.02, 0.9, 0.02),
                     NPR_VERDICT_WITHIN_NOISE);
    /* wider than the threshold both ways */
    assert_int_equal(npr_compare_verdict(-0.03, 0.03, 0.9, 0.02),
                     NPR_VERDICT_NO_CHANGE);
    /* no interval */
    assert_int_equal(npr_compare_verdict(NAN, NAN, 0.001, 0.02),
                     NPR_VERDICT_NO_CHANGE);
    /* no test (ft_median_ms): the threshold alone */
    assert_int_equal(npr_compare_verdict(0.021, 0.021, NAN, 0.02),
                     NPR_VERDICT_REGRESSED);
    assert_int_equal(npr_compare_verdict(0.02, 0.02, NAN, 0.02),
                     NPR_VERDICT_WITHIN_NOISE);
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
          "assert d['tone_sigma_px'] == 1.5, d['tone_sigma_px']\n"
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
        cmocka_unit_test(identical_repetitions_are_within_noise),
        cmocka_unit_test(every_repetition_ten_percent_slower_is_a_regression),
        cmocka_unit_test(twenty_percent_faster_is_an_improvement),
        cmocka_unit_test(
            a_change_lost_in_spread_says_how_many_reps_would_tell),
        cmocka_unit_test(three_repetitions_a_side_give_no_interval),
        cmocka_unit_test(
            tight_frames_in_varying_repetitions_are_not_a_verdict),
        cmocka_unit_test(cells_in_one_run_only_are_reported_missing),
        cmocka_unit_test(a_failed_cell_is_not_compared_and_says_why),
        cmocka_unit_test(untimed_keys_do_not_keep_cells_apart),
        cmocka_unit_test(duplicate_specs_pair_in_order),
        cmocka_unit_test(the_table_labels_cells_instead_of_printing_specs),
        cmocka_unit_test(without_frames_csv_change_comes_from_ft_median),
        cmocka_unit_test(
            fail_on_regression_exits_1_only_when_a_cell_regressed),
        cmocka_unit_test(
            a_shift_every_cell_shares_and_env_differences_are_said),
        cmocka_unit_test(
            normalize_finds_the_cell_that_moved_beyond_the_shared_shift),
        cmocka_unit_test(a_missing_dir_or_bad_argument_exits_2),
        cmocka_unit_test(a_malformed_frames_csv_exits_2_naming_the_row),
        cmocka_unit_test(a_torn_last_line_is_left_out_and_the_rest_kept),
        cmocka_unit_test(verdict_needs_the_test_and_the_whole_interval),
        cmocka_unit_test(env_json_parses_and_escapes_any_command_line),
        cmocka_unit_test(env_json_of_a_zero_info_writes_nulls),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
