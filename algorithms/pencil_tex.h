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

typedef struct npr_pencil_tex_params {
    int size;       /* texels a side, NPR_PENCIL_MIN_SIZE..MAX_SIZE */
    int levels;     /* tone bands, 1..NPR_PENCIL_MAX_LEVELS */
    int strokes;    /* strokes of band 0 (the darkest), >= levels */
    float jitter;   /* up-and-down amplitude of a stroke, as a fraction of
                       its section's height, 0..1 */
    float width;    /* stroke width in texels, > 0 */
    unsigned seed;
} npr_pencil_tex_params;

/* The number of strokes in band k of p's 2004 texture: p->strokes for band
 * 0, strictly decreasing with k, at least 1. */
int npr_pencil_stroke_count(const npr_pencil_tex_params *p, int k);

/* Draws texture `variant` (0, 1, ...: each a different seed) of band
 * `level` into out, which holds size * size bytes. */
void npr_pencil_texture(const npr_pencil_tex_params *p, int level,
                        int variant, unsigned char *out);

/* The mip levels a tonal art map of that size has: from size x size down
 * to NPR_PENCIL_MIN_SIZE x NPR_PENCIL_MIN_SIZE (below that a stroke of a
 * texel or more covers the texture). */
int npr_tam_mip_count(int size);

/* The mean luminance in [0, 1] that band k of L aims at in a tonal art map:
 * the tone at the band's middle, mapped onto [1 - ink, 1] with ink = 0.85
 * (pencil on paper never reaches black). */
double npr_tam_target(int k, int levels);

/* Builds tonal art map `variant` of p: every band and every mip level.
 * out[k * mips + m] holds (size >> m)^2 bytes for band k and mip level m,
 * mips = npr_tam_mip_count(p->size). Strokes are added from the lightest
 * band to the darkest and, within a band, from the coarsest level to the
 * finest, each added to its level and every finer one, until the level's
 * mean luminance reaches npr_tam_target (Praun et al., section 3.2,
 * without the choice among candidate strokes). Returns 0 or -1 (memory). */
int npr_tam_build(const npr_pencil_tex_params *p, int variant,
                  unsigned char *const *out);

/* Mean luminance of n bytes, in [0, 1]. */
double npr_pencil_mean(const unsigned char *texels, size_t n);

#endif
