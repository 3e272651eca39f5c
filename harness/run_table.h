/*
 * The table a run prints when it ends: a line per cell it wrote, with fps
 * and its interval, the speed ratio to the cell's base and the accuracy.
 */
#ifndef NPR_RUN_TABLE_H
#define NPR_RUN_TABLE_H

#include "runner.h"
#include "spec.h"

/* What the table shows of a cell, kept when its row is written and its
 * result freed. */
typedef struct npr_run_summary {
    npr_cell_status status;
    char error[120];
    double fps, fps_lo, fps_hi, median_ms; /* fps_lo NaN: no interval */
    char rmse[16], shower_door[16], recall[16]; /* "" when not measured;
                                                   rmse: rmse_ref, or
                                                   tone_err for pencil */
    int number;          /* the cell's number in the whole suite */
} npr_run_summary;

/* Prints the table of the cells whose row_spec (full spec) is set, their
 * summaries beside them, with the ratios read back from the run
 * directory dir. */
void npr_run_table(const npr_cell_list *cells, char *const *row_spec,
                   const npr_run_summary *summaries, const char *dir);

#endif
