/*
 * Frame-time statistics as ../shared/METRICS.md defines them: percentiles
 * by linear interpolation between order statistics, standard deviation
 * with n-1, Tukey outliers outside Q1 - 1.5 IQR .. Q3 + 1.5 IQR; the
 * percentile bootstrap of a median (Efron & Tibshirani, An Introduction to
 * the Bootstrap, 1993, ch. 13) and the Mann-Whitney U test (Mann & Whitney,
 * Ann. Math. Statist. 18, 1947) that fps intervals and `nprbench compare`
 * use.
 *
 * All functions are pure: they read their inputs, allocate only scratch
 * memory they free before returning, and keep no state between calls. No
 * input may hold NaN.
 */
#ifndef NPR_STATS_H
#define NPR_STATS_H

#include <stddef.h>

typedef struct npr_ft_stats {
    size_t n;
    double mean, median, p95, p99, min, max, sd, cv;
    size_t outliers;
} npr_ft_stats;

/* The p-th percentile (0..100) of n sorted values, interpolating linearly
 * at rank p/100 * (n - 1). n must be > 0. */
double npr_percentile_sorted(const double *sorted, size_t n, double p);

/* Median of n values (n > 0); v is reordered. */
double npr_median(double *v, size_t n);

/* Statistics of n frame times (n > 0); ms is not modified. Returns 0, or -1
 * when memory for the sorted copy is short. */
int npr_ft_stats_compute(const double *ms, size_t n, npr_ft_stats *out);

/* Resamples for the bootstrap intervals the harness reports: enough that
 * the 2.5% and 97.5% points move by well under the interval's width from
 * one seed to another. */
#define NPR_BOOTSTRAP_RESAMPLES 2000

/* Percentile-bootstrap interval of the median of v[0..n-1] (n > 0): draws
 * `resamples` (> 0) samples of n values with replacement, takes the median
 * of each (linear interpolation, as npr_median), and sets *lo and *hi to
 * the (1 - level) / 2 and (1 + level) / 2 percentiles of those medians
 * (level in (0, 1), 0.95 for a 95% interval). The draws come from a
 * splitmix64 generator started at `seed`, so the same arguments give the
 * same interval on every machine. n == 1 gives lo = hi = v[0]. v is not
 * modified. Returns 0, or -1 when scratch memory is short (*lo, *hi then
 * untouched). */
int npr_bootstrap_median_ci(const double *v, size_t n, int resamples,
                            unsigned seed, double level, double *lo,
                            double *hi);

/* Percentile-bootstrap interval of the relative change of medians,
 * median(new) / median(base) - 1: each of the `resamples` rounds resamples
 * base (nb > 0 values) and new (nn > 0) independently, with replacement.
 * Every base value must be > 0 (frame times are), so no resampled median
 * of base is 0. Otherwise as npr_bootstrap_median_ci. Returns 0 or -1 (out
 * of memory). */
int npr_bootstrap_ratio_ci(const double *base, size_t nb, const double *new_,
                           size_t nn, int resamples, unsigned seed,
                           double level, double *lo, double *hi);

/* Two-sided Mann-Whitney U test of a[0..na-1] against b[0..nb-1] (na, nb
 * > 0). *u is U of a: the number of pairs (a_i, b_j) with a_i > b_j, ties
 * counted 1/2 (so U of b is na * nb - *u). *p is the two-sided p-value:
 *  - exact, from the distribution of U under the null, when no value is
 *    tied, C(na + nb, na) < 2^53 (the arrangements still count exactly in
 *    a double: up to about 28 against 28, 8 against 360, 4 against 21500)
 *    and na * nb <= 10^6: p = min(1, 2 P(U <= min(u, na nb - u)));
 *  - otherwise the normal approximation with the tie-corrected variance
 *    na nb / 12 ((N + 1) - sum(t^3 - t) / (N (N - 1))), N = na + nb, t the
 *    size of each group of tied values, and a continuity correction of
 *    1/2; p = 1 when every value is tied. Where the exact test stops it is
 *    within 0.015 of the exact p-value for groups of 4 or more (and
 *    closer for larger ones); frame-time samples of hundreds are far
 *    beyond that.
 * Inputs are not modified. Returns 0, or -1 when scratch memory is short
 * (*u, *p then untouched). */
int npr_mann_whitney_u(const double *a, size_t na, const double *b,
                       size_t nb, double *u, double *p);

/* A power law y = c x^slope fitted by least squares on log x and log y,
 * over the n points with x > 0 and y > 0 (others are skipped): for cost
 * against size, slope 1 is linear growth. r2 is the coefficient of
 * determination on the logs (1 when every point lies on the line; 1 also
 * when every log y is equal). Returns the number of points used; slope,
 * c and r2 are set only when at least two points with distinct x remain,
 * else the return is that count negated (or 0) and they are untouched. */
int npr_fit_power(const double *x, const double *y, int n, double *slope,
                  double *c, double *r2);

#endif
