/*
 * The sampled distance between two triangle surfaces: Metro's one-sided
 * and symmetric Hausdorff distances (Cignoni, Rocchini, Scopigno 1998),
 * to check a simplified mesh's real error against the error meshoptimizer
 * estimates for it. GL-free.
 *
 * Who owns what: the caller owns the meshes; nothing here keeps a pointer
 * into them. npr_nearest_grid_create copies what it needs, and
 * npr_nearest_grid_destroy frees it.
 *
 * Preconditions, checked in every build (NPR_CHECK): every index is below
 * vertex_count and every position a face uses is finite, as
 * npr_mesh_validate reports.
 */
#ifndef NPR_MESH_DISTANCE_H
#define NPR_MESH_DISTANCE_H

#include "mesh.h"

typedef struct npr_mesh_distance {
    double a_to_b_max, a_to_b_mean; /* over samples on a: distance to the
                                       nearest point of b's surface */
    double b_to_a_max, b_to_a_mean; /* the same from b to a */
    double hausdorff;               /* the larger of the two maxima */
    unsigned long samples_a, samples_b; /* samples taken on each */
} npr_mesh_distance;

/* Samples each mesh and measures every sample's distance to the nearest
 * point of the other mesh's triangles. The samples on a mesh are every
 * vertex that a face uses, then `samples` points on its faces, spread in
 * proportion to area: systematic sampling along the faces' running area
 * (each face gets its share of `samples`, rounded up or down), each point
 * uniform in its face. `seed` fixes every random choice, so a result
 * repeats exactly. A mesh whose faces all have zero area gets its vertex
 * samples only. Means are over all of a side's samples, vertices included.
 *
 * Empty meshes (no faces): an empty mesh has no samples (its side's max
 * and mean are 0), and a sample measured against an empty mesh is
 * INFINITY away. So two empty meshes are 0 apart, and an empty and a
 * non-empty one INFINITY, as Hausdorff distance defines it.
 *
 * Cost: a uniform grid is built over each mesh's triangles in turn (one at
 * a time), so memory is about 40 bytes a face of the larger mesh plus its
 * grid (at most 4 cells and 12 entries a face, 4 bytes each); each query
 * tests the triangles of the few cells near its point (about 20 on a
 * smooth surface). A 1,003,520-face mesh against a 50,174-face one, 200,000
 * samples each way plus the vertices, takes about 1.1 s on one core.
 * Meshes whose triangles' boxes all overlap (thousands of long slivers
 * across the whole mesh) fall back towards testing every triangle.
 * Returns 0, or -1 when memory runs out (*out is then all zero). */
int npr_mesh_distance_sampled(const npr_mesh *a, const npr_mesh *b,
                              unsigned long samples, unsigned seed,
                              npr_mesh_distance *out);

/* A uniform grid over one mesh's triangles for nearest-point queries: the
 * index npr_mesh_distance_sampled measures against, public so that tests
 * can check it point by point against brute force. */
typedef struct npr_nearest_grid npr_nearest_grid;

/* Copies m's triangles (degenerate ones included) into a new grid; NULL
 * when memory runs out. A mesh without faces gives a grid that answers
 * INFINITY. Free it with npr_nearest_grid_destroy. */
npr_nearest_grid *npr_nearest_grid_create(const npr_mesh *m);

/* The distance from p to the nearest point of the grid's triangles: exact
 * up to double rounding, wherever p is (outside the grid too). p must be
 * finite. */
double npr_nearest_grid_distance(const npr_nearest_grid *g, const double p[3]);

/* Frees g; NULL is a no-op. */
void npr_nearest_grid_destroy(npr_nearest_grid *g);

#endif
