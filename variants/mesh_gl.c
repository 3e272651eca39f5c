#include "mesh_gl.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

int npr_gpu_mesh_create(npr_gpu_mesh *g, const npr_mesh *m, int parts)
{
    NPR_CHECK(m->normals && parts >= 1, "GPU mesh needs normals%s and at "
              "least one part (%d)", m->normals ? "" : " (none)", parts);
    memset(g, 0, sizeof *g);
    size_t nv = m->vertex_count, ni = (size_t)m->face_count * 3;
    int small = nv <= 65536;
    size_t vbytes = nv * 6 * sizeof(float);
    size_t ibytes = ni * (small ? sizeof(uint16_t) : sizeof(uint32_t));
    float *v = malloc(vbytes + 1);
    void *idx = malloc(ibytes + 1);
    if (!v || !idx) {
        free(v);
        free(idx);
        return -1;
    }
    for (size_t i = 0; i < nv; i++) {
        memcpy(&v[6 * i], &m->positions[3 * i], 3 * sizeof(float));
        memcpy(&v[6 * i + 3], &m->normals[3 * i], 3 * sizeof(float));
    }
    if (small)
        for (size_t i = 0; i < ni; i++)
            ((uint16_t *)idx)[i] = (uint16_t)m->indices[i];
    else
        memcpy(idx, m->indices, ibytes);

    gl.GenVertexArrays(1, &g->vao);
    gl.BindVertexArray(g->vao);
    gl.GenBuffers(1, &g->vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, g->vbo);
    gl.BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)vbytes, v, GL_STATIC_DRAW);
    gl.GenBuffers(1, &g->ibo);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g->ibo);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)ibytes, idx,
                  GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                           (void *)0);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                           (void *)(3 * sizeof(float)));
    gl.BindVertexArray(0);
    free(v);
    free(idx);
    g->index_count = (GLsizei)ni;
    g->parts = parts;
    g->index_type = small ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT;
    g->bytes = vbytes + ibytes;
    return 0;
}

void npr_gpu_mesh_draw(const npr_gpu_mesh *g)
{
    gl.BindVertexArray(g->vao);
    GLsizei triangles = g->index_count / 3;
    GLsizei per = (triangles + g->parts - 1) / g->parts * 3;
    size_t index_size = g->index_type == GL_UNSIGNED_SHORT ? 2 : 4;
    for (GLsizei first = 0; first < g->index_count; first += per) {
        GLsizei n = g->index_count - first < per ? g->index_count - first : per;
        gl.DrawElements(GL_TRIANGLES, n, g->index_type,
                        (void *)((size_t)first * index_size));
        /* Hands the part to the rasterizer now, so that on llvmpipe its
         * threads fill pixels while this thread transforms the next part. */
        if (first + per < g->index_count)
            gl.Flush();
    }
}

void npr_gpu_mesh_destroy(npr_gpu_mesh *g)
{
    if (gl.DeleteBuffers) {
        GLuint bufs[2] = {g->vbo, g->ibo};
        gl.DeleteBuffers(2, bufs);
        gl.DeleteVertexArrays(1, &g->vao);
    }
    memset(g, 0, sizeof *g);
}
