/*
 * silhouette.tree: an exact silhouette search that skips whole groups of
 * edges, after Sander, Gu, Gortler, Hoppe and Snyder, "Silhouette
 * clipping" (SIGGRAPH 2000), section 4. GL-free.
 *
 * A binary tree over the TESTED and FLIPPED edges of an npr_sil_mesh,
 * whose nodes carry anchored normal cones: a cone bounding the normals of
 * the faces of the node's edges, and two cones of eye positions (apexes
 * on its axis) inside which every one of those faces is strictly
 * front-facing, or strictly back-facing. For an eye inside either, no
 * edge below the node can be a silhouette and the node is skipped. Every
 * edge of a leaf that is not skipped is decided by npr_sil_test_d's
 * arithmetic on the tree's copy of its data (bit for bit the same signs),
 * and the skips carry a margin that covers the rounding of both this test
 * and npr_sil_test_d (silhouette_tree.c states the bound): the result is
 * npr_sil_exact's set for every view, perspective or orthographic.
 *
 * FLIPPED edges live in the tree with their second normal negated, as
 * npr_sil_test_d treats them. BORDER and NONE edges are never silhouettes
 * (npr_sil_test_d returns 0 for them) and are not in the tree; borders
 * are drawn from s->border, as for every line variant
 * (variants/silhouette_common.c).
 *
 * Memory: the tree holds 32 bytes per node, 2 nodes per leaf of about 3
 * edges on a closed triangle mesh, and a 64-byte copy of each edge's
 * position and normals, so that a leaf's edges are decided from
 * consecutive cache lines (npr_sil_tree_bytes: 128 MB for bumpy-1m's 1.5
 * million edges, 32 MB of it nodes); building it needs 36 bytes per
 * adjacency edge more, and 32 per leaf, for the time of
 * npr_sil_tree_create.
 *
 * Threads: the search is cut into up to 32 subtrees (tasks), each
 * writing its candidates to its own slice of `out`, and the silhouette
 * edges are gathered in task order, so the list is the same, element for
 * element, whichever thread ran which task and with one thread or two.
 * A tree of more than one task (32,768 edges or more) owns a second
 * thread, started by npr_sil_tree_create and joined by
 * npr_sil_tree_destroy, that sleeps between searches; a search wakes it
 * and both take tasks. So with two threads (the default) one search at a
 * time may run on a tree; with npr_sil_tree_set_threads(t, 1) the search
 * keeps no state in the tree and any number of threads may search it at
 * once, each with its own `out`.
 */
#ifndef NPR_SILHOUETTE_TREE_H
#define NPR_SILHOUETTE_TREE_H

#include <stddef.h>
#include <stdint.h>

#include "silhouette.h"

typedef struct npr_sil_tree npr_sil_tree;

/* Builds the hierarchy over s's TESTED and FLIPPED edges. s (and its mesh
 * and adjacency) must outlive the tree and not change while it lives. A
 * mesh with no such edge gives an empty tree, whose search finds nothing.
 * Returns NULL on out of memory (a thread that cannot start is not an
 * error: the tree searches with one); the caller frees the tree with
 * npr_sil_tree_destroy. */
npr_sil_tree *npr_sil_tree_create(const npr_sil_mesh *s);

/* Searches with 1 thread (the calling one) or 2 (it and the tree's
 * own, the default). A tree that could not start its thread, or of one
 * task, searches with one either way. Not while a search runs. */
void npr_sil_tree_set_threads(npr_sil_tree *t, int threads);

/* Frees t, joining its thread; NULL is a no-op. */
void npr_sil_tree_destroy(npr_sil_tree *t);

/* Every silhouette edge for v: the same set as npr_sil_exact, without
 * duplicates, in the tree's order rather than edge order (the same order
 * for the same view and tree, with either thread count). `out` must hold
 * s->adj->edge_count entries (the search also uses it for its
 * candidates). `tested`, unless NULL, gets how many edges npr_sil_test_d
 * decided in this call. Returns the count. */
uint32_t npr_sil_tree_find(const npr_sil_tree *t, const npr_sil_view *v,
                           uint32_t *out, uint32_t *tested);

/* How many tasks the search is cut into (1 for an empty tree). */
uint32_t npr_sil_tree_tasks(const npr_sil_tree *t);

/* Bytes the tree holds (its nodes and itself), for reporting. */
size_t npr_sil_tree_bytes(const npr_sil_tree *t);

#endif
