/*
 * How a unit's result joins its cell's. A run does each repetition of a
 * cell, and its capture pass, in a child process of its own (a unit:
 * harness/run.c); the child sends its result back, and the parent merges
 * it into the cell's by each metric's merge rule (results/runs_metrics.h).
 */
#ifndef NPR_UNIT_MERGE_H
#define NPR_UNIT_MERGE_H

#include "resume.h"
#include "runner.h"

/* Merges unit u's result into cell's: repetition rep's (0-based) frame
 * times ms (frames of them, taken) and its metrics, or, for rep < 0, the
 * capture pass's scores and tidy rows. A repetition's own metrics (resume.h's
 * NPR_REP_METRICS, for reps.csv) go into *rep_m. */
void npr_unit_merge(npr_cell_result *cell, const npr_cell_result *u, int rep,
                    double *ms, int frames, npr_runs_metrics *rep_m);

/* Merges a repetition kept from before a resume as npr_unit_merge merged
 * it then: its frame times (taken from g), fps and metrics. */
void npr_unit_merge_resumed(npr_cell_result *cell, int rep,
                            npr_resumed_rep *g);

#endif
