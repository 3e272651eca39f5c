/*
 * The 2004 program's pencil shading, its CPU half, GL-free: a tone per
 * vertex, a level per vertex, the faces sorted into one bin per level, and
 * every face whose vertices fall in different levels split into pieces
 * that each lie in one level, by walking the face's vertices and
 * interpolating a new vertex wherever two neighbours differ in level. Each
 * bin is then drawn with its level's stroke texture (pencil.bins).
 *
 * Tone and level follow the band rule of algorithms/cel.h,
 * t = (1 + n.l) / 2 clamped to [0, 1], band k of L holds [k/L, (k+1)/L),
 * with one refinement: tones are floats, so the boundaries are too. The
 * boundary k/L is (float)(k/L) (npr_bins_boundary), and a vertex whose
 * tone is that float is exactly on the boundary even where k/L itself has
 * no float (L = 3, 7, ...). The bands differ from npr_cel_level_of_tone
 * only for a tone equal to a boundary that rounded down.
 * Tone is linear across a face (the per-vertex tone interpolated), so the
 * points of a face in band k are the face cut by two parallel lines, a
 * convex polygon, which is fanned into triangles.
 *
 * The guarantees the tests hold it to:
 *   - the pieces of a face add up to its area, up to the rounding of new
 *     vertices to float: each may leave its edge by 6e-8 of its
 *     coordinates, which changes the total by about that over the face's
 *     height (1e-6 for a face a tenth as high as it is far from the origin,
 *     1e-5 for a bunny face);
 *   - every piece lies in one band: its vertices' tones are within
 *     [k/L, (k+1)/L];
 *   - a new vertex lies on a band boundary: it is computed from its edge's
 *     two end vertices (the lower index first) and the boundary tone, in
 *     double, so the two faces of an edge cut it at bit-identical points
 *     and a closed mesh stays closed (no cracks, no T-junctions);
 *   - a cut point is a function of its edge and its boundary alone (the
 *     boundaries strictly between the edge's two end tones), so the faces
 *     of an edge share one new vertex for it: the first face to reach the
 *     edge makes its cuts, in rising tone, and the others index them. The
 *     edges are numbered once, at init, from the mesh's faces;
 *   - a vertex exactly on a boundary makes no zero-area piece: a face
 *     only touching a band (at a vertex or along an edge) is not cut for
 *     it.
 * The 2004 program did not share them: each face made its own bit-identical
 * copies. copy_cuts = 1 (set after npr_bins_init) makes them so again, the
 * same bits on more vertices, for test.pencil_2004, the reference that
 * pencil.bins' frames are held to.
 */
#ifndef NPR_PENCIL_BINS_H
#define NPR_PENCIL_BINS_H

#include <stddef.h>
#include <stdint.h>

#include "mesh.h"

enum { NPR_BINS_MAX_LEVELS = 16 };

typedef struct npr_bins {
    int levels;
    uint32_t vertex_count; /* the mesh's; new vertices are numbered after */
    /* Per mesh vertex, filled by npr_bins_tones or the caller. */
    float *tone;
    /* Output of npr_bins_build. Bin k's triangles are bin[k][0 ..
     * bin_len[k]) (3 indices per triangle, counter-clockwise as their
     * face); bin 0 is the darkest. */
    uint32_t *bin[NPR_BINS_MAX_LEVELS];
    size_t bin_len[NPR_BINS_MAX_LEVELS];
    /* The new vertices: vertex vertex_count + i has position new_pos[3i..],
     * normal new_nrm[3i..] (interpolated, normalised), tone new_tone[i]
     * (exactly the boundary's) and lies on the edge new_edge[2i],
     * new_edge[2i + 1] of the mesh (the lower index first). */
    float *new_pos, *new_nrm, *new_tone;
    uint32_t *new_edge;
    uint32_t new_count;
    uint32_t split_faces; /* faces cut this frame */
    int copy_cuts;        /* 1: a face's own copies of its edges' cuts */
    /* Internal: each vertex's band; the edge of each face's corner e
     * (corners e, e + 1) and, per edge, its first new vertex this build
     * (its cuts follow in rising tone) or UINT32_MAX; the capacities of
     * the growable buffers, kept between frames. */
    uint8_t *band;
    uint32_t *face_edge, *edge_cut;
    uint32_t edge_count;
    size_t bin_cap[NPR_BINS_MAX_LEVELS], new_cap;
} npr_bins;

/* Band k's lower boundary, k/L rounded to float, widened to double. */
double npr_bins_boundary(int k, int levels);

/* The band of tone t among `levels`: the largest k with
 * npr_bins_boundary(k, levels) <= t (t below 0 gives 0, NaN too). */
int npr_bins_band(float t, int levels);

/* Prepares b for m with `levels` bands (1..NPR_BINS_MAX_LEVELS). Returns 0
 * or -1 (memory). Free with npr_bins_free. */
int npr_bins_init(npr_bins *b, const npr_mesh *m, int levels);
void npr_bins_free(npr_bins *b);

/* b->tone for light l (unit, object space) from m's vertex normals, as the
 * shaders compute it: t = (1 + n.l) / 2 in float, clamped to [0, 1], a NaN
 * as 0. */
void npr_bins_tones(npr_bins *b, const npr_mesh *m, const float l[3]);

/* Bins and splits m's faces by b->tone. m's normals must be built (new
 * vertices interpolate them). Returns 0 or -1 (memory; b then holds
 * nothing drawable). */
int npr_bins_build(npr_bins *b, const npr_mesh *m);

#endif
