/*
 * test.pencil_2004: pencil.bins as it was before it cached its bins, kept
 * so that tests/test_pencil_cache.c can hold pencil.bins' frames to it
 * byte for byte. It is the 2004 program's way exactly: every frame the
 * tones, the binning and the cutting (algorithms/pencil_bins.h) with each
 * face's own copies of its edges' cut points (copy_cuts), the new
 * vertices and all the indices uploaded, one draw call per band, no flush
 * between. No research result uses it; measure pencil.bins.
 */
#include <stdio.h>
#include <stdlib.h>

#include "pencil_bins.h"
#include "pencil_common.h"

typedef struct state {
    npr_pencil pencil;
    npr_bins bins;
    const npr_mesh *mesh;
    GLuint vao, vbo[2], ibo; /* positions, normals; indices */
    size_t vertex_cap;       /* vertices the two buffers hold */
    size_t index_cap;        /* indices the index buffer holds */
} state;

/* (Re)allocates the vertex buffers for cap vertices, the mesh's own first. */
static void vertex_buffers(state *s, size_t cap)
{
    const npr_mesh *m = s->mesh;
    size_t n = m->vertex_count;
    const float *src[2] = {m->positions, m->normals};
    for (int i = 0; i < 2; i++) {
        gl.BindBuffer(GL_ARRAY_BUFFER, s->vbo[i]);
        gl.BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(cap * 3 * sizeof(float)),
                      NULL, GL_DYNAMIC_DRAW);
        gl.BufferSubData(GL_ARRAY_BUFFER, 0,
                         (GLsizeiptr)(n * 3 * sizeof(float)), src[i]);
    }
    s->vertex_cap = cap;
}

static void teardown(void *p)
{
    state *s = p;
    if (gl.DeleteBuffers) {
        gl.DeleteBuffers(2, s->vbo);
        gl.DeleteBuffers(1, &s->ibo);
        gl.DeleteVertexArrays(1, &s->vao);
    }
    npr_bins_free(&s->bins);
    npr_pencil_teardown(&s->pencil);
    free(s);
}

static int setup(const npr_scene *scene, void **out, char *err,
                 size_t errlen)
{
    const npr_variant *v = scene->variant;
    state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "%s: out of memory", v->name);
        return -1;
    }
    if (npr_pencil_setup(NPR_PENCIL_KIND_BINS, scene, &s->pencil, err,
                         errlen) != 0) {
        free(s);
        return -1;
    }
    if (!scene->mesh) {
        snprintf(err, errlen, "%s: has no mesh to bin (as a reference it "
                 "cannot run)", v->name);
        teardown(s);
        return -1;
    }
    s->mesh = scene->mesh;
    if (npr_bins_init(&s->bins, s->mesh, s->pencil.levels) != 0) {
        snprintf(err, errlen, "%s: out of memory for the bins", v->name);
        teardown(s);
        return -1;
    }
    /* Each face its own copies of its edges' cuts, as in 2004. */
    s->bins.copy_cuts = 1;
    gl.GenVertexArrays(1, &s->vao);
    gl.GenBuffers(2, s->vbo);
    gl.GenBuffers(1, &s->ibo);
    gl.BindVertexArray(s->vao);
    /* Room for new vertices of a tenth of the faces, grown when a frame
     * cuts more. */
    vertex_buffers(s, s->mesh->vertex_count + s->mesh->face_count / 10 + 64);
    for (GLuint i = 0; i < 2; i++) {
        gl.BindBuffer(GL_ARRAY_BUFFER, s->vbo[i]);
        gl.EnableVertexAttribArray(i);
        gl.VertexAttribPointer(i, 3, GL_FLOAT, GL_FALSE, 0, NULL);
    }
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, s->ibo);
    gl.BindVertexArray(0);
    *out = s;
    return 0;
}

static void cpu(void *p, const npr_frame *f)
{
    state *s = p;
    npr_pencil_frame(&s->pencil, f);
    npr_bins_tones(&s->bins, s->mesh, f->light);
    /* On failure (memory) the bins are empty and the frame draws nothing,
     * which the capture pass's images show. */
    if (npr_bins_build(&s->bins, s->mesh) != 0)
        for (int k = 0; k < s->bins.levels; k++)
            s->bins.bin_len[k] = 0;
}

static void draw(void *p, const npr_frame *f)
{
    state *s = p;
    npr_bins *b = &s->bins;
    gl.BindVertexArray(s->vao);
    size_t need = (size_t)b->vertex_count + b->new_count;
    if (need > s->vertex_cap)
        vertex_buffers(s, need + need / 4);
    if (b->new_count) {
        const float *src[2] = {b->new_pos, b->new_nrm};
        for (int i = 0; i < 2; i++) {
            gl.BindBuffer(GL_ARRAY_BUFFER, s->vbo[i]);
            gl.BufferSubData(GL_ARRAY_BUFFER,
                             (GLintptr)((size_t)b->vertex_count * 12),
                             (GLsizeiptr)((size_t)b->new_count * 12), src[i]);
        }
    }
    size_t total = 0;
    for (int k = 0; k < b->levels; k++)
        total += b->bin_len[k];
    /* A fresh index store every frame (orphaning), so the upload never
     * waits for the last frame's draws. */
    if (total > s->index_cap)
        s->index_cap = total + total / 4;
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                  (GLsizeiptr)(s->index_cap * sizeof(uint32_t)), NULL,
                  GL_STREAM_DRAW);
    size_t off = 0;
    for (int k = 0; k < b->levels; k++) {
        gl.BufferSubData(GL_ELEMENT_ARRAY_BUFFER,
                         (GLintptr)(off * sizeof(uint32_t)),
                         (GLsizeiptr)(b->bin_len[k] * sizeof(uint32_t)),
                         b->bin[k]);
        off += b->bin_len[k];
    }
    npr_pencil_bind(&s->pencil, f);
    off = 0;
    for (int k = 0; k < b->levels; k++) {
        if (b->bin_len[k]) {
            gl.Uniform1i(s->pencil.u_bin_level, k);
            gl.DrawElements(GL_TRIANGLES, (GLsizei)b->bin_len[k],
                            GL_UNSIGNED_INT,
                            (const void *)(off * sizeof(uint32_t)));
        }
        off += b->bin_len[k];
    }
    gl.BindVertexArray(0);
}

static size_t texture_bytes(const void *p)
{
    return npr_pencil_gpu_bytes(&((const state *)p)->pencil);
}

static size_t gpu_bytes(const void *p)
{
    const state *s = p;
    return npr_pencil_gpu_bytes(&s->pencil) + s->vertex_cap * 24 +
           s->index_cap * sizeof(uint32_t);
}

const npr_variant npr_variant_test_pencil_2004 = {
    .name = "test.pencil_2004",
    .kind = NPR_KIND_SHADE,
    .summary = "pencil.bins before its cache, re-binned and re-uploaded "
               "every frame: the reference its frames are tested against",
    .cite = "the 2004 program's pencil shading",
    .params = npr_pencil_params,
    .needs = NPR_NEED_NORMALS,
    .setup = setup,
    .cpu = cpu,
    .draw = draw,
    .gpu_bytes = gpu_bytes,
    .texture_bytes = texture_bytes,
    .teardown = teardown,
};
