/*
 * GL dispatch table and the few GL helpers shared by the harness and the
 * variants (shader programs, offscreen framebuffers).
 *
 * The table is filled by npr_gl_load() from the active backend's
 * get-proc-address right after its context is made current; see
 * gl_funcs.h for why nothing calls gl* symbols directly.
 */
#ifndef NPR_GL_H
#define NPR_GL_H

#include <stddef.h>
#include <GL/glcorearb.h>

#include "gl_funcs.h"

typedef struct npr_gl_api {
#define NPR_GL_MEMBER(type, name) type name;
    NPR_GL_FUNCS(NPR_GL_MEMBER)
#undef NPR_GL_MEMBER
} npr_gl_api;

/* The one dispatch table. Valid only while a backend context is current. */
extern npr_gl_api gl;

typedef void (*npr_gl_proc)(void);
typedef npr_gl_proc (*npr_gl_getproc)(const char *name);

/* Fills `gl` through getproc. Returns 0, or -1 with the first missing
 * function named in err. */
int npr_gl_load(npr_gl_getproc getproc, char *err, size_t errlen);

/* The current context's entry point of that name, through the getproc
 * npr_gl_load was given (for plugins, which call GL functions the table
 * lacks); NULL when none is loaded or the driver has no such function. */
npr_gl_proc npr_gl_proc_address(const char *name);

/* Clears the table, so a call after the context is gone crashes loudly at
 * a NULL pointer instead of reaching a dead driver. */
void npr_gl_unload(void);

/* Compiles one stage (GL_VERTEX_SHADER, ...) from src, with "#version 330
 * core" put before it unless it opens with a #version line of its own.
 * Returns the shader, or 0 with "NAME: vertex shader does not compile:
 * LOG" in err. The caller deletes it. */
GLuint npr_gl_shader(const char *name, GLenum type, const char *src,
                     char *err, size_t errlen);

/* Compiles and links a program from GLSL sources (without #version; the
 * helper prepends "#version 330 core"). attribs is a NULL-terminated list
 * bound to locations 0, 1, ...; the fragment output is "frag_color".
 * Returns the program, or 0 with the compiler's log in err. */
GLuint npr_gl_program(const char *name, const char *vs, const char *fs,
                      const char *const *attribs, char *err, size_t errlen);
/* The same with a geometry stage between them (gs may be NULL: none). */
GLuint npr_gl_program_gs(const char *name, const char *vs, const char *gs,
                         const char *fs, const char *const *attribs,
                         char *err, size_t errlen);

/* The depth buffer's bits in every target (GL_DEPTH_COMPONENT24). */
enum { NPR_TARGET_DEPTH_BITS = 24 };

/* An offscreen render target: RGBA8 colour and 24-bit depth, optionally
 * multisampled, in which case resolve_fbo holds the single-sample copy
 * that readback reads. */
typedef struct npr_target {
    int width, height, samples;
    GLenum color_format; /* GL_RGBA8, or GL_RGBA32F for float targets */
    GLuint fbo, color_rb, depth_rb;
    GLuint resolve_fbo, resolve_rb, resolve_depth_rb;
} npr_target;

/* Creates the target and leaves its FBO bound. Returns 0, or -1 with a
 * message (size too large, MSAA samples unsupported, incomplete FBO). */
int npr_target_create(npr_target *t, int width, int height, int samples,
                      char *err, size_t errlen);
/* The same with a colour format of choice (GL_RGBA32F for the capture
 * pass's position buffer). */
int npr_target_create_format(npr_target *t, int width, int height,
                             int samples, GLenum color_format, char *err,
                             size_t errlen);
void npr_target_bind(const npr_target *t);
/* Reads the colour buffer into rgba (width*height*4 bytes, bottom row
 * first, as GL stores it), resolving multisampling first. Never timed. */
void npr_target_read_rgba(const npr_target *t, unsigned char *rgba);
/* Reads RGBA as floats (width*height*4) from a GL_RGBA32F target. */
void npr_target_read_rgba_float(const npr_target *t, float *rgba);
/* Reads window depth (width*height floats), resolving first. */
void npr_target_read_depth(const npr_target *t, float *depth);
void npr_target_destroy(npr_target *t);

#endif
