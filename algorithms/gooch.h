/*
 * Cool-to-warm shading: the tone and colour functions and their GLSL.
 *
 * Gooch, Gooch, Shirley, Cohen, "A Non-Photorealistic Lighting Model for
 * Automatic Technical Illustration", SIGGRAPH 1998. The 2004 program (and
 * gooch.vertex) uses its simplest form: t = (1 + n.l) / 2 and
 * colour = mix(cool, warm, t), evaluated per vertex.
 *
 * formula=gooch98 is the paper's own model (its section 4.2): the ends of
 * the ramp are a blue-to-yellow tone plus a share of the object's diffuse
 * colour k_d,
 *     k_cool = (0, 0, b) + alpha k_d,    k_warm = (y, y, 0) + beta k_d,
 * and the colour is mix(k_cool, k_warm, t) with the same t. It changes only
 * the two colours, so it is computed once on the CPU (npr_gooch98_colors)
 * and the shaders are the same for both formulas.
 */
#ifndef NPR_GOOCH_H
#define NPR_GOOCH_H

/* t = (1 + n.l) / 2 with n.l clamped to [-1, 1], so rounding in unit
 * vectors never leaves [0, 1]. */
double npr_gooch_tone(double n_dot_l);

/* out = mix(cool, warm, npr_gooch_tone(n_dot_l)), per channel. */
void npr_gooch_color(const float cool[3], const float warm[3], double n_dot_l,
                     double out[3]);

/* The paper's cool and warm colours from k_d and its four scalars (paper
 * defaults b = 0.4, y = 0.4, alpha = 0.2, beta = 0.6). Not clamped: with
 * large b, y, alpha or beta a channel may exceed 1, and the framebuffer
 * clamps the mixed colour, as GL does for any colour. */
void npr_gooch98_colors(const float kd[3], double b, double y, double alpha,
                        double beta, float cool[3], float warm[3]);

/* GLSL (without #version) for per-vertex cool-to-warm: attributes
 * a_position, a_normal (unit, object space); uniforms u_mvp, u_light (unit,
 * object space) in the vertex stage, u_cool, u_warm in the fragment stage.
 * Mirrors npr_gooch_color. */
extern const char npr_gooch_vertex_vs[];
extern const char npr_gooch_vertex_fs[];

/* The same per fragment, from the interpolated and renormalised normal
 * (vertex stage: npr_normal_vs in surface.h): uniforms u_light, u_cool,
 * u_warm. */
extern const char npr_gooch_pixel_fs[];

#endif
