#include "stats.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double npr_percentile_sorted(const double *s, size_t n, double p)
{
    assert(n > 0 && p >= 0.0 && p <= 100.0);
    double rank = p / 100.0 * (double)(n - 1);
    size_t lo = (size_t)floor(rank);
    size_t hi = lo + 1 < n ? lo + 1 : lo;
    return s[lo] + (rank - (double)lo) * (s[hi] - s[lo]);
}

double npr_median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return npr_percentile_sorted(v, n, 50.0);
}

int npr_ft_stats_compute(const double *ms, size_t n, npr_ft_stats *out)
{
    assert(n > 0);
    double *s = malloc(n * sizeof *s);
    if (!s)
        return -1;
    memcpy(s, ms, n * sizeof *s);
    qsort(s, n, sizeof *s, cmp_double);

    double sum = 0.0;
    for (size_t i = 0; i < n; i++)
        sum += s[i];
    double mean = sum / (double)n, ss = 0.0;
    for (size_t i = 0; i < n; i++)
        ss += (s[i] - mean) * (s[i] - mean);

    out->n = n;
    out->mean = mean;
    out->median = npr_percentile_sorted(s, n, 50.0);
    out->p95 = npr_percentile_sorted(s, n, 95.0);
    out->p99 = npr_percentile_sorted(s, n, 99.0);
    out->min = s[0];
    out->max = s[n - 1];
    out->sd = n > 1 ? sqrt(ss / (double)(n - 1)) : 0.0;
    out->cv = mean > 0.0 ? out->sd / mean : 0.0;

    double q1 = npr_percentile_sorted(s, n, 25.0);
    double q3 = npr_percentile_sorted(s, n, 75.0);
    double iqr = q3 - q1;
    out->outliers = 0;
    for (size_t i = 0; i < n; i++)
        out->outliers += s[i] < q1 - 1.5 * iqr || s[i] > q3 + 1.5 * iqr;
    free(s);
    return 0;
}

/* ---- bootstrap ---------------------------------------------------------
 *
 * C's rand() is neither seedable per call (one hidden global state) nor
 * the same sequence across C libraries, so the intervals would differ
 * between machines and between runs of the same data. splitmix64 (Steele,
 * Lea & Flood, OOPSLA 2014) is a few lines, passes BigCrush, and makes an
 * interval a function of its arguments alone. */

typedef struct rng {
    uint64_t s;
} rng;

static uint64_t rng_next(rng *r)
{
    uint64_t z = (r->s += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}

/* Uniform in [0, n), unbiased. Below 2^32, Lemire's multiply-and-reject
 * (ACM TOMACS 2019), which almost never divides: the draws dominate a
 * bootstrap's time. */
static size_t rng_below(rng *r, size_t n)
{
    uint64_t x;
    if ((uint64_t)n <= UINT32_MAX) {
        uint32_t n32 = (uint32_t)n;
        uint64_t m = (rng_next(r) >> 32) * n32;
        if ((uint32_t)m < n32) {
            uint32_t floor_ = (uint32_t)(0u - n32) % n32;
            while ((uint32_t)m < floor_)
                m = (rng_next(r) >> 32) * n32;
        }
        return (size_t)(m >> 32);
    }
    uint64_t m = (uint64_t)n, floor_ = (0 - m) % m;
    do
        x = rng_next(r);
    while (x < floor_);
    return (size_t)(x % m);
}

/* A resample of n values is fully described by how often each sorted
 * value was drawn, so its median comes from a scan of those counts:
 * O(n) per resample instead of a sort. */
typedef struct resampler {
    double *sorted;
    size_t *count;
    size_t n;
} resampler;

static int resampler_init(resampler *rs, const double *v, size_t n)
{
    rs->n = n;
    rs->sorted = malloc(n * sizeof *rs->sorted);
    rs->count = malloc(n * sizeof *rs->count);
    if (!rs->sorted || !rs->count) {
        free(rs->sorted);
        free(rs->count);
        return -1;
    }
    memcpy(rs->sorted, v, n * sizeof *v);
    qsort(rs->sorted, n, sizeof *rs->sorted, cmp_double);
    return 0;
}

static void resampler_free(resampler *rs)
{
    free(rs->sorted);
    free(rs->count);
}

/* Median of one resample: the order statistics at ranks floor and ceil of
 * (n - 1) / 2, interpolated as npr_percentile_sorted does. */
static double resampler_median(resampler *rs, rng *r)
{
    size_t n = rs->n;
    memset(rs->count, 0, n * sizeof *rs->count);
    for (size_t i = 0; i < n; i++)
        rs->count[rng_below(r, n)]++;
    size_t k0 = (n - 1) / 2, k1 = n / 2, seen = 0, i = 0;
    while (seen + rs->count[i] <= k0)
        seen += rs->count[i++];
    double lo = rs->sorted[i];
    while (seen + rs->count[i] <= k1)
        seen += rs->count[i++];
    return 0.5 * (lo + rs->sorted[i]);
}

static void percentile_interval(double *stat, int resamples, double level,
                                double *lo, double *hi)
{
    qsort(stat, (size_t)resamples, sizeof *stat, cmp_double);
    *lo = npr_percentile_sorted(stat, (size_t)resamples,
                                50.0 * (1.0 - level));
    *hi = npr_percentile_sorted(stat, (size_t)resamples,
                                50.0 * (1.0 + level));
}

int npr_bootstrap_median_ci(const double *v, size_t n, int resamples,
                            unsigned seed, double level, double *lo,
                            double *hi)
{
    assert(v && n > 0 && resamples > 0 && level > 0.0 && level < 1.0);
    if (n == 1) {
        *lo = *hi = v[0];
        return 0;
    }
    resampler rs;
    double *stat = malloc((size_t)resamples * sizeof *stat);
    if (!stat || resampler_init(&rs, v, n) != 0) {
        free(stat);
        return -1;
    }
    rng r = {seed};
    for (int i = 0; i < resamples; i++)
        stat[i] = resampler_median(&rs, &r);
    percentile_interval(stat, resamples, level, lo, hi);
    resampler_free(&rs);
    free(stat);
    return 0;
}

int npr_bootstrap_ratio_ci(const double *base, size_t nb, const double *new_,
                           size_t nn, int resamples, unsigned seed,
                           double level, double *lo, double *hi)
{
    assert(base && new_ && nb > 0 && nn > 0 && resamples > 0);
    assert(level > 0.0 && level < 1.0);
    resampler rb, rn;
    double *stat = malloc((size_t)resamples * sizeof *stat);
    if (!stat || resampler_init(&rb, base, nb) != 0) {
        free(stat);
        return -1;
    }
    if (resampler_init(&rn, new_, nn) != 0) {
        resampler_free(&rb);
        free(stat);
        return -1;
    }
    assert(rb.sorted[0] > 0.0);
    rng r = {seed};
    for (int i = 0; i < resamples; i++) {
        double mb = resampler_median(&rb, &r);
        stat[i] = resampler_median(&rn, &r) / mb - 1.0;
    }
    percentile_interval(stat, resamples, level, lo, hi);
    resampler_free(&rn);
    resampler_free(&rb);
    free(stat);
    return 0;
}

/* ---- Mann-Whitney U ---------------------------------------------------- */

typedef struct ranked {
    double v;
    int from_a;
} ranked;

static int cmp_ranked(const void *x, const void *y)
{
    return cmp_double(&((const ranked *)x)->v, &((const ranked *)y)->v);
}

/* P(U <= k) for tie-free samples of sizes m and n: the number of
 * arrangements with U = u is the coefficient of q^u in the Gaussian
 * binomial [m + n choose m]_q = prod_{i=1..m} (1 - q^(n+i)) / (1 - q^i),
 * built one factor at a time; every intermediate is an integer. Returns
 * -1.0 when memory is short. */
static double mwu_exact_cdf(size_t m, size_t n, size_t k)
{
    if (m > n) { /* [m + n choose m]_q is symmetric in m and n */
        size_t t = m;
        m = n;
        n = t;
    }
    size_t deg = m * n + m;
    int64_t *c = calloc(deg + 1, sizeof *c);
    if (!c)
        return -1.0;
    c[0] = 1;
    for (size_t i = 1; i <= m; i++) {
        for (size_t j = deg; j >= n + i; j--)
            c[j] -= c[j - (n + i)];
        for (size_t j = i; j <= deg; j++)
            c[j] += c[j - i];
    }
    double below = 0.0, total = 0.0;
    for (size_t u = 0; u <= m * n; u++) {
        total += (double)c[u];
        if (u <= k)
            below += (double)c[u];
    }
    free(c);
    return below / total;
}

/* Whether the exact distribution counts exactly in a double and its table
 * stays small (see stats.h). */
static int exact_is_exact(size_t na, size_t nb)
{
    if ((double)na * (double)nb > 1e6)
        return 0;
    size_t m = na < nb ? na : nb, n = na + nb;
    double c = 1.0; /* C(n, i), exactly, while below 2^53 */
    for (size_t i = 1; i <= m; i++) {
        c = c * (double)(n - m + i) / (double)i;
        if (c >= 9007199254740992.0)
            return 0;
    }
    return 1;
}

int npr_mann_whitney_u(const double *a, size_t na, const double *b,
                       size_t nb, double *u, double *p)
{
    assert(a && b && na > 0 && nb > 0 && u && p);
    size_t n = na + nb;
    ranked *r = malloc(n * sizeof *r);
    if (!r)
        return -1;
    for (size_t i = 0; i < na; i++)
        r[i] = (ranked){a[i], 1};
    for (size_t i = 0; i < nb; i++)
        r[na + i] = (ranked){b[i], 0};
    qsort(r, n, sizeof *r, cmp_ranked);

    /* Ranks are 1-based; a group of t tied values shares the mean of the
     * ranks it spans. */
    double rank_sum_a = 0.0, ties = 0.0;
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && r[j].v == r[i].v)
            j++;
        double t = (double)(j - i), rank = 0.5 * (double)(i + 1 + j);
        for (size_t k = i; k < j; k++)
            rank_sum_a += r[k].from_a ? rank : 0.0;
        ties += t * t * t - t;
        i = j;
    }
    free(r);

    double m = (double)na, nn = (double)nb, big_n = (double)n;
    double ua = rank_sum_a - m * (m + 1.0) / 2.0, mn = m * nn;
    if (ties == 0.0 && exact_is_exact(na, nb)) {
        double tail = ua < mn - ua ? ua : mn - ua;
        double cdf = mwu_exact_cdf(na, nb, (size_t)tail);
        if (cdf < 0.0)
            return -1;
        *u = ua;
        *p = fmin(1.0, 2.0 * cdf);
        return 0;
    }
    double var = mn / 12.0 * ((big_n + 1.0) - ties / (big_n * (big_n - 1.0)));
    double d = fabs(ua - mn / 2.0) - 0.5;
    *u = ua;
    *p = var <= 0.0 || d <= 0.0 ? 1.0 : fmin(1.0, erfc(d / sqrt(2.0 * var)));
    return 0;
}

int npr_fit_power(const double *x, const double *y, int n, double *slope,
                  double *c, double *r2)
{
    double sx = 0, sy = 0;
    int m = 0;
    for (int i = 0; i < n; i++)
        if (x[i] > 0 && y[i] > 0) {
            sx += log(x[i]);
            sy += log(y[i]);
            m++;
        }
    if (m < 2)
        return -m;
    double mx = sx / m, my = sy / m, sxx = 0, sxy = 0, syy = 0;
    for (int i = 0; i < n; i++)
        if (x[i] > 0 && y[i] > 0) {
            double dx = log(x[i]) - mx, dy = log(y[i]) - my;
            sxx += dx * dx;
            sxy += dx * dy;
            syy += dy * dy;
        }
    if (sxx <= 0)
        return -m;
    double b = sxy / sxx;
    *slope = b;
    *c = exp(my - b * mx);
    *r2 = syy > 0 ? fmin(1.0, b * sxy / syy) : 1.0;
    return m;
}
