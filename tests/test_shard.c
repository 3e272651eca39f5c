/*
 * Runs spread over machines: `nprbench run --shard I/N` and `nprbench
 * merge` (results/merge.c).
 *
 * Proves: two shards run at once by GNU parallel, then merged, give the
 * same cells, with the same numbers and specs, as one unsharded run, and
 * their frames, their repetitions (reps.csv, each row with the shard that
 * ran it), speed ratios that pair rounds within one run but never across
 * shards, and a report whose contact sheets hold every cell's frame
 * from the shard that ran it, also after the tree of runs is moved
 * (shards.csv names the shards relative to the merged run); shards keep
 * the whole suite's cell numbers; merge refuses shards of another suite, a missing shard (unless
 * --partial, which then exits 1), a shard given twice, and an output that
 * exists; --shard refuses values that are not I/N with 1 <= I <= N.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "runs_test.h"
#include "table.h"
#include "cli_test.h"
#include "tmp_test.h"

static char tmp[256];

/* The group setup: the directory that this file's tests write in. */
static int make_tmp(void **state)
{
    (void)state;
    return tmp_test_make(tmp, sizeof tmp, NPR_TEST_TMP, "shard");
}

static void path_in(char *out, size_t n, const char *name)
{
    snprintf(out, n, "%s/%s", tmp, name);
}

/* The suite: 7 tiny cells, so the two shards are of 4 and 3. */
static void write_suite(const char *path, const char *extra)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, ":frames=3:warmup=0:repeat=1:captures=1:size=32x32\n"
               "model=sphere,cube,torus:shade=gooch.vertex,gooch.pixel\n"
               "model=cube:shade=gooch.vertex:lines=silhouette.cached%s\n",
            extra);
    fclose(f);
}

static long lines_of(const char *dir, const char *file)
{
    char path[512], line[4096];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    long n = 0;
    while (fgets(line, sizeof line, f))
        n++;
    fclose(f);
    return n;
}

/* The shard (1 or 2) whose runs.csv, a or b, holds cell; 0 if neither. */
static int shard_of(const npr_table *a, const npr_table *b, long cell)
{
    for (int s = 0; s < 2; s++) {
        const npr_table *t = s ? b : a;
        for (size_t i = 0; i < t->nrows; i++)
            if (strtol(runs_test_col(t, i, NPR_RUNS_COL_cell), NULL, 10) ==
                cell)
                return s + 1;
    }
    return 0;
}

/* dir's ratios.csv: each cell's base cell (0: none but itself) and
 * pairing, indexed by cell - 1. */
static void read_pairings(const char *dir, long *bases, char pairing[][16],
                          size_t n)
{
    char path[600], err[800];
    snprintf(path, sizeof path, "%s/ratios.csv", dir);
    npr_table t;
    if (npr_table_read(path, &t, err, sizeof err) != 0)
        fail_msg("%s", err);
    int cell = npr_table_col(&t, "cell"), base = npr_table_col(&t, "base_cell");
    int p = npr_table_col(&t, "pairing");
    assert_true(cell >= 0 && base >= 0 && p >= 0);
    for (size_t i = 0; i < n; i++) {
        pairing[i][0] = '\0';
        bases[i] = 0;
    }
    for (size_t r = 0; r < t.nrows; r++) {
        long c = strtol(t.rows[r][cell], NULL, 10);
        assert_true(c >= 1 && (size_t)c <= n);
        if (strcmp(t.rows[r][base], t.rows[r][cell]) == 0)
            continue;
        bases[c - 1] = strtol(t.rows[r][base], NULL, 10);
        snprintf(pairing[c - 1], 16, "%s", t.rows[r][p]);
    }
    npr_table_free(&t);
}

/* The merged reps.csv: every shard's rows, each with the shard that ran
 * its cell (the shards' runs.csv a and b say which). */
static void expect_reps_by_shard(const char *merged, const npr_table *a,
                                 const npr_table *b)
{
    npr_table t;
    runs_test_read_aux(merged, 0, &t);
    int cell = npr_table_col(&t, "cell"), shard = npr_table_col(&t, "shard");
    assert_true(cell >= 0);
    assert_int_equal(shard, t.ncols - 1);
    for (size_t r = 0; r < t.nrows; r++) {
        const char *want = NULL;
        for (size_t i = 0; !want && i < a->nrows; i++)
            if (strcmp(runs_test_col(a, i, NPR_RUNS_COL_cell),
                       t.rows[r][cell]) == 0)
                want = "1";
        for (size_t i = 0; !want && i < b->nrows; i++)
            if (strcmp(runs_test_col(b, i, NPR_RUNS_COL_cell),
                       t.rows[r][cell]) == 0)
                want = "2";
        if (!want)
            fail_msg("%s/reps.csv: cell %s ran in no shard", merged,
                     t.rows[r][cell]);
        assert_string_equal(t.rows[r][shard], want);
    }
    npr_table_free(&t);
}

/* The report of the seven-cell suite's run in dir has a contact sheet
 * holding every cell of each model: every captured frame was found. */
static void expect_every_cell_on_a_sheet(const char *dir)
{
    char path[600];
    snprintf(path, sizeof path, "%s/report/summary.md", dir);
    char *md = npr_file_slurp(path);
    assert_non_null(md);
    static const char *const sheets[] = {"sphere, sheet 1: 2 cells",
                                         "cube, sheet 1: 3 cells",
                                         "torus, sheet 1: 2 cells"};
    for (size_t k = 0; k < 3; k++)
        if (!strstr(md, sheets[k]))
            fail_msg("%s lacks \"%s\"", path, sheets[k]);
    free(md);
}

static void parallel_shards_merge_into_the_unsharded_run(void **unused)
{
    char suite[512], whole[512], merged[512], s1[512], s2[512], cmd[4096];
    path_in(suite, sizeof suite, "seven.suite");
    path_in(whole, sizeof whole, "whole");
    path_in(merged, sizeof merged, "merged");
    path_in(s1, sizeof s1, "shard-1");
    path_in(s2, sizeof s2, "shard-2");
    write_suite(suite, "");
    assert_int_equal(CLI("run", suite, "--out", whole), 0);

    /* Both shards at once, as on two machines. */
    snprintf(cmd, sizeof cmd,
             "parallel --will-cite --halt now,fail=1 '%s' run '%s' --shard "
             "{}/2 --out '%s/shard-{}' '>' /dev/null '2>&1' ::: 1 2",
             NPR_BINARY, suite, tmp);
    int st = system(cmd);
    if (st == -1 || !WIFEXITED(st) || WEXITSTATUS(st) == 127)
        fail_msg("GNU parallel did not run (harness/setup.sh installs the "
                 "Debian package parallel): %s", cmd);
    assert_int_equal(WEXITSTATUS(st), 0);

    npr_table a, b, m;
    runs_test_read(s1, &a);
    runs_test_read(s2, &b);
    assert_int_equal(a.nrows, 4);
    assert_int_equal(b.nrows, 3);
    /* shard 1 holds 1, 3, 5, 7 */
    assert_string_equal(runs_test_col(&a, 1, NPR_RUNS_COL_cell), "3");
    assert_string_equal(runs_test_col(&b, 0, NPR_RUNS_COL_cell), "2");

    assert_int_equal(CLI("merge", s2, s1, "--out", merged), 0);
    /* Every repetition of both shards, one header, with its shard. */
    assert_int_equal(lines_of(merged, "reps.csv"),
                     lines_of(s1, "reps.csv") + lines_of(s2, "reps.csv") - 1);
    expect_reps_by_shard(merged, &a, &b);
    /* gooch.pixel's ratio to gooch.vertex: rounds paired in the whole run,
     * not across the shards that split them */
    char pw[7][16], pm[7][16];
    long bw[7], bm[7];
    read_pairings(whole, bw, pw, 7);
    read_pairings(merged, bm, pm, 7);
    int crossed = 0;
    for (long c = 1; c <= 7; c++) {
        assert_int_equal(bm[c - 1], bw[c - 1]);
        if (!bw[c - 1])
            continue;
        assert_string_equal(pw[c - 1], "rounds");
        int same = shard_of(&a, &b, c) == shard_of(&a, &b, bm[c - 1]);
        assert_string_equal(pm[c - 1], same ? "rounds" : "unpaired");
        crossed += !same;
    }
    assert_true(crossed > 0);
    npr_table w;
    runs_test_read(whole, &w);
    runs_test_read(merged, &m);
    assert_int_equal(m.nrows, w.nrows);
    for (size_t i = 0; i < w.nrows; i++) {
        assert_string_equal(runs_test_col(&m, i, NPR_RUNS_COL_cell),
                            runs_test_col(&w, i, NPR_RUNS_COL_cell));
        assert_string_equal(runs_test_col(&m, i, NPR_RUNS_COL_spec),
                            runs_test_col(&w, i, NPR_RUNS_COL_spec));
    }
    npr_table_free(&a);
    npr_table_free(&b);
    npr_table_free(&w);
    npr_table_free(&m);
    /* Every frame of both shards, one header. */
    assert_int_equal(lines_of(merged, "frames.csv"),
                     lines_of(s1, "frames.csv") +
                         lines_of(s2, "frames.csv") - 1);
    assert_int_equal(lines_of(merged, "shards.csv"), 3);
    /* The merge's report: its contact sheets find every cell's frame in
     * the shard that ran it (frames/ stays in the shards' directories). */
    expect_every_cell_on_a_sheet(merged);
    char path[600];
    snprintf(path, sizeof path, "%s/report/sheets/model-cube-1.png", merged);
    assert_int_equal(access(path, R_OK), 0);
}

/* The report of a merged run finds the shards' frames through shards.csv,
 * which names them relative to the merged directory: the same sheets come
 * out after the tree of runs is moved, and from another working
 * directory. */
static void merged_report_survives_a_moved_tree(void **unused)
{
    char suite[512], parent[512], moved[512], s1[512], s2[512], merged[600];
    path_in(suite, sizeof suite, "seven.suite");
    path_in(parent, sizeof parent, "tree");
    path_in(moved, sizeof moved, "tree-moved");
    assert_int_equal(mkdir(parent, 0777), 0);
    snprintf(s1, sizeof s1, "%s/s1", parent);
    snprintf(s2, sizeof s2, "%s/s2", parent);
    assert_int_equal(CLI("run", suite, "--shard", "1/2", "--out", s1), 0);
    assert_int_equal(CLI("run", suite, "--shard", "2/2", "--out", s2), 0);
    snprintf(merged, sizeof merged, "%s/merged", parent);
    assert_int_equal(CLI("merge", s1, s2, "--out", merged), 0);

    npr_table sh;
    runs_test_read_aux(merged, 1, &sh);
    int dir = npr_table_col(&sh, "dir");
    assert_true(dir >= 0);
    assert_int_equal(sh.nrows, 2);
    assert_string_equal(sh.rows[0][dir], "../s1");
    assert_string_equal(sh.rows[1][dir], "../s2");
    npr_table_free(&sh);

    assert_int_equal(rename(parent, moved), 0);
    snprintf(merged, sizeof merged, "%s/merged", moved);
    char cwd[512];
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir("/"), 0);
    int rc = CLI("report", merged);
    assert_int_equal(chdir(cwd), 0);
    assert_int_equal(rc, 0);
    expect_every_cell_on_a_sheet(merged);
}

static void merge_refuses_what_is_not_one_suite(void **unused)
{
    char suite[512], other[512], s1[512], s2[512], o1[512], out[512];
    path_in(suite, sizeof suite, "seven.suite");
    path_in(other, sizeof other, "other.suite");
    path_in(s1, sizeof s1, "shard-1");
    path_in(s2, sizeof s2, "shard-2");
    path_in(o1, sizeof o1, "other-1");
    path_in(out, sizeof out, "refused");
    write_suite(other, ":crease=45");
    assert_int_equal(CLI("run", other, "--shard", "1/2", "--out", o1), 0);

    /* Another suite's shard; a shard twice; a shard missing. */
    assert_int_equal(CLI("merge", s2, o1, "--out", out), 2);
    assert_int_equal(CLI("merge", s1, s1, "--out", out), 2);
    assert_int_equal(CLI("merge", s1, "--out", out), 2);
    struct stat sb;
    assert_int_not_equal(stat(out, &sb), 0); /* nothing written */
    /* --partial merges what there is, and says cells are missing. */
    assert_int_equal(CLI("merge", s1, "--partial", "--out", out), 1);
    npr_table m;
    runs_test_read(out, &m);
    assert_int_equal(m.nrows, 4);
    npr_table_free(&m);
    /* An output that exists is never written into. */
    assert_int_equal(CLI("merge", s1, s2, "--out", out), 3);
    (void)suite;
}

static void bad_shard_values_exit_2(void **unused)
{
    static const char *const bad[] = {"0/2", "3/2", "1", "1/", "/2", "a/b",
                                      "2/1", "1/2x"};
    char suite[512], out[512];
    path_in(suite, sizeof suite, "seven.suite");
    path_in(out, sizeof out, "never");
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        assert_int_equal(CLI("run", suite, "--shard", bad[i], "--out", out),
                         2);
    struct stat sb;
    assert_int_not_equal(stat(out, &sb), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(parallel_shards_merge_into_the_unsharded_run),
        cmocka_unit_test(merged_report_survives_a_moved_tree),
        cmocka_unit_test(merge_refuses_what_is_not_one_suite),
        cmocka_unit_test(bad_shard_values_exit_2),
    };
    return cmocka_run_group_tests(tests, make_tmp, NULL);
}
