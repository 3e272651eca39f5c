/*
 * `nprbench compare BASE_DIR NEW_DIR`: is NEW faster or slower than BASE,
 * cell by cell, and is the difference more than noise? (../shared/
 * METRICS.md, Speed.)
 *
 * Cells are matched by runs.csv's `spec` column without its save= and
 * cell_timeout= tokens, which change nothing timed (the k-th occurrence of a
 * spec in BASE with the k-th in NEW, should a run hold one twice). For a
 * matched pair with status ok on both sides, from the frame times in each
 * run's frames.csv (`cell,repetition,frame,ms`, read by header name):
 *   change      median(new) / median(base) - 1 (+0.2: 20% slower)
 *   interval    95% percentile bootstrap of change, both sides resampled
 *               (npr_bootstrap_ratio_ci, fixed seed: rerunning compare
 *               gives the same numbers)
 *   p           two-sided Mann-Whitney U on all frame times of all
 *               repetitions (npr_mann_whitney_u)
 *   verdict     npr_compare_verdict
 * Frames of one repetition are not independent draws (the machine's state
 * drifts between repetitions), so p and the interval are somewhat
 * optimistic; the noise threshold is there to absorb that.
 *
 * Without frame times on both sides (no frames.csv, or no rows for the
 * cell) change comes from runs.csv's ft_median_ms, with no interval and
 * no p-value; the verdict then rests on the noise threshold alone and the
 * row's note says so. Pairs that cannot be compared (status error, no
 * times) get `not-compared` and a note; cells in one run only get
 * `missing-in-base` / `missing-in-new`.
 *
 * compare.csv (default NEW_DIR/compare.csv), one row per cell, NEW's
 * order first, then cells found only in BASE: spec, model, shade, lines,
 * base_median_ms, new_median_ms, change, change_ci_lo, change_ci_hi,
 * p_value, verdict, note. change and its interval are fractions (0.2, not
 * 20%); a value that does not apply is empty.
 */
#ifndef NPR_COMPARE_H
#define NPR_COMPARE_H

#define NPR_VERDICTS(X)                                                      \
    X(NOT_COMPARED, "not-compared")                                          \
    X(IMPROVED, "improved")                                                  \
    X(REGRESSED, "regressed")                                                \
    X(WITHIN_NOISE, "within-noise")                                          \
    X(NO_CHANGE, "no-change")                                                \
    X(MISSING_IN_BASE, "missing-in-base")                                    \
    X(MISSING_IN_NEW, "missing-in-new")

typedef enum npr_verdict {
#define NPR_VERDICT_ENUM(id, name) NPR_VERDICT_##id,
    NPR_VERDICTS(NPR_VERDICT_ENUM)
#undef NPR_VERDICT_ENUM
    NPR_VERDICT_COUNT
} npr_verdict;

/* The verdicts' names as compare.csv writes them, indexed by npr_verdict. */
extern const char *const npr_verdict_names[];

#define NPR_COMPARE_NOISE 0.02 /* default noise threshold, as a fraction */
#define NPR_COMPARE_ALPHA 0.05 /* p at or above this: no-change */

/* Exit statuses of npr_compare_main (the same numbers as cli.h's). */
enum {
    NPR_COMPARE_EXIT_OK = 0,
    NPR_COMPARE_EXIT_REGRESSED = 1, /* only with --fail-on-regression */
    NPR_COMPARE_EXIT_USAGE = 2,     /* bad arguments, unreadable runs */
    NPR_COMPARE_EXIT_OUTPUT = 3,    /* compare.csv could not be written */
};

/* The verdict for a relative change and its p-value (NaN when there is
 * none), noise a fraction (0.02). The first that applies wins:
 *   within-noise  |change| < noise, whatever p says: too small to matter
 *                 even if real;
 *   no-change     p >= NPR_COMPARE_ALPHA: large, but not told apart from
 *                 chance;
 *   regressed     change > 0 (slower), improved: change < 0, no-change:
 *                 change == 0 (only reachable with noise 0). */
npr_verdict npr_compare_verdict(double change, double p, double noise);

/* `nprbench compare`: argv[0..argc-1] are the arguments after the word
 * `compare` (as cli.c passes them to its commands, argv + 2): BASE_DIR
 * NEW_DIR [--noise PCT] [--fail-on-regression] [--out FILE] | --help.
 * Prints a table to stdout, messages to stderr, writes compare.csv.
 * Returns an NPR_COMPARE_EXIT_ status. argv is only read. */
int npr_compare_main(int argc, char **argv);

#endif
