/*
 * sil_precision and sil_recall: how one set of edges (a line variant's
 * silhouettes for a frame) scores against another (its reference's, as
 * silhouette.exact reports them). Edges are plain indices into the
 * model's adjacency; nothing here knows meshes.
 */
#ifndef NPR_SIL_SCORE_H
#define NPR_SIL_SCORE_H

#include <stdint.h>

/* Precision and recall of `found` (n_found edge indices, any order, no
 * duplicates) against `truth` (n_truth edge indices in increasing order,
 * as from npr_sil_exact). Precision is 1 when nothing was found (no false
 * positives), recall 1 when there was nothing to find. */
void npr_sil_score(const uint32_t *found, uint32_t n_found,
                   const uint32_t *truth, uint32_t n_truth,
                   double *precision, double *recall);

#endif
