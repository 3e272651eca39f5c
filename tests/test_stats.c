/*
 * Frame-time statistics against hand-computed answers (shared/METRICS.md):
 * percentiles by linear interpolation at rank p/100 * (n - 1), the median
 * of an even count, mean, standard deviation with n - 1, coefficient of
 * variation, min/max, Tukey outliers outside Q1 - 1.5 IQR .. Q3 + 1.5 IQR,
 * and the one-sample case; the bootstrap intervals and the Mann-Whitney
 * U test against textbook cases and hand-counted distributions.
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

#define EPS 1e-12

/* cmocka 1.1's assert_float_equal compares as float; these are doubles. */
#define assert_near(actual, expected, eps)                                   \
    do {                                                                     \
        double near_a_ = (actual), near_e_ = (expected);                     \
        if (!(fabs(near_a_ - near_e_) <= (eps)))                             \
            fail_msg("%s = %.17g, expected %.17g", #actual, near_a_,         \
                     near_e_);                                               \
    } while (0)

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

/* ---- bootstrap --------------------------------------------------------- */

/* The test's own generator (a 64-bit LCG, top 53 bits), so the data do
 * not depend on the C library. */
static double uniform01(uint64_t *s)
{
    *s = *s * 6364136223846793005u + 1442695040888963407u;
    return (double)(*s >> 11) / 9007199254740992.0;
}

static void bootstrap_ci_of_large_uniform_sample_holds_true_median(
    void **state)
{
    enum { N = 10001 };
    double *v = malloc(N * sizeof *v), *copy = malloc(N * sizeof *v);
    assert_non_null(v);
    assert_non_null(copy);
    uint64_t s = 42;
    for (int i = 0; i < N; i++)
        v[i] = uniform01(&s);
    memcpy(copy, v, N * sizeof *v);
    double lo, hi;
    assert_int_equal(npr_bootstrap_median_ci(v, N, NPR_BOOTSTRAP_RESAMPLES,
                                             7u, 0.95, &lo, &hi),
                     0);
    /* The population median of U(0,1) is 0.5. The sample median's
     * standard error is 1 / (2 f(m) sqrt(n)) = 0.005, so the 95% interval
     * is about 2 * 1.96 * 0.005 = 0.0196 wide. */
    assert_true(lo < 0.5 && 0.5 < hi);
    assert_true(hi - lo > 0.012 && hi - lo < 0.03);
    double median = npr_median(copy, N);
    assert_true(lo <= median && median <= hi);
    /* v is not modified (copy was reordered by npr_median, so compare the
     * regenerated sequence) */
    s = 42;
    for (int i = 0; i < N; i++)
        assert_true(v[i] == uniform01(&s));
    free(v);
    free(copy);
}

static void bootstrap_ci_is_reproducible_for_a_fixed_seed(void **state)
{
    double v[200], lo1, hi1, lo2, hi2, lo3, hi3;
    uint64_t s = 3;
    for (int i = 0; i < 200; i++)
        v[i] = 60.0 + 4.0 * uniform01(&s);
    assert_int_equal(npr_bootstrap_median_ci(v, 200, 999, 123u, 0.95, &lo1,
                                             &hi1), 0);
    assert_int_equal(npr_bootstrap_median_ci(v, 200, 999, 123u, 0.95, &lo2,
                                             &hi2), 0);
    assert_true(lo1 == lo2 && hi1 == hi2);
    assert_true(lo1 < hi1);
    /* Another seed draws other resamples, so the percentiles land on other
     * resample medians (200 values: each median is the mean of two). */
    int differs = 0;
    for (unsigned seed = 1; seed <= 8 && !differs; seed++) {
        assert_int_equal(npr_bootstrap_median_ci(v, 200, 999, seed, 0.95,
                                                 &lo3, &hi3), 0);
        differs = lo3 != lo1 || hi3 != hi1;
    }
    assert_true(differs);
}

/* Of few values (an fps per repetition), a median's interval stays within
 * their range, and an odd count's resample medians are data values. */
static void bootstrap_ci_of_few_values_lies_within_their_range(void **state)
{
    const double v[] = {61.2, 59.8, 60.4, 62.9, 58.1};
    double lo, hi;
    assert_int_equal(npr_bootstrap_median_ci(v, 5, 2000, 1u, 0.95, &lo, &hi),
                     0);
    assert_true(lo >= 58.1 && hi <= 62.9 && lo < 60.4 && 60.4 < hi);
}

static void bootstrap_ci_of_one_value_or_constant_data_is_that_value(
    void **state)
{
    const double one[] = {16.25}, same[] = {8.5, 8.5, 8.5, 8.5};
    double lo, hi;
    assert_int_equal(npr_bootstrap_median_ci(one, 1, 100, 1u, 0.95, &lo,
                                             &hi), 0);
    assert_near(lo, 16.25, 0.0);
    assert_near(hi, 16.25, 0.0);
    assert_int_equal(npr_bootstrap_median_ci(same, 4, 100, 1u, 0.95, &lo,
                                             &hi), 0);
    assert_near(lo, 8.5, 0.0);
    assert_near(hi, 8.5, 0.0);
}

static void bootstrap_ratio_ci_of_a_20_percent_slowdown_holds_0_2(
    void **state)
{
    enum { N = 600 };
    double base[N], slow[N];
    uint64_t s = 9;
    for (int i = 0; i < N; i++) {
        base[i] = 10.0 + uniform01(&s); /* 10..11 ms, median ~10.5 */
        slow[i] = 1.2 * (10.0 + uniform01(&s));
    }
    double lo, hi;
    assert_int_equal(npr_bootstrap_ratio_ci(base, N, slow, N, 2000, 5u,
                                            0.95, &lo, &hi), 0);
    assert_true(lo < 0.2 && 0.2 < hi);
    /* Each median has a standard error of about 1 / (2 sqrt(600)) = 0.02
     * ms of 10.5: the ratio's interval is about +-0.5% wide. */
    assert_true(hi - lo > 0.004 && hi - lo < 0.03);

    const double same[] = {5.0, 5.0, 5.0};
    assert_int_equal(npr_bootstrap_ratio_ci(same, 3, same, 3, 100, 1u, 0.95,
                                            &lo, &hi), 0);
    assert_near(lo, 0.0, 0.0);
    assert_near(hi, 0.0, 0.0);
}

/* ---- Mann-Whitney U ---------------------------------------------------- */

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(percentile_of_one_to_five_interpolates_linearly),
        cmocka_unit_test(percentile_between_unequal_neighbours_is_weighted),
        cmocka_unit_test(median_of_even_count_is_mean_of_middle_two),
        cmocka_unit_test(median_of_odd_count_is_middle_value),
        cmocka_unit_test(ft_stats_of_textbook_data_match_hand_computation),
        cmocka_unit_test(ft_stats_count_planted_outliers_on_both_sides),
        cmocka_unit_test(
            ft_stats_of_constant_data_have_no_spread_or_outliers),
        cmocka_unit_test(
            ft_stats_of_one_sample_have_zero_sd_and_equal_percentiles),
        cmocka_unit_test(
            bootstrap_ci_of_large_uniform_sample_holds_true_median),
        cmocka_unit_test(bootstrap_ci_is_reproducible_for_a_fixed_seed),
        cmocka_unit_test(power_fit_recovers_a_square_root_law),
        cmocka_unit_test(power_fit_of_scattered_points_is_least_squares),
        cmocka_unit_test(bootstrap_ci_of_few_values_lies_within_their_range),
        cmocka_unit_test(
            bootstrap_ci_of_one_value_or_constant_data_is_that_value),
        cmocka_unit_test(
            bootstrap_ratio_ci_of_a_20_percent_slowdown_holds_0_2),
        cmocka_unit_test(mann_whitney_tortoise_and_hare_is_25_and_exact_p),
        cmocka_unit_test(
            mann_whitney_small_samples_use_the_exact_distribution),
        cmocka_unit_test(
            mann_whitney_with_ties_uses_corrected_normal_approximation),
        cmocka_unit_test(
            mann_whitney_large_samples_use_the_normal_approximation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
