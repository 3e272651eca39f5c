/*
 * assert_near for doubles: cmocka 1.1's assert_float_equal compares as
 * float. Include after <cmocka.h> and <math.h>.
 */
#ifndef NPR_NEAR_TEST_H
#define NPR_NEAR_TEST_H

#define assert_near(actual, expected, eps)                                   \
    do {                                                                     \
        double near_a_ = (actual), near_e_ = (expected);                     \
        if (!(fabs(near_a_ - near_e_) <= (eps)))                             \
            fail_msg("%s = %.17g, expected %.17g", #actual, near_a_,         \
                     near_e_);                                               \
    } while (0)

#endif
