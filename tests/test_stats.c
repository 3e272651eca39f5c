/*
 * Frame-time statistics against hand-computed answers (shared/METRICS.md):
 * percentiles by linear interpolation at rank p/100 * (n - 1), the median
 * of an even count, mean, standard deviation with n - 1, coefficient of
 * variation, min/max, Tukey outliers outside Q1 - 1.5 IQR .. Q3 + 1.5 IQR,
 * and the one-sample case.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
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
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
