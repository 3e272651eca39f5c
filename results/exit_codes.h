/*
 * The exit statuses of every nprbench command (run, ab, compare, report,
 * merge, view): one table, X(NAME, number, meaning), giving NPR_EXIT_NAME. At
 * the results layer so that results' commands and harness share it.
 */
#ifndef NPR_EXIT_CODES_H
#define NPR_EXIT_CODES_H

#define NPR_EXIT_CODES(X)                                                    \
    X(OK, 0, "success: every cell ran (compare: no regression, or not "     \
             "asked to fail on one)")                                        \
    X(CELLS, 1, "the run finished, some cells failed or were interrupted "  \
                "(compare --fail-on-regression: a cell regressed)")          \
    X(USAGE, 2, "bad command line, suite, spec or input runs: nothing ran") \
    X(OUTPUT, 3, "the output directory or a file could not be written")    \
    X(START, 4, "view: cannot start: no display, or no OpenGL 3.3 core "     \
                "context from it")

enum npr_exit_code {
#define NPR_EXIT_ENUM_(name, value, meaning) NPR_EXIT_##name = value,
    NPR_EXIT_CODES(NPR_EXIT_ENUM_)
#undef NPR_EXIT_ENUM_
    /* compare's name for 1 (only with --fail-on-regression) */
    NPR_EXIT_REGRESSED = NPR_EXIT_CELLS,
};

/* The meaning of an exit status, from the table; NULL for another. */
static inline const char *npr_exit_meaning(int code)
{
#define NPR_EXIT_MEANING_(name, value, meaning)                              \
    if (code == value)                                                       \
        return meaning;
    NPR_EXIT_CODES(NPR_EXIT_MEANING_)
#undef NPR_EXIT_MEANING_
    return 0;
}

#endif
