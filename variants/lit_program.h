/*
 * The program of a shading variant (gooch, cel, pencil): a vertex and a
 * fragment stage over an npr_gpu_mesh's position and normal, and the two
 * uniforms each of them takes per frame, u_mvp and u_light, as its vertex
 * stage declares them (NPR_LIT_VS_INPUTS, algorithms/lit_glsl.h). The
 * variant keeps its own uniforms and textures beside it.
 */
#ifndef NPR_LIT_PROGRAM_H
#define NPR_LIT_PROGRAM_H

#include <stddef.h>

#include "gl.h"
#include "variant.h"

typedef struct npr_lit_program {
    GLuint program; /* 0: none */
    GLint u_mvp, u_light;
} npr_lit_program;

/* Compiles vs and fs (named name in errors) with a_position and a_normal
 * at attributes 0 and 1, and leaves the program in use, for the caller to
 * set its own uniforms. Returns 0, or -1 with the compiler's log in err
 * and lp->program 0. */
int npr_lit_program_create(npr_lit_program *lp, const char *name,
                           const char *vs, const char *fs, char *err,
                           size_t errlen);
/* Puts the program in use with frame f's u_mvp and u_light. */
void npr_lit_program_use(const npr_lit_program *lp, const npr_frame *f);
/* Deletes the program, if any and if GL is still loaded. */
void npr_lit_program_destroy(npr_lit_program *lp);

#endif
