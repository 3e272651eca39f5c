/*
 * Pencil accuracy as tone reproduction: how well a frame's strokes, seen
 * through one fixed low-pass filter, carry the target tone
 * t = (1 + n.l) / 2 that they are meant to convey. Tonal art maps
 * (Praun, Hoppe, Webb, Finkelstein, "Real-Time Hatching", SIGGRAPH 2001)
 * are built so that a filtered stroke image matches a target tone; the
 * eye model is that of model-based halftoning (Pappas and Neuhoff,
 * "Least-Squares Model-Based Halftoning", IEEE TIP 8(8), 1999): one
 * Gaussian low-pass, the same for every image scored.
 *
 * Definitions (results/README.md, "Pencil accuracy as tone
 * reproduction"). Y is the frame's luminance, t the target tone, both
 * over the surface mask S (pixels the model covers):
 *  - Y_f, t_f: Y and t low-passed by normalised convolution over S
 *    (Knutsson and Westin, "Normalized and Differential Convolution",
 *    CVPR 1993): at p in S, sum_q G(p - q) m(q) v(q) / sum_q G(p - q) m(q),
 *    with G a Gaussian of standard deviation sigma pixels cut at 3 sigma
 *    and m the mask (0 off S and off the image), so the background does
 *    not bleed in at silhouettes;
 *  - err: the RMS over S of t_f - (a Y_f + b), for the least-squares a, b
 *    with a >= 0 (with a clamped to 0 the best b is the mean of t_f, so an
 *    inverted tone scores like a constant image);
 *  - err_abs: the RMS over S of t_f - npr_tam_tone(Y_f): against the fixed
 *    map from tone to luminance the tonal art map is calibrated to
 *    (algorithms/pencil_tex.h), inverted so that both errors are in units
 *    of tone; err <= err_abs always, since that map is one affine map with
 *    a positive slope;
 *  - rank: Spearman's rank correlation of Y_f and t_f over S (ties get
 *    their mean rank); undefined when either is constant.
 */
#ifndef NPR_TONE_REPRO_H
#define NPR_TONE_REPRO_H

#include <stddef.h>

/* The filter's standard deviation in pixels, the same for every cell:
 * results/README.md says why this width. */
#define NPR_TONE_SIGMA_PX 1.5

typedef struct npr_tone_score {
    double err, err_abs;     /* units of tone */
    double slope, intercept; /* t_f ~ slope * Y_f + intercept, slope >= 0 */
    double rank;             /* valid when has_rank */
    int has_rank;
    long pixels;             /* |S| */
} npr_tone_score;

/* Normalised convolution of v over mask (nonzero: in S), w x h, row 0
 * first: out[p] for p in S as above, 0 elsewhere. Returns 0, or -1 when
 * memory runs out. */
int npr_tone_filter(const float *v, const unsigned char *mask, int w, int h,
                    double sigma, double *out);

/* Scores luminance lum against tone over mask with the filter of width
 * sigma. Returns 0; 1 when S is empty (out then holds pixels = 0 and
 * nothing else); -1 when memory runs out. */
int npr_tone_score_image(const float *lum, const float *tone,
                         const unsigned char *mask, int w, int h,
                         double sigma, npr_tone_score *out);

/* Spearman's rank correlation of x and y (n pairs), ties at their mean
 * rank. Returns 0, or 1 when either is constant (or n < 2), -1 when memory
 * runs out. */
int npr_spearman(const double *x, const double *y, size_t n, double *rho);

#endif
