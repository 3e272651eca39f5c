#include "stats.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double npr_percentile_sorted(const double *s, size_t n, double p)
{
    /* Outside these the rank falls outside s[0..n-1]. */
    NPR_CHECK(n > 0 && p >= 0.0 && p <= 100.0, "percentile %g of %zu values",
              p, n);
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

/* v[0..n-1] sorted into a malloc'd copy, or NULL when memory is short. */
static double *sorted_copy(const double *v, size_t n)
{
    double *s = malloc(n * sizeof *s);
    if (s) {
        memcpy(s, v, n * sizeof *s);
        qsort(s, n, sizeof *s, cmp_double);
    }
    return s;
}

int npr_median_of_copy(const double *v, size_t n, double *median)
{
    NPR_CHECK(n > 0 && v && median, "median of %zu values", n);
    double *s = sorted_copy(v, n);
    if (!s)
        return -1;
    *median = npr_percentile_sorted(s, n, 50.0);
    free(s);
    return 0;
}

double npr_sum_sq_dev(const double *v, size_t n)
{
    double mean = 0.0, ss = 0.0;
    for (size_t i = 0; i < n; i++)
        mean += v[i];
    mean /= (double)n;
    for (size_t i = 0; i < n; i++)
        ss += (v[i] - mean) * (v[i] - mean);
    return ss;
}

int npr_ft_stats_compute(const double *ms, size_t n, npr_ft_stats *out)
{
    NPR_CHECK(n > 0 && ms && out, "frame-time statistics of %zu frames", n);
    double *s = sorted_copy(ms, n);
    if (!s)
        return -1;

    double sum = 0.0;
    for (size_t i = 0; i < n; i++)
        sum += s[i];
    double mean = sum / (double)n, ss = npr_sum_sq_dev(s, n);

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

/* ---- Mann-Whitney U ---------------------------------------------------- */

/* A value to rank, marked when its rank counts towards the sum: a value of
 * the first sample (Mann-Whitney), a positive difference (signed rank). */
typedef struct ranked {
    double v;
    int marked;
} ranked;

static int cmp_ranked(const void *x, const void *y)
{
    return cmp_double(&((const ranked *)x)->v, &((const ranked *)y)->v);
}

/* Sorts r and returns the sum of its marked values' ranks, 1-based, a
 * group of t tied values sharing the mean of the ranks it spans; *ties
 * gets the sum of t^3 - t over the groups, for the variance's correction. */
static double marked_rank_sum(ranked *r, size_t n, double *ties)
{
    qsort(r, n, sizeof *r, cmp_ranked);
    double sum = 0.0;
    *ties = 0.0;
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && r[j].v == r[i].v)
            j++;
        double t = (double)(j - i), rank = 0.5 * (double)(i + 1 + j);
        for (size_t k = i; k < j; k++)
            sum += r[k].marked ? rank : 0.0;
        *ties += t * t * t - t;
        i = j;
    }
    return sum;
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
    NPR_CHECK(a && b && na > 0 && nb > 0 && u && p,
              "Mann-Whitney U of %zu against %zu values", na, nb);
    size_t n = na + nb;
    ranked *r = malloc(n * sizeof *r);
    if (!r)
        return -1;
    for (size_t i = 0; i < na; i++)
        r[i] = (ranked){a[i], 1};
    for (size_t i = 0; i < nb; i++)
        r[na + i] = (ranked){b[i], 0};
    double ties;
    double rank_sum_a = marked_rank_sum(r, n, &ties);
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

/* ---- rank procedures over repetitions ---------------------------------- */

/* z with P(Z > z) = (1 - level) / 2 for a standard normal Z, by bisection
 * on erfc: the few levels asked for do not justify a rational
 * approximation's constants. */
static double z_of_level(double level)
{
    double alpha = 1.0 - level, lo = 0.0, hi = 40.0;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (0.5 * erfc(mid / sqrt(2.0)) > alpha / 2.0)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* P(B <= j) for B ~ Binomial(n, 1/2). */
static double binom_half_cdf(size_t n, size_t j)
{
    double sum = 0.0;
    for (size_t i = 0; i <= j && i <= n; i++)
        sum += exp(lgamma((double)n + 1) - lgamma((double)i + 1) -
                   lgamma((double)(n - i) + 1) - (double)n * log(2.0));
    return fmin(1.0, sum);
}

/* The order-statistic index k (1-based) of a two-sided interval
 * [s_(k), s_(N+1-k)] whose null distribution has cdf(j) = P(S <= j): the
 * largest k with 2 cdf(k - 1) <= 1 - level, or 0 when even k = 1 is too
 * wide a bet (too small a sample). *achieved = 1 - 2 cdf(k - 1). */
typedef double (*cdf_fn)(const void *ctx, size_t j);

static size_t interval_k(cdf_fn cdf, const void *ctx, size_t count,
                         double level, double *achieved)
{
    double alpha = 1.0 - level;
    size_t k = 0;
    /* cdf grows with j: walk up while the tail stays within alpha / 2 */
    while (k + 1 <= (count + 1) / 2 && 2.0 * cdf(ctx, k) <= alpha * (1 + 1e-12))
        k++;
    *achieved = k ? 1.0 - 2.0 * cdf(ctx, k - 1) : NAN;
    return k;
}

typedef struct binom_ctx {
    size_t n;
} binom_ctx;

static double binom_cdf_fn(const void *ctx, size_t j)
{
    return binom_half_cdf(((const binom_ctx *)ctx)->n, j);
}

/* A null distribution as a table of P(S <= j), j = 0..max, or its normal
 * approximation (mean, sd, continuity correction 1/2) when the table is
 * not exact in a double. */
typedef struct dist {
    double *cdf; /* NULL: normal */
    size_t max;
    double mean, sd;
} dist;

static double dist_cdf(const void *ctx, size_t j)
{
    const dist *d = ctx;
    if (d->cdf)
        return d->cdf[j < d->max ? j : d->max];
    return 0.5 * erfc(-(((double)j + 0.5 - d->mean) / d->sd) / sqrt(2.0));
}

/* Counts to a cdf table, in place. */
static void counts_to_cdf(double *c, size_t max)
{
    double total = 0.0, run = 0.0;
    for (size_t u = 0; u <= max; u++)
        total += c[u];
    for (size_t u = 0; u <= max; u++) {
        run += c[u];
        c[u] = run / total;
    }
}

/* Mann-Whitney U for sizes m and n: exact (the Gaussian binomial's
 * coefficients, as mwu_exact_cdf builds them) or normal. -1 on memory. */
static int mw_dist(size_t m, size_t n, dist *d)
{
    d->max = m * n;
    d->mean = (double)m * (double)n / 2.0;
    d->sd = sqrt((double)m * (double)n * (double)(m + n + 1) / 12.0);
    d->cdf = NULL;
    if (!exact_is_exact(m, n))
        return 0;
    size_t a = m < n ? m : n, b = m < n ? n : m, deg = a * b + a;
    int64_t *c = calloc(deg + 1, sizeof *c);
    double *t = malloc((a * b + 1) * sizeof *t);
    if (!c || !t) {
        free(c);
        free(t);
        return -1;
    }
    c[0] = 1;
    for (size_t i = 1; i <= a; i++) {
        for (size_t j = deg; j >= b + i; j--)
            c[j] -= c[j - (b + i)];
        for (size_t j = i; j <= deg; j++)
            c[j] += c[j - i];
    }
    for (size_t u = 0; u <= a * b; u++)
        t[u] = (double)c[u];
    free(c);
    counts_to_cdf(t, a * b);
    d->cdf = t;
    return 0;
}

/* Wilcoxon's signed-rank statistic T+ for n untied, non-zero differences:
 * exact while 2^n counts exactly in a double (n <= 52), else normal. */
static int sr_dist(size_t n, dist *d)
{
    d->max = n * (n + 1) / 2;
    d->mean = (double)n * (double)(n + 1) / 4.0;
    d->sd = sqrt((double)n * (double)(n + 1) * (double)(2 * n + 1) / 24.0);
    d->cdf = NULL;
    if (n > 52)
        return 0;
    double *c = calloc(d->max + 1, sizeof *c);
    if (!c)
        return -1;
    c[0] = 1.0;
    for (size_t i = 1; i <= n; i++)
        for (size_t s = d->max; s >= i; s--)
            c[s] += c[s - i];
    counts_to_cdf(c, d->max);
    d->cdf = c;
    return 0;
}

size_t npr_median_min_n(double level)
{
    size_t n = 1;
    while (2.0 * binom_half_cdf(n, 0) > 1.0 - level)
        n++;
    return n;
}

size_t npr_paired_min_n(double level)
{
    /* P(T+ <= 0) = 2^-n, the same bound as the median's */
    return npr_median_min_n(level);
}

size_t npr_unpaired_min_n(double level)
{
    /* P(U <= 0) = 1 / C(2n, n) */
    size_t n = 1;
    for (;;) {
        double c = 1.0;
        for (size_t i = 1; i <= n; i++)
            c = c * (double)(n + i) / (double)i;
        if (2.0 / c <= 1.0 - level)
            return n;
        n++;
    }
}

static void shift_empty(npr_shift *out, size_t m, size_t n)
{
    *out = (npr_shift){.n = n, .m = m, .est = NAN, .lo = NAN, .hi = NAN,
                       .level = NAN, .p = NAN};
}

int npr_median_ci(const double *v, size_t n, double level, npr_shift *out)
{
    assert(level > 0.0 && level < 1.0);
    npr_shift s;
    shift_empty(&s, 0, n);
    if (n == 0) {
        *out = s;
        return 0;
    }
    double *t = sorted_copy(v, n);
    if (!t)
        return -1;
    s.est = npr_percentile_sorted(t, n, 50.0);
    binom_ctx ctx = {n};
    size_t k = interval_k(binom_cdf_fn, &ctx, n, level, &s.level);
    if (k > 0) {
        s.has_ci = 1;
        s.lo = t[k - 1];
        s.hi = t[n - k];
    }
    free(t);
    *out = s;
    return 0;
}

/* Fills est, lo, hi of s from `count` sorted values (differences or Walsh
 * averages) and the statistic's null distribution d. */
static void invert(npr_shift *s, const double *sorted, size_t count,
                   const dist *d, double level)
{
    s->est = npr_percentile_sorted(sorted, count, 50.0);
    size_t k = interval_k(dist_cdf, d, count, level, &s->level);
    if (k > 0) {
        s->has_ci = 1;
        s->lo = sorted[k - 1];
        s->hi = sorted[count - k];
    }
}

int npr_shift_unpaired(const double *x, size_t m, const double *y, size_t n,
                       double level, npr_shift *out)
{
    assert(level > 0.0 && level < 1.0);
    npr_shift s;
    shift_empty(&s, m, n);
    if (m == 0 || n == 0) {
        *out = s;
        return 0;
    }
    size_t count = m * n;
    double *diff = malloc(count * sizeof *diff), u;
    dist d;
    if (!diff || mw_dist(m, n, &d) != 0) {
        free(diff);
        return -1;
    }
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < n; j++)
            diff[i * n + j] = y[j] - x[i];
    qsort(diff, count, sizeof *diff, cmp_double);
    invert(&s, diff, count, &d, level);
    free(diff);
    free(d.cdf);
    if (npr_mann_whitney_u(y, n, x, m, &u, &s.p) != 0)
        return -1;
    *out = s;
    return 0;
}

double npr_signed_rank_p(const double *d, size_t n)
{
    ranked *r = malloc((n ? n : 1) * sizeof *r);
    if (!r)
        return NAN;
    size_t nz = 0;
    for (size_t i = 0; i < n; i++)
        if (d[i] != 0.0)
            r[nz++] = (ranked){fabs(d[i]), d[i] > 0.0};
    if (nz == 0) {
        free(r);
        return 1.0;
    }
    double ties;
    double tplus = marked_rank_sum(r, nz, &ties);
    free(r);
    dist dd;
    if (sr_dist(nz, &dd) != 0)
        return NAN;
    double p;
    if (ties == 0.0 && dd.cdf) {
        size_t t = (size_t)tplus, lower = t < dd.max - t ? t : dd.max - t;
        p = fmin(1.0, 2.0 * dd.cdf[lower]);
    } else {
        double var = dd.sd * dd.sd - ties / 48.0;
        double z = fabs(tplus - dd.mean) - 0.5;
        p = var <= 0.0 || z <= 0.0 ? 1.0
                                   : fmin(1.0, erfc(z / sqrt(2.0 * var)));
    }
    free(dd.cdf);
    return p;
}

int npr_shift_paired(const double *d, size_t n, double level,
                     npr_shift *out)
{
    assert(level > 0.0 && level < 1.0);
    npr_shift s;
    shift_empty(&s, 0, n);
    if (n == 0) {
        *out = s;
        return 0;
    }
    size_t count = n * (n + 1) / 2, k = 0;
    double *w = malloc(count * sizeof *w);
    dist dd;
    if (!w || sr_dist(n, &dd) != 0) {
        free(w);
        return -1;
    }
    for (size_t a = 0; a < n; a++)
        for (size_t b = a; b < n; b++)
            w[k++] = 0.5 * (d[a] + d[b]);
    qsort(w, count, sizeof *w, cmp_double);
    invert(&s, w, count, &dd, level);
    free(w);
    free(dd.cdf);
    s.p = npr_signed_rank_p(d, n);
    if (isnan(s.p))
        return -1;
    *out = s;
    return 0;
}

void npr_log_values(const double *v, size_t n, double *out)
{
    for (size_t i = 0; i < n; i++)
        out[i] = log(v[i]);
}

double npr_dl_tau2(const double *y, const double *se, size_t k,
                   double centre)
{
    if (k < 2)
        return 0.0;
    double q = 0.0, s1 = 0.0, s2 = 0.0;
    for (size_t i = 0; i < k; i++) {
        double w = 1.0 / (se[i] * se[i]);
        q += w * (y[i] - centre) * (y[i] - centre);
        s1 += w;
        s2 += w * w;
    }
    double denom = s1 - s2 / s1;
    double t = denom > 0.0 ? (q - (double)(k - 1)) / denom : 0.0;
    return t > 0.0 ? t : 0.0;
}

size_t npr_reps_needed(double sd, double gap, double level, int paired)
{
    size_t least = paired ? npr_paired_min_n(level) : npr_unpaired_min_n(level);
    if (!(gap > 0.0) || !isfinite(sd))
        return 0;
    double z = z_of_level(level), are = 3.0 / acos(-1.0);
    double n = (paired ? 1.0 : 2.0) * (z * sd / gap) * (z * sd / gap) / are;
    if (n > 1e9)
        n = 1e9;
    size_t need = (size_t)ceil(n);
    return need > least ? need : least;
}

int npr_auto_done(const double *v, size_t n, double target, size_t min_n,
                  size_t max_n, int *capped)
{
    *capped = 0;
    if (n >= max_n) {
        *capped = 1;
        return 1;
    }
    if (n < min_n)
        return 0;
    npr_shift s;
    if (npr_median_ci(v, n, NPR_LEVEL, &s) != 0)
        return -1;
    return s.has_ci && s.est > 0.0 &&
           0.5 * (s.hi - s.lo) <= target * s.est;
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
