#include "gl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

npr_gl_api gl;
static npr_gl_getproc loaded_from; /* npr_gl_load's, for npr_gl_proc_address */

npr_gl_proc npr_gl_proc_address(const char *name)
{
    return loaded_from && name ? loaded_from(name) : NULL;
}

int npr_gl_load(npr_gl_getproc getproc, char *err, size_t errlen)
{
    npr_gl_proc p;
    loaded_from = getproc;
#define NPR_GL_LOAD(type, name)                                              \
    p = getproc("gl" #name);                                                 \
    if (!p) {                                                                \
        snprintf(err, errlen, "the GL driver has no gl%s", #name);           \
        npr_gl_unload();                                                     \
        return -1;                                                           \
    }                                                                        \
    gl.name = (type)p;
    NPR_GL_FUNCS(NPR_GL_LOAD)
#undef NPR_GL_LOAD
    return 0;
}

void npr_gl_unload(void)
{
    memset(&gl, 0, sizeof gl);
    loaded_from = NULL;
}

/* Whether src opens with its own #version line (after white space):
 * then it is compiled as it is. */
static int has_version(const char *src)
{
    while (*src == ' ' || *src == '\t' || *src == '\n' || *src == '\r')
        src++;
    return strncmp(src, "#version", 8) == 0;
}

static GLuint compile(const char *name, GLenum type, const char *src,
                      char *err, size_t errlen)
{
    const char *parts[2] = {"#version 330 core\n", src};
    int own = has_version(src);
    GLuint s = gl.CreateShader(type);
    GLint ok = 0;

    gl.ShaderSource(s, own ? 1 : 2, own ? parts + 1 : parts, NULL);
    gl.CompileShader(s);
    gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = "";
        gl.GetShaderInfoLog(s, sizeof log, NULL, log);
        snprintf(err, errlen, "%s: %s shader does not compile: %s", name,
                 type == GL_VERTEX_SHADER     ? "vertex"
                 : type == GL_GEOMETRY_SHADER ? "geometry"
                                              : "fragment",
                 log);
        gl.DeleteShader(s);
        return 0;
    }
    return s;
}

GLuint npr_gl_shader(const char *name, GLenum type, const char *src,
                     char *err, size_t errlen)
{
    return compile(name, type, src, err, errlen);
}

GLuint npr_gl_program(const char *name, const char *vs, const char *fs,
                      const char *const *attribs, char *err, size_t errlen)
{
    return npr_gl_program_gs(name, vs, NULL, fs, attribs, err, errlen);
}

GLuint npr_gl_program_gs(const char *name, const char *vs, const char *gs,
                         const char *fs, const char *const *attribs,
                         char *err, size_t errlen)
{
    GLuint v = compile(name, GL_VERTEX_SHADER, vs, err, errlen);
    if (!v)
        return 0;
    GLuint g = 0;
    if (gs && !(g = compile(name, GL_GEOMETRY_SHADER, gs, err, errlen))) {
        gl.DeleteShader(v);
        return 0;
    }
    GLuint f = compile(name, GL_FRAGMENT_SHADER, fs, err, errlen);
    if (!f) {
        gl.DeleteShader(v);
        if (g)
            gl.DeleteShader(g);
        return 0;
    }
    GLuint p = gl.CreateProgram();
    gl.AttachShader(p, v);
    if (g)
        gl.AttachShader(p, g);
    gl.AttachShader(p, f);
    for (GLuint i = 0; attribs && attribs[i]; i++)
        gl.BindAttribLocation(p, i, attribs[i]);
    gl.BindFragDataLocation(p, 0, "frag_color");
    gl.LinkProgram(p);
    gl.DeleteShader(v);
    if (g)
        gl.DeleteShader(g);
    gl.DeleteShader(f);

    GLint ok = 0;
    gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[1024] = "";
        gl.GetProgramInfoLog(p, sizeof log, NULL, log);
        snprintf(err, errlen, "%s: program does not link: %s", name, log);
        gl.DeleteProgram(p);
        return 0;
    }
    return p;
}

static GLuint renderbuffer(GLenum format, int samples, int w, int h)
{
    GLuint rb;
    gl.GenRenderbuffers(1, &rb);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
    return rb;
}

static int framebuffer(GLuint *fbo, GLuint color, GLuint depth)
{
    gl.GenFramebuffers(1, fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, *fbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0,
                               GL_RENDERBUFFER, color);
    if (depth)
        gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
                                   GL_RENDERBUFFER, depth);
    return gl.CheckFramebufferStatus(GL_FRAMEBUFFER) ==
                   GL_FRAMEBUFFER_COMPLETE
               ? 0
               : -1;
}

int npr_target_create(npr_target *t, int width, int height, int samples,
                      char *err, size_t errlen)
{
    return npr_target_create_format(t, width, height, samples, GL_RGBA8, err,
                                    errlen);
}

int npr_target_create_format(npr_target *t, int width, int height,
                             int samples, GLenum color_format, char *err,
                             size_t errlen)
{
    GLint max_size = 0, max_samples = 0;

    memset(t, 0, sizeof *t);
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (width > max_size || height > max_size) {
        snprintf(err, errlen,
                 "size=%dx%d is larger than this GL's maximum render target "
                 "(%dx%d)", width, height, max_size, max_size);
        return -1;
    }
    if (samples > max_samples) {
        snprintf(err, errlen,
                 "samples=%d is more than this GL supports (at most %d)",
                 samples, max_samples);
        return -1;
    }
    t->width = width;
    t->height = height;
    t->samples = samples;
    t->color_format = color_format;
    t->color_rb = renderbuffer(color_format, samples, width, height);
    t->depth_rb = renderbuffer(GL_DEPTH_COMPONENT24, samples, width, height);
    int bad = framebuffer(&t->fbo, t->color_rb, t->depth_rb);
    if (!bad && samples > 0) {
        t->resolve_rb = renderbuffer(color_format, 0, width, height);
        t->resolve_depth_rb =
            renderbuffer(GL_DEPTH_COMPONENT24, 0, width, height);
        bad = framebuffer(&t->resolve_fbo, t->resolve_rb, t->resolve_depth_rb);
    }
    if (bad) {
        snprintf(err, errlen, "the %dx%d framebuffer (samples=%d) is "
                 "incomplete on this GL", width, height, samples);
        npr_target_destroy(t);
        return -1;
    }
    npr_target_bind(t);
    return 0;
}

void npr_target_bind(const npr_target *t)
{
    gl.BindFramebuffer(GL_FRAMEBUFFER, t->fbo);
    gl.Viewport(0, 0, t->width, t->height);
}

/* Binds the single-sample framebuffer that holds what to read, resolving
 * `mask` (colour and/or depth) into it first when multisampled. */
static void bind_for_read(const npr_target *t, GLbitfield mask)
{
    GLuint src = t->fbo;
    if (t->resolve_fbo) {
        gl.BindFramebuffer(GL_READ_FRAMEBUFFER, t->fbo);
        gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, t->resolve_fbo);
        gl.BlitFramebuffer(0, 0, t->width, t->height, 0, 0, t->width,
                           t->height, mask, GL_NEAREST);
        src = t->resolve_fbo;
    }
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, src);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
}

void npr_target_read_rgba(const npr_target *t, unsigned char *rgba)
{
    bind_for_read(t, GL_COLOR_BUFFER_BIT);
    gl.ReadPixels(0, 0, t->width, t->height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    npr_target_bind(t);
}

void npr_target_read_rgba_float(const npr_target *t, float *rgba)
{
    bind_for_read(t, GL_COLOR_BUFFER_BIT);
    gl.ReadPixels(0, 0, t->width, t->height, GL_RGBA, GL_FLOAT, rgba);
    npr_target_bind(t);
}

void npr_target_read_depth(const npr_target *t, float *depth)
{
    bind_for_read(t, GL_DEPTH_BUFFER_BIT);
    gl.ReadPixels(0, 0, t->width, t->height, GL_DEPTH_COMPONENT, GL_FLOAT,
                  depth);
    npr_target_bind(t);
}

void npr_target_destroy(npr_target *t)
{
    if (!gl.DeleteFramebuffers)
        return;
    GLuint fbos[2] = {t->fbo, t->resolve_fbo};
    GLuint rbs[4] = {t->color_rb, t->depth_rb, t->resolve_rb,
                     t->resolve_depth_rb};
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl.DeleteFramebuffers(2, fbos);
    gl.DeleteRenderbuffers(4, rbs);
    memset(t, 0, sizeof *t);
}
