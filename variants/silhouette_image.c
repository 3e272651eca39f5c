/*
 * silhouette.image: lines found in image space, after Saito and Takahashi
 * 1990 ("Comprehensible rendering of 3-D shapes", SIGGRAPH 90): the
 * surface is rendered into a G-buffer of depth and normal, and a pixel is
 * a line where either is discontinuous. No edge is examined, so the cost
 * beyond the G-buffer pass is one full-screen pass, whatever the mesh.
 *
 * The G-buffer (RGBA32F, the frame's size) holds the visible face's unit
 * normal, from the derivatives of the view-space position, so that it is
 * the face's own and not the smoothed vertex normal, and a depth value q
 * that is affine in screen space on every plane: 1 / z under perspective
 * (z the view-space depth), z under ortho. A depth discontinuity is then
 * a second difference of q, the discrete second derivative Saito and
 * Takahashi threshold, that is large relative to q:
 *
 *     |q(p - d) + q(p + d) - 2 q(p)| > depth_threshold * max of the three
 *
 * for d one pixel along x or y. On a plane, however steep, it is zero
 * (where a second difference of z itself is not under perspective); at a
 * step from depth z to z (1 + t) it is about t / (1 + t). The background
 * has q = 0 (infinitely far) under perspective and 1e4 under ortho. A
 * normal discontinuity is an angle above `normal_threshold` degrees between
 * the normal at p and at one of its four neighbours (the background has
 * none). A step between two pixels marks both, so lines are 2 pixels wide
 * at least; a pixel within width / 2 - 1 pixels of a marked one is drawn,
 * so that lines are `width` wide as the edge variants' quads are.
 *
 * The lines are composited without a depth test: the G-buffer holds only
 * what is visible, so image-space lines are visible by construction. The
 * G-buffer has one sample a pixel whatever `samples=` says. Culling stays
 * as the harness set it for the G-buffer pass.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "silhouette_common.h"

extern const npr_variant npr_variant_silhouette_image;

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

/* q of the background under ortho: far beyond any depth of a model inside
 * the unit sphere, and finite, so that differences stay defined. */
#define ORTHO_BACKGROUND 1.0e4f

static const char gbuffer_vs[] =
    "in vec3 a_position;\n"
    "uniform mat4 u_mvp;\n"
    "uniform mat4 u_view;\n"
    "out vec3 v_view;\n"
    "void main() {\n"
    "    v_view = (u_view * vec4(a_position, 1.0)).xyz;\n"
    "    gl_Position = u_mvp * vec4(a_position, 1.0);\n"
    "}\n";

/* The derivatives of a linear varying are exact within a triangle, so the
 * normal is the face's plane; it faces the viewer whatever the winding. */
static const char gbuffer_fs[] =
    "in vec3 v_view;\n"
    "uniform int u_ortho;\n"
    "out vec4 frag_color;\n"
    "void main() {\n"
    "    vec3 c = cross(dFdx(v_view), dFdy(v_view));\n"
    "    float len = length(c);\n"
    "    float z = -v_view.z;\n"
    "    frag_color = vec4(len > 0.0 ? c / len : vec3(0.0),\n"
    "                      u_ortho != 0 ? z : 1.0 / z);\n"
    "}\n";

/* One triangle over the whole viewport, from gl_VertexID alone. */
static const char composite_vs[] =
    "void main() {\n"
    "    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0,\n"
    "                  gl_VertexID == 2 ? 3.0 : -1.0);\n"
    "    gl_Position = vec4(p, 0.0, 1.0);\n"
    "}\n";

static const char composite_fs[] =
    "uniform sampler2D u_gbuffer;\n"
    "uniform float u_depth_threshold;\n"
    "uniform float u_cos_normal;\n"
    "uniform float u_reach;\n"
    "uniform vec3 u_color;\n"
    "out vec4 frag_color;\n"
    "ivec2 last;\n"
    "vec4 at(ivec2 p) {\n"
    "    return texelFetch(u_gbuffer, clamp(p, ivec2(0), last), 0);\n"
    "}\n"
    "bool depth_step(float a, float c, float b) {\n"
    "    return abs(a + b - 2.0 * c) >\n"
    "           u_depth_threshold * max(max(a, b), c);\n"
    "}\n"
    /* Zero normals (background, or a face seen exactly edge-on) take part
     * in no normal test. */
    "bool normal_step(vec3 a, vec3 b) {\n"
    "    return dot(a, a) > 0.0 && dot(b, b) > 0.0 &&\n"
    "           dot(a, b) < u_cos_normal;\n"
    "}\n"
    "bool marked(ivec2 p) {\n"
    "    vec4 c = at(p);\n"
    "    vec4 l = at(p - ivec2(1, 0)), r = at(p + ivec2(1, 0));\n"
    "    vec4 d = at(p - ivec2(0, 1)), u = at(p + ivec2(0, 1));\n"
    "    return depth_step(l.w, c.w, r.w) || depth_step(d.w, c.w, u.w) ||\n"
    "           normal_step(c.xyz, l.xyz) || normal_step(c.xyz, r.xyz) ||\n"
    "           normal_step(c.xyz, d.xyz) || normal_step(c.xyz, u.xyz);\n"
    "}\n"
    "void main() {\n"
    "    last = textureSize(u_gbuffer, 0) - 1;\n"
    "    ivec2 p = ivec2(gl_FragCoord.xy);\n"
    "    int n = int(u_reach);\n"
    "    for (int dy = -n; dy <= n; dy++)\n"
    "        for (int dx = -n; dx <= n; dx++)\n"
    "            if (float(dx * dx + dy * dy) <= u_reach * u_reach &&\n"
    "                marked(p + ivec2(dx, dy))) {\n"
    "                frag_color = vec4(u_color, 1.0);\n"
    "                return;\n"
    "            }\n"
    "    discard;\n"
    "}\n";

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
    const npr_variant *v = &npr_variant_silhouette_image;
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
    s->cos_normal = (float)cos(normal * 3.14159265358979323846 / 180.0);
    s->gbuffer_prog = npr_gl_program("silhouette.image G-buffer",
                                     gbuffer_vs, gbuffer_fs, attribs, err,
                                     errlen);
    if (s->gbuffer_prog)
        s->composite_prog = npr_gl_program("silhouette.image composite",
                                           composite_vs, composite_fs, NULL,
                                           err, errlen);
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
                                   f->ortho ? ORTHO_BACKGROUND : 0.0f};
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
    float reach = 0.5f * s->width - 1.0f;
    gl.Uniform1f(s->c_u_reach, reach > 0.0f ? reach : 0.0f);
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
    out->silhouettes = NULL;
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
    .reference = "silhouette.exact",
    .setup = setup,
    .draw = draw,
    .gpu_bytes = gpu_bytes,
    .texture_bytes = texture_bytes,
    .report = report,
    .teardown = teardown,
};
