/*
 * What the cel.* variants share (Lake et al. 2000; algorithms/cel.h): the
 * parameter table, the palette as a 1-D RGBA8 texture of `levels` texels
 * (nearest, clamp-to-edge) and a program with u_mvp, u_light, u_ramp and,
 * where the shader has it, u_levels, drawn over the harness's GPU mesh.
 */
#ifndef NPR_CEL_COMMON_H
#define NPR_CEL_COMMON_H

#include "variant.h"

/* levels, colors, base, shadow. */
extern const npr_param_def npr_cel_params[];

/* The palette of v's parameters: colors= when it lists any, else the ramp
 * from shadow to base (npr_cel_palette). out holds NPR_CEL_MAX_LEVELS
 * colours. Returns the number of levels, or -1 with a message naming both
 * when colors= lists a number of colours other than levels=. */
int npr_cel_params_palette(const npr_variant *v, const npr_value *params,
                           float out[][3], char *err, size_t errlen);

/* Compiles vs/fs as v's name and uploads the palette. Returns 0, or -1
 * with a message. */
int npr_cel_setup(const char *vs, const char *fs, const npr_scene *scene,
                  void **state, char *err,
                  size_t errlen);
void npr_cel_draw(void *state, const npr_frame *frame);
size_t npr_cel_gpu_bytes(const void *state);
void npr_cel_teardown(void *state);

#endif
