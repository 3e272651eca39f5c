/*
 * Inside `nprbench compare` (compare.c; compare.h is its interface): a run
 * directory as compare reads it back (compare_run.c, through run_dir.h):
 * its cells from runs.csv, their frames from frames.csv, each
 * repetition's median.
 */
#ifndef NPR_COMPARE_INT_H
#define NPR_COMPARE_INT_H

#include <stddef.h>

#include "run_dir.h"

typedef struct frame {
    int rep;
    double ms;
} frame;

typedef struct cell {
    long number; /* runs.csv `cell`, which frames.csv refers to */
    const char *spec, *model, *shade, *lines, *error; /* the run dir's */
    char *key; /* spec without the keys that change nothing timed */
    int ok;
    double ft_median; /* NAN when absent */
    frame *fr;        /* the cell's frames from frames.csv */
    size_t nfr, cap;
    double *rep_ms; /* each repetition's median frame time */
    size_t nreps;
} cell;

typedef struct run {
    npr_run_dir d; /* runs.csv, env.json; the cells' fields point into it */
    cell *cells;
    size_t n;
    int has_frames;
} run;

enum { ERR = 1024 }; /* the size of an error message's buffer */

/* Reads runs.csv and frames.csv (when there) of the run directory dir
 * into *r, and each cell's repetition medians. Returns 0, or -1 with the
 * reason in err (ERR bytes); *r is then empty. */
int compare_run_load(run *r, const char *dir, char *err);

void compare_run_free(run *r);

#endif
