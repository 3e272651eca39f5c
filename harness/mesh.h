/*
 * The indexed triangle mesh every variant draws, and the CPU passes that
 * prepare it. GL-free: mesh_gl.h uploads it.
 *
 * Who owns what: npr_mesh owns its arrays; npr_mesh_free releases them.
 */
#ifndef NPR_MESH_H
#define NPR_MESH_H

#include <stddef.h>
#include <stdint.h>

typedef struct npr_mesh_stats {
    uint32_t edges;             /* undirected, zero-length edges excluded */
    uint32_t border_edges;      /* edges with one face */
    uint32_t nonmanifold_edges; /* edges with three or more faces */
    uint32_t degenerate_faces;  /* repeated index or zero area */
    int closed;                 /* no border and no non-manifold edge */
    int oriented;               /* every two-face edge used in opposite
                                   directions by its faces */
    double signed_volume;       /* > 0: faces wind counter-clockwise seen
                                   from outside (meaningful when closed) */
} npr_mesh_stats;

typedef struct npr_mesh {
    float *positions;  /* 3 per vertex, after npr_mesh_normalise: unit sphere */
    float *normals;    /* 3 per vertex, NULL until npr_mesh_vertex_normals */
    uint32_t *indices; /* 3 per face, counter-clockwise seen from outside */
    uint32_t vertex_count, face_count;
    double model_scale;     /* radius of the original bounding sphere */
    double model_center[3]; /* its centre in the file's coordinates */
    npr_mesh_stats stats;   /* filled by npr_mesh_topology */
} npr_mesh;

void npr_mesh_free(npr_mesh *m);

/* Merges vertices with bit-identical positions (meshoptimizer's remap on the
 * position stream alone), so that faces split only by normals or texture
 * coordinates in the file share vertices again. Drops unused vertices. */
int npr_mesh_weld_exact(npr_mesh *m);

/* Moves and scales positions into the unit sphere around the origin: the
 * centre is the bounding box's centre, the radius the farthest vertex from
 * it. Records model_scale and model_center. Empty meshes are left alone. */
void npr_mesh_normalise(npr_mesh *m);

/* Area-weighted vertex normals. Degenerate faces add nothing; a vertex
 * touched only by degenerate faces gets the direction from the origin (or
 * +z at the origin), never NaN or a zero vector. Returns 0 or -1 (memory). */
int npr_mesh_vertex_normals(npr_mesh *m);

/* Edge and orientation statistics into m->stats. Returns 0 or -1. */
int npr_mesh_topology(npr_mesh *m);

/* Vertex-cache then vertex-fetch order (meshoptimizer). Positions and
 * normals (if built) are reordered together. Returns 0 or -1. */
int npr_mesh_optimise(npr_mesh *m);

/* A UV sphere of radius 1 with `rings` latitude bands and `segments`
 * longitude segments, closed (poles shared) and outward-oriented. Normals
 * are left to npr_mesh_vertex_normals, as for any mesh. Returns 0 or -1. */
int npr_mesh_sphere(npr_mesh *m, int rings, int segments);

#endif
