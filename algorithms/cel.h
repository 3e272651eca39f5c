/*
 * Cartoon (cel) shading: the band rule, the default palette and their GLSL.
 *
 * Lake, Marshall, Harris, Blackstein, "Stylized Rendering Techniques for
 * Scalable Real-Time 3D Animation", NPAR 2000: the tone is quantised by a
 * 1-D texture of a few texels with nearest filtering, so band edges stay
 * hard. The 2004 program followed it (cel.texture); cel.pixel chooses the
 * band per fragment instead.
 *
 * The band rule, one for the 1-D texture, the per-fragment shader and the
 * CPU (npr_cel_level):
 *     t = (1 + n.l) / 2, n.l clamped to [-1, 1] (a NaN or zero normal
 *         counts as n.l = 0);
 *     level = min(floor(t * levels), levels - 1).
 * So band k of L covers t in [k/L, (k+1)/L): a t exactly on a threshold
 * k/L belongs to the upper band k, and t = 1 to the last band. With
 * nearest filtering and clamp-to-edge, texel k of an L-texel 1-D texture
 * covers exactly that interval and t = 1 lands on the last texel. The GPU
 * evaluates it in single precision, so a t within rounding of a threshold
 * may land on either side there; the CPU rule is exact (below).
 */
#ifndef NPR_CEL_H
#define NPR_CEL_H

enum { NPR_CEL_MAX_LEVELS = 256 };

/* The band of tone t (clamped to [0, 1]; NaN as 0.5) among `levels`
 * (1..NPR_CEL_MAX_LEVELS): the largest k < levels with (double)k / levels
 * <= t. That is floor(t * levels) without the rounding of the product, so
 * t == (double)k / levels gives k exactly. */
int npr_cel_level_of_tone(double t, int levels);

/* The band of n.l: npr_cel_level_of_tone((1 + n.l) / 2, levels) with n.l
 * clamped to [-1, 1]. */
int npr_cel_level(double n_dot_l, int levels);

/* The default palette, when no colours are given: band k of L is
 * mix(shadow, base, (k + 0.5) / L), the tone at the band's middle, so the
 * bands are shades from `shadow` (unlit) to `base` (lit) and L = 256 is the
 * smooth ramp mix(shadow, base, t) to within half a band. out holds
 * `levels` colours. */
void npr_cel_palette(const float shadow[3], const float base[3], int levels,
                     float out[][3]);

/* GLSL (without #version). Attributes a_position, a_normal (unit, object
 * space); uniforms u_mvp, u_light (unit, object space) and u_ramp, the
 * palette as a 1-D texture of `levels` texels (RGBA8, nearest,
 * clamp-to-edge) on unit 0.
 *
 * cel.texture: the tone per vertex, Gouraud-interpolated, sampled from the
 * texture by nearest filtering (Lake et al. 2000). */
extern const char npr_cel_texture_vs[];
extern const char npr_cel_texture_fs[];

/* cel.pixel: the band per fragment from the interpolated, renormalised
 * normal; u_levels (int) is the texture's width, read with texelFetch. Its
 * vertex stage is npr_normal_vs (surface.h). */
extern const char npr_cel_pixel_fs[];

#endif
