/*
 * `nprbench run --resume DIR` (harness/resume.h), and the signals that
 * stop a run (harness/run.c), through the real binary: a run killed with
 * SIGKILL mid-repetition, mid-capture and between rounds, then resumed,
 * holds what an uninterrupted run of the same spec holds (the same rows,
 * repetitions, rounds, frames counted and captures byte for byte), but
 * for the columns that are clocks and the resume mark.
 */
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "exit_codes.h"
#include "runs_csv.h"
#include "runs_test.h"
#include "table.h"
#include "tmp_test.h"

static char tmpdir[256];

/* Four cells in rounds: their repetitions and capture passes take long
 * enough (a child each) for a kill to land where it is aimed. */
#define SPEC                                                                 \
    "model=cube,sphere:shade=gooch.vertex,cel.texture:frames=30:"            \
    "warmup=0:repeat=4:size=64x64:captures=3:save=first"

/* The uninterrupted run every resumed one is held to, made once. */
static char full[512];

static int sh(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int sh(const char *fmt, ...)
{
    char cmd[8192];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

static int file_has(const char *path, const char *s)
{
    char *text = npr_file_slurp(path);
    int has = text && strstr(text, s);
    free(text);
    return has;
}

/* Starts `nprbench run -b SPEC --out out [flag...]` (flag NULL-ended,
 * or NULL), waits until its stderr holds `when` (its progress line for
 * the unit aimed at), sends it each of sigs (0-terminated) 20 ms apart,
 * and returns its wait status. */
static int stop_run(const char *out, const char *const *flag,
                    const char *when, const int *sigs)
{
    char log[600];
    snprintf(log, sizeof log, "%s.stderr", out);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        freopen("/dev/null", "w", stdout);
        freopen(log, "w", stderr);
        const char *argv[16] = {"nprbench", "run", "-b", SPEC, "--out", out};
        for (int k = 0; flag && flag[k] && k < 9; k++)
            argv[6 + k] = flag[k];
        execv(NPR_BINARY, (char **)argv);
        _exit(127);
    }
    struct timespec tick = {0, 5 * 1000 * 1000};
    for (int i = 0; i < 12000 && !file_has(log, when); i++)
        nanosleep(&tick, NULL);
    struct timespec gap = {0, 20 * 1000 * 1000};
    for (const int *s = sigs; *s; s++) {
        kill(pid, *s);
        nanosleep(&gap, NULL);
    }
    int st;
    waitpid(pid, &st, 0);
    return st;
}

/* The columns that are clocks (or follow from them), the resume mark,
 * and the two that say what this process did first: model_source (the
 * first run fills the mesh cache that the resume reads) and built (the
 * derived data a cell built, not found built by a cell before it in the
 * same process). Every other column of a resumed run's row is the
 * uninterrupted run's. */
static int is_clock(const char *col)
{
    static const char *const clock[] = {
        "fps", "fps_ci_lo", "fps_ci_hi", "rep_fps", "cpu_ms", "gpu_ms",
        "load_ms", "prep_ms", "setup_ms", "lod_ms", "pareto", "resumed",
        "model_source", "built"};
    if (strncmp(col, "ft_", 3) == 0)
        return 1;
    for (size_t i = 0; i < sizeof clock / sizeof clock[0]; i++)
        if (strcmp(col, clock[i]) == 0)
            return 1;
    return 0;
}

static int by_text(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Some columns of every row of a CSV file, each row's joined by commas,
 * sorted: what two runs must share whatever order they wrote rows in. */
static char **rows_of(const char *path, const char *const *cols, size_t *n)
{
    npr_table t;
    char err[800];
    if (npr_table_read(path, &t, err, sizeof err) != 0)
        fail_msg("%s", err);
    char **out = calloc(t.nrows + 1, sizeof *out);
    assert_non_null(out);
    for (size_t r = 0; r < t.nrows; r++) {
        char line[512] = "";
        for (int k = 0; cols[k]; k++) {
            int c = npr_table_col(&t, cols[k]);
            assert_true(c >= 0);
            snprintf(line + strlen(line), sizeof line - strlen(line), "%s,",
                     npr_table_get(&t, r, c));
        }
        out[r] = strdup(line);
    }
    *n = t.nrows;
    qsort(out, *n, sizeof *out, by_text);
    npr_table_free(&t);
    return out;
}

static void same_rows(const char *a, const char *b, const char *file,
                      const char *const *cols)
{
    char pa[600], pb[600];
    snprintf(pa, sizeof pa, "%s/%s", a, file);
    snprintf(pb, sizeof pb, "%s/%s", b, file);
    size_t na, nb;
    char **ra = rows_of(pa, cols, &na), **rb = rows_of(pb, cols, &nb);
    if (na != nb)
        fail_msg("%s has %zu rows, %s %zu", pa, na, pb, nb);
    for (size_t i = 0; i < na; i++)
        if (strcmp(ra[i], rb[i]) != 0)
            fail_msg("%s and %s differ: %s against %s", pa, pb, ra[i], rb[i]);
    for (size_t i = 0; i < na; i++) {
        free(ra[i]);
        free(rb[i]);
    }
    free(ra);
    free(rb);
}

/* A resumed run against the uninterrupted one: runs.csv's non-clock
 * columns cell by cell, reps.csv's repetitions with their rounds and
 * frame counts, frames.csv's frames, and the captured frames' files. */
static void same_as_full(const char *out)
{
    npr_table a, b;
    runs_test_read(full, &a);
    runs_test_read(out, &b);
    assert_int_equal(a.nrows, 4);
    assert_int_equal(b.nrows, a.nrows);
    for (size_t r = 0; r < a.nrows; r++)
        for (int c = 0; c < NPR_RUNS_COLUMN_COUNT; c++)
            if (!is_clock(npr_runs_column_names[c]) &&
                strcmp(a.rows[r][c], b.rows[r][c]) != 0)
                fail_msg("cell %s, %s: %s uninterrupted, %s resumed",
                         a.rows[r][0], npr_runs_column_names[c],
                         a.rows[r][c], b.rows[r][c]);
    npr_table_free(&a);
    npr_table_free(&b);
    static const char *const reps[] = {"cell", "repetition", "round",
                                       "frames", "faces_drawn", NULL};
    static const char *const frames[] = {"cell", "repetition", "frame",
                                         NULL};
    same_rows(full, out, "reps.csv", reps);
    same_rows(full, out, "frames.csv", frames);
    assert_int_equal(sh("cd '%s/frames' && find . -type f | sort | "
                        "xargs sha1sum > ../../sums-full.txt && cd '%s/"
                        "frames' && find . -type f | sort | xargs sha1sum | "
                        "cmp -s - ../../sums-full.txt",
                        full, out),
                     0);
    /* the report and compare read it */
    assert_int_equal(sh("'%s' compare '%s' '%s' >/dev/null 2>&1", NPR_BINARY,
                        full, out),
                     0);
}

/* Kills a run with SIGKILL where `when` says, resumes it with the command
 * line env.json kept, and holds it to the uninterrupted run. Returns how
 * many of its cells carry a resume mark. */
static int kill_and_resume(const char *name, const char *when)
{
    char out[512];
    snprintf(out, sizeof out, "%s/%s", tmpdir, name);
    int st = stop_run(out, NULL, when, (const int[]){SIGKILL, 0});
    assert_true(WIFSIGNALED(st));
    assert_int_equal(sh("'%s' run --resume '%s' >/dev/null 2>'%s.resume'",
                        NPR_BINARY, out, out),
                     0);
    same_as_full(out);
    npr_table t;
    runs_test_read(out, &t);
    int marked = 0;
    for (size_t r = 0; r < t.nrows; r++)
        marked += atoi(runs_test_col(&t, r, NPR_RUNS_COL_resumed)) > 0;
    npr_table_free(&t);
    char env[600];
    snprintf(env, sizeof env, "%s/env.json", out);
    assert_true(file_has(env, "\"resumes\": 1"));
    assert_true(file_has(env, "\"resume_forced\": null"));
    return marked;
}

static int make_full(void **state)
{
    (void)state;
    snprintf(full, sizeof full, "%s/full", tmpdir);
    return sh("'%s' run -b '%s' --out '%s' >/dev/null 2>&1", NPR_BINARY, SPEC,
              full);
}

static void killed_mid_repetition_resumes_as_if_never_stopped(void **unused)
{
    (void)unused;
    /* a unit of round 2 has just begun in its child */
    assert_true(kill_and_resume("mid-rep", "round 2, cell 3/4") > 0);
}

static void killed_between_rounds_resumes_as_if_never_stopped(void **unused)
{
    (void)unused;
    /* round 3's first unit is the first thing after round 2 ended */
    assert_true(kill_and_resume("between-rounds", "[round 3, ") > 0);
}

static void killed_mid_capture_resumes_as_if_never_stopped(void **unused)
{
    (void)unused;
    /* every repetition is done: the cells run their capture passes */
    assert_true(kill_and_resume("mid-capture", "capture pass") > 0);
}

/* What a kill can leave that a timed one seldom does, made by hand from
 * the uninterrupted run: cell 2's last repetition with its frames in
 * frames.csv but no line in reps.csv, cell 3's third with only 20 of its
 * 30 frames, neither cell's row, and a line cut off at the end of reps.csv.
 * The resume runs exactly those repetitions again (cell 2's fourth, cell
 * 3's third and fourth), drops the half-written lines, and matches. */
static void half_written_repetitions_run_again(void **unused)
{
    (void)unused;
    char out[512];
    snprintf(out, sizeof out, "%s/half-written", tmpdir);
    assert_int_equal(
        sh("cp -r '%s' '%s' && cd '%s' && "
           "awk -F, 'NR==1 || ($1!=2 && $1!=3)' runs.csv > t && mv t runs.csv "
           "&& awk -F, '!($1==2 && $2==4)' reps.csv > t && mv t reps.csv && "
           "printf '4,5,5,0.1' >> reps.csv && "
           "awk -F, '!($1==3 && $2==3 && $3>=20)' frames.csv > t && "
           "mv t frames.csv",
           full, out, out),
        0);
    assert_int_equal(sh("'%s' run --resume '%s' >/dev/null 2>'%s.resume'",
                        NPR_BINARY, out, out),
                     0);
    same_as_full(out);
    npr_table t;
    runs_test_read(out, &t);
    for (size_t r = 0; r < t.nrows; r++) {
        const char *cell = runs_test_col(&t, r, NPR_RUNS_COL_cell);
        const char *want = strcmp(cell, "2") == 0   ? "3"
                           : strcmp(cell, "3") == 0 ? "2"
                                                    : "";
        assert_string_equal(runs_test_col(&t, r, NPR_RUNS_COL_resumed), want);
    }
    npr_table_free(&t);
}

/* SIGTERM ends the run at the end of the round with rows marked
 * interrupted, as Ctrl-C does; the resume runs those cells' missing
 * repetitions and captures. */
static void sigterm_gives_interrupted_rows_that_resume(void **unused)
{
    (void)unused;
    char out[512];
    snprintf(out, sizeof out, "%s/sigterm", tmpdir);
    int st = stop_run(out, NULL, "[round 3, ", (const int[]){SIGTERM, 0});
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), NPR_EXIT_CELLS);
    npr_table t;
    runs_test_read(out, &t);
    assert_int_equal(t.nrows, 4);
    for (size_t r = 0; r < t.nrows; r++) {
        assert_string_equal(runs_test_col(&t, r, NPR_RUNS_COL_status),
                            "interrupted");
        assert_string_equal(runs_test_col(&t, r, NPR_RUNS_COL_reps), "3");
    }
    npr_table_free(&t);
    assert_int_equal(sh("'%s' run --resume '%s' >/dev/null 2>&1", NPR_BINARY,
                        out),
                     0);
    same_as_full(out);
    runs_test_read(out, &t);
    for (size_t r = 0; r < t.nrows; r++)
        assert_string_equal(runs_test_col(&t, r, NPR_RUNS_COL_resumed), "3");
    npr_table_free(&t);
}

/* A second signal (SIGHUP after SIGTERM) stops at once: no table, a
 * message that says how to go on, every line whole; the resume is whole. */
static void a_second_signal_stops_at_once(void **unused)
{
    (void)unused;
    char out[512], log[600];
    snprintf(out, sizeof out, "%s/twice", tmpdir);
    snprintf(log, sizeof log, "%s.stderr", out);
    int st = stop_run(out, NULL, "round 2, cell 2/4",
                      (const int[]){SIGTERM, SIGHUP, 0});
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), NPR_EXIT_CELLS);
    assert_true(file_has(log, "stopped at once"));
    assert_true(file_has(log, "--resume"));
    assert_false(file_has(log, " cells in "));
    /* no child is left behind */
    assert_int_equal(sh("sleep 0.2; pgrep -f -- '[-]-out %s' >/dev/null", out),
                     1);
    assert_int_equal(sh("'%s' run --resume '%s' >/dev/null 2>&1", NPR_BINARY,
                        out),
                     0);
    same_as_full(out);
}

/* A resume that does not match env.json (another spec) is refused with
 * what differs, unless --force, which env.json records. */
static void a_resume_that_does_not_match_is_refused(void **unused)
{
    (void)unused;
    char out[512], log[600], env[600];
    snprintf(out, sizeof out, "%s/mismatch", tmpdir);
    snprintf(log, sizeof log, "%s.resume", out);
    snprintf(env, sizeof env, "%s/env.json", out);
    assert_int_equal(sh("cp -r '%s' '%s'", full, out), 0);
    const char *other = "model=cube:shade=gooch.vertex:frames=30:warmup=0:"
                        "repeat=4:size=64x64:captures=3:save=first";
    assert_int_equal(sh("'%s' run -b '%s' --resume '%s' >/dev/null 2>'%s'",
                        NPR_BINARY, other, out, log),
                     NPR_EXIT_USAGE);
    assert_true(file_has(log, "suite_digest was"));
    assert_true(file_has(log, "--force"));
    assert_true(file_has(env, "\"resumes\": 0"));
    assert_int_equal(sh("'%s' run -b '%s' --resume '%s' --force >/dev/null "
                        "2>'%s'",
                        NPR_BINARY, other, out, log),
                     0);
    assert_true(file_has(env, "\"resume_forced\": \"suite_digest was"));
    /* the rows of cells the forced spec does not have are kept */
    npr_table t;
    runs_test_read(out, &t);
    assert_int_equal(t.nrows, 4);
    npr_table_free(&t);
    /* and a directory without a run is named */
    snprintf(out, sizeof out, "%s/nothing-here", tmpdir);
    assert_int_equal(sh("'%s' run --resume '%s' 2>'%s.err'", NPR_BINARY, out,
                        log),
                     NPR_EXIT_USAGE);
}

/* Shards resume as runs do, and merge joins a resumed shard. */
static void merge_joins_a_resumed_shard(void **unused)
{
    (void)unused;
    char one[512], two[512], all[512];
    snprintf(one, sizeof one, "%s/shard-1", tmpdir);
    snprintf(two, sizeof two, "%s/shard-2", tmpdir);
    snprintf(all, sizeof all, "%s/merged", tmpdir);
    assert_int_equal(sh("'%s' run -b '%s' --shard 2/2 --out '%s' >/dev/null "
                        "2>&1",
                        NPR_BINARY, SPEC, two),
                     0);
    int st = stop_run(one, (const char *[]){"--shard", "1/2", NULL},
                      "round 2, cell 2/2", (const int[]){SIGKILL, 0});
    assert_true(WIFSIGNALED(st));
    assert_int_equal(sh("'%s' run --resume '%s' >/dev/null 2>&1", NPR_BINARY,
                        one),
                     0);
    assert_int_equal(sh("'%s' merge '%s' '%s' --out '%s' >/dev/null 2>&1",
                        NPR_BINARY, one, two, all),
                     0);
    npr_table t;
    runs_test_read(all, &t);
    assert_int_equal(t.nrows, 4);
    int marked = 0;
    for (size_t r = 0; r < t.nrows; r++)
        marked += atoi(runs_test_col(&t, r, NPR_RUNS_COL_resumed)) > 0;
    assert_true(marked > 0);
    npr_table_free(&t);
}

int main(void)
{
    if (tmp_test_make(tmpdir, sizeof tmpdir, NPR_TEST_TMP, "resume") != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(killed_mid_repetition_resumes_as_if_never_stopped),
        cmocka_unit_test(killed_between_rounds_resumes_as_if_never_stopped),
        cmocka_unit_test(killed_mid_capture_resumes_as_if_never_stopped),
        cmocka_unit_test(half_written_repetitions_run_again),
        cmocka_unit_test(sigterm_gives_interrupted_rows_that_resume),
        cmocka_unit_test(a_second_signal_stops_at_once),
        cmocka_unit_test(a_resume_that_does_not_match_is_refused),
        cmocka_unit_test(merge_joins_a_resumed_shard),
    };
    return tmp_test_done(tmpdir,
                         cmocka_run_group_tests(tests, make_full, NULL));
}
