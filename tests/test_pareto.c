/*
 * The pareto column: a cell is on the front unless another cell of its
 * family, model, backend and size is at least as fast and as accurate and
 * better in one (so of two equally accurate cells the slower is off it);
 * cells without accuracy, or whose variant no family lists, stay empty;
 * pencil cells are judged by tone_err, line cells (with a shading or
 * without, of one line variant or several of one family) by 1 - F1 of
 * line_precision and line_recall, 1 where both are 0; the file is
 * rewritten whole.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "csv.h"
#include "pareto.h"
#include "runs_csv.h"
#include "runs_test.h"

/* One row: shade, model, width, fps, rmse_ref and tone_err (NULL or ""
 * for none). */
typedef struct fake {
    const char *shade, *model, *width, *fps, *rmse, *tone;
} fake;

static void write_runs(const char *dir, const fake *rows, int n)
{
    FILE *f = runs_test_create(dir);
    for (int i = 0; i < n; i++) {
        const char *v[NPR_RUNS_COLUMN_COUNT];
        runs_test_row(v, rows[i].model, rows[i].shade, NULL, rows[i].width,
                      rows[i].width);
        v[NPR_RUNS_COL_fps] = rows[i].fps;
        v[NPR_RUNS_COL_rmse_ref] = rows[i].rmse;
        v[NPR_RUNS_COL_tone_err] = rows[i].tone;
        v[NPR_RUNS_COL_status] = "ok";
        assert_int_equal(npr_csv_write_row(f, v, NPR_RUNS_COLUMN_COUNT), 0);
    }
    fclose(f);
}

static void front_is_the_cells_no_other_beats_on_both(void **state)
{
    char dir[] = "/tmp/nprbench-test-pareto-XXXXXX", path[64];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    static const fake rows[] = {
        {"gooch.vertex", "bunny", "512", "150", "0.020", ""}, /* fast, rough */
        {"gooch.pixel", "bunny", "512", "120", "0.010", ""},  /* slower, more */
        {"gooch.vertex", "bunny", "512", "100", "0.030", ""}, /* beaten twice */
        {"gooch.vertex", "sphere", "512", "90", "0.050", ""}, /* alone: front */
        {"gooch.vertex", "bunny", "256", "80", "0.040", ""},  /* other size */
        {"gooch.pixel", "bunny", "512", "110", "", ""},       /* no accuracy */
        {"cel.texture", "bunny", "512", "200", "0.001", ""},  /* other family */
        /* pencil: judged by tone_err, its reference's error */
        {"pencil.bins", "bunny", "512", "100", "", "0.13"},
        {"pencil.shader", "bunny", "512", "150", "", "0.12"}, /* beats it */
        {"pencil.tam", "bunny", "512", "160", "", "0.15"}, /* faster */
        {"pencil.tam", "bunny", "512", "300", "", ""},     /* no accuracy */
    };
    static const char *const want[] = {"1", "1", "0", "1", "1", "",
                                       "1", "0", "1", "1", ""};
    enum { ROWS = sizeof rows / sizeof rows[0] };
    write_runs(dir, rows, ROWS);
    assert_int_equal(npr_pareto_fill(dir), 0);

    FILE *f = fopen(path, "r");
    char **fields;
    int n = npr_csv_read_row(f, &fields);
    assert_int_equal(n, NPR_RUNS_COLUMN_COUNT);
    npr_csv_free_row(fields, n);
    for (int i = 0; i < ROWS; i++) {
        n = npr_csv_read_row(f, &fields);
        assert_int_equal(n, NPR_RUNS_COLUMN_COUNT);
        assert_string_equal(fields[NPR_RUNS_COL_pareto], want[i]);
        assert_string_equal(fields[NPR_RUNS_COL_fps], rows[i].fps);
        npr_csv_free_row(fields, n);
    }
    assert_int_equal(npr_csv_read_row(f, &fields), 0);
    fclose(f);
    unlink(path);
    rmdir(dir);
}

/* A line row: shade, lines, fps, line_precision and line_recall. */
typedef struct line_fake {
    const char *shade, *lines, *fps, *precision, *recall;
} line_fake;

static void lines_share_the_front_by_family_and_ties_are_off_it(
    void **state)
{
    char dir[] = "/tmp/nprbench-test-pareto-XXXXXX", path[64];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    static const line_fake rows[] = {
        /* the silhouette family, judged by 1 - F1 */
        {"none", "silhouette.cached", "300", "1", "1"},     /* exact */
        {"none", "silhouette.perframe", "200", "1", "1"},  /* as exact, slower */
        {"none", "silhouette.gpu", "400", "0.9", "0.8"},   /* faster, rougher */
        {"none", "silhouette.image", "350", "0.8", "0.7"}, /* beaten by gpu */
        {"none", "silhouette.randomized", "500", "0", "0"}, /* F1 0: error 1 */
        /* two line variants of one family: that family's */
        {"none", "silhouette.tree+silhouette.gpu", "450", "0.9", "0.8"},
        /* a variant no family lists: on no front, in no one's way */
        {"none", "silhouette.future", "9000", "1", "1"},
        /* a shading cell with lines is a line cell */
        {"gooch.vertex", "silhouette.cached", "100", "1", "1"},
    };
    static const char *const want[] = {"1", "0", "0", "0", "1",
                                       "1", "", "0"};
    enum { ROWS = sizeof rows / sizeof rows[0] };
    FILE *f = runs_test_create(dir);
    for (int i = 0; i < ROWS; i++) {
        const char *v[NPR_RUNS_COLUMN_COUNT];
        runs_test_row(v, "bunny", rows[i].shade, rows[i].lines, "512", "512");
        v[NPR_RUNS_COL_fps] = rows[i].fps;
        v[NPR_RUNS_COL_line_precision] = rows[i].precision;
        v[NPR_RUNS_COL_line_recall] = rows[i].recall;
        v[NPR_RUNS_COL_status] = "ok";
        assert_int_equal(npr_csv_write_row(f, v, NPR_RUNS_COLUMN_COUNT), 0);
    }
    fclose(f);
    assert_int_equal(npr_pareto_fill(dir), 0);
    f = fopen(path, "r");
    char **fields;
    int n = npr_csv_read_row(f, &fields);
    npr_csv_free_row(fields, n);
    for (int i = 0; i < ROWS; i++) {
        n = npr_csv_read_row(f, &fields);
        assert_int_equal(n, NPR_RUNS_COLUMN_COUNT);
        if (strcmp(fields[NPR_RUNS_COL_pareto], want[i]) != 0)
            fail_msg("row %d (%s): pareto '%s', not '%s'", i + 1,
                     rows[i].lines, fields[NPR_RUNS_COL_pareto], want[i]);
        npr_csv_free_row(fields, n);
    }
    fclose(f);
    unlink(path);
    rmdir(dir);
}

static void a_missing_file_is_an_error_and_creates_nothing(void **state)
{
    assert_int_equal(npr_pareto_fill("/nonexistent"), -1);
    assert_int_equal(access("/nonexistent/runs.csv.tmp", F_OK), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(front_is_the_cells_no_other_beats_on_both),
        cmocka_unit_test(
            lines_share_the_front_by_family_and_ties_are_off_it),
        cmocka_unit_test(a_missing_file_is_an_error_and_creates_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
