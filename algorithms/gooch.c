/*
 * Cool-to-warm shading after Gooch et al., "A Non-Photorealistic Lighting
 * Model for Automatic Technical Illustration", SIGGRAPH 1998 (see gooch.h).
 */
#include "gooch.h"

#include "lit_glsl.h"

double npr_gooch_tone(double n_dot_l)
{
    double d = n_dot_l < -1.0 ? -1.0 : n_dot_l > 1.0 ? 1.0 : n_dot_l;
    return 0.5 * (1.0 + d);
}

void npr_gooch_color(const float cool[3], const float warm[3], double n_dot_l,
                     double out[3])
{
    double t = npr_gooch_tone(n_dot_l);
    for (int k = 0; k < 3; k++)
        out[k] = cool[k] + t * ((double)warm[k] - cool[k]);
}

void npr_gooch98_colors(const float kd[3], double b, double y, double alpha,
                        double beta, float cool[3], float warm[3])
{
    const double blue[3] = {0.0, 0.0, b}, yellow[3] = {y, y, 0.0};
    for (int k = 0; k < 3; k++) {
        cool[k] = (float)(blue[k] + alpha * kd[k]);
        warm[k] = (float)(yellow[k] + beta * kd[k]);
    }
}

/* The light is given in object space and normals are unit already, so the
 * vertex stage needs neither a normal matrix nor a normalize. The vertex
 * passes the tone t, not the colour: mix() is linear in t, so interpolating
 * t and mixing per fragment gives exactly the Gouraud-interpolated colour,
 * with one interpolant instead of three for llvmpipe's triangle setup. */
const char npr_gooch_vertex_vs[] =
    NPR_LIT_VS_INPUTS
    "out float v_tone;\n"
    "void main() {\n"
    "    v_tone = 0.5 * (1.0 + clamp(dot(a_normal, u_light), -1.0, 1.0));\n"
    "    gl_Position = u_mvp * vec4(a_position, 1.0);\n"
    "}\n";

const char npr_gooch_vertex_fs[] =
    "in float v_tone;\n"
    "uniform vec3 u_cool;\n"
    "uniform vec3 u_warm;\n"
    "out vec4 frag_color;\n"
    "void main() { frag_color = vec4(mix(u_cool, u_warm, v_tone), 1.0); }\n";

/* Per fragment: the interpolated normal is renormalised before the tone,
 * so the tone is exact for the interpolated normal field. */
const char npr_gooch_pixel_fs[] =
    "in vec3 v_normal;\n"
    "uniform vec3 u_light;\n"
    "uniform vec3 u_cool;\n"
    "uniform vec3 u_warm;\n"
    "out vec4 frag_color;\n"
    "void main() {\n"
    "    float len = length(v_normal);\n"
    "    vec3 n = len > 0.0 ? v_normal / len : vec3(0.0, 0.0, 1.0);\n"
    "    float t = 0.5 * (1.0 + clamp(dot(n, u_light), -1.0, 1.0));\n"
    "    frag_color = vec4(mix(u_cool, u_warm, t), 1.0);\n"
    "}\n";
