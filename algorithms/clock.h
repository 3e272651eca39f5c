/*
 * The monotonic clock every timing in nprbench reads. Inline, so that the
 * timed loop reads it with no call between it and the frame.
 */
#ifndef NPR_CLOCK_H
#define NPR_CLOCK_H

#include <time.h>

/* Milliseconds of CLOCK_MONOTONIC since an arbitrary start. */
static inline double npr_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* The same clock in seconds, for deadlines and progress. */
static inline double npr_now_s(void)
{
    return npr_now_ms() / 1e3;
}

#endif
