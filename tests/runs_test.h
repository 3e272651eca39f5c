/*
 * What the tests that read a run back share: its runs.csv as an npr_table
 * (results/table.h), checked to have this build's columns, and a row's
 * field by column. Include after <cmocka.h>.
 */
#ifndef NPR_RUNS_TEST_H
#define NPR_RUNS_TEST_H

#include <stdio.h>
#include <stdlib.h>

#include "runs_csv.h"
#include "table.h"

static inline int runs_test_by_cell(const void *a, const void *b)
{
    long x = atol((*(char *const *const *)a)[NPR_RUNS_COL_cell]);
    long y = atol((*(char *const *const *)b)[NPR_RUNS_COL_cell]);
    return (x > y) - (x < y);
}

/* dir/runs.csv into *t (free with npr_table_free), or the test fails;
 * its header must be npr_runs_column_names in order. Rows are sorted by
 * cell number: a run writes each row as its cell finishes, and in rounds
 * a failed cell finishes first. */
static inline void runs_test_read(const char *dir, npr_table *t)
{
    char path[600], err[800];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    if (npr_table_read(path, t, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(t->ncols, NPR_RUNS_COLUMN_COUNT);
    for (int i = 0; i < NPR_RUNS_COLUMN_COUNT; i++)
        assert_string_equal(t->header[i], npr_runs_column_names[i]);
    qsort(t->rows, t->nrows, sizeof *t->rows, runs_test_by_cell);
}

/* Row `row`'s field in column c; the row must exist. */
static inline const char *runs_test_col(const npr_table *t, size_t row,
                                        npr_runs_column c)
{
    assert_true(row < t->nrows);
    return t->rows[row][c];
}

#endif
