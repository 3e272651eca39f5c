/*
 * A run directory read back: runs.csv as a table with its columns found
 * by results/runs_csv.h's enum (so runs from before a column existed still
 * read), each row's metrics typed by results/runs_metrics.h's parser,
 * env.json's text and a merged run's shards.csv.
 */
#ifndef NPR_RUN_DIR_H
#define NPR_RUN_DIR_H

#include <stddef.h>

#include "runs_csv.h"
#include "runs_metrics.h"
#include "table.h"

typedef struct npr_run_dir {
    const char *dir;
    npr_table t;                     /* runs.csv */
    int col[NPR_RUNS_COLUMN_COUNT];  /* t's column of each, or -1 */
    npr_table shards; /* a merged run's shards.csv, else empty */
    char *env;        /* env.json, or NULL */
} npr_run_dir;

/* Reads dir/runs.csv and dir/env.json (which may be missing) into d,
 * keeping the pointer dir. Returns 0, or -1 with a message in err (runs.csv
 * missing or malformed); d is then empty. Free with npr_run_dir_close. */
int npr_run_dir_open(const char *dir, npr_run_dir *d, char *err,
                     size_t errlen);

/* Reads dir/shards.csv when there is one. Returns 0 (read or absent), or
 * -1 with a message in err (shards then stays empty). */
int npr_run_dir_read_shards(npr_run_dir *d, char *err, size_t errlen);

/* Row i's field of column c, "" where runs.csv has no such column. */
const char *npr_run_dir_get(const npr_run_dir *d, size_t i,
                            npr_runs_column c);

/* Row i's metrics. A field that is not a number of its column's type is
 * left unset (has_X 0). */
void npr_run_dir_metrics(const npr_run_dir *d, size_t i,
                         npr_runs_metrics *m);

void npr_run_dir_close(npr_run_dir *d);

#endif
