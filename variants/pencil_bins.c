/*
 * pencil.bins: the 2004 program's pencil shading as it did it, on the CPU
 * (algorithms/pencil_bins.h): a tone per vertex from n.l, a band per
 * vertex, the faces sorted into one bin per band, faces that straddle
 * bands cut at the band boundaries, and each bin drawn with its band's
 * stroke texture. Textures, swap and spaces: pencil_common.h; space=screen
 * takes texture coordinates from the window position, which is the
 * projected vertex positions interpolated.
 *
 * The bins are a function of the light in object space alone (the mesh
 * and the band count are fixed for the variant's life), so they are kept
 * with the light they were made for and made again only when a frame's
 * light differs from it in any bit. Under light=object (a light fixed to
 * the model) that is never after the first frame: the cpu stage (cpu_ms)
 * is then the texture choice only, and the draw uploads nothing. Under
 * light=camera the light moves every frame and each frame re-bins, as
 * the 2004 program did.
 *
 * What reaches GL is made cheap for llvmpipe without changing a pixel:
 * each cut edge's new vertices shared by its faces (pencil_bins.h), so
 * half as many new vertices to upload and transform; positions and
 * normals interleaved in one buffer (the mesh's once, the new vertices
 * after them when the bins change), 16-bit indices while
 * the mesh's and the new vertices number at most 65536, and no upload at
 * all while the bins stand. One draw a band and no flush between: cutting
 * the draws into split= parts with flushes (mesh_gl.h) measured slower
 * here (docs/pencil.md). The triangles, their order and their
 * vertices' bits are those of re-binning every frame with each face's own
 * copies of its cuts (only the indices naming them differ), so every
 * frame is byte-identical to test.pencil_2004's (the variant before its
 * cache and its shared cuts), which tests/test_pencil_cache.c checks.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pencil_bins.h"
#include "pencil_common.h"

_Static_assert((int)NPR_BINS_MAX_LEVELS >= (int)NPR_PENCIL_MAX_LEVELS,
               "the bins hold every band levels= allows");

typedef struct state {
    npr_pencil pencil;
    npr_bins bins;
    const npr_mesh *mesh;
    GLuint vao, vbo, ibo; /* interleaved position and normal; indices */
    size_t vertex_cap;    /* vertices the vertex buffer holds */
    size_t index_bytes;   /* bytes of the index buffer's store */
    GLenum index_type;    /* of the uploaded indices */
    /* The bins' light, bit for bit, and whether the bins hold its bins. */
    float light[3];
    int binned;
    int dirty;            /* bins changed since the last upload */
    void *staging;        /* interleaved vertices or converted indices */
    size_t staging_cap;
} state;

static int staging(state *s, size_t bytes)
{
    if (bytes <= s->staging_cap)
        return 0;
    size_t c = bytes + bytes / 4;
    void *p = realloc(s->staging, c);
    if (!p)
        return -1;
    s->staging = p;
    s->staging_cap = c;
    return 0;
}

/* (Re)allocates the vertex buffer for cap vertices, the mesh's own first.
 * Returns 0 or -1 (memory for the interleaving). */
static int vertex_buffer(state *s, size_t cap)
{
    const npr_mesh *m = s->mesh;
    size_t n = m->vertex_count;
    if (staging(s, n * 6 * sizeof(float) + 1) != 0)
        return -1;
    float *v = s->staging;
    for (size_t i = 0; i < n; i++) {
        memcpy(&v[6 * i], &m->positions[3 * i], 3 * sizeof(float));
        memcpy(&v[6 * i + 3], &m->normals[3 * i], 3 * sizeof(float));
    }
    gl.BindBuffer(GL_ARRAY_BUFFER, s->vbo);
    gl.BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(cap * 6 * sizeof(float)),
                  NULL, GL_DYNAMIC_DRAW);
    gl.BufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)(n * 6 * sizeof(float)),
                     v);
    s->vertex_cap = cap;
    return 0;
}

static void teardown(void *p)
{
    state *s = p;
    if (gl.DeleteBuffers) {
        gl.DeleteBuffers(1, &s->vbo);
        gl.DeleteBuffers(1, &s->ibo);
        gl.DeleteVertexArrays(1, &s->vao);
    }
    free(s->staging);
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
    gl.GenVertexArrays(1, &s->vao);
    gl.GenBuffers(1, &s->vbo);
    gl.GenBuffers(1, &s->ibo);
    gl.BindVertexArray(s->vao);
    /* Room for new vertices of a tenth of the faces, grown when a frame
     * cuts more. */
    if (vertex_buffer(s, s->mesh->vertex_count + s->mesh->face_count / 10 +
                             64) != 0) {
        gl.BindVertexArray(0);
        snprintf(err, errlen, "%s: out of memory for the vertices", v->name);
        teardown(s);
        return -1;
    }
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                           (void *)0);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                           (void *)(3 * sizeof(float)));
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, s->ibo);
    gl.BindVertexArray(0);
    *out = s;
    return 0;
}

static void cpu(void *p, const npr_frame *f)
{
    state *s = p;
    npr_pencil_frame(&s->pencil, f);
    if (s->binned && memcmp(s->light, f->light, sizeof s->light) == 0)
        return;
    memcpy(s->light, f->light, sizeof s->light);
    npr_bins_tones(&s->bins, s->mesh, f->light);
    s->binned = npr_bins_build(&s->bins, s->mesh) == 0;
    /* On failure (memory) the bins are empty and the frame draws nothing,
     * which the capture pass's images show; the next frame tries again. */
    if (!s->binned)
        for (int k = 0; k < s->bins.levels; k++)
            s->bins.bin_len[k] = 0;
    s->dirty = 1;
}

/* Uploads the bins: the new vertices after the mesh's, and every bin's
 * indices one after another, bin 0 first. Returns 0 or -1 (memory: the
 * frame then draws nothing). */
static int upload(state *s)
{
    const npr_bins *b = &s->bins;
    size_t nv = (size_t)b->vertex_count + b->new_count;
    if (nv > s->vertex_cap && vertex_buffer(s, nv + nv / 4) != 0)
        return -1;
    if (b->new_count) {
        if (staging(s, (size_t)b->new_count * 6 * sizeof(float)) != 0)
            return -1;
        float *v = s->staging;
        for (size_t i = 0; i < b->new_count; i++) {
            memcpy(&v[6 * i], &b->new_pos[3 * i], 3 * sizeof(float));
            memcpy(&v[6 * i + 3], &b->new_nrm[3 * i], 3 * sizeof(float));
        }
        gl.BindBuffer(GL_ARRAY_BUFFER, s->vbo);
        gl.BufferSubData(GL_ARRAY_BUFFER,
                         (GLintptr)((size_t)b->vertex_count * 24),
                         (GLsizeiptr)((size_t)b->new_count * 24), v);
    }
    size_t total = 0;
    for (int k = 0; k < b->levels; k++)
        total += b->bin_len[k];
    int small = nv <= 65536;
    size_t size = small ? sizeof(uint16_t) : sizeof(uint32_t);
    if (staging(s, total * size + 1) != 0)
        return -1;
    size_t off = 0;
    for (int k = 0; k < b->levels; k++) {
        const uint32_t *src = b->bin[k];
        if (small) {
            uint16_t *o = (uint16_t *)s->staging + off;
            for (size_t i = 0; i < b->bin_len[k]; i++)
                o[i] = (uint16_t)src[i];
        } else {
            memcpy((uint32_t *)s->staging + off, src,
                   b->bin_len[k] * sizeof *src);
        }
        off += b->bin_len[k];
    }
    /* A fresh store whenever the bins change (orphaning), so the upload
     * never waits for the last frame's draws. */
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(total * size + 1),
                  s->staging, GL_DYNAMIC_DRAW);
    s->index_bytes = total * size + 1;
    s->index_type = small ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT;
    return 0;
}

static void draw(void *p, const npr_frame *f)
{
    state *s = p;
    npr_bins *b = &s->bins;
    gl.BindVertexArray(s->vao);
    if (s->dirty) {
        s->dirty = 0;
        if (upload(s) != 0) {
            for (int k = 0; k < b->levels; k++)
                b->bin_len[k] = 0;
            s->binned = 0;
        }
    }
    npr_pencil_bind(&s->pencil, f);
    size_t isize = s->index_type == GL_UNSIGNED_SHORT ? 2 : 4;
    size_t off = 0;
    for (int k = 0; k < b->levels; k++) {
        if (b->bin_len[k]) {
            gl.Uniform1i(s->pencil.u_bin_level, k);
            gl.DrawElements(GL_TRIANGLES, (GLsizei)b->bin_len[k],
                            s->index_type, (const void *)(off * isize));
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
           s->index_bytes;
}

const npr_variant npr_variant_pencil_bins = {
    .name = "pencil.bins",
    .kind = NPR_KIND_SHADE,
    .summary = "pencil strokes the 2004 way: faces binned and cut per band "
               "on the CPU when the light moves, one draw a band",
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
