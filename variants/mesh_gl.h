/*
 * A mesh in GL buffers: interleaved position (attribute 0) and normal
 * (attribute 1), as floats or packed (npr_gpu_format), and indices as
 * 16-bit when the vertex count allows (less to fetch on llvmpipe's front
 * end), else 32-bit.
 *
 * The mesh is drawn in `parts` consecutive index ranges with a glFlush
 * between them (the `split=` key). llvmpipe transforms and bins triangles on
 * the calling thread and rasterizes only when a scene is flushed; a flush
 * mid-frame lets its rasterizer threads work on one part while the next is
 * transformed. Bunny, 512x512, 2-core VM, EGL/llvmpipe, split=8 against 1
 * in one run: about 1.1x with llvmpipe's default two rasterizer threads and
 * 1.4x with LP_NUM_THREADS=1 (runs vary by 20-30% here, so this is a
 * median of alternating cells). On a GPU a flush is a cheap submission.
 */
#ifndef NPR_MESH_GL_H
#define NPR_MESH_GL_H

#include <stddef.h>
#include <stdint.h>

#include "gl.h"
#include "mesh.h"

/* The vertex format (opt=): every format keeps the attributes' locations
 * and GLSL types (vec3 position, vec3 normal), so no shader changes.
 * PACKED: float positions, normals as GL_INT_2_10_10_10_REV normalised
 * (16 bytes a vertex, not 24; each normal component within 1/1022 of
 * the float's). PACKED16: as PACKED with positions as normalised 16-bit
 * GL_SHORTs too (12 bytes; within 1/65534 of the float's, for a mesh
 * inside [-1, 1]^3, as npr_mesh_normalise leaves it; a mesh outside
 * keeps float positions). */
typedef enum npr_gpu_format {
    NPR_GPU_FLOAT,
    NPR_GPU_PACKED,
    NPR_GPU_PACKED16
} npr_gpu_format;

typedef struct npr_gpu_mesh {
    GLuint vao, vbo, ibo;
    GLsizei index_count;
    GLenum index_type;
    size_t bytes; /* buffer memory, for gpu_bytes */
    npr_gpu_format format; /* as uploaded (PACKED16 may fall back) */
    int parts;    /* draws per npr_gpu_mesh_draw, flushed in between */
} npr_gpu_mesh;

/* Uploads m (its normals must be built) in `format`, to be drawn in
 * `parts` >= 1 parts. Returns 0 or -1 (memory). */
int npr_gpu_mesh_create(npr_gpu_mesh *g, const npr_mesh *m, int parts,
                        npr_gpu_format format);

/* One component in [-1, 1] as GL's signed normalised integer of `bits`
 * bits (GL 4.2's rule: c / (2^(bits-1) - 1)), rounded to nearest. */
int npr_snorm(float x, int bits);
/* A normal as GL_INT_2_10_10_10_REV: x in bits 0-9, y 10-19, z 20-29,
 * w (0) in 30-31. */
uint32_t npr_pack_normal(const float n[3]);
/* Binds the VAO and draws every triangle, in g->parts parts. */
void npr_gpu_mesh_draw(const npr_gpu_mesh *g);
void npr_gpu_mesh_destroy(npr_gpu_mesh *g);

#endif
