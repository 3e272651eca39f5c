/*
 * What the tests that read a run back share, through the one reader of a
 * run directory (results/run_dir.h): its runs.csv as an npr_table
 * (results/table.h), checked to have this build's columns, a row's field
 * by column, and its reps.csv and shards.csv; and a runs.csv written by
 * hand, row by row. Include after <cmocka.h>.
 */
#ifndef NPR_RUNS_TEST_H
#define NPR_RUNS_TEST_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run_dir.h"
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
    char err[800];
    npr_run_dir d;
    if (npr_run_dir_open(dir, &d, err, sizeof err) != 0)
        fail_msg("%s", err);
    *t = d.t; /* the table is the caller's now */
    memset(&d.t, 0, sizeof d.t);
    npr_run_dir_close(&d);
    assert_int_equal(t->ncols, NPR_RUNS_COLUMN_COUNT);
    for (int i = 0; i < NPR_RUNS_COLUMN_COUNT; i++)
        assert_string_equal(t->header[i], npr_runs_column_names[i]);
    qsort(t->rows, t->nrows, sizeof *t->rows, runs_test_by_cell);
}

/* dir's reps.csv (which must be there) or, with shards set, a merged
 * run's shards.csv, into *t (free with npr_table_free). */
static inline void runs_test_read_aux(const char *dir, int shards,
                                      npr_table *t)
{
    char err[800];
    npr_run_dir d = {.dir = dir};
    int rc = shards ? npr_run_dir_read_shards(&d, err, sizeof err)
                    : npr_run_dir_read_reps(&d, err, sizeof err);
    if (rc != 0)
        fail_msg("%s", err);
    npr_table *from = shards ? &d.shards : &d.reps;
    if (!from->header)
        fail_msg("%s has no %s", dir, shards ? "shards.csv" : "reps.csv");
    *t = *from;
    memset(from, 0, sizeof *from);
    npr_run_dir_close(&d);
}

/* dir/runs.csv, opened to write a run by hand, with this build's header.
 * The caller closes it. */
static inline FILE *runs_test_create(const char *dir)
{
    char path[600];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(npr_runs_csv_header(f), 0);
    return f;
}

/* Starts v, a runs.csv row written by hand: a cell of model, shade and
 * lines on egl-surfaceless at width x height, every other field empty
 * (NULL, which npr_csv_write_row writes as ""). */
static inline void runs_test_row(const char **v, const char *model,
                                 const char *shade, const char *lines,
                                 const char *width, const char *height)
{
    for (int i = 0; i < NPR_RUNS_COLUMN_COUNT; i++)
        v[i] = NULL;
    v[NPR_RUNS_COL_model] = model;
    v[NPR_RUNS_COL_shade] = shade;
    v[NPR_RUNS_COL_lines] = lines;
    v[NPR_RUNS_COL_backend] = "egl-surfaceless";
    v[NPR_RUNS_COL_width] = width;
    v[NPR_RUNS_COL_height] = height;
}

/* Row `row`'s field in column c; the row must exist. */
static inline const char *runs_test_col(const npr_table *t, size_t row,
                                        npr_runs_column c)
{
    assert_true(row < t->nrows);
    return t->rows[row][c];
}

#endif
