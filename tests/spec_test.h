/*
 * What the tests of specs share (test_spec.c, test_camera.c): a message
 * check, and a spec that must be refused without touching the list it
 * would have gone into. Include after <cmocka.h>.
 */
#ifndef NPR_SPEC_TEST_H
#define NPR_SPEC_TEST_H

#include <stdarg.h>
#include <string.h>

#include "spec.h"

static inline void assert_contains(const char *haystack, const char *needle)
{
    if (!strstr(haystack, needle))
        fail_msg("message \"%s\" lacks \"%s\"", haystack, needle);
}

/* Asserts spec (over defaults, which may be NULL) is an error whose
 * message names its origin and holds every string of the NULL-terminated
 * list, and leaves a list of one cell as it was. */
static inline void expand_fails(const char *spec, const char *defaults, ...)
{
    npr_cell_list l = {0};
    char err[2048] = "", before[4096], after[4096];
    assert_int_equal(npr_spec_expand("model=sphere:frames=7", NULL, "keep",
                                     &l, err, sizeof err),
                     0);
    npr_cell_spec_text(&l.cells[0], before, sizeof before);

    if (npr_spec_expand(spec, defaults, "t", &l, err, sizeof err) != -1)
        fail_msg("spec \"%s\" was accepted", spec);
    assert_contains(err, "t: ");
    va_list ap;
    va_start(ap, defaults);
    for (const char *s; (s = va_arg(ap, const char *)) != NULL;)
        assert_contains(err, s);
    va_end(ap);

    assert_int_equal(l.count, 1);
    npr_cell_spec_text(&l.cells[0], after, sizeof after);
    assert_string_equal(after, before);
    assert_string_equal(l.cells[0].origin, "keep");
    npr_cell_list_free(&l);
}

#endif
