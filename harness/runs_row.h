/*
 * A cell's row of runs.csv: the columns of results/runs_csv.h filled from
 * the cell (harness/spec.h) and what running it gave (harness/runner.h).
 */
#ifndef NPR_RUNS_ROW_H
#define NPR_RUNS_ROW_H

#include <stdio.h>

#include "runner.h"
#include "spec.h"

/* Writes the row of cell number `index` (1-based). malloc_tuning describes
 * the allocator tuning in force. Returns 0 or -1 (I/O). */
int npr_runs_csv_row(FILE *f, int index, const npr_cell *c,
                     const npr_cell_result *res, const char *malloc_tuning);

#endif
