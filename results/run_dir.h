/*
 * A run directory read back, the one reader compare, report, merge, the
 * ratios and the tests share: runs.csv as a table with its columns found
 * by name through results/runs_csv.h's enum (the schemas it reads:
 * run_dir.c), each row's metrics typed by results/runs_metrics.h's
 * parser, env.json's text, reps.csv (each repetition's median), a merged
 * run's shards.csv, and frames.csv streamed a row at a time; each of the
 * last four may be missing.
 */
#ifndef NPR_RUN_DIR_H
#define NPR_RUN_DIR_H

#include <stddef.h>

#include "runs_csv.h"
#include "runs_metrics.h"
#include "table.h"

/* The most repetitions a run makes of a cell: repeat='s and repeat_max='s
 * largest (results/spec_keys.h). reps.csv and frames.csv with more are
 * refused, so that what is worked out from them (every pair of
 * repetitions of two cells) stays bounded. */
#define NPR_RUN_REPS_MAX 1000

typedef struct npr_run_dir {
    const char *dir;
    npr_table t;                     /* runs.csv */
    int col[NPR_RUNS_COLUMN_COUNT];  /* t's column of each, or -1 */
    npr_table shards; /* a merged run's shards.csv, else empty */
    npr_table reps;   /* reps.csv, else empty */
    int has_reps;     /* reps.csv was there */
    char *env;        /* env.json, or NULL */
} npr_run_dir;

/* One timed frame, a row of frames.csv. */
typedef struct npr_run_frame {
    long cell; /* runs.csv's `cell` */
    int rep;   /* the repetition, as frames.csv numbers it (from 1) */
    double ms;
} npr_run_frame;

/* Called for each frame; returns 0 to go on, anything else to stop. */
typedef int (*npr_run_frame_fn)(void *ctx, const npr_run_frame *fr);

/* Reads dir/runs.csv and dir/env.json (which may be missing) into d,
 * keeping the pointer dir. Returns 0, or -1 with a message in err naming
 * the file and the line: runs.csv missing or malformed (npr_table_read),
 * or an env.json that is no JSON object (npr_json_check); d is then
 * empty. Free with npr_run_dir_close. */
int npr_run_dir_open(const char *dir, npr_run_dir *d, char *err,
                     size_t errlen);

/* Reads dir/shards.csv when there is one. Returns 0 (read or absent), or
 * -1 with a message in err (shards then stays empty). */
int npr_run_dir_read_shards(npr_run_dir *d, char *err, size_t errlen);

/* Reads dir/reps.csv when there is one, setting has_reps. Returns 0 (read
 * or absent), or -1 with a message in err naming the file and the line: a
 * malformed file, no cell, round and median_ms columns, a cell that is not
 * a count, a round that is neither empty nor a count, a median_ms that is
 * not a number >= 0, or a cell's NPR_RUN_REPS_MAX + 1-th repetition. */
int npr_run_dir_read_reps(npr_run_dir *d, char *err, size_t errlen);

/* Streams dir/frames.csv to fn a row at a time (a large suite's holds
 * millions of rows), by npr_table_read's rules (a torn last line is left
 * out). Returns 1 when the run has no frames.csv, 0 when every row was
 * passed, fn's value when it stopped, or -1 with a message in err naming
 * the file and the line: a malformed row, no cell, repetition and ms
 * columns, a cell that is not a count, a repetition that is not one up to
 * NPR_RUN_REPS_MAX, or an ms that is not a positive number. */
int npr_run_dir_frames(const npr_run_dir *d, npr_run_frame_fn fn, void *ctx,
                       char *err, size_t errlen);

/* Row i's cell number, or -1 when its `cell` is not a count. */
long npr_run_dir_cell(const npr_run_dir *d, size_t i);

/* Row i's field of column c, "" where runs.csv has no such column. */
const char *npr_run_dir_get(const npr_run_dir *d, size_t i,
                            npr_runs_column c);

/* Row i's metrics. A field that is not a number of its column's type is
 * left unset (has_X 0). */
void npr_run_dir_metrics(const npr_run_dir *d, size_t i,
                         npr_runs_metrics *m);

void npr_run_dir_close(npr_run_dir *d);

#endif
