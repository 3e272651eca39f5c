/*
 * The `pareto` column: 1 where no other cell of the same family, model,
 * backend and size is both faster (higher fps) and more accurate (lower
 * error against the family's reference: rmse_ref, or tone_err for pencil,
 * npr_runs_ref_error); results/README.md documents the column. A family is
 * a variant name's part before the dot (gooch.vertex: gooch). Cells
 * without fps or that error get an empty pareto.
 */
#ifndef NPR_PARETO_H
#define NPR_PARETO_H

/* Rewrites the runs.csv of run directory dir with the pareto column
 * filled, atomically (a temporary file renamed over it), so the file stays
 * valid if this is interrupted. Returns 0 or -1 (the file is then left as
 * it was). */
int npr_pareto_fill(const char *dir);

#endif
