/*
 * Pencil accuracy as tone reproduction (see tone_repro.h): Praun, Hoppe,
 * Webb, Finkelstein, "Real-Time Hatching", SIGGRAPH 2001, scored through
 * the eye model of model-based halftoning (Pappas and Neuhoff, IEEE TIP
 * 8(8), 1999), with normalised convolution (Knutsson and Westin, CVPR
 * 1993) and Spearman's rank correlation (Spearman, Am. J. Psychol. 15,
 * 1904).
 *
 * Where the definition is silent this file decides, and says so:
 *  - The Gaussian is sampled at whole pixels, exp(-k^2 / (2 sigma^2)) for
 *    |k| <= ceil(3 sigma), and applied separably: rows, then columns.
 *    Normalising by the filtered mask makes the kernel's own scale drop
 *    out, and leaves 1.1% of a continuous Gaussian's weight beyond the
 *    cut at 3 sigma.
 *  - Y_f is "constant" when its range over S is at most 1e-9 (a constant
 *    image filters to its value up to rounding, which must not be fitted
 *    as a slope); then a = 0 and rank is undefined. Likewise for t_f and
 *    rank.
 *  - Sums run in double after the filter; the fit and the residual are
 *    two passes (mean first), not one-pass moments, so an image that is
 *    the tone itself scores 0 to rounding, not to the square root of it.
 */
#include "tone_repro.h"

#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "pencil_tex.h"

#define CONSTANT_RANGE 1e-9

/* One separable pass of kernel g (radius r) along rows (step 1, n = w,
 * lines h) or columns (step w, n = h, lines w): dst = g * src, zero
 * outside the image. */
static void blur_1d(const double *src, double *dst, int w, int h, int along_x,
                    const double *g, int r)
{
    int n = along_x ? w : h, lines = along_x ? h : w;
    long step = along_x ? 1 : w, next = along_x ? w : 1;
    for (int l = 0; l < lines; l++) {
        const double *s = src + (long)l * next;
        double *d = dst + (long)l * next;
        for (int i = 0; i < n; i++) {
            int lo = i - r < 0 ? -i : -r, hi = i + r >= n ? n - 1 - i : r;
            double acc = 0.0;
            for (int k = lo; k <= hi; k++)
                acc += g[k < 0 ? -k : k] * s[(long)(i + k) * step];
            d[(long)i * step] = acc;
        }
    }
}

/* g[0..r]: the half kernel of a Gaussian of sigma pixels cut at 3 sigma. */
static int kernel(double sigma, double **g)
{
    int r = (int)ceil(3.0 * sigma);
    *g = malloc(((size_t)r + 1) * sizeof **g);
    if (!*g)
        return -1;
    for (int k = 0; k <= r; k++)
        (*g)[k] = exp(-(double)k * k / (2.0 * sigma * sigma));
    return r;
}

/* out = G * (m v), or G * m for v NULL; tmp is working space. */
static void blur_masked(const float *v, const unsigned char *mask, int w,
                        int h, const double *g, int r, double *tmp,
                        double *out)
{
    size_t n = (size_t)w * (size_t)h;
    for (size_t i = 0; i < n; i++)
        out[i] = mask[i] ? (v ? (double)v[i] : 1.0) : 0.0;
    blur_1d(out, tmp, w, h, 1, g, r);
    blur_1d(tmp, out, w, h, 0, g, r);
}

/* npr_tone_filter of count images v[i] into out[i], over one mask: the
 * kernel and the filtered mask made once. */
static int filter_images(const float *const *v, double *const *out,
                         int count, const unsigned char *mask, int w, int h,
                         double sigma)
{
    NPR_CHECK(mask && w > 0 && h > 0 && sigma > 0.0,
              "tone filter of a %dx%d image, sigma %g", w, h, sigma);
    size_t n = (size_t)w * (size_t)h;
    double *g, *tmp = malloc(n * sizeof *tmp), *den = malloc(n * sizeof *den);
    int r = kernel(sigma, &g);
    if (r < 0 || !tmp || !den) {
        if (r >= 0)
            free(g);
        free(tmp);
        free(den);
        return -1;
    }
    blur_masked(NULL, mask, w, h, g, r, tmp, den);
    for (int c = 0; c < count; c++) {
        NPR_CHECK(v[c] && out[c], "tone filter of image %d", c);
        blur_masked(v[c], mask, w, h, g, r, tmp, out[c]);
        /* den > 0 on S: the pixel's own weight is 1 */
        for (size_t i = 0; i < n; i++)
            out[c][i] = mask[i] ? out[c][i] / den[i] : 0.0;
    }
    free(g);
    free(tmp);
    free(den);
    return 0;
}

int npr_tone_filter(const float *v, const unsigned char *mask, int w, int h,
                    double sigma, double *out)
{
    return filter_images(&v, &out, 1, mask, w, h, sigma);
}

typedef struct ranked {
    double v;
    size_t i;
} ranked;

static int cmp_ranked(const void *a, const void *b)
{
    double x = ((const ranked *)a)->v, y = ((const ranked *)b)->v;
    return (x > y) - (x < y);
}

/* rank[i]: the rank (1..n) of v[i] among v, ties at their mean. */
static int ranks(const double *v, size_t n, double *rank)
{
    ranked *s = malloc(n * sizeof *s);
    if (!s)
        return -1;
    for (size_t i = 0; i < n; i++)
        s[i] = (ranked){v[i], i};
    qsort(s, n, sizeof *s, cmp_ranked);
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && s[j].v == s[i].v)
            j++;
        double mean = 0.5 * (double)(i + 1 + j);
        for (size_t k = i; k < j; k++)
            rank[s[k].i] = mean;
        i = j;
    }
    free(s);
    return 0;
}

/* The range of v[0..n-1] is at most CONSTANT_RANGE. */
static int constant(const double *v, size_t n)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        lo = v[i] < lo ? v[i] : lo;
        hi = v[i] > hi ? v[i] : hi;
    }
    return !(hi - lo > CONSTANT_RANGE);
}

int npr_spearman(const double *x, const double *y, size_t n, double *rho)
{
    NPR_CHECK(x && y && rho, "Spearman of %zu pairs", n);
    if (n < 2 || constant(x, n) || constant(y, n))
        return 1;
    double *rx = malloc(n * sizeof *rx), *ry = malloc(n * sizeof *ry);
    if (!rx || !ry || ranks(x, n, rx) != 0 || ranks(y, n, ry) != 0) {
        free(rx);
        free(ry);
        return -1;
    }
    /* Pearson's correlation of the ranks; both have mean (n + 1) / 2 */
    double mean = 0.5 * ((double)n + 1.0), sxy = 0.0, sxx = 0.0, syy = 0.0;
    for (size_t i = 0; i < n; i++) {
        double a = rx[i] - mean, b = ry[i] - mean;
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
    }
    free(rx);
    free(ry);
    *rho = sxy / sqrt(sxx * syy);
    return 0;
}

/* The fit, the residuals and the rank of Y_f and t_f (n pixels of S). */
static int score(const double *y, const double *t, size_t n,
                 npr_tone_score *out)
{
    double my = 0.0, mt = 0.0;
    for (size_t i = 0; i < n; i++) {
        my += y[i];
        mt += t[i];
    }
    my /= (double)n;
    mt /= (double)n;
    double syy = 0.0, syt = 0.0;
    for (size_t i = 0; i < n; i++) {
        syy += (y[i] - my) * (y[i] - my);
        syt += (y[i] - my) * (t[i] - mt);
    }
    double a = constant(y, n) || !(syt > 0.0) ? 0.0 : syt / syy;
    double b = mt - a * my, se = 0.0, se_abs = 0.0;
    for (size_t i = 0; i < n; i++) {
        double e = t[i] - (a * y[i] + b), f = t[i] - npr_tam_tone(y[i]);
        se += e * e;
        se_abs += f * f;
    }
    out->slope = a;
    out->intercept = b;
    out->err = sqrt(se / (double)n);
    out->err_abs = sqrt(se_abs / (double)n);
    int rc = npr_spearman(y, t, n, &out->rank);
    out->has_rank = rc == 0;
    return rc < 0 ? -1 : 0;
}

int npr_tone_score_image(const float *lum, const float *tone,
                         const unsigned char *mask, int w, int h,
                         double sigma, npr_tone_score *out)
{
    NPR_CHECK(lum && tone && mask && out, "tone score of a %dx%d image", w,
              h);
    size_t n = (size_t)w * (size_t)h, k = 0;
    *out = (npr_tone_score){.pixels = 0};
    for (size_t i = 0; i < n; i++)
        k += mask[i] != 0;
    if (k == 0)
        return 1;
    double *yf = malloc(n * sizeof *yf), *tf = malloc(n * sizeof *tf);
    int rc = -1;
    const float *in[2] = {lum, tone};
    double *filtered[2] = {yf, tf};
    if (!yf || !tf || filter_images(in, filtered, 2, mask, w, h, sigma) != 0)
        goto done;
    /* pack S's pixels to the front, in order */
    for (size_t i = 0, j = 0; i < n; i++)
        if (mask[i]) {
            yf[j] = yf[i];
            tf[j] = tf[i];
            j++;
        }
    out->pixels = (long)k;
    rc = score(yf, tf, k, out);
done:
    free(yf);
    free(tf);
    return rc;
}
