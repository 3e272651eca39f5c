/*
 * Line scores (runs.csv's line_* columns, results/README.md): how one set
 * of edges (a line variant's silhouettes for a frame) scores against
 * another (its reference's, as silhouette.exact reports them), the pixel
 * tolerance of scoring on line pixels instead, and the F1 of a precision
 * and a recall. Edges are plain indices into the model's adjacency;
 * nothing here knows meshes.
 */
#ifndef NPR_SIL_SCORE_H
#define NPR_SIL_SCORE_H

#include <stdint.h>

/* How near, in pixels, a line pixel of one side must lie to one of the
 * other for it to count when lines are scored on pixels (line_tol_px). */
#define NPR_LINE_TOL_PX 1

/* Precision and recall of `found` (n_found edge indices, any order, no
 * duplicates) against `truth` (n_truth edge indices in increasing order,
 * as from npr_sil_exact). Precision is 1 when nothing was found (no false
 * positives), recall 1 when there was nothing to find. */
void npr_sil_score(const uint32_t *found, uint32_t n_found,
                   const uint32_t *truth, uint32_t n_truth,
                   double *precision, double *recall);

/* The harmonic mean 2PR/(P+R) of a precision and a recall (line_f1);
 * NaN when P + R is 0, where it is undefined. */
double npr_line_f1(double precision, double recall);

#endif
