#include "gooch_common.h"

#include <stdio.h>
#include <stdlib.h>

#include "gl.h"
#include "gooch.h"
#include "lit_program.h"

const npr_param_def npr_gooch_params[] = {
    {"cool", NPR_PARAM_COLOR, "#3045b5", 0, 0, NULL,
     "colour facing away from the light (the 2004 \"Low\" colour)"},
    {"warm", NPR_PARAM_COLOR, "#f2c84b", 0, 0, NULL,
     "colour facing the light (the 2004 \"High\" colour)"},
    {"formula", NPR_PARAM_ENUM, "simple", 0, 0, "simple|gooch98",
     "simple: mix(cool, warm, t) (2004); gooch98: the paper's k_cool, k_warm "
     "from kd, b, y, alpha, beta (cool and warm unused)"},
    {"kd", NPR_PARAM_COLOR, "#ffffff", 0, 0, NULL,
     "gooch98: the object's diffuse colour k_d (white: the plain "
     "blue-to-yellow ramp of b and y)"},
    {"b", NPR_PARAM_FLOAT, "0.4", 0, 1, NULL,
     "gooch98: blue of k_cool = (0,0,b) + alpha kd"},
    {"y", NPR_PARAM_FLOAT, "0.4", 0, 1, NULL,
     "gooch98: yellow of k_warm = (y,y,0) + beta kd"},
    {"alpha", NPR_PARAM_FLOAT, "0.2", 0, 1, NULL,
     "gooch98: share of kd in k_cool"},
    {"beta", NPR_PARAM_FLOAT, "0.6", 0, 1, NULL,
     "gooch98: share of kd in k_warm"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

typedef struct state {
    const npr_gpu_mesh *gpu;
    npr_lit_program lit;
} state;

void npr_gooch_params_colors(const npr_variant *v, const npr_value *params,
                             float cool[3], float warm[3])
{
    const npr_value *p = params;
    if (npr_variant_param(v, p, "formula")->i == NPR_GOOCH_FORMULA_98) {
        npr_gooch98_colors(npr_variant_param(v, p, "kd")->rgb,
                           npr_variant_param(v, p, "b")->f,
                           npr_variant_param(v, p, "y")->f,
                           npr_variant_param(v, p, "alpha")->f,
                           npr_variant_param(v, p, "beta")->f, cool, warm);
        return;
    }
    for (int k = 0; k < 3; k++) {
        cool[k] = npr_variant_param(v, p, "cool")->rgb[k];
        warm[k] = npr_variant_param(v, p, "warm")->rgb[k];
    }
}

int npr_gooch_setup(const npr_scene *scene, void **out, char *err,
                    size_t errlen)
{
    const npr_variant *v = scene->variant;
    const npr_gooch_impl *impl = v->impl;
    state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    s->gpu = scene->gpu;
    if (npr_lit_program_create(&s->lit, v->name, impl->vs, impl->fs, err,
                               errlen) != 0) {
        free(s);
        return -1;
    }
    GLuint prog = s->lit.program;
    float cool[3], warm[3];
    npr_gooch_params_colors(v, scene->params, cool, warm);
    gl.Uniform3fv(gl.GetUniformLocation(prog, "u_cool"), 1, cool);
    gl.Uniform3fv(gl.GetUniformLocation(prog, "u_warm"), 1, warm);
    *out = s;
    return 0;
}

void npr_gooch_draw(void *p, const npr_frame *f)
{
    state *s = p;
    npr_lit_program_use(&s->lit, f);
    npr_gpu_mesh_draw(s->gpu);
}

void npr_gooch_teardown(void *p)
{
    state *s = p;
    npr_lit_program_destroy(&s->lit);
    free(s);
}
