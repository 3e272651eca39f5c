/*
 * silhouette.gpu: silhouettes, creases and borders decided and drawn by a
 * geometry shader over GL_TRIANGLES_ADJACENCY (McGuire and Hughes 2004,
 * "Hardware-determined feature edges", NPAR 2004; algorithms/
 * silhouette_gpu.h). Nothing runs on the CPU per frame: one draw of the
 * mesh with adjacency tests every edge once and emits the quads of those
 * to draw, `width` pixels wide as algorithms/lines.c draws them.
 *
 * Setup builds the adjacency index buffer (6 indices a face) and the
 * per-face edge codes (a GL_R8UI texture buffer read at gl_PrimitiveIDIn),
 * and reads positions from the harness's GPU mesh through a VAO of its
 * own. The mesh is drawn in one call, whatever `split=` says, because
 * gl_PrimitiveIDIn counts from the start of each draw.
 *
 * The silhouettes are not known on the CPU, so report() gives none and
 * the harness scores the lines on pixels; every edge is tested.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "silhouette_common.h"
#include "silhouette_gpu.h"

typedef struct gpu_state {
    GLuint program, vao, ibo, code_buffer, code_texture;
    GLint u_mvp, u_codes, u_eye, u_ortho, u_crease, u_viewport, u_width,
        u_color;
    GLsizei index_count;
    GLenum index_type;
    size_t bytes;
    float width, color[3], crease;
} gpu_state;

static void teardown(void *state)
{
    gpu_state *s = state;
    if (gl.DeleteBuffers) {
        GLuint bufs[2] = {s->ibo, s->code_buffer};
        gl.DeleteBuffers(2, bufs);
        gl.DeleteTextures(1, &s->code_texture);
        gl.DeleteVertexArrays(1, &s->vao);
        gl.DeleteProgram(s->program);
    }
    free(s);
}

/* Uploads the adjacency indices (16-bit where the vertex count allows, as
 * the GPU mesh's) and the codes. Returns 0 or -1 (memory). */
static int upload(gpu_state *s, const npr_scene *scene)
{
    const npr_mesh *m = scene->mesh;
    size_t nf = m->face_count, ni = 6 * nf;
    int small = m->vertex_count <= 65536;
    size_t isize = small ? sizeof(uint16_t) : sizeof(uint32_t);
    uint32_t *adj6 = malloc(ni * sizeof *adj6 + 1);
    uint16_t *narrow = small ? malloc(ni * sizeof *narrow + 1) : NULL;
    uint8_t *codes = malloc(nf + 1);
    if (!adj6 || (small && !narrow) || !codes) {
        free(adj6);
        free(narrow);
        free(codes);
        return -1;
    }
    npr_sil_gpu_build(m, scene->adjacency, scene->face_normals, adj6, codes);
    for (size_t i = 0; small && i < ni; i++)
        narrow[i] = (uint16_t)adj6[i];

    gl.GenVertexArrays(1, &s->vao);
    gl.BindVertexArray(s->vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, scene->gpu->vbo);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                           (void *)0);
    gl.GenBuffers(1, &s->ibo);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, s->ibo);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(ni * isize),
                  small ? (const void *)narrow : (const void *)adj6,
                  GL_STATIC_DRAW);
    gl.BindVertexArray(0);

    gl.GenBuffers(1, &s->code_buffer);
    gl.BindBuffer(GL_TEXTURE_BUFFER, s->code_buffer);
    gl.BufferData(GL_TEXTURE_BUFFER, (GLsizeiptr)nf, codes, GL_STATIC_DRAW);
    gl.GenTextures(1, &s->code_texture);
    gl.BindTexture(GL_TEXTURE_BUFFER, s->code_texture);
    gl.TexBuffer(GL_TEXTURE_BUFFER, GL_R8UI, s->code_buffer);
    gl.BindTexture(GL_TEXTURE_BUFFER, 0);
    gl.BindBuffer(GL_TEXTURE_BUFFER, 0);
    free(adj6);
    free(narrow);
    free(codes);

    s->index_count = (GLsizei)ni;
    s->index_type = small ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT;
    s->bytes = ni * isize + nf;
    return 0;
}

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    const npr_variant *v = scene->variant;
    static const char *const attribs[] = {"a_position", NULL};
    gpu_state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "%s: out of memory", v->name);
        return -1;
    }
    npr_sil_stroke(v, scene->params, &s->width, s->color);
    s->crease = (float)npr_variant_param(v, scene->params, "crease")->f;
    s->program = npr_gl_program_gs(v->name, npr_sil_gpu_vs, npr_sil_gpu_gs,
                                   npr_sil_gpu_fs, attribs, err, errlen);
    if (!s->program) {
        teardown(s);
        return -1;
    }
    s->u_mvp = gl.GetUniformLocation(s->program, "u_mvp");
    s->u_codes = gl.GetUniformLocation(s->program, "u_codes");
    s->u_eye = gl.GetUniformLocation(s->program, "u_eye");
    s->u_ortho = gl.GetUniformLocation(s->program, "u_ortho");
    s->u_crease = gl.GetUniformLocation(s->program, "u_crease");
    s->u_viewport = gl.GetUniformLocation(s->program, "u_viewport");
    s->u_width = gl.GetUniformLocation(s->program, "u_width");
    s->u_color = gl.GetUniformLocation(s->program, "u_color");
    GLint max_texels = 0;
    gl.GetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &max_texels);
    if ((double)scene->mesh->face_count > (double)max_texels) {
        snprintf(err, errlen, "%s: %u faces, but this GL's texture buffers "
                 "hold at most %d texels (one a face)", v->name,
                 scene->mesh->face_count, max_texels);
        teardown(s);
        return -1;
    }
    if (upload(s, scene) != 0) {
        snprintf(err, errlen, "%s: out of memory for the adjacency indices",
                 v->name);
        teardown(s);
        return -1;
    }
    *state = s;
    return 0;
}

static void draw(void *state, const npr_frame *f)
{
    gpu_state *s = state;
    if (!s->index_count)
        return;
    /* npr_line_corner's strips wind clockwise on screen whatever the
     * edge's direction: back faces for a counter-clockwise front face. */
    GLboolean cull = gl.IsEnabled(GL_CULL_FACE);
    gl.Disable(GL_CULL_FACE);
    gl.UseProgram(s->program);
    gl.UniformMatrix4fv(s->u_mvp, 1, GL_FALSE, (const GLfloat *)f->mvp);
    gl.Uniform1i(s->u_codes, 0);
    gl.Uniform3fv(s->u_eye, 1, f->eye);
    gl.Uniform1i(s->u_ortho, f->ortho);
    gl.Uniform1f(s->u_crease, s->crease);
    gl.Uniform2f(s->u_viewport, (float)f->width, (float)f->height);
    gl.Uniform1f(s->u_width, s->width);
    gl.Uniform3fv(s->u_color, 1, s->color);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_BUFFER, s->code_texture);
    gl.BindVertexArray(s->vao);
    gl.DrawElements(GL_TRIANGLES_ADJACENCY, s->index_count, s->index_type,
                    NULL);
    if (cull)
        gl.Enable(GL_CULL_FACE);
}

static size_t gpu_bytes(const void *state)
{
    const gpu_state *s = state;
    return s->bytes;
}

static void report(const void *state, npr_line_report *out)
{
    out->edges = NULL;
    out->count = 0;
    out->tested = 1.0;
}

const npr_variant npr_variant_silhouette_gpu = {
    .name = "silhouette.gpu",
    .kind = NPR_KIND_LINES,
    .summary = "silhouettes, creases and borders tested and drawn by a "
               "geometry shader over triangles with adjacency",
    .cite = "McGuire and Hughes 2004, NPAR (hardware-determined feature "
            "edges)",
    .params = npr_sil_params,
    .needs = NPR_NEED_ADJACENCY | NPR_NEED_FACE_NORMALS | NPR_NEED_GPU_MESH,
    .setup = setup,
    .draw = draw,
    .gpu_bytes = gpu_bytes,
    .report = report,
    .teardown = teardown,
};
