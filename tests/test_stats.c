/*
 * Frame-time statistics against hand-computed answers (results/README.md, runs.csv):
 * percentiles by linear interpolation at rank p/100 * (n - 1), the median
 * of an even count, mean, standard deviation with n - 1, coefficient of
 * variation, min/max, Tukey outliers outside Q1 - 1.5 IQR .. Q3 + 1.5 IQR,
 * and the one-sample case; the Mann-Whitney U test against textbook cases
 * and hand-counted distributions; the rank intervals over repetitions
 * (median, paired and unpaired shift) against textbook tables, against
 * their own tests, and for coverage on data shaped like the machine's
 * (two llvmpipe speed modes, a slow drift); repeat=auto's stopping rule,
 * DerSimonian-Laird's tau^2 and the repetition count a gap needs.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "stats.h"

#include "near_test.h"

#define EPS 1e-12

static void percentile_of_one_to_five_interpolates_linearly(void **state)
{
    const double v[] = {1, 2, 3, 4, 5};
    assert_near(npr_percentile_sorted(v, 5, 0.0), 1.0, EPS);
    assert_near(npr_percentile_sorted(v, 5, 25.0), 2.0, EPS);
    assert_near(npr_percentile_sorted(v, 5, 50.0), 3.0, EPS);
    /* rank 0.95 * 4 = 3.8: 4 + 0.8 * (5 - 4) */
    assert_near(npr_percentile_sorted(v, 5, 95.0), 4.8, EPS);
    /* rank 0.99 * 4 = 3.96 */
    assert_near(npr_percentile_sorted(v, 5, 99.0), 4.96, EPS);
    assert_near(npr_percentile_sorted(v, 5, 100.0), 5.0, EPS);
}

static void percentile_between_unequal_neighbours_is_weighted(void **state)
{
    const double v[] = {10, 20, 40};
    /* rank 0.75 * 2 = 1.5: halfway between 20 and 40 */
    assert_near(npr_percentile_sorted(v, 3, 75.0), 30.0, EPS);
    /* rank 0.1 * 2 = 0.2: 10 + 0.2 * 10 */
    assert_near(npr_percentile_sorted(v, 3, 10.0), 12.0, EPS);
}

static void median_of_even_count_is_mean_of_middle_two(void **state)
{
    double v[] = {4, 1, 3, 2};
    assert_near(npr_median(v, 4), 2.5, EPS);
    /* v is reordered (sorted) by the call */
    assert_near(v[0], 1.0, EPS);
    assert_near(v[3], 4.0, EPS);
}

static void median_of_odd_count_is_middle_value(void **state)
{
    double v[] = {9, 1, 5};
    assert_near(npr_median(v, 3), 5.0, EPS);
}

static void median_of_copy_leaves_its_input_in_order(void **state)
{
    const double v[] = {4, 1, 3, 2};
    double m = -1.0;
    assert_int_equal(npr_median_of_copy(v, 4, &m), 0);
    assert_near(m, 2.5, EPS);
    assert_near(v[0], 4.0, EPS);
    assert_near(v[3], 2.0, EPS);
}

/* The textbook data below: mean 5, squared deviations 9+1+1+1+0+0+4+16. */
static void sum_sq_dev_of_textbook_data_is_32(void **state)
{
    const double v[] = {2, 4, 4, 4, 5, 5, 7, 9};
    assert_near(npr_sum_sq_dev(v, 8), 32.0, EPS);
}

/* 2 4 4 4 5 5 7 9: mean 5, squared deviations 9+1+1+1+0+0+4+16 = 32, so
 * sd (n - 1) = sqrt(32 / 7). Q1 at rank 1.75 = 4, Q3 at rank 5.25 = 5.5,
 * IQR 1.5, fences 1.75 .. 7.75: 9 is the one outlier. */
static void ft_stats_of_textbook_data_match_hand_computation(void **state)
{
    const double ms[] = {5, 9, 2, 4, 7, 4, 5, 4}; /* unsorted on purpose */
    double copy[8];
    memcpy(copy, ms, sizeof ms);
    npr_ft_stats s;
    assert_int_equal(npr_ft_stats_compute(ms, 8, &s), 0);
    assert_int_equal(s.n, 8);
    assert_near(s.mean, 5.0, EPS);
    assert_near(s.median, 4.5, EPS);
    assert_near(s.sd, sqrt(32.0 / 7.0), EPS);
    assert_near(s.sd, 2.1380899352993950, 1e-12);
    assert_near(s.cv, sqrt(32.0 / 7.0) / 5.0, EPS);
    assert_near(s.min, 2.0, EPS);
    assert_near(s.max, 9.0, EPS);
    /* p95 at rank 6.65: 7 + 0.65 * 2; p99 at rank 6.93: 7 + 0.93 * 2 */
    assert_near(s.p95, 8.3, 1e-9);
    assert_near(s.p99, 8.86, 1e-9);
    assert_int_equal(s.outliers, 1);
    /* the input is not modified */
    assert_memory_equal(ms, copy, sizeof ms);
}

/* 1, 10..19, 40 (n = 12): Q1 at rank 2.75 = 11.75, Q3 at rank 8.25 =
 * 17.25, IQR 5.5, fences 3.5 .. 25.5: the planted 1 and 40 are outliers,
 * nothing else is. */
static void ft_stats_count_planted_outliers_on_both_sides(void **state)
{
    const double ms[] = {14, 40, 10, 11, 19, 12, 1, 13, 15, 16, 17, 18};
    npr_ft_stats s;
    assert_int_equal(npr_ft_stats_compute(ms, 12, &s), 0);
    assert_int_equal(s.outliers, 2);
    assert_near(s.min, 1.0, EPS);
    assert_near(s.max, 40.0, EPS);
    assert_near(s.mean, 186.0 / 12.0, EPS);
    /* rank 5.5: halfway between 14 and 15 */
    assert_near(s.median, 14.5, EPS);
}

static void ft_stats_of_constant_data_have_no_spread_or_outliers(void **state)
{
    const double ms[] = {16.5, 16.5, 16.5, 16.5};
    npr_ft_stats s;
    assert_int_equal(npr_ft_stats_compute(ms, 4, &s), 0);
    assert_near(s.sd, 0.0, 0.0);
    assert_near(s.cv, 0.0, 0.0);
    assert_int_equal(s.outliers, 0);
}

static void ft_stats_of_one_sample_have_zero_sd_and_equal_percentiles(
    void **state)
{
    const double ms[] = {16.25};
    npr_ft_stats s;
    assert_int_equal(npr_ft_stats_compute(ms, 1, &s), 0);
    assert_int_equal(s.n, 1);
    assert_near(s.mean, 16.25, 0.0);
    assert_near(s.median, 16.25, 0.0);
    assert_near(s.p95, 16.25, 0.0);
    assert_near(s.p99, 16.25, 0.0);
    assert_near(s.min, 16.25, 0.0);
    assert_near(s.max, 16.25, 0.0);
    assert_near(s.sd, 0.0, 0.0);
    assert_near(s.cv, 0.0, 0.0);
    assert_int_equal(s.outliers, 0);
}

/* ---- Mann-Whitney U ------------------------------------------------- */

/* The tortoise and the hare (Wikipedia's "Mann-Whitney U test", after
 * Aesop): finishing order T H H H H H T T T T T H, so the tortoises
 * finish at places 1, 7, 8, 9, 10, 11 and the hares at 2..6, 12. U of the
 * tortoises' places, counting pairs where a tortoise finished behind a
 * hare: 0 + 5 + 5 + 5 + 5 + 5 = 25; U of the hares 1 + 1 + 1 + 1 + 1 + 6 =
 * 11 = 36 - 25. No ties and 6 against 6, so p is exact: 143 of the C(12,
 * 6) = 924 arrangements have U <= 11, p = 2 * 143 / 924. */
static void mann_whitney_tortoise_and_hare_is_25_and_exact_p(void **state)
{
    const double tortoise[] = {1, 7, 8, 9, 10, 11};
    const double hare[] = {2, 3, 4, 5, 6, 12};
    double u, p;
    assert_int_equal(npr_mann_whitney_u(tortoise, 6, hare, 6, &u, &p), 0);
    assert_near(u, 25.0, 0.0);
    assert_near(p, 2.0 * 143.0 / 924.0, 1e-12);
    assert_int_equal(npr_mann_whitney_u(hare, 6, tortoise, 6, &u, &p), 0);
    assert_near(u, 11.0, 0.0);
    assert_near(p, 2.0 * 143.0 / 924.0, 1e-12);
}

/* {1, 3, 5} against {2, 4, 6}: pairs with a > b are 3 > 2, 5 > 2, 5 > 4,
 * U = 3. For 3 against 3 the number of arrangements with U = 0..9 is 1,
 * 1, 2, 3, 3, 3, 3, 2, 1, 1 (of 20), so P(U <= 3) = 7 / 20, p = 0.7.
 * Completely separated 4 against 5: U = 0, one arrangement of C(9, 4) =
 * 126 on each side, p = 2 / 126. */
static void mann_whitney_small_samples_use_the_exact_distribution(
    void **state)
{
    const double a[] = {1, 3, 5}, b[] = {2, 4, 6};
    double u, p;
    assert_int_equal(npr_mann_whitney_u(a, 3, b, 3, &u, &p), 0);
    assert_near(u, 3.0, 0.0);
    assert_near(p, 0.7, 1e-12);
    const double lo[] = {1.1, 2.2, 3.3, 4.4}, hi[] = {5.5, 6.6, 7.7, 8.8, 9.9};
    assert_int_equal(npr_mann_whitney_u(lo, 4, hi, 5, &u, &p), 0);
    assert_near(u, 0.0, 0.0);
    assert_near(p, 2.0 / 126.0, 1e-12);
    /* identical single values: a tie, so the normal path, and p = 1 */
    const double x[] = {3.0};
    assert_int_equal(npr_mann_whitney_u(x, 1, x, 1, &u, &p), 0);
    assert_near(u, 0.5, 0.0);
    assert_near(p, 1.0, 0.0);
}

/* a = {1, 2, 2, 3}, b = {2, 3, 4, 5}. Pooled and sorted: 1a 2a 2a 2b 3a 3b
 * 4b 5b; the three 2s share rank (2+3+4)/3 = 3, the two 3s (5+6)/2 = 5.5.
 * R_a = 1 + 3 + 3 + 5.5 = 12.5, U_a = 12.5 - 4*5/2 = 2.5 (by pairs: 2, 2
 * tie one b each: 0.5 + 0.5; 3 beats 2 and ties 3: 1.5). Ties: t = 3 and
 * t = 2, sum(t^3 - t) = 24 + 6 = 30. Variance 16/12 * (9 - 30/56) =
 * 11.285714..., z = (|2.5 - 8| - 0.5) / sqrt(11.2857) = 1.48838, p =
 * erfc(z / sqrt 2) = 0.136658. */
static void mann_whitney_with_ties_uses_corrected_normal_approximation(
    void **state)
{
    const double a[] = {1, 2, 2, 3}, b[] = {2, 3, 4, 5};
    double u, p;
    assert_int_equal(npr_mann_whitney_u(a, 4, b, 4, &u, &p), 0);
    assert_near(u, 2.5, 0.0);
    assert_near(p, erfc(5.0 / sqrt(2.0 * 16.0 / 12.0 * (9.0 - 30.0 / 56.0))),
                1e-12);
    assert_near(p, 0.13665824773814744, 1e-12);
}

/* 0..29 against 10.5..39.5 (30 against 30: C(60, 30) is past 2^53, so the
 * normal approximation): a_i > b_j when i - j >= 11, sum_{d=11}^{29} (30 -
 * d) = 190 pairs. Mean 450, variance 900/12 * 61 = 4575, z = (260 - 0.5)
 * / sqrt(4575), p = erfc(z / sqrt 2) = 1.2477e-4. */
static void mann_whitney_large_samples_use_the_normal_approximation(
    void **state)
{
    double a[30], b[30], u, p;
    for (int i = 0; i < 30; i++) {
        a[i] = i;
        b[i] = i + 10.5;
    }
    assert_int_equal(npr_mann_whitney_u(a, 30, b, 30, &u, &p), 0);
    assert_near(u, 190.0, 0.0);
    assert_near(p, 0.0001247705378909993, 1e-15);
    /* all values tied: nothing to tell apart */
    const double same[] = {2, 2, 2, 2, 2};
    assert_int_equal(npr_mann_whitney_u(same, 2, same, 5, &u, &p), 0);
    assert_near(u, 5.0, 0.0);
    assert_near(p, 1.0, 0.0);
}

/* cost = 0.002 * faces^0.5 at 10^3..10^6 faces: slope 0.5 and c 0.002
 * back; a point with y = 0 is skipped, not a log of zero. */
static void power_fit_recovers_a_square_root_law(void **state)
{
    (void)state;
    double x[] = {1e3, 1e4, 1e5, 1e6, 5e5}, y[5];
    for (int i = 0; i < 4; i++)
        y[i] = 0.002 * sqrt(x[i]);
    y[4] = 0.0;
    double slope = 0, c = 0, r2 = 0;
    assert_int_equal(npr_fit_power(x, y, 5, &slope, &c, &r2), 4);
    assert_float_equal(slope, 0.5, 1e-12);
    assert_float_equal(c, 0.002, 1e-12);
    assert_float_equal(r2, 1.0, 1e-12);
}

/* Scattered points: the slope is the least-squares one on the logs,
 * computed here by hand for x = 1, 10, 100 and y = 1, 100, 1000 (log10:
 * 0,1,2 against 0,2,3: slope 1.5, r2 = 1.5 * 3 / 4.667 = 0.9643). One
 * point, or points at one x, give no fit. */
static void power_fit_of_scattered_points_is_least_squares(void **state)
{
    (void)state;
    double x[] = {1, 10, 100}, y[] = {1, 100, 1000};
    double slope = 0, c = 0, r2 = 0;
    assert_int_equal(npr_fit_power(x, y, 3, &slope, &c, &r2), 3);
    assert_float_equal(slope, 1.5, 1e-12);
    assert_float_equal(r2, 4.5 / (14.0 / 3.0), 1e-12);
    assert_float_equal(c, pow(10.0, 5.0 / 3.0 - 1.5), 1e-9);
    double same_x[] = {4, 4};
    slope = -7;
    assert_int_equal(npr_fit_power(same_x, y, 2, &slope, &c, &r2), -2);
    assert_int_equal(npr_fit_power(x, y, 1, &slope, &c, &r2), -1);
    assert_float_equal(slope, -7, 0);
}

/* ---- rank intervals over repetitions: textbook values --------------- */

/* Sorted data of ten repetitions: 14.2 15.1 15.6 16.0 16.2 16.4 16.8 17.1
 * 17.9 18.7. P(B <= j) for B ~ Binomial(10, 1/2) is 1/1024, 11/1024,
 * 56/1024 for j = 0, 1, 2: 2 * 11/1024 = 0.0215 <= 0.05 but 2 * 56/1024 =
 * 0.109 is not, so k = 2 and the interval is [x(2), x(9)] = [15.1, 17.9]
 * with coverage 1 - 2 * 11/1024 = 0.978515625. The median is (16.2 +
 * 16.4) / 2. */
static void median_ci_of_10_values_is_x2_to_x9_at_1_minus_22_over_1024(
    void **state)
{
    (void)state;
    const double v[] = {16.4, 15.1, 17.9, 16.0, 15.6,
                        18.7, 16.8, 14.2, 17.1, 16.2};
    double copy[10];
    memcpy(copy, v, sizeof v);
    npr_shift s;
    assert_int_equal(npr_median_ci(v, 10, 0.95, &s), 0);
    assert_int_equal(s.n, 10);
    assert_int_equal(s.has_ci, 1);
    assert_near(s.est, 16.3, 1e-12);
    assert_near(s.lo, 15.1, 0.0);
    assert_near(s.hi, 17.9, 0.0);
    assert_near(s.level, 1.0 - 2.0 * 11.0 / 1024.0, 1e-12);
    assert_true(isnan(s.p));
    assert_memory_equal(v, copy, sizeof v);
}

/* Ten differences d (no two |d| equal): 0.8 -0.3 1.7 2.9 0.1 4.2 1.1 -1.4
 * 3.6 2.2. The number of subsets of ranks {1..10} with sum <= t is 1, 2,
 * 3, 5, 7, 10, 14, 19, 25, 33 for t = 0..9 (of 2^10 = 1024; counted by a
 * short Python enumeration): 2 * 25/1024 = 0.0488 <= 0.05 but 2 * 33/1024
 * = 0.0645 is not, so the critical value is 8 (the textbook table's for
 * n = 10) and k = 9: the interval is [W(9), W(47)] of the 55 Walsh
 * averages, coverage 1 - 2 * 25/1024. By enumeration of the averages
 * (d_a + d_b) / 2, a <= b: W(9) = 0.15, W(28) = 1.5 (the estimate),
 * W(47) = 2.9. |d| ranks: the negative ones are -0.3 (rank 2) and -1.4
 * (rank 5), so T- = 7, T+ = 48, and p = 2 P(T <= 7) = 2 * 19/1024. */
static void wilcoxon_n10_at_95_uses_critical_value_8_so_k_is_9(void **state)
{
    (void)state;
    const double d[] = {0.8, -0.3, 1.7, 2.9, 0.1, 4.2, 1.1, -1.4, 3.6, 2.2};
    npr_shift s;
    assert_int_equal(npr_shift_paired(d, 10, 0.95, &s), 0);
    assert_int_equal(s.n, 10);
    assert_int_equal(s.has_ci, 1);
    assert_near(s.est, 1.5, 1e-12);
    assert_near(s.lo, 0.15, 1e-12);
    assert_near(s.hi, 2.9, 1e-12);
    assert_near(s.level, 1.0 - 2.0 * 25.0 / 1024.0, 1e-12);
    assert_near(s.p, 2.0 * 19.0 / 1024.0, 1e-12);
    assert_near(npr_signed_rank_p(d, 10), 2.0 * 19.0 / 1024.0, 1e-12);
}

/* x: 10.3 11.9 9.4 12.6 10.8 11.2 9.9 13.1 10.1 12.2; y: 12.05 13.45
 * 11.35 14.15 12.75 13.85 11.75 15.25 12.45 13.15 (no value shared). Of
 * the C(20, 10) = 184756 arrangements, 3996 have U <= 23 and 4843 have
 * U <= 24 (a recursion f(m, n, u) = f(m-1, n, u-n) + f(m, n-1, u) in
 * Python): 2 * 3996/184756 = 0.0433 <= 0.05, 2 * 4843/184756 = 0.0524 is
 * not, so k = 24 and the interval is [D(24), D(77)] of the 100 differences
 * y_j - x_i: 0.55 and 3.05 by enumeration, the estimate (D(50) + D(51)) /
 * 2 = 1.95. 86 of the pairs have y > x, U = 14 on the other side, p = 2 *
 * 480/184756 (480 arrangements with U <= 14). */
static void mann_whitney_10_vs_10_at_95_gives_k_24(void **state)
{
    (void)state;
    const double x[] = {10.3, 11.9, 9.4, 12.6, 10.8, 11.2, 9.9, 13.1, 10.1,
                        12.2};
    const double y[] = {12.05, 13.45, 11.35, 14.15, 12.75, 13.85, 11.75,
                        15.25, 12.45, 13.15};
    npr_shift s;
    assert_int_equal(npr_shift_unpaired(x, 10, y, 10, 0.95, &s), 0);
    assert_int_equal(s.m, 10);
    assert_int_equal(s.n, 10);
    assert_int_equal(s.has_ci, 1);
    assert_near(s.est, 1.95, 1e-12);
    assert_near(s.lo, 0.55, 1e-12);
    assert_near(s.hi, 3.05, 1e-12);
    assert_near(s.level, 1.0 - 2.0 * 3996.0 / 184756.0, 1e-12);
    assert_near(s.p, 2.0 * 480.0 / 184756.0, 1e-12);
    /* swapping the sides flips the shift */
    assert_int_equal(npr_shift_unpaired(y, 10, x, 10, 0.95, &s), 0);
    assert_near(s.est, -1.95, 1e-12);
    assert_near(s.lo, -3.05, 1e-12);
    assert_near(s.hi, -0.55, 1e-12);
}

/* The smallest interval at 0.95: a median's needs 2 * 2^-n <= 0.05, n = 6
 * (2/32 = 0.0625 at 5, 2/64 = 0.03125 at 6); a paired one the same, as
 * P(T+ = 0) = 2^-n; an unpaired one 2 / C(2n, n) <= 0.05: 2/20 = 0.1 at
 * 3, 2/70 = 0.0286 at 4. Just below each size there is no interval. */
static void minimum_sizes_at_95_are_6_6_and_4(void **state)
{
    (void)state;
    assert_int_equal(npr_median_min_n(0.95), 6);
    assert_int_equal(npr_paired_min_n(0.95), 6);
    assert_int_equal(npr_unpaired_min_n(0.95), 4);
    const double v[] = {3.0, 1.0, 4.0, 1.5, 5.0, 9.0};
    npr_shift s;
    assert_int_equal(npr_median_ci(v, 5, 0.95, &s), 0);
    assert_int_equal(s.has_ci, 0);
    assert_true(isnan(s.lo) && isnan(s.hi) && isnan(s.level));
    assert_near(s.est, 3.0, 0.0);
    assert_int_equal(npr_median_ci(v, 6, 0.95, &s), 0);
    assert_int_equal(s.has_ci, 1);
    assert_near(s.lo, 1.0, 0.0); /* k = 1: the extremes */
    assert_near(s.hi, 9.0, 0.0);
    assert_near(s.level, 1.0 - 2.0 / 64.0, 1e-12);
    assert_int_equal(npr_shift_paired(v, 5, 0.95, &s), 0);
    assert_int_equal(s.has_ci, 0);
    assert_int_equal(npr_shift_paired(v, 6, 0.95, &s), 0);
    assert_int_equal(s.has_ci, 1);
    /* k = 1: the smallest and largest Walsh averages, min and max of d */
    assert_near(s.lo, 1.0, 0.0);
    assert_near(s.hi, 9.0, 0.0);
    const double x4[] = {1, 2, 3, 4}, y4[] = {5, 6, 7, 8};
    assert_int_equal(npr_shift_unpaired(x4, 4, y4, 4, 0.95, &s), 0);
    assert_int_equal(s.has_ci, 1);
    assert_near(s.lo, 1.0, 0.0); /* k = 1: 5 - 4 and 8 - 1 */
    assert_near(s.hi, 7.0, 0.0);
    assert_near(s.p, 2.0 / 70.0, 1e-12);
}

/* 3 against 3: 2 / C(6, 3) = 0.1 is the smallest two-sided p any
 * arrangement reaches (U = 0 or 9), so there is no 95% interval. Every one
 * of the 20 ways to split the ranks 1..6 into x and y is tried: none has
 * an interval or a p below 0.1, and the separated ones reach 0.1. */
static void three_against_three_has_no_interval_and_p_at_least_0_1(
    void **state)
{
    (void)state;
    int at_floor = 0;
    for (unsigned mask = 0; mask < 64; mask++) {
        double x[6], y[6];
        int nx = 0, ny = 0;
        for (int r = 0; r < 6; r++) {
            if (mask >> r & 1)
                x[nx++] = r + 1;
            else
                y[ny++] = r + 1;
        }
        if (nx != 3)
            continue;
        npr_shift s;
        assert_int_equal(npr_shift_unpaired(x, 3, y, 3, 0.95, &s), 0);
        assert_int_equal(s.has_ci, 0);
        assert_true(isnan(s.lo) && isnan(s.hi));
        assert_true(s.p >= 0.1 - 1e-12);
        at_floor += fabs(s.p - 0.1) < 1e-12;
    }
    assert_int_equal(at_floor, 2);
    /* {1, 2, 3} against {4, 5, 6}: differences 1..5, median 3 */
    const double x[] = {1, 2, 3}, y[] = {4, 5, 6};
    npr_shift s;
    assert_int_equal(npr_shift_unpaired(x, 3, y, 3, 0.95, &s), 0);
    assert_near(s.est, 3.0, 0.0);
    assert_near(s.p, 0.1, 1e-12);
}

/* ---- a generator for constructed data ------------------------------- */

/* splitmix64 (Steele, Lea & Flood, OOPSLA 2014): the data do not depend
 * on the C library's rand(). */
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

/* Uniform in (0, 1): never 0, so Box-Muller's log is finite. */
static double rng_uniform(rng *r)
{
    return ((double)(rng_next(r) >> 11) + 0.5) / 9007199254740992.0;
}

/* Standard normal by Box-Muller (one of the pair; the other is dropped to
 * keep the generator stateless beyond s). */
static double rng_normal(rng *r)
{
    double u1 = rng_uniform(r), u2 = rng_uniform(r);
    return sqrt(-2.0 * log(u1)) * cos(2.0 * acos(-1.0) * u2);
}

/* ---- interval and test agree ---------------------------------------- */

/* Both come from one rank statistic, so on tie-free data "the interval
 * excludes 0" and "p < 0.05" must be the same event, exact distribution
 * or normal approximation (n = 60 pairs, 30 against 30). Shifts are drawn
 * so that both outcomes occur often. */
static void paired_interval_excludes_0_exactly_when_p_below_0_05(
    void **state)
{
    (void)state;
    static const size_t sizes[] = {6, 7, 8, 10, 12, 15, 20, 60};
    rng r = {12345};
    int excluded = 0, kept = 0;
    for (int trial = 0; trial < 2400; trial++) {
        size_t n = sizes[trial % 8];
        double d[60], shift = 1.2 * rng_normal(&r) / sqrt((double)n);
        for (size_t i = 0; i < n; i++)
            d[i] = shift + rng_normal(&r);
        npr_shift s;
        assert_int_equal(npr_shift_paired(d, n, 0.95, &s), 0);
        assert_int_equal(s.has_ci, 1);
        int excludes = s.lo > 0.0 || s.hi < 0.0;
        if (excludes != (s.p < 0.05))
            fail_msg("n %zu: interval [%g, %g], p %.17g", n, s.lo, s.hi,
                     s.p);
        excluded += excludes;
        kept += !excludes;
    }
    assert_true(excluded > 300 && kept > 300);
}

static void unpaired_interval_excludes_0_exactly_when_p_below_0_05(
    void **state)
{
    (void)state;
    static const size_t sizes[][2] = {{4, 4},   {4, 7},   {5, 5},
                                      {6, 9},   {10, 10}, {12, 8},
                                      {15, 15}, {30, 30}};
    rng r = {777};
    int excluded = 0, kept = 0;
    for (int trial = 0; trial < 2400; trial++) {
        size_t m = sizes[trial % 8][0], n = sizes[trial % 8][1];
        double x[30], y[30];
        double shift = 1.5 * rng_normal(&r) / sqrt((double)(m < n ? m : n));
        for (size_t i = 0; i < m; i++)
            x[i] = rng_normal(&r);
        for (size_t j = 0; j < n; j++)
            y[j] = shift + rng_normal(&r);
        npr_shift s;
        assert_int_equal(npr_shift_unpaired(x, m, y, n, 0.95, &s), 0);
        assert_int_equal(s.has_ci, 1);
        int excludes = s.lo > 0.0 || s.hi < 0.0;
        if (excludes != (s.p < 0.05))
            fail_msg("%zu vs %zu: interval [%g, %g], p %.17g", m, n, s.lo,
                     s.hi, s.p);
        excluded += excludes;
        kept += !excludes;
    }
    assert_true(excluded > 300 && kept > 300);
}

/* ---- coverage on data shaped like the machine's -------------------------
 *
 * Each repetition's log median frame time = the cell's true level + a
 * llvmpipe thread mode (fast, +0, with probability 0.4, or slow, +0.3,
 * with 0.6; drawn afresh for every repetition of every cell, since each
 * is its own process) + noise (sd 0.02) + a slow drift across the run,
 * AR(1) with phi 0.9 and innovation sd 0.05, shared by the cells of one
 * interleave round. Paired: the two cells' deviations in a round are
 * i.i.d. apart from the shared drift, so they are exchangeable and their
 * difference symmetric about the true shift: the signed-rank interval's
 * assumption holds, and its coverage must be its achieved level (0.951 at
 * n = 10). Unpaired: without drift both samples are i.i.d. from one shape
 * shifted, the Mann-Whitney assumption (0.957 at 10 against 10). */

enum { COVER_N = 10, COVER_TRIALS = 4000 };

#define COVER_SHIFT 0.0953101798043249 /* log 1.1: y is 10% slower */

static double machine_mode(rng *r)
{
    return rng_uniform(r) < 0.4 ? 0.0 : 0.3;
}

static double machine_rep(rng *r, double level, double drift)
{
    return level + machine_mode(r) + 0.02 * rng_normal(r) + drift;
}

static int cmp_width(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void paired_interval_covers_true_shift_93_to_97_percent_under_drift(
    void **state)
{
    (void)state;
    static double paired_w[COVER_TRIALS], unpaired_w[COVER_TRIALS];
    rng r = {20240601};
    int covered = 0;
    double level = 0.0;
    for (int t = 0; t < COVER_TRIALS; t++) {
        /* the drift starts from its stationary distribution, sd 0.05 /
         * sqrt(1 - 0.81) */
        double drift = 0.05 / sqrt(1.0 - 0.81) * rng_normal(&r);
        double x[COVER_N], y[COVER_N], d[COVER_N];
        for (int i = 0; i < COVER_N; i++) {
            drift = 0.9 * drift + 0.05 * rng_normal(&r);
            x[i] = machine_rep(&r, 1.6, drift);
            y[i] = machine_rep(&r, 1.6 + COVER_SHIFT, drift);
            d[i] = y[i] - x[i];
        }
        npr_shift p, u;
        assert_int_equal(npr_shift_paired(d, COVER_N, 0.95, &p), 0);
        assert_int_equal(p.has_ci, 1);
        covered += p.lo <= COVER_SHIFT && COVER_SHIFT <= p.hi;
        level = p.level;
        paired_w[t] = p.hi - p.lo;
        /* the same rounds taken as two unrelated samples: the drift now
         * widens the spread of each */
        assert_int_equal(npr_shift_unpaired(x, COVER_N, y, COVER_N, 0.95, &u),
                         0);
        unpaired_w[t] = u.hi - u.lo;
    }
    qsort(paired_w, COVER_TRIALS, sizeof *paired_w, cmp_width);
    qsort(unpaired_w, COVER_TRIALS, sizeof *unpaired_w, cmp_width);
    double cover = (double)covered / COVER_TRIALS;
    double pw = paired_w[COVER_TRIALS / 2], uw = unpaired_w[COVER_TRIALS / 2];
    print_message("paired, n = %d, drift: coverage %.4f (achieved level "
                  "%.4f) over %d trials; median width %.4f paired, %.4f "
                  "unpaired on the same rounds\n",
                  COVER_N, cover, level, COVER_TRIALS, pw, uw);
    assert_true(cover >= 0.93 && cover <= 0.97);
    assert_true(pw < uw);
}

static void unpaired_interval_covers_true_shift_93_to_97_percent(
    void **state)
{
    (void)state;
    rng r = {8675309};
    int covered = 0;
    double level = 0.0;
    for (int t = 0; t < COVER_TRIALS; t++) {
        double x[COVER_N], y[COVER_N];
        for (int i = 0; i < COVER_N; i++) {
            x[i] = machine_rep(&r, 1.6, 0.0);
            y[i] = machine_rep(&r, 1.6 + COVER_SHIFT, 0.0);
        }
        npr_shift u;
        assert_int_equal(npr_shift_unpaired(x, COVER_N, y, COVER_N, 0.95, &u),
                         0);
        assert_int_equal(u.has_ci, 1);
        covered += u.lo <= COVER_SHIFT && COVER_SHIFT <= u.hi;
        level = u.level;
    }
    double cover = (double)covered / COVER_TRIALS;
    print_message("unpaired, %d against %d, no drift: coverage %.4f "
                  "(achieved level %.4f) over %d trials\n",
                  COVER_N, COVER_N, cover, level, COVER_TRIALS);
    assert_true(cover >= 0.93 && cover <= 0.97);
}

/* ---- repeat=auto ---------------------------------------------------- */

/* Two low and two high outliers, then values within 2% of 100. Up to n =
 * 8 the interval is [x(1), x(n)] (k = 1), from n = 9 to 11 it is [x(2),
 * x(n-1)] (2 * P(B <= 1) = 20/512 <= 0.05 at 9; 2 * P(B <= 2) = 134/2048
 * > 0.05 at 11), and either end is then still an outlier. At n = 12, 2 *
 * P(B <= 2) = 2 * 79/4096 = 0.0386: k = 3, the sorted values are 60 70 98
 * 99 99.5 100 100.5 101 101.5 102 130 140, the interval [98, 102], its
 * half-width 2 <= 0.03 * 100.25: stop at 12, and not capped. */
static const double auto_settling[] = {100, 70, 130, 60, 140, 101, 99,
                                       102, 98, 100.5, 99.5, 101.5, 98.5};

static void auto_stops_when_half_width_falls_below_3_percent_at_n_12(
    void **state)
{
    (void)state;
    int capped = -1;
    for (size_t n = 1; n < 12; n++) {
        assert_int_equal(npr_auto_done(auto_settling, n, 0.03, 6, 30,
                                       &capped), 0);
        assert_int_equal(capped, 0);
    }
    assert_int_equal(npr_auto_done(auto_settling, 12, 0.03, 6, 30, &capped),
                     1);
    assert_int_equal(capped, 0);
    /* a 1% target is not met by a half-width of 2% */
    assert_int_equal(npr_auto_done(auto_settling, 12, 0.01, 6, 30, &capped),
                     0);
}

/* With min_n = 13 the settled interval at 12 does not stop the run; at 13
 * (k = 3 still: 2 * P(B <= 3) = 2 * 378/8192 > 0.05) it is [98, 102]
 * around a median of 100, and the run stops. */
static void auto_never_stops_before_min_n(void **state)
{
    (void)state;
    int capped = -1;
    for (size_t n = 1; n <= 12; n++)
        assert_int_equal(npr_auto_done(auto_settling, n, 0.03, 13, 30,
                                       &capped), 0);
    assert_int_equal(npr_auto_done(auto_settling, 13, 0.03, 13, 30, &capped),
                     1);
    assert_int_equal(capped, 0);
}

/* 50, 150, 50, 150, ...: the interval spans both values at every n, so
 * only max_n = 20 stops the run, and says it was capped. */
static void auto_caps_at_max_n_for_a_sequence_that_never_settles(
    void **state)
{
    (void)state;
    double v[20];
    for (int i = 0; i < 20; i++)
        v[i] = i % 2 ? 150.0 : 50.0;
    int capped = -1;
    for (size_t n = 1; n < 20; n++) {
        assert_int_equal(npr_auto_done(v, n, 0.03, 6, 20, &capped), 0);
        assert_int_equal(capped, 0);
    }
    assert_int_equal(npr_auto_done(v, 20, 0.03, 6, 20, &capped), 1);
    assert_int_equal(capped, 1);
}

/* ---- DerSimonian-Laird ---------------------------------------------- */

/* 1.00, 1.05, 0.95 with standard errors 0.1 around 1: Q = 100 * (0 +
 * 0.0025 + 0.0025) = 0.5 < k - 1 = 2, so tau^2 = 0. One estimate: 0. */
static void dl_tau2_is_0_for_estimates_that_agree_within_their_errors(
    void **state)
{
    (void)state;
    const double y[] = {1.00, 1.05, 0.95}, se[] = {0.1, 0.1, 0.1};
    assert_near(npr_dl_tau2(y, se, 3, 1.0), 0.0, 0.0);
    assert_near(npr_dl_tau2(y, se, 1, 7.0), 0.0, 0.0);
}

/* y = 0, 1, 2, 3 with se = 0.5, 0.5, 1, 1: w = 4, 4, 1, 1, S1 = 10, S2 =
 * 34, the weighted mean 9/10 = 0.9 as centre. Q = 4 * 0.81 + 4 * 0.01 +
 * 1.21 + 4.41 = 8.9, S1 - S2/S1 = 6.6, tau^2 = (8.9 - 3) / 6.6 = 59/66. */
static void dl_tau2_of_four_scattered_estimates_is_59_over_66(void **state)
{
    (void)state;
    const double y[] = {0, 1, 2, 3}, se[] = {0.5, 0.5, 1, 1};
    assert_near(npr_dl_tau2(y, se, 4, 0.9), 59.0 / 66.0, 1e-12);
}

/* ---- repetitions a gap needs ---------------------------------------- */

/* n = (paired ? 1 : 2) (z sd / gap)^2 / (3 / pi), z = 1.959964 at 0.95.
 * sd 1, gap 0.5: (3.919928)^2 = 15.3658, / 0.954930 = 16.091, so 17
 * pairs, and 32.18, so 33 a side, unpaired. */
static void reps_needed_grows_as_sd_over_gap_squared(void **state)
{
    (void)state;
    assert_int_equal(npr_reps_needed(1.0, 0.5, 0.95, 1), 17);
    assert_int_equal(npr_reps_needed(1.0, 0.5, 0.95, 0), 33);
    /* only the ratio counts */
    assert_int_equal(npr_reps_needed(0.2, 0.1, 0.95, 1), 17);
    /* doubling sd / gap quadruples the count, up to the rounding up */
    for (double ratio = 3.0; ratio <= 48.0; ratio *= 2.0) {
        double a = (double)npr_reps_needed(ratio, 1.0, 0.95, 1);
        double b = (double)npr_reps_needed(2.0 * ratio, 1.0, 0.95, 1);
        assert_true(fabs(b - 4.0 * a) <= 4.0);
    }
}

static void reps_needed_is_at_least_the_minimum_and_0_without_a_gap(
    void **state)
{
    (void)state;
    assert_int_equal(npr_reps_needed(0.001, 1.0, 0.95, 1), 6);
    assert_int_equal(npr_reps_needed(0.001, 1.0, 0.95, 0), 4);
    assert_int_equal(npr_reps_needed(0.0, 1.0, 0.95, 0), 4);
    assert_int_equal(npr_reps_needed(1.0, 0.0, 0.95, 1), 0);
    assert_int_equal(npr_reps_needed(1.0, -0.1, 0.95, 0), 0);
    assert_int_equal(npr_reps_needed(INFINITY, 1.0, 0.95, 0), 0);
    assert_int_equal(npr_reps_needed(NAN, 1.0, 0.95, 1), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(percentile_of_one_to_five_interpolates_linearly),
        cmocka_unit_test(percentile_between_unequal_neighbours_is_weighted),
        cmocka_unit_test(median_of_even_count_is_mean_of_middle_two),
        cmocka_unit_test(median_of_odd_count_is_middle_value),
        cmocka_unit_test(median_of_copy_leaves_its_input_in_order),
        cmocka_unit_test(sum_sq_dev_of_textbook_data_is_32),
        cmocka_unit_test(ft_stats_of_textbook_data_match_hand_computation),
        cmocka_unit_test(ft_stats_count_planted_outliers_on_both_sides),
        cmocka_unit_test(
            ft_stats_of_constant_data_have_no_spread_or_outliers),
        cmocka_unit_test(
            ft_stats_of_one_sample_have_zero_sd_and_equal_percentiles),
        cmocka_unit_test(power_fit_recovers_a_square_root_law),
        cmocka_unit_test(power_fit_of_scattered_points_is_least_squares),
        cmocka_unit_test(mann_whitney_tortoise_and_hare_is_25_and_exact_p),
        cmocka_unit_test(
            mann_whitney_small_samples_use_the_exact_distribution),
        cmocka_unit_test(
            mann_whitney_with_ties_uses_corrected_normal_approximation),
        cmocka_unit_test(
            mann_whitney_large_samples_use_the_normal_approximation),
        cmocka_unit_test(
            median_ci_of_10_values_is_x2_to_x9_at_1_minus_22_over_1024),
        cmocka_unit_test(wilcoxon_n10_at_95_uses_critical_value_8_so_k_is_9),
        cmocka_unit_test(mann_whitney_10_vs_10_at_95_gives_k_24),
        cmocka_unit_test(minimum_sizes_at_95_are_6_6_and_4),
        cmocka_unit_test(
            three_against_three_has_no_interval_and_p_at_least_0_1),
        cmocka_unit_test(paired_interval_excludes_0_exactly_when_p_below_0_05),
        cmocka_unit_test(
            unpaired_interval_excludes_0_exactly_when_p_below_0_05),
        cmocka_unit_test(
            paired_interval_covers_true_shift_93_to_97_percent_under_drift),
        cmocka_unit_test(unpaired_interval_covers_true_shift_93_to_97_percent),
        cmocka_unit_test(
            auto_stops_when_half_width_falls_below_3_percent_at_n_12),
        cmocka_unit_test(auto_never_stops_before_min_n),
        cmocka_unit_test(auto_caps_at_max_n_for_a_sequence_that_never_settles),
        cmocka_unit_test(
            dl_tau2_is_0_for_estimates_that_agree_within_their_errors),
        cmocka_unit_test(dl_tau2_of_four_scattered_estimates_is_59_over_66),
        cmocka_unit_test(reps_needed_grows_as_sd_over_gap_squared),
        cmocka_unit_test(
            reps_needed_is_at_least_the_minimum_and_0_without_a_gap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
