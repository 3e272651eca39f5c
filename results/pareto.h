/*
 * The front of speed against accuracy, one definition for runs.csv's
 * `pareto` column and the report's trade-off plots and tables
 * (results/README.md, "pareto"): a cell is on the front when no other
 * cell of its group is at least as fast (fps) and at least as accurate
 * (its family's error, results/cell_family.h) and better in one of the
 * two. Its group: the cells of its family (a composite cell's own, see
 * cell_family.h), model, backend and size. A cell without fps, or without
 * the error its family is judged by (or without a family), is on no front
 * and in no other cell's way.
 */
#ifndef NPR_PARETO_H
#define NPR_PARETO_H

#include "run_dir.h"

/* Marks each row of d in front[0 .. rows-1]: 1 on the front, 0 off it,
 * -1 outside (no fps or no error). Returns 0, or -1 when memory is short
 * (front is then all -1). */
int npr_pareto_front(const npr_run_dir *d, signed char *front);

/* Rewrites the runs.csv of run directory dir with the pareto column
 * filled from npr_pareto_front ("1", "0", or empty outside), whole or not
 * at all (atomic_file.h), so the file stays valid if this is interrupted
 * or the disk is full. Returns 0, or -1 with errno (EINVAL: runs.csv lacks
 * a column the front needs) and the file left as it was. */
int npr_pareto_fill(const char *dir);

#endif
