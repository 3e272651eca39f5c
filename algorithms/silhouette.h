/*
 * Feature edges of a triangle mesh as the 2004 program defined them, and
 * the exact brute-force silhouette reference every line variant is
 * measured against. GL-free.
 *
 *   border      an edge with one face (view-independent);
 *   crease      an edge whose two face normals are more than `crease`
 *               degrees apart (npr_creases_build; view-independent);
 *   silhouette  an edge with one face toward the viewer and one away. The
 *               2004 test: v = eye - P[v0] (or the view direction under an
 *               orthographic projection); a silhouette when
 *               (v . n0)(v . n1) <= 0.
 *
 * The rules for edges the 2004 write-up did not meet (tested in
 * tests/test_silhouette.c):
 *   - A non-manifold edge (three or more faces) is drawn always, with the
 *     borders: it is a view-independent seam, and with three faces some
 *     two always face the same way, so no facing test can classify it.
 *   - Faces of zero area (npr_mesh_face_normals gives them (0,0,0)) take
 *     part in no facing or crease test: a two-face edge with such a face is
 *     never a silhouette or a crease. A one-face edge is a border whatever
 *     its face.
 *   - The product's sign is taken as a comparison of the two signs, so
 *     two tiny dot products whose product underflows to zero do not make a
 *     silhouette. A dot product of exactly 0 (the eye in a face's plane)
 *     makes one: "<= 0" as written.
 *   - Flipped faces: when both faces of an edge run it in the same
 *     direction (one face is wound the other way round), n1 is negated
 *     before the test, so that the edge is a silhouette where the surface
 *     really turns away and not everywhere. Such edges are counted in
 *     `misoriented` so that the harness can report them.
 *
 * Ownership: npr_sil_mesh owns its arrays (npr_sil_mesh_free); the mesh
 * and adjacency it was built from must outlive it.
 */
#ifndef NPR_SILHOUETTE_H
#define NPR_SILHOUETTE_H

#include <stddef.h>
#include <stdint.h>

#include "mesh.h"

/* What an edge of the adjacency is, for the line variants. */
typedef enum npr_edge_class {
    NPR_EDGE_NONE,    /* two faces, at least one of zero area: never drawn */
    NPR_EDGE_BORDER,  /* one face, or three and more: always drawn */
    NPR_EDGE_TESTED,  /* two faces of non-zero area, wound consistently */
    NPR_EDGE_FLIPPED, /* two faces of non-zero area running the edge the
                         same way: n1 is negated in the test */
    NPR_EDGE_CLASS_COUNT
} npr_edge_class;

/* Where the viewer is. Under perspective v = eye - P[v0]; under an
 * orthographic projection v = eye itself, the direction from the model
 * towards the viewer (the camera looks at the origin). */
typedef struct npr_sil_view {
    double eye[3];
    int ortho;
} npr_sil_view;

/* The per-model data every CPU silhouette search shares. */
typedef struct npr_sil_mesh {
    const npr_mesh *mesh;
    const npr_adjacency *adj;
    uint8_t *cls;      /* npr_edge_class, one per adjacency edge */
    uint32_t *faces;   /* 2 per edge: its faces for TESTED and FLIPPED
                          edges, NPR_NO_FACE otherwise */
    float *normals;    /* 3 per face: unit normals (npr_mesh_face_normals) */
    double *normals_d; /* 3 per face: (P1 - P0) x (P2 - P0) in double */
    uint32_t *border;  /* the BORDER edges, in edge order */
    uint32_t border_count;
    uint32_t tested;      /* TESTED + FLIPPED edges */
    uint32_t misoriented; /* FLIPPED edges */
} npr_sil_mesh;

/* Builds s for mesh m and its adjacency a (npr_adjacency_build). `face_
 * normals`: 3 per face as from npr_mesh_face_normals, copied. Returns 0,
 * or -1 (memory; s is then empty). */
int npr_sil_mesh_build(const npr_mesh *m, const npr_adjacency *a,
                       const float *face_normals, npr_sil_mesh *s);
void npr_sil_mesh_free(npr_sil_mesh *s);

/* Fills v from an eye position in object space. */
void npr_sil_view_set(npr_sil_view *v, const float eye[3], int ortho);

/* The reference test of one edge, in double precision, exactly as the
 * header describes: 1 for a silhouette, 0 otherwise (also for BORDER and
 * NONE edges). Every exact variant decides its edges with this function,
 * so that exact means identical to npr_sil_exact. */
int npr_sil_test_d(const npr_sil_mesh *s, uint32_t edge,
                   const npr_sil_view *v);

/* The same test in single precision with the unit float normals, as the
 * 2004 program ran it. eye as for npr_sil_view. */
int npr_sil_test_f(const npr_sil_mesh *s, uint32_t edge, const float eye[3],
                   int ortho);

/* Every silhouette edge by brute force with npr_sil_test_d, in edge order.
 * `out` must hold s->adj->edge_count entries. Returns how many. */
uint32_t npr_sil_exact(const npr_sil_mesh *s, const npr_sil_view *v,
                       uint32_t *out);

/* How a line variant's edge set is scored against this one: npr_sil_score
 * (results/sil_score.h), a metric. */

#endif
