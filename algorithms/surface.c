/* The vertex stage of the per-fragment shading variants (surface.h). */
#include "surface.h"

const char npr_normal_vs[] =
    "in vec3 a_position;\n"
    "in vec3 a_normal;\n"
    "uniform mat4 u_mvp;\n"
    "out vec3 v_normal;\n"
    "void main() {\n"
    "    v_normal = a_normal;\n"
    "    gl_Position = u_mvp * vec4(a_position, 1.0);\n"
    "}\n";
