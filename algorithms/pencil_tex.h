/*
 * Stroke textures for pencil shading, GL-free.
 *
 * The 2004 program's textures: for each of `levels` tone bands (band k
 * holds t = (1+n.l)/2 in [k/L, (k+1)/L), the rule of algorithms/cel.h, so
 * band 0 is the darkest), a square texture of size x size texels divided
 * into as many horizontal sections as the band has strokes, with one
 * pencil line drawn across each section: random up-and-down jitter,
 * anti-aliased by coverage, and a little pressure variation along it.
 * Darker bands have more strokes. Every texture tiles in both directions
 * (GL_REPEAT shows no seam).
 *
 * Tonal art maps after Praun, Hoppe, Webb and Finkelstein, "Real-Time
 * Hatching", SIGGRAPH 2001: the bands' textures are nested (every stroke of
 * a lighter band is also in every darker band) and so are their mip levels
 * (every stroke of a coarser level is also in every finer one), and strokes
 * keep their width in texels at every mip level, so that blending between
 * two neighbouring tones or two mip levels never makes strokes appear or
 * vanish abruptly.
 *
 * Texels are 8-bit luminance, row 0 first: 255 is bare paper, 0 full ink.
 * Every random choice comes from (seed, variant, level), so the same
 * parameters give the same bytes.
 */
#ifndef NPR_PENCIL_TEX_H
#define NPR_PENCIL_TEX_H

#include <stddef.h>

enum { NPR_PENCIL_MAX_LEVELS = 16, NPR_PENCIL_MIN_SIZE = 8,
       NPR_PENCIL_MAX_SIZE = 4096 };

/* Suggested defaults (those of the pencil variant): size 256, strokes 48,
 * jitter 0.3, width 1.5. Every field is a precondition: size and levels,
 * which bound arrays, are checked in every build (NPR_CHECK, check.h),
 * the others asserted. */
typedef struct npr_pencil_tex_params {
    int size;       /* texels a side, NPR_PENCIL_MIN_SIZE..MAX_SIZE; need
                       not be a power of two */
    int levels;     /* tone bands, 1..NPR_PENCIL_MAX_LEVELS */
    int strokes;    /* strokes of band 0 (the darkest), >= levels */
    float jitter;   /* up-and-down amplitude of a 2004 stroke, 0..1: it
                       strays at most jitter * h / 2 from the centre of its
                       section of height h, so at 1 it reaches the section's
                       edges (the tonal art map does not use it) */
    float width;    /* stroke width in texels at every mip level, > 0 */
    unsigned seed;
} npr_pencil_tex_params;

/* The number of strokes in band k of p's 2004 texture: p->strokes for band
 * 0, strictly decreasing with k, at least 1: round(strokes * (L - k) / L),
 * so 48, 36, 24, 12 for strokes 48 and 4 bands. */
int npr_pencil_stroke_count(const npr_pencil_tex_params *p, int k);

/* Draws texture `variant` (0, 1, ...: each a different seed) of band
 * `level` into out, which holds size * size bytes. Section i of the
 * band's n is rows [i h, (i + 1) h) with h = size / n; its line wobbles by
 * a sum of three sines with whole numbers of periods across the texture
 * and random phases, and its pressure (0.6 to 1) likewise, so the texture
 * tiles; a line that strays across the top or bottom wraps round. */
void npr_pencil_texture(const npr_pencil_tex_params *p, int level,
                        int variant, unsigned char *out);

/* The mip levels a tonal art map of that size has: level m is
 * (size >> m) texels a side (GL's rule for sizes that are not powers of
 * two), for every m where that is at least NPR_PENCIL_MIN_SIZE (below it a
 * stroke of a texel or more covers the texture): 6 for 256, 1 for 8..15.
 * The chain stops there, so the GL texture needs GL_TEXTURE_MAX_LEVEL =
 * mips - 1 to be complete. */
int npr_tam_mip_count(int size);

/* The ink density a tonal art map is calibrated to: the luminance in
 * [0, 1] that tone t in [0, 1] should read as, t mapped onto [1 - ink, 1]
 * with ink = 0.85 (pencil on paper never reaches black): 0.15 + 0.85 t.
 * npr_tam_tone is its inverse, (lum - 0.15) / 0.85, for any lum. */
double npr_tam_luminance(double t);
double npr_tam_tone(double lum);

/* The mean luminance in [0, 1] that band k of L aims at in a tonal art map:
 * npr_tam_luminance of the tone at the band's middle, (k + 0.5) / L. */
double npr_tam_target(int k, int levels);

/* Builds tonal art map `variant` of p: every band and every mip level.
 * out[k * mips + m] holds (size >> m)^2 bytes for band k and mip level m,
 * mips = npr_tam_mip_count(p->size); the caller owns them. Strokes are
 * added from the lightest band to the darkest and, within a band, from the
 * coarsest level to the finest, each added to its level and every finer
 * one, until the level's mean luminance reaches npr_tam_target (Praun et
 * al., section 3.2, without the choice among candidate strokes).
 *
 * Strokes are straight, 0.3 to 1 of the side long, within 3 degrees of
 * horizontal, at random places, wrapping both ways; in the darker half of
 * the tones (band middle below 1/2) every other one is vertical instead,
 * the cross-hatching of Praun et al.'s figures. The stroke that would take
 * a level past its target is shortened and lightened to land on it, so
 * every level's mean is within about 1/255 of its target. A level takes
 * at most 64 + 16 s / max(width, 1/16) strokes (s its side: over four
 * times what the darkest tone needs); only strokes much thinner than a
 * texel reach that cap, and then the level stays lighter than its target.
 * The result depends on levels (the targets) as well as on (seed,
 * variant). Returns 0, or -1 where the float working copy (4/3 size^2
 * floats) cannot be allocated; then out is left as it was. */
int npr_tam_build(const npr_pencil_tex_params *p, int variant,
                  unsigned char *const *out);

/* Mean luminance of n bytes, in [0, 1]; 1 (bare paper) for n = 0. */
double npr_pencil_mean(const unsigned char *texels, size_t n);

#endif
