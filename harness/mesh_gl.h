/*
 * A mesh in GL buffers: interleaved position (attribute 0) and normal
 * (attribute 1) as floats, and indices as 16-bit when the vertex count
 * allows (less to fetch on llvmpipe's front end), else 32-bit.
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
} npr_gpu_mesh;

/* Uploads m (its normals must be built). Returns 0 or -1 (memory). */
int npr_gpu_mesh_create(npr_gpu_mesh *g, const npr_mesh *m);
/* Binds the VAO and draws every triangle. */
void npr_gpu_mesh_draw(const npr_gpu_mesh *g);
void npr_gpu_mesh_destroy(npr_gpu_mesh *g);

#endif
