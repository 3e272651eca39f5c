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

/* A cel.* variant's impl: its shaders. */
typedef struct npr_cel_impl {
    const char *vs, *fs;
} npr_cel_impl;

/* Every cel.* variant's table, needs and hooks; each adds its name,
 * summary, reference and impl (an npr_cel_impl). */
#define NPR_CEL_VARIANT                                                      \
    .kind = NPR_KIND_SHADE, .params = npr_cel_params,                        \
    .needs = NPR_NEED_NORMALS | NPR_NEED_GPU_MESH,                           \
    .cite = "Lake et al. 2000, NPAR", .setup = npr_cel_setup,                \
    .draw = npr_cel_draw, .gpu_bytes = npr_cel_gpu_bytes,                    \
    .texture_bytes = npr_cel_gpu_bytes, /* all of it is the tone ramp */     \
    .teardown = npr_cel_teardown

/* Every cel.* variant's setup: compiles the shaders of the variant's impl
 * (an npr_cel_impl) as its name and uploads the palette. Returns 0, or -1
 * with a message. */
int npr_cel_setup(const npr_scene *scene, void **state, char *err,
                  size_t errlen);
void npr_cel_draw(void *state, const npr_frame *frame);
size_t npr_cel_gpu_bytes(const void *state);
void npr_cel_teardown(void *state);

#endif
