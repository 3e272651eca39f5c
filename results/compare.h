/*
 * `nprbench compare BASE_DIR NEW_DIR`: is NEW faster or slower than BASE,
 * cell by cell, and is the difference more than noise?
 *
 * The statistical unit is the repetition, never the frame: the frames of
 * one repetition share one process, one llvmpipe thread mode and one
 * minute of the machine's memory speed, so they are not independent draws
 * of a cell's speed, and an interval over frames is far too narrow.
 *
 * Cells are matched by runs.csv's `spec` column without its save=,
 * cell_timeout=, ratio_base=, target= and repeat_max= tokens, none of which
 * changes what is timed (so a spec without one of them matches a spec
 * with it at any value); the k-th occurrence of a key in BASE pairs with
 * the k-th in NEW. For a matched pair with status ok on both sides, from
 * each run's frames.csv (`cell,repetition,frame,ms`, read by header name):
 *   repetition value  the median frame time of each repetition, logged
 *   change      exp(s) - 1, s the Hodges-Lehmann shift of NEW's log
 *               repetition values against BASE's: the median of the m n
 *               differences new_j - base_i (+0.1: 10% slower)
 *   interval    exp(lo) - 1, exp(hi) - 1, lo and hi the order statistics
 *               of those differences that the exact Mann-Whitney
 *               distribution gives for 95% (npr_shift_unpaired); none when
 *               a side has fewer than npr_unpaired_min_n (4) repetitions
 *   p           the two-sided Mann-Whitney U test of the same values
 *   verdict     npr_compare_verdict of the interval and p
 *   base/new_median_ms  the median over repetitions of the repetition
 *               medians
 *   reps_needed for a no-change with an interval: repetitions a side for
 *               a 95% interval narrower than the estimate's distance from
 *               the noise threshold, | |s| - noise |, from the pooled
 *               standard deviation of both sides' log repetition values
 *               (npr_reps_needed); at least one more than the smaller side
 *               has, as those were not enough.
 *
 * --normalize takes each cell's change relative to the shift most cells
 * share, for runs whose machine sped up or slowed down as a whole: the
 * shared shift c is the median of the log shifts s_i of the k cells with
 * an interval (its interval from npr_median_ci); each cell's within-run
 * standard error is se_i = (hi_i - lo_i) / (2 * 1.96) on the log scale;
 * since the machine does not shift every cell equally, a between-cell
 * variance tau^2 = npr_dl_tau2(s, se, k, c) joins it; the normalised shift
 * s_i - c gets the interval (s_i - c) +- 1.96 sqrt(se_i^2 + tau^2) and the
 * normal approximation's p-value, and the same verdict rule. Cells without
 * an interval are left as they are (normalized 0).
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
 * p_value, verdict, note, base_reps, new_reps, reps_needed, normalized,
 * raw_change. change and its interval are fractions (0.2, not 20%); a value
 * that does not apply is empty. `nprbench ab` writes the same columns.
 */
#ifndef NPR_COMPARE_H
#define NPR_COMPARE_H

#include <stddef.h>
#include <stdio.h>

#include "stats.h"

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
#define NPR_COMPARE_ALPHA 0.05 /* the test rejects when p is below this */
#define NPR_COMPARE_Z 1.959964 /* the normal quantile for NPR_LEVEL (0.95) */

/* Exit statuses of npr_compare_main: NPR_EXIT_ of exit_codes.h
 * (REGRESSED only with --fail-on-regression). */
#include "exit_codes.h"

/* The verdict for a relative change's interval [lo, hi] (fractions) and
 * its test's p-value, noise a fraction (0.02):
 *   regressed     p < NPR_COMPARE_ALPHA and lo > noise: slower, and by
 *                 more than noise all through the interval;
 *   improved      p < NPR_COMPARE_ALPHA and hi < -noise;
 *   within-noise  -noise <= lo and hi <= noise: whatever it is, too small
 *                 to matter;
 *   no-change     otherwise, or without an interval (lo or hi NaN): the
 *                 data cannot tell.
 * p NaN means no test was made (change from ft_median_ms alone, lo = hi =
 * the change): the threshold alone decides. */
npr_verdict npr_compare_verdict(double lo, double hi, double p, double noise);

/* One row of compare.csv (and of the terminal table). */
typedef struct npr_compare_row {
    const char *spec, *model, *shade, *lines; /* not owned */
    double base_ms, new_ms;   /* median ms of each side (NaN: none) */
    size_t base_reps, new_reps; /* repetitions (pairs for ab); 0: none */
    double change, lo, hi, p; /* fractions, p-value; NaN: does not apply */
    double raw_change;        /* the change before --normalize (NaN) */
    npr_verdict verdict;
    size_t reps_needed;       /* 0: does not apply */
    int normalized;           /* change relative to the shared shift */
    char note[320];
} npr_compare_row;

/* Sets row's change, lo, hi, p, raw_change, verdict, reps_needed and note
 * from a shift on the log scale (s: npr_shift_unpaired of log repetition
 * values, or npr_shift_paired of pair differences when paired != 0), sd
 * the standard deviation of one repetition's log value (pooled over both
 * sides) or of one pair's difference, noise a fraction. Without an
 * interval (s->has_ci 0) the verdict is no-change and the note says how
 * many repetitions or pairs an interval needs. */
void npr_compare_judge(npr_compare_row *row, const npr_shift *s, double sd,
                       int paired, double noise);

/* Writes compare.csv's header and rows. Returns 0 or -1 (I/O). */
int npr_compare_write_csv(FILE *f, const npr_compare_row *rows, size_t n);

/* Writes compare.csv's header and rows to path, whole or not at all
 * (atomic_file.h). Returns 0, or -1 with errno. */
int npr_compare_save_csv(const char *path, const npr_compare_row *rows,
                         size_t n);

/* The terminal table of rows, each cell labelled by npr_label_cells (the
 * model shown), base_name and new_name heading the ms columns ("base",
 * "new"; "A", "B"), and a count of each verdict. */
void npr_compare_print_table(FILE *f, const npr_compare_row *rows, size_t n,
                             const char *base_name, const char *new_name);

/* `nprbench compare`: argv[0..argc-1] are the arguments after the word
 * `compare` (as cli.c passes them to its commands, argv + 2): BASE_DIR
 * NEW_DIR [--noise PCT] [--normalize] [--fail-on-regression] [--out FILE]
 * | --help. Prints a table to stdout, messages to stderr, writes
 * compare.csv. Returns an NPR_EXIT_ status. argv is only read. */
int npr_compare_main(int argc, char **argv);

/* A --noise argument, "2" or "2%", into a fraction (0.02). Returns 0, or
 * -1 when it is not a percentage >= 0. */
int npr_compare_parse_noise(const char *s, double *out);

#endif
