/*
 * silhouette.image: lines found in image space, after Saito and Takahashi
 * 1990 ("Comprehensible rendering of 3-D shapes", SIGGRAPH 90): the
 * surface is rendered into a G-buffer of depth and normal, and a pixel is
 * a line where either is discontinuous (the filter, its thresholds and
 * its GLSL: algorithms/saito_takahashi.h).
 *
 * The lines are composited without a depth test: the G-buffer holds only
 * what is visible, so image-space lines are visible by construction. The
 * G-buffer has one sample a pixel whatever `samples=` says. Culling stays
 * as the harness set it for the G-buffer pass.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "saito_takahashi.h"
#include "silhouette_common.h"

static const npr_param_def image_params[] = {
    NPR_SIL_STROKE_PARAMS,
    {"depth_threshold", NPR_PARAM_FLOAT, "0.02", 0, 1, NULL,
     "depth discontinuity: the second difference of 1/depth (depth under "
     "ortho), relative to it, above which a pixel is a line"},
    {"normal_threshold", NPR_PARAM_FLOAT, "60", 0, 180, NULL,
     "normal discontinuity: the angle in degrees between neighbouring "
     "pixels' face normals above which they are lines (like crease)"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

typedef struct image_state {
    const npr_gpu_mesh *gpu;
    GLuint gbuffer_prog, composite_prog, empty_vao;
    GLuint fbo, gbuffer_tex, depth_rb;
    GLint g_u_mvp, g_u_view, g_u_ortho;
    GLint c_u_gbuffer, c_u_depth_threshold, c_u_cos_normal, c_u_reach,
        c_u_color;
    int w, h; /* of the G-buffer */
    float width, color[3], depth_threshold, cos_normal;
} image_state;

static void free_gbuffer(image_state *s)
{
    if (s->fbo)
        gl.DeleteFramebuffers(1, &s->fbo);
    if (s->gbuffer_tex)
        gl.DeleteTextures(1, &s->gbuffer_tex);
    if (s->depth_rb)
        gl.DeleteRenderbuffers(1, &s->depth_rb);
    s->fbo = s->gbuffer_tex = s->depth_rb = 0;
    s->w = s->h = 0;
}

/* (Re)makes the G-buffer at w x h. The caller's draw framebuffer and
 * renderbuffer bindings are kept. Returns 0, or -1 when the framebuffer is
 * incomplete. */
static int make_gbuffer(image_state *s, int w, int h)
{
    free_gbuffer(s);
    GLint prev = 0, prev_rb = 0;
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &prev);
    gl.GetIntegerv(GL_RENDERBUFFER_BINDING, &prev_rb);
    gl.GenTextures(1, &s->gbuffer_tex);
    gl.BindTexture(GL_TEXTURE_2D, s->gbuffer_tex);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT,
                  NULL);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl.BindTexture(GL_TEXTURE_2D, 0);
    gl.GenRenderbuffers(1, &s->depth_rb);
    gl.BindRenderbuffer(GL_RENDERBUFFER, s->depth_rb);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0,
                                      GL_DEPTH_COMPONENT24, w, h);
    gl.BindRenderbuffer(GL_RENDERBUFFER, (GLuint)prev_rb);
    gl.GenFramebuffers(1, &s->fbo);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, s->fbo);
    gl.FramebufferTexture2D(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0,
                            GL_TEXTURE_2D, s->gbuffer_tex, 0);
    gl.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
                               GL_RENDERBUFFER, s->depth_rb);
    GLenum status = gl.CheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, (GLuint)prev);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        free_gbuffer(s);
        return -1;
    }
    s->w = w;
    s->h = h;
    return 0;
}

static void teardown(void *state)
{
    image_state *s = state;
    if (gl.DeleteProgram) {
        free_gbuffer(s);
        gl.DeleteProgram(s->gbuffer_prog);
        gl.DeleteProgram(s->composite_prog);
        gl.DeleteVertexArrays(1, &s->empty_vao);
    }
    free(s);
}

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    const npr_variant *v = scene->variant;
    static const char *const attribs[] = {"a_position", NULL};
    image_state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "%s: out of memory", v->name);
        return -1;
    }
    s->gpu = scene->gpu;
    npr_sil_stroke(v, scene->params, &s->width, s->color);
    s->depth_threshold =
        (float)npr_variant_param(v, scene->params, "depth_threshold")->f;
    double normal = npr_variant_param(v, scene->params,
                                      "normal_threshold")->f;
    s->cos_normal = npr_st_cos_normal(normal);
    s->gbuffer_prog = npr_gl_program("silhouette.image G-buffer",
                                     npr_st_gbuffer_vs, npr_st_gbuffer_fs,
                                     attribs, err, errlen);
    if (s->gbuffer_prog)
        s->composite_prog = npr_gl_program("silhouette.image composite",
                                           npr_st_composite_vs,
                                           npr_st_composite_fs, NULL, err,
                                           errlen);
    if (!s->composite_prog) {
        teardown(s);
        return -1;
    }
    s->g_u_mvp = gl.GetUniformLocation(s->gbuffer_prog, "u_mvp");
    s->g_u_view = gl.GetUniformLocation(s->gbuffer_prog, "u_view");
    s->g_u_ortho = gl.GetUniformLocation(s->gbuffer_prog, "u_ortho");
    GLuint c = s->composite_prog;
    s->c_u_gbuffer = gl.GetUniformLocation(c, "u_gbuffer");
    s->c_u_depth_threshold = gl.GetUniformLocation(c, "u_depth_threshold");
    s->c_u_cos_normal = gl.GetUniformLocation(c, "u_cos_normal");
    s->c_u_reach = gl.GetUniformLocation(c, "u_reach");
    s->c_u_color = gl.GetUniformLocation(c, "u_color");
    gl.GenVertexArrays(1, &s->empty_vao);
    if (make_gbuffer(s, scene->width, scene->height) != 0) {
        snprintf(err, errlen, "%s: the %dx%d RGBA32F G-buffer is incomplete "
                 "on this GL", v->name, scene->width, scene->height);
        teardown(s);
        return -1;
    }
    *state = s;
    return 0;
}

static void draw(void *state, const npr_frame *f)
{
    image_state *s = state;
    if ((f->width != s->w || f->height != s->h) &&
        make_gbuffer(s, f->width, f->height) != 0)
        return; /* no G-buffer at this size: no lines */
    GLint prev_fbo = 0, viewport[4];
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &prev_fbo);
    gl.GetIntegerv(GL_VIEWPORT, viewport);
    GLboolean depth_test = gl.IsEnabled(GL_DEPTH_TEST);
    GLboolean cull = gl.IsEnabled(GL_CULL_FACE);

    /* The G-buffer pass: depth-tested, culled as the harness set it. */
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, s->fbo);
    gl.Viewport(0, 0, s->w, s->h);
    const GLfloat background[4] = {0.0f, 0.0f, 0.0f,
                                   f->ortho ? NPR_ST_ORTHO_BACKGROUND : 0.0f};
    const GLfloat far_depth = 1.0f;
    gl.ClearBufferfv(GL_COLOR, 0, background);
    gl.ClearBufferfv(GL_DEPTH, 0, &far_depth);
    gl.Enable(GL_DEPTH_TEST);
    gl.UseProgram(s->gbuffer_prog);
    gl.UniformMatrix4fv(s->g_u_mvp, 1, GL_FALSE, (const GLfloat *)f->mvp);
    gl.UniformMatrix4fv(s->g_u_view, 1, GL_FALSE, (const GLfloat *)f->view);
    gl.Uniform1i(s->g_u_ortho, f->ortho);
    npr_gpu_mesh_draw(s->gpu);

    /* The composite into the caller's framebuffer. */
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, (GLuint)prev_fbo);
    gl.Viewport(viewport[0], viewport[1], viewport[2], viewport[3]);
    gl.Disable(GL_DEPTH_TEST);
    gl.Disable(GL_CULL_FACE);
    gl.UseProgram(s->composite_prog);
    gl.Uniform1i(s->c_u_gbuffer, 0);
    gl.Uniform1f(s->c_u_depth_threshold, s->depth_threshold);
    gl.Uniform1f(s->c_u_cos_normal, s->cos_normal);
    gl.Uniform1f(s->c_u_reach, npr_st_reach(s->width));
    gl.Uniform3fv(s->c_u_color, 1, s->color);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, s->gbuffer_tex);
    gl.BindVertexArray(s->empty_vao);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
    if (depth_test)
        gl.Enable(GL_DEPTH_TEST);
    if (cull)
        gl.Enable(GL_CULL_FACE);
}

static size_t gpu_bytes(const void *state)
{
    const image_state *s = state;
    return (size_t)s->w * (size_t)s->h * (16 + 4);
}

/* The G-buffer's RGBA32F texture; its depth is a renderbuffer. */
static size_t texture_bytes(const void *state)
{
    const image_state *s = state;
    return (size_t)s->w * (size_t)s->h * 16;
}

static void report(const void *state, npr_line_report *out)
{
    out->edges = NULL;
    out->count = 0;
    out->tested = -1.0;
}

const npr_variant npr_variant_silhouette_image = {
    .name = "silhouette.image",
    .kind = NPR_KIND_LINES,
    .summary = "image-space lines: depth and normal discontinuities in a "
               "G-buffer",
    .cite = "Saito and Takahashi 1990, SIGGRAPH (comprehensible rendering "
            "of 3-D shapes)",
    .params = image_params,
    .needs = NPR_NEED_GPU_MESH,
    .setup = setup,
    .draw = draw,
    .gpu_bytes = gpu_bytes,
    .texture_bytes = texture_bytes,
    .report = report,
    .teardown = teardown,
};
