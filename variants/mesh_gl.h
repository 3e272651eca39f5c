/*
 * A mesh in GL buffers: interleaved position (attribute 0) and normal
 * (attribute 1) as floats, and indices as 16-bit when the vertex count
 * allows (less to fetch on llvmpipe's front end), else 32-bit.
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

#include "gl.h"
#include "mesh.h"

typedef struct npr_gpu_mesh {
    GLuint vao, vbo, ibo;
    GLsizei index_count;
    GLenum index_type;
    size_t bytes; /* buffer memory, for gpu_bytes */
    int parts;    /* draws per npr_gpu_mesh_draw, flushed in between */
} npr_gpu_mesh;

/* Uploads m (its normals must be built), to be drawn in `parts` >= 1
 * parts. Returns 0 or -1 (memory). */
int npr_gpu_mesh_create(npr_gpu_mesh *g, const npr_mesh *m, int parts);
/* Binds the VAO and draws every triangle, in g->parts parts. */
void npr_gpu_mesh_draw(const npr_gpu_mesh *g);
void npr_gpu_mesh_destroy(npr_gpu_mesh *g);

#endif
