/*
 * What the gooch.* variants share: a program with u_mvp, u_light, u_cool
 * and u_warm, drawn over the harness's GPU mesh. Each variant file passes
 * its own shaders.
 */
#ifndef NPR_GOOCH_COMMON_H
#define NPR_GOOCH_COMMON_H

#include "variant.h"

/* The parameters every gooch.* variant declares (cool, warm). */
extern const npr_param_def npr_gooch_params[];

/* Compiles vs/fs as `name`, sets cool and warm from v's parameters. */
int npr_gooch_setup(const npr_variant *v, const char *vs, const char *fs,
                    const npr_scene *scene, void **state, char *err,
                    size_t errlen);
void npr_gooch_draw(void *state, const npr_frame *frame);
void npr_gooch_teardown(void *state);

#endif
