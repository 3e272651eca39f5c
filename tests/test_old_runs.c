/*
 * Run directories written before runs.csv's line scores were named line_*
 * (sil_precision, sil_recall, sil_scoring, and no line_f1 or line_tol_px)
 * read through the one run-directory reader (results/run_dir.c) as if
 * they had been written now.
 *
 * Proves: the old columns read as line_precision, line_recall and
 * line_scoring with their values; line_f1 comes out as 2PR/(P+R) to the
 * column's 6 digits, empty where P + R is 0; line_tol_px is 1 for pixel
 * scoring and empty for edge scoring; `nprbench report` writes the same
 * summary for the old run as for the same run in the new schema; and
 * `nprbench compare` pairs every cell of an old run with the new one's.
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

#include "compare.h"
#include "csv.h"
#include "report.h"
#include "run_dir.h"
#include "runs_csv.h"
#include "table.h"
#include "runs_test.h"
#include "tmp_test.h"

static char tmp[256];

/* The group setup: the directory that this file's tests write in. */
static int make_tmp(void **state)
{
    (void)state;
    return tmp_test_make(tmp, sizeof tmp, NPR_TEST_TMP, "old-runs");
}

typedef struct line_row {
    const char *shade, *lines, *fps, *precision, *recall, *f1, *scoring;
    const char *tol, *exact;
} line_row;

/* Line cells on the bunny, the first the silhouette family's base. */
static const line_row rows[] = {
    {"none", "silhouette.cached", "254", "1.000000", "1.000000", "1.000000",
     "edges", "", "1"},
    {"none", "silhouette.perframe", "200", "0.999000", "0.998000",
     "0.998500", "edges", "", "1"},
    {"none", "silhouette.gpu", "400", "0.950000", "0.900000", "0.924324",
     "pixels", "1", "0"},
    {"none", "silhouette.image", "500", "0.000000", "0.000000", "", "pixels",
     "1", "0"},
    {"gooch.vertex", "none", "300", "", "", "", "", "", ""},
};
#define NROWS (sizeof rows / sizeof *rows)

/* Whether column c is one a runs.csv of the old schema lacks. */
static int only_new(int c)
{
    return c == NPR_RUNS_COL_line_f1 || c == NPR_RUNS_COL_line_tol_px;
}

/* Its name in the old schema of column c. */
static const char *old_name(int c)
{
    switch (c) {
    case NPR_RUNS_COL_line_precision:
        return "sil_precision";
    case NPR_RUNS_COL_line_recall:
        return "sil_recall";
    case NPR_RUNS_COL_line_scoring:
        return "sil_scoring";
    default:
        return npr_runs_column_names[c];
    }
}

/* dir/runs.csv of rows, in this build's schema or (old) the one before
 * line_*: its header renamed and line_f1 and line_tol_px left out. */
static void write_run(const char *dir, int old)
{
    mkdir(dir, 0777);
    char path[512];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    const char *h[NPR_RUNS_COLUMN_COUNT];
    int n = 0;
    for (int c = 0; c < NPR_RUNS_COLUMN_COUNT; c++)
        if (!old || !only_new(c))
            h[n++] = old ? old_name(c) : npr_runs_column_names[c];
    assert_int_equal(npr_csv_write_row(f, h, n), 0);
    for (size_t k = 0; k < NROWS; k++) {
        const line_row *r = &rows[k];
        const char *v[NPR_RUNS_COLUMN_COUNT], *w[NPR_RUNS_COLUMN_COUNT];
        runs_test_row(v, "bunny", r->shade, r->lines, "512", "512");
        char cell[16], spec[256];
        snprintf(cell, sizeof cell, "%zu", k + 1);
        snprintf(spec, sizeof spec, "model=bunny:shade=%s:lines=%s:size="
                 "512x512:faces=off", r->shade, r->lines);
        v[NPR_RUNS_COL_cell] = cell;
        v[NPR_RUNS_COL_fps] = r->fps;
        v[NPR_RUNS_COL_ft_median_ms] = "4";
        v[NPR_RUNS_COL_rmse_ref] = r->lines[0] == 'n' ? "0.02" : "";
        v[NPR_RUNS_COL_line_precision] = r->precision;
        v[NPR_RUNS_COL_line_recall] = r->recall;
        v[NPR_RUNS_COL_line_f1] = r->f1;
        v[NPR_RUNS_COL_line_scoring] = r->scoring;
        v[NPR_RUNS_COL_line_tol_px] = r->tol;
        v[NPR_RUNS_COL_lines_exact] = r->exact;
        v[NPR_RUNS_COL_status] = "ok";
        v[NPR_RUNS_COL_spec] = spec;
        n = 0;
        for (int c = 0; c < NPR_RUNS_COLUMN_COUNT; c++)
            if (!old || !only_new(c))
                w[n++] = v[c];
        assert_int_equal(npr_csv_write_row(f, w, n), 0);
    }
    fclose(f);
}

static void path_of(char *out, size_t n, const char *name)
{
    snprintf(out, n, "%s/%s", tmp, name);
}

static void old_sil_columns_read_as_the_line_columns(void **state)
{
    (void)state;
    char dir[300], err[800];
    path_of(dir, sizeof dir, "old-read");
    write_run(dir, 1);
    npr_run_dir d;
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(d.t.nrows, NROWS);
    for (size_t k = 0; k < NROWS; k++) {
        const line_row *r = &rows[k];
        assert_string_equal(npr_run_dir_get(&d, k,
                                            NPR_RUNS_COL_line_precision),
                            r->precision);
        assert_string_equal(npr_run_dir_get(&d, k, NPR_RUNS_COL_line_recall),
                            r->recall);
        assert_string_equal(npr_run_dir_get(&d, k, NPR_RUNS_COL_line_f1),
                            r->f1);
        assert_string_equal(npr_run_dir_get(&d, k,
                                            NPR_RUNS_COL_line_scoring),
                            r->scoring);
        assert_string_equal(npr_run_dir_get(&d, k, NPR_RUNS_COL_line_tol_px),
                            r->tol);
        npr_runs_metrics m;
        npr_run_dir_metrics(&d, k, &m);
        assert_int_equal(m.has_line_precision, r->precision[0] != '\0');
        assert_int_equal(m.has_line_f1, r->f1[0] != '\0');
    }
    /* no old name is left for a later reader to find */
    assert_int_equal(npr_table_col(&d.t, "sil_precision"), -1);
    npr_run_dir_close(&d);
}

static void an_old_run_reports_as_the_same_run_written_now(void **state)
{
    (void)state;
    char old[300], now[300], path[400];
    path_of(old, sizeof old, "old-report");
    path_of(now, sizeof now, "new-report");
    write_run(old, 1);
    write_run(now, 0);
    assert_int_equal(npr_report_write(old, NULL, stderr), 0);
    assert_int_equal(npr_report_write(now, NULL, stderr), 0);
    snprintf(path, sizeof path, "%s/report/summary.md", old);
    char *a = npr_file_slurp(path);
    snprintf(path, sizeof path, "%s/report/summary.md", now);
    char *b = npr_file_slurp(path);
    assert_non_null(a);
    assert_non_null(b);
    /* the exact variant that missed an edge is listed from the old names,
     * and the trade-off judges it by 1 - F1 (no cpu ratio without
     * reps.csv) */
    static const char *const want[] = {
        "| 2 | bunny | silhouette.perframe |  | 0.999000 | 0.998000 |",
        "| 2 | bunny | silhouette.perframe faces=off | 200 | 0.79 | 1 "
        "silhouette.cached | no reps.csv: runs.csv's fps ratio, no interval "
        "|  | 0.00150025 |  |",
        "| 4 | bunny | silhouette.image faces=off | 500 | 1.97 | 1 "
        "silhouette.cached | no reps.csv: runs.csv's fps ratio, no interval "
        "|  | 1 | yes |",
    };
    for (size_t k = 0; k < sizeof want / sizeof *want; k++)
        if (!strstr(a, want[k]))
            fail_msg("the old run's report lacks: %s", want[k]);
    /* the same after the first lines, which name the directory */
    const char *pa = strstr(a, "\n## "), *pb = strstr(b, "\n## ");
    assert_non_null(pa);
    assert_non_null(pb);
    assert_string_equal(pa, pb);
    free(a);
    free(b);
}

static void compare_pairs_every_cell_of_an_old_run_with_a_new_one(
    void **state)
{
    (void)state;
    char old[300], now[300], out[400];
    path_of(old, sizeof old, "old-compare");
    path_of(now, sizeof now, "new-compare");
    write_run(old, 1);
    write_run(now, 0);
    snprintf(out, sizeof out, "%s/compare.csv", now);
    char *argv[] = {old, now, "--out", out, NULL};
    assert_int_equal(npr_compare_main(4, argv), NPR_EXIT_OK);
    npr_table t;
    char err[800];
    assert_int_equal(npr_table_read(out, &t, err, sizeof err), 0);
    assert_int_equal(t.nrows, NROWS);
    int verdict = npr_table_col(&t, "verdict");
    for (size_t k = 0; k < t.nrows; k++)
        assert_string_equal(npr_table_get(&t, k, verdict), "within-noise");
    npr_table_free(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(old_sil_columns_read_as_the_line_columns),
        cmocka_unit_test(an_old_run_reports_as_the_same_run_written_now),
        cmocka_unit_test(
            compare_pairs_every_cell_of_an_old_run_with_a_new_one),
    };
    return cmocka_run_group_tests(tests, make_tmp, NULL);
}
