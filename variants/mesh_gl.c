#include "mesh_gl.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

int npr_snorm(float x, int bits)
{
    float top = (float)((1 << (bits - 1)) - 1);
    float c = x * top;
    c = c > top ? top : c < -top ? -top : c;
    return (int)lrintf(c);
}

uint32_t npr_pack_normal(const float n[3])
{
    uint32_t p = 0;
    for (int k = 0; k < 3; k++)
        p |= ((uint32_t)npr_snorm(n[k], 10) & 0x3ffu) << (10 * k);
    return p;
}

/* Whether every position lies in [-1, 1], where a normalised short
 * holds it. */
static int fits_snorm(const npr_mesh *m)
{
    for (size_t i = 0; i < (size_t)m->vertex_count * 3; i++)
        if (!(m->positions[i] >= -1.0f && m->positions[i] <= 1.0f))
            return 0;
    return 1;
}

/* Bytes a vertex takes in format f. */
static size_t stride_of(npr_gpu_format f)
{
    return f == NPR_GPU_PACKED16 ? 12 : f == NPR_GPU_PACKED ? 16 : 24;
}

/* Writes vertex i of m into dst in format f. */
static void put_vertex(unsigned char *dst, const npr_mesh *m, size_t i,
                       npr_gpu_format f)
{
    const float *p = &m->positions[3 * i], *n = &m->normals[3 * i];
    if (f == NPR_GPU_FLOAT) {
        memcpy(dst, p, 3 * sizeof(float));
        memcpy(dst + 12, n, 3 * sizeof(float));
        return;
    }
    size_t at = 12;
    if (f == NPR_GPU_PACKED16) {
        int16_t s[4] = {(int16_t)npr_snorm(p[0], 16),
                        (int16_t)npr_snorm(p[1], 16),
                        (int16_t)npr_snorm(p[2], 16), 0};
        memcpy(dst, s, sizeof s);
        at = 8;
    } else {
        memcpy(dst, p, 3 * sizeof(float));
    }
    uint32_t q = npr_pack_normal(n);
    memcpy(dst + at, &q, sizeof q);
}

/* Points attributes 0 and 1 of the bound VAO at the bound buffer in
 * format f. */
static void set_attributes(npr_gpu_format f)
{
    GLsizei stride = (GLsizei)stride_of(f);
    gl.EnableVertexAttribArray(0);
    if (f == NPR_GPU_PACKED16)
        gl.VertexAttribPointer(0, 3, GL_SHORT, GL_TRUE, stride, (void *)0);
    else
        gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, (void *)0);
    gl.EnableVertexAttribArray(1);
    if (f == NPR_GPU_FLOAT)
        gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                               (void *)(3 * sizeof(float)));
    else /* the fourth component (w) is read and ignored: vec3 a_normal */
        gl.VertexAttribPointer(1, 4, GL_INT_2_10_10_10_REV, GL_TRUE, stride,
                               (void *)(f == NPR_GPU_PACKED16 ? (size_t)8
                                                              : (size_t)12));
}

int npr_gpu_mesh_create(npr_gpu_mesh *g, const npr_mesh *m, int parts,
                        npr_gpu_format format)
{
    NPR_CHECK(m->normals && parts >= 1, "GPU mesh needs normals%s and at "
              "least one part (%d)", m->normals ? "" : " (none)", parts);
    memset(g, 0, sizeof *g);
    if (format == NPR_GPU_PACKED16 && !fits_snorm(m))
        format = NPR_GPU_PACKED;
    size_t nv = m->vertex_count, ni = (size_t)m->face_count * 3;
    int small = nv <= 65536;
    size_t stride = stride_of(format);
    size_t vbytes = nv * stride;
    size_t ibytes = ni * (small ? sizeof(uint16_t) : sizeof(uint32_t));
    unsigned char *v = malloc(vbytes + 1);
    void *idx = malloc(ibytes + 1);
    if (!v || !idx) {
        free(v);
        free(idx);
        return -1;
    }
    for (size_t i = 0; i < nv; i++)
        put_vertex(v + stride * i, m, i, format);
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
    set_attributes(format);
    gl.BindVertexArray(0);
    free(v);
    free(idx);
    g->index_count = (GLsizei)ni;
    g->parts = parts;
    g->index_type = small ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT;
    g->bytes = vbytes + ibytes;
    g->format = format;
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
