/*
 * Frame-time statistics as ../shared/METRICS.md defines them: percentiles
 * by linear interpolation between order statistics, standard deviation
 * with n-1, Tukey outliers outside Q1 - 1.5 IQR .. Q3 + 1.5 IQR.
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

#endif
