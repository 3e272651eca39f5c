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
    uint32_t components;        /* sets of faces connected through vertices */
    int closed;                 /* no border and no non-manifold edge */
    uint32_t misoriented_edges; /* two-face edges both faces run the
                                   same way (a face wound the other way) */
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
    const char *source; /* "file", "cache", "generated", "memory" (static) */
} npr_mesh;

void npr_mesh_free(npr_mesh *m);

/* Merges vertices with bit-identical positions (meshoptimizer's remap on the
 * position stream alone), so that faces split only by normals or texture
 * coordinates in the file share vertices again. Drops unused vertices. */
int npr_mesh_weld_exact(npr_mesh *m);

/* The default weld tolerance, relative to the bounding box's diagonal. */
#define NPR_WELD_TOLERANCE 1e-6

/* Merges vertices closer than `relative` times the bounding box's diagonal
 * (each to the first vertex found within that distance), then drops unused
 * vertices. Exact duplicates are merged whatever the tolerance. Returns 0
 * or -1 (memory). */
int npr_mesh_weld(npr_mesh *m, double relative);

/* Returns 0 when every coordinate is finite and every index is below
 * vertex_count, else -1 with what is wrong in err (vertex or face number). */
int npr_mesh_validate(const npr_mesh *m, char *err, size_t errlen);

/* Moves and scales positions into the unit sphere around the origin: the
 * centre is the bounding box's centre, the radius the farthest vertex from
 * it. Records model_scale and model_center. Empty meshes are left alone. */
void npr_mesh_normalise(npr_mesh *m);

/* Area-weighted vertex normals. Degenerate faces add nothing; a vertex
 * touched only by degenerate faces gets the direction from the origin (or
 * +z at the origin), never NaN or a zero vector. Returns 0 or -1 (memory). */
int npr_mesh_vertex_normals(npr_mesh *m);

/* Edge and orientation statistics into m->stats. Indices must be valid
 * (npr_mesh_validate). Returns 0 or -1 (memory). */
int npr_mesh_topology(npr_mesh *m);

/* Vertex-cache then vertex-fetch order (meshoptimizer). Positions and
 * normals (if built) are reordered together. Returns 0 or -1. */
int npr_mesh_optimise(npr_mesh *m);

/* As npr_mesh_optimise, with meshoptimizer's overdraw order between the
 * cache and fetch orders (Sander, Nehab and Barczak, "Fast triangle
 * reordering for vertex locality and reduced overdraw", SIGGRAPH 2007):
 * clusters of the cache order sorted so that the ones facing outwards
 * come first, trading at most `threshold` (1.05: 5%) of the cache
 * efficiency for less overdraw. Returns 0 or -1 (memory). */
int npr_mesh_optimise_overdraw(npr_mesh *m, float threshold);

/* Simplifies to about ratio * face_count faces with meshopt_simplify
 * (topology-preserving edge collapses), then drops unused vertices. Normals
 * must not be built yet. *error gets meshoptimizer's resulting error,
 * relative to the mesh's extent. ratio >= 1 leaves m alone. Returns 0 or
 * -1 (memory). */
int npr_mesh_simplify(npr_mesh *m, double ratio, double *error);

/* The mesh's extent as meshoptimizer measures simplification error: its
 * bounding box's largest side (meshopt_simplifyScale). An error relative
 * to the extent times this is in model units. */
double npr_mesh_extent(const npr_mesh *m);

/* A copy of src's positions and faces (no normals) simplified as far as
 * meshopt_simplify can go without its error estimate passing target
 * (relative to the extent; no face-count target), unused vertices
 * dropped, into the empty dst. *error gets the error it reached, relative
 * to the extent: a quadric estimate at the vertices (meshoptimizer 0.18),
 * not a bound on the distance between the surfaces. Every level of detail
 * is built from the full mesh this way, since the error is only measured
 * against the input. Returns 0 or -1 (memory; dst is then empty). */
int npr_mesh_simplify_to_error(const npr_mesh *src, double target,
                               npr_mesh *dst, double *error);

/* (P1 - P0) x (P2 - P0) of face f in double, into n; returns its length.
 * In double, so that a mesh of size 1e-20 keeps its faces (the float cross
 * product's squared length would underflow to 0). */
double npr_face_cross_d(const npr_mesh *m, uint32_t f, double n[3]);

/* Unit face normals, 3 floats per face into `out` (face_count * 3 floats);
 * (0,0,0) for a degenerate face (a repeated index, or a cross product of
 * length 0 or not finite). */
void npr_mesh_face_normals(const npr_mesh *m, float *out);

/* The angle in degrees between two vectors, as atan2(|a x b|, a . b): exact
 * near 0 and 180 degrees where acos of a rounded dot product is not, and
 * never outside [0, 180]. 0 when either vector is zero. */
double npr_angle_deg(const float a[3], const float b[3]);

#define NPR_NO_FACE UINT32_MAX

/* One undirected edge and the faces that use it. */
typedef struct npr_edge {
    uint32_t v0, v1;     /* v0 < v1 */
    uint32_t first;      /* its faces: faces[first .. first + count - 1] */
    uint32_t count;      /* 1: border, 2: manifold, >= 3: non-manifold */
} npr_edge;

/* Edge adjacency: every undirected edge of non-zero length with its faces,
 * in order of (v0, v1). */
typedef struct npr_adjacency {
    npr_edge *edges;
    uint32_t edge_count;
    uint32_t *faces;     /* the faces of all edges, edge by edge */
    uint32_t border, nonmanifold;
} npr_adjacency;

/* Builds a's arrays (the caller frees with npr_adjacency_free). Returns 0 or
 * -1 (memory). */
int npr_adjacency_build(const npr_mesh *m, npr_adjacency *a);
void npr_adjacency_free(npr_adjacency *a);

/* 1 when edge e has two faces that run it in the same direction (one of
 * them is wound the other way round), else 0. */
int npr_edge_misoriented(const npr_mesh *m, const npr_adjacency *a,
                         uint32_t e);

/* Crease edges for a threshold in degrees: edges with exactly two faces,
 * both non-degenerate, whose face normals are more than `degrees` apart
 * (npr_angle_deg). The second normal is negated first on a misoriented
 * edge, so that a flipped face makes no false creases. Border, non-manifold
 * and degenerate-face edges are never creases. face_normals as from
 * npr_mesh_face_normals. *edges gets a malloc'd list of edge indices into a
 * (NULL when *count is 0). Returns 0 or -1 (memory). */
int npr_creases_build(const npr_mesh *m, const npr_adjacency *a,
                      const float *face_normals, double degrees,
                      uint32_t **edges, uint32_t *count);

/* A UV sphere of radius 1 with `rings` latitude bands and `segments`
 * longitude segments, closed (poles shared) and outward-oriented. Normals
 * are left to npr_mesh_vertex_normals, as for any mesh. Returns 0 or -1. */
int npr_mesh_sphere(npr_mesh *m, int rings, int segments);

#endif
