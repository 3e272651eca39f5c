/*
 * The face-code silhouette search of silhouette.cached: the 2004
 * program's brute-force test of every edge, in single precision, after
 * Markosian, Kowalski, Trychin, Bourdev, Goldstein and Hughes, "Real-time
 * nonphotorealistic rendering" (SIGGRAPH 97), section 3: an edge is a
 * silhouette when its two faces lie on opposite sides of the eye.
 * GL-free.
 *
 * The test is factored per face: for an edge's vertex P on face f,
 * (eye - P) . n_f = n_f . eye - n_f . P_f0, the same for every vertex of f,
 * so one plane evaluation per face and one comparison of two face codes
 * per edge decide every edge. That reads 6 bytes an edge and 16 a face, a
 * stream the compiler vectorises, where the literal per-edge test gathers
 * two normals and a position for each edge. (Normals packed in 16-bit
 * fixed point, 10 bytes a face, were measured no faster on the bunny and
 * cost 2e-4 of line_recall, so they are not offered.)
 *
 * It cannot give npr_sil_test_d's answers (precision=double): the double
 * test measures from the edge's own v0, and a plane through the face's
 * first vertex rounds differently where the eye grazes the face, which is
 * the only place the two precisions differ.
 *
 * Ownership: the codes copy what they need of the npr_sil_mesh they are
 * built from (npr_sil_codes_free frees them); it need not outlive them.
 */
#ifndef NPR_SILHOUETTE_CODES_H
#define NPR_SILHOUETTE_CODES_H

#include <stdint.h>

#include "silhouette.h"

typedef struct npr_sil_codes npr_sil_codes;

/* The face planes and per-edge face pairs of s (its mesh and adjacency).
 * Returns NULL when out of memory. */
npr_sil_codes *npr_sil_codes_create(const npr_sil_mesh *s);
void npr_sil_codes_free(npr_sil_codes *c);

/* Every silhouette edge for the eye (object space; with ortho, the
 * direction towards the viewer), the TESTED edges in edge order, then the
 * FLIPPED ones and those whose faces lie far apart in the face order.
 * `out` must hold the adjacency's edge_count + 1 entries. Returns how
 * many. */
uint32_t npr_sil_codes_find(npr_sil_codes *c, const float eye[3], int ortho,
                            uint32_t *out);

#endif
