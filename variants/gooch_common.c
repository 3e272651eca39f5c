#include "gooch_common.h"

#include <stdio.h>
#include <stdlib.h>

#include "gl.h"

const npr_param_def npr_gooch_params[] = {
    {"cool", NPR_PARAM_COLOR, "#3045b5", 0, 0, NULL,
     "colour facing away from the light (the 2004 \"Low\" colour)"},
    {"warm", NPR_PARAM_COLOR, "#f2c84b", 0, 0, NULL,
     "colour facing the light (the 2004 \"High\" colour)"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

typedef struct state {
    const npr_gpu_mesh *gpu;
    GLuint program;
    GLint u_mvp, u_light;
} state;

int npr_gooch_setup(const npr_variant *v, const char *vs, const char *fs,
                    const npr_scene *scene, void **out, char *err,
                    size_t errlen)
{
    static const char *const attribs[] = {"a_position", "a_normal", NULL};
    state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    s->gpu = scene->gpu;
    s->program = npr_gl_program(v->name, vs, fs, attribs, err, errlen);
    if (!s->program) {
        free(s);
        return -1;
    }
    gl.UseProgram(s->program);
    s->u_mvp = gl.GetUniformLocation(s->program, "u_mvp");
    s->u_light = gl.GetUniformLocation(s->program, "u_light");
    gl.Uniform3fv(gl.GetUniformLocation(s->program, "u_cool"), 1,
                  npr_variant_param(v, scene->params, "cool")->rgb);
    gl.Uniform3fv(gl.GetUniformLocation(s->program, "u_warm"), 1,
                  npr_variant_param(v, scene->params, "warm")->rgb);
    *out = s;
    return 0;
}

void npr_gooch_draw(void *p, const npr_frame *f)
{
    state *s = p;
    gl.UseProgram(s->program);
    gl.UniformMatrix4fv(s->u_mvp, 1, GL_FALSE, (const GLfloat *)f->mvp);
    gl.Uniform3fv(s->u_light, 1, f->light);
    npr_gpu_mesh_draw(s->gpu);
}

void npr_gooch_teardown(void *p)
{
    state *s = p;
    if (gl.DeleteProgram)
        gl.DeleteProgram(s->program);
    free(s);
}
