/*
 * What the gooch.* variants share: a program with u_mvp, u_light, u_cool
 * and u_warm, drawn over the harness's GPU mesh. Each variant file names
 * its own shaders as its impl.
 */
#ifndef NPR_GOOCH_COMMON_H
#define NPR_GOOCH_COMMON_H

#include "variant.h"

/* The parameters every gooch.* variant declares: cool, warm, and formula
 * with kd, b, y, alpha, beta for formula=gooch98. */
extern const npr_param_def npr_gooch_params[];

/* Values of formula= (the order of its choices). */
enum { NPR_GOOCH_FORMULA_SIMPLE, NPR_GOOCH_FORMULA_98 };

/* The effective cool and warm colours of v's parameters: cool= and warm=
 * for formula=simple, the paper's k_cool and k_warm for formula=gooch98. */
void npr_gooch_params_colors(const npr_variant *v, const npr_value *params,
                             float cool[3], float warm[3]);

/* A gooch.* variant's impl: its shaders. */
typedef struct npr_gooch_impl {
    const char *vs, *fs;
} npr_gooch_impl;

/* Every gooch.* variant's table, needs and hooks; each adds its name,
 * summary, cite, reference and impl (an npr_gooch_impl). */
#define NPR_GOOCH_VARIANT                                                    \
    .kind = NPR_KIND_SHADE, .params = npr_gooch_params,                      \
    .needs = NPR_NEED_NORMALS | NPR_NEED_GPU_MESH,                           \
    .cite = "Gooch et al. 1998, SIGGRAPH", .setup = npr_gooch_setup,         \
    .draw = npr_gooch_draw, .teardown = npr_gooch_teardown

/* Every gooch.* variant's setup: compiles the shaders of the variant's
 * impl (an npr_gooch_impl) as its name, sets u_cool and u_warm from its
 * parameters (npr_gooch_params_colors). */
int npr_gooch_setup(const npr_scene *scene, void **state, char *err,
                    size_t errlen);
void npr_gooch_draw(void *state, const npr_frame *frame);
void npr_gooch_teardown(void *state);

#endif
