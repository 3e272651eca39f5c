/*
 * Cartoon shading after Lake et al., "Stylized Rendering Techniques for
 * Scalable Real-Time 3D Animation", NPAR 2000 (see cel.h).
 */
#include "cel.h"

#include <math.h>

#include "check.h"
#include "lit_glsl.h"

int npr_cel_level_of_tone(double t, int levels)
{
    NPR_CHECK(levels >= 1 && levels <= NPR_CEL_MAX_LEVELS, "cel levels %d",
              levels);
    if (isnan(t))
        t = 0.5;
    t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
    int k = (int)floor(t * levels);
    /* t * levels may round across an integer: settle k against the
     * thresholds themselves. */
    if (k > 0 && (double)k / levels > t)
        k--;
    else if (k + 1 <= levels && (double)(k + 1) / levels <= t)
        k++;
    return k < levels - 1 ? k : levels - 1;
}

int npr_cel_level(double n_dot_l, int levels)
{
    double d = isnan(n_dot_l) ? 0.0 : n_dot_l;
    d = d < -1.0 ? -1.0 : d > 1.0 ? 1.0 : d;
    return npr_cel_level_of_tone(0.5 * (1.0 + d), levels);
}

void npr_cel_palette(const float shadow[3], const float base[3], int levels,
                     float out[][3])
{
    NPR_CHECK(levels >= 1 && levels <= NPR_CEL_MAX_LEVELS, "cel levels %d",
              levels);
    for (int k = 0; k < levels; k++) {
        double s = (k + 0.5) / levels;
        for (int c = 0; c < 3; c++)
            out[k][c] = (float)(shadow[c] + s * ((double)base[c] - shadow[c]));
    }
}

/* `t > 0.0 ? min(t, 1.0) : 0.0` rather than clamp(): it sends a NaN to 0
 * where clamp's result would be undefined. A zero normal gives n.l = 0. */
const char npr_cel_texture_vs[] =
    NPR_LIT_VS_INPUTS
    "out float v_tone;\n"
    "void main() {\n"
    "    float t = 0.5 * (1.0 + dot(a_normal, u_light));\n"
    "    v_tone = t > 0.0 ? min(t, 1.0) : 0.0;\n"
    "    gl_Position = u_mvp * vec4(a_position, 1.0);\n"
    "}\n";

/* Nearest filtering is the band rule: texel floor(t * L), clamped to the
 * edge for t = 1. */
const char npr_cel_texture_fs[] =
    "in float v_tone;\n"
    "uniform sampler1D u_ramp;\n"
    "out vec4 frag_color;\n"
    "void main() { frag_color = vec4(texture(u_ramp, v_tone).rgb, 1.0); }\n";

const char npr_cel_pixel_fs[] =
    "in vec3 v_normal;\n"
    "uniform vec3 u_light;\n"
    "uniform sampler1D u_ramp;\n"
    "uniform int u_levels;\n"
    "out vec4 frag_color;\n"
    "void main() {\n"
    "    float len = length(v_normal);\n"
    "    float d = len > 0.0 ? dot(v_normal, u_light) / len : 0.0;\n"
    "    float t = 0.5 * (1.0 + d);\n"
    "    t = t > 0.0 ? min(t, 1.0) : 0.0;\n"
    "    int k = min(int(t * float(u_levels)), u_levels - 1);\n"
    "    frag_color = vec4(texelFetch(u_ramp, k, 0).rgb, 1.0);\n"
    "}\n";
