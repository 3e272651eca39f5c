/*
 * Frame-time statistics (results/README.md defines the columns):
 * percentiles by linear interpolation between order statistics, standard
 * deviation with n-1, Tukey outliers outside Q1 - 1.5 IQR .. Q3 + 1.5 IQR;
 * and the rank procedures over repetitions that fps intervals, ratios,
 * `nprbench compare` and `nprbench ab` use: the Mann-Whitney U test (Mann
 * & Whitney, Ann. Math. Statist. 18, 1947), Wilcoxon's signed-rank test
 * (Biometrics Bulletin 1, 1945) and the Hodges-Lehmann estimators
 * (Ann. Math. Statist. 34, 1963).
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

/* Median of n values (n > 0) into *median; v is not modified. Returns 0,
 * or -1 when memory for the sorted copy is short. */
int npr_median_of_copy(const double *v, size_t n, double *median);

/* The sum of the squared deviations of n values (n > 0) from their mean,
 * summed in the order given: the numerator of a sample variance. */
double npr_sum_sq_dev(const double *v, size_t n);

/* Statistics of n frame times (n > 0); ms is not modified. Returns 0, or -1
 * when memory for the sorted copy is short. */
int npr_ft_stats_compute(const double *ms, size_t n, npr_ft_stats *out);

/* ---- speed comparisons over repetitions --------------------------------
 *
 * The statistical unit is the repetition, never the frame: frames of one
 * repetition share one process, one llvmpipe thread mode and one minute of
 * the machine's memory speed, so they are not independent draws of a
 * cell's speed. Each repetition is summarised by one number (its median
 * frame time, on a log scale where ratios are wanted) and every interval
 * and test below takes those numbers as its sample.
 *
 * Interval and test come from one rank procedure, so "the interval
 * excludes 0" and "the test rejects at 1 - level" agree (up to ties):
 *  - one sample: the median with the distribution-free interval between
 *    order statistics, k from the Binomial(n, 1/2) distribution;
 *  - unpaired (two runs): the Hodges-Lehmann shift, the median of the m n
 *    differences y_j - x_i, with the interval between order statistics of
 *    those differences, k from the exact Mann-Whitney distribution, and
 *    the Mann-Whitney U test;
 *  - paired (repetitions of one interleave round, A/B pairs): the median of
 *    the Walsh averages (d_a + d_b) / 2, a <= b, with k from the exact
 *    Wilcoxon signed-rank distribution, and the signed-rank test.
 * (Hollander, Wolfe & Chicken, Nonparametric Statistical Methods, 3rd ed.,
 * 2014, sections 3.2, 3.3, 4.3 and 4.4.) Exact distributions are used while
 * they count exactly in a double; beyond, the normal approximation, where
 * the samples are large enough for it.
 *
 * Too few repetitions give no interval at all rather than a misleading
 * one: at level 0.95 a median needs n >= 6, an unpaired comparison m = n
 * = 4 (3 against 3 cannot give p < 0.05), a paired one 6 pairs. */

#define NPR_LEVEL 0.95 /* every interval about speed the harness reports */

/* The smallest sample that has a two-sided interval at `level` (0 < level
 * < 1): for a median, for a paired shift (pairs), and for an unpaired one
 * with both sides of that size. */
size_t npr_median_min_n(double level);
size_t npr_paired_min_n(double level);
size_t npr_unpaired_min_n(double level);

/* A location or shift estimate with its interval and test. */
typedef struct npr_shift {
    size_t n, m;   /* sample sizes (m: the first sample of an unpaired
                      comparison; 0 otherwise) */
    double est;    /* the estimate (NaN when n == 0) */
    int has_ci;    /* 1 when the sample is large enough for an interval */
    double lo, hi; /* the interval (NaN without one) */
    double level;  /* its coverage under the procedure's assumptions, >=
                      the level asked for (NaN without one) */
    double p;      /* two-sided p-value of the test of "no shift" (NaN for
                      one sample, or when n == 0) */
} npr_shift;

/* Median of v[0..n-1] and its distribution-free interval [v_(k),
 * v_(n+1-k)] at `level`, k the largest with 2 P(B <= k - 1) <= 1 - level,
 * B ~ Binomial(n, 1/2). v is not modified. Returns 0, or -1 when memory is
 * short (out untouched). */
int npr_median_ci(const double *v, size_t n, double level, npr_shift *out);

/* The shift of y against x (y - x: positive when y is larger):
 * Hodges-Lehmann estimate, its interval inverted from the Mann-Whitney
 * test, and that test's two-sided p-value. Inputs are not modified.
 * Returns 0, or -1 when memory is short (out untouched). */
int npr_shift_unpaired(const double *x, size_t m, const double *y, size_t n,
                       double level, npr_shift *out);

/* The shift of paired differences d[0..n-1] (each y_r - x_r): the median
 * of their Walsh averages, its interval inverted from the signed-rank
 * test, and that test's two-sided p-value (zero differences dropped from
 * the test, as Wilcoxon's; average ranks for tied |d|, then the normal
 * approximation). d is not modified. Returns 0 or -1 (memory). */
int npr_shift_paired(const double *d, size_t n, double level,
                     npr_shift *out);

/* Two-sided p-value of the Wilcoxon signed-rank test of d[0..n-1] against
 * a centre of 0 (see npr_shift_paired). 1 when every d is 0. Returns the
 * p-value, or NaN when memory is short. */
double npr_signed_rank_p(const double *d, size_t n);

/* The log of each of n positive values, into out (the repetitions' median
 * frame times as a comparison takes them). */
void npr_log_values(const double *v, size_t n, double *out);

/* The between-cell variance of a random-effects model (DerSimonian & Laird,
 * Controlled Clinical Trials 7, 1986): k estimates y[i] with within-cell
 * standard errors se[i] > 0, around the common value `centre`:
 * tau^2 = max(0, (Q - (k - 1)) / (S1 - S2 / S1)), Q = sum w (y - centre)^2,
 * w = 1 / se^2, S1 = sum w, S2 = sum w^2. 0 when k < 2. */
double npr_dl_tau2(const double *y, const double *se, size_t k,
                   double centre);

/* How many repetitions a side (or pairs, paired != 0) a comparison needs
 * before an interval at `level` around a shift is narrower than `gap`
 * either side, given sd, the standard deviation of one repetition's value
 * (for paired, of one pair's difference). Rank procedures lose about 5% of
 * the t procedures' efficiency on normal data (asymptotic relative
 * efficiency 3/pi), which is allowed for. At least the procedure's minimum
 * sample; 0 when gap <= 0 or sd is not finite (never). */
size_t npr_reps_needed(double sd, double gap, double level, int paired);

/* repeat=auto's stopping rule, after n repetitions whose values (median
 * frame times) are v[0..n-1]: stop when n >= max_n (then *capped = 1), or
 * when n >= min_n and the interval of the median (npr_median_ci at
 * NPR_LEVEL) has a half-width of at most `target` (a fraction, 0.03 for
 * +-3%) of the median. Returns 1 to stop, 0 to go on, -1 on memory. */
int npr_auto_done(const double *v, size_t n, double target, size_t min_n,
                  size_t max_n, int *capped);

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
