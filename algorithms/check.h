/*
 * NPR_CHECK: the project's run-time check, in every build type.
 *
 * Every standard build defines NDEBUG (Release; RelWithDebInfo in
 * harness/setup.sh and CI), which removes every assert(). A condition that
 * guards memory (an index or a count that would otherwise read or write
 * out of bounds, a NULL that would otherwise be read or written) is
 * therefore checked with NPR_CHECK, which NDEBUG never removes:
 *
 *     NPR_CHECK(i >= 0, "variant %s reads parameter %s, which it does "
 *               "not declare", v->name, name);
 *
 * On failure it prints "FILE:LINE: check failed: CONDITION: MESSAGE" to
 * stderr and calls abort(), so a cell's child process ends as `crashed`
 * with the reason in its log rather than corrupting memory. The message
 * is a printf format with its arguments.
 *
 * Plain assert() stays only for notes to the reader: invariants whose
 * failure would give a wrong number but no out-of-bounds access (a count
 * that a construction guarantees, a range that keeps a result meaningful).
 *
 * The bottom layer (algorithms/) so that every layer above may use it;
 * C11 and C++ alike (results/image_oiio.cpp).
 */
#ifndef NPR_CHECK_H
#define NPR_CHECK_H

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#if defined(__GNUC__) || defined(__clang__)
#define NPR_CHECK_NORETURN __attribute__((noreturn, format(printf, 4, 5)))
#define NPR_CHECK_UNLIKELY(x) __builtin_expect(!!(x), 0)
#else
#define NPR_CHECK_NORETURN
#define NPR_CHECK_UNLIKELY(x) (x)
#endif

NPR_CHECK_NORETURN static inline void
npr_check_fail(const char *file, int line, const char *cond, const char *fmt,
               ...)
{
    va_list ap;
    fflush(stdout);
    fprintf(stderr, "%s:%d: check failed: %s: ", file, line, cond);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    abort();
}

/* NPR_CHECK(cond, format, ...): see above. */
#define NPR_CHECK(cond, ...)                                                 \
    (NPR_CHECK_UNLIKELY(!(cond))                                             \
         ? npr_check_fail(__FILE__, __LINE__, #cond, __VA_ARGS__)            \
         : (void)0)

#endif
