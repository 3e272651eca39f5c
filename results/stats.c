#include "stats.h"

#include <assert.h>
#include <math.h>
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
