#include "lit_program.h"

int npr_lit_program_create(npr_lit_program *lp, const char *name,
                           const char *vs, const char *fs, char *err,
                           size_t errlen)
{
    static const char *const attribs[] = {"a_position", "a_normal", NULL};
    lp->program = npr_gl_program(name, vs, fs, attribs, err, errlen);
    if (!lp->program)
        return -1;
    gl.UseProgram(lp->program);
    lp->u_mvp = gl.GetUniformLocation(lp->program, "u_mvp");
    lp->u_light = gl.GetUniformLocation(lp->program, "u_light");
    return 0;
}

void npr_lit_program_use(const npr_lit_program *lp, const npr_frame *f)
{
    gl.UseProgram(lp->program);
    gl.UniformMatrix4fv(lp->u_mvp, 1, GL_FALSE, (const GLfloat *)f->mvp);
    gl.Uniform3fv(lp->u_light, 1, f->light);
}

void npr_lit_program_destroy(npr_lit_program *lp)
{
    if (lp->program && gl.DeleteProgram)
        gl.DeleteProgram(lp->program);
    lp->program = 0;
}
