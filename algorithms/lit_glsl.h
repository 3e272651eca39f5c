/*
 * The declarations that open the vertex stage of every shading (gooch,
 * cel, pencil), GLSL text to concatenate: position and normal at
 * attributes 0 and 1, the model-view-projection u_mvp, and u_light, the
 * unit direction towards the light in object space. The harness's side of
 * them is variants/lit_program.h.
 */
#ifndef NPR_LIT_GLSL_H
#define NPR_LIT_GLSL_H

#define NPR_LIT_VS_INPUTS                                                    \
    "in vec3 a_position;\n"                                                  \
    "in vec3 a_normal;\n"                                                    \
    "uniform mat4 u_mvp;\n"                                                  \
    "uniform vec3 u_light;\n"

#endif
