/*
 * `nprbench ab BINARY_A BINARY_B SUITE... | -b SPEC...`: did a change make
 * a variant faster, on a machine whose speed drifts?
 *
 * Two builds are timed in alternation, one repetition per process: in
 * round r (0-based) the cells go in a seeded shuffled order, and each cell
 * runs A then B in even rounds, B then A in odd ones (A B, B A, A B, ...),
 * so that a slow minute of the machine lands on both builds alike and a
 * drift within a pair cancels over the rounds. Each pair gives one
 * difference d_r = log(ms_B) - log(ms_A) of the two repetitions' median
 * frame times; per cell, npr_shift_paired of the d_r (the median of their
 * Walsh averages, the signed-rank interval and test) gives change =
 * exp(est) - 1 with its 95% interval and p, judged by compare's verdict
 * rule (npr_compare_verdict). Fewer than 6 pairs give no interval.
 *
 * Output (--out DIR, which must not exist or be empty): DIR/compare.csv
 * in compare's columns (base = A, new = B, base_reps = new_reps = pairs),
 * DIR/ab.csv with every repetition, DIR/ab.json naming both binaries'
 * paths, git revisions and build types, and DIR/runs/<a|b>-cell-NNN-rep-RR/
 * with each repetition's own run directory and log.txt.
 *
 * Older builds: each binary's `list keys` says which keys it knows; a key
 * it lacks is left out of its spec where the cell holds the value builds
 * without the key implied (results/spec_keys.h's implied and tol), and a
 * cell holding anything else is refused before anything runs
 * (npr_ab_binary_spec).
 */
#ifndef NPR_AB_H
#define NPR_AB_H

#include <stddef.h>

#include "spec.h"

/* The spec each binary is given for one repetition of cell c (CELL_SPEC):
 * c's full spec (npr_cell_spec_text) with repeat=1 and captures=0 put in
 * place of its repeat= and captures= (the parser rejects a key given
 * twice), and without the late keys that hold a default builds without
 * them implied too (npr_key_default_is_implied: ratio_base=, target= and
 * repeat_max= at auto, 3 and 30; the spec text leaves out the others
 * already), so that a build from before those keys existed accepts it.
 * Returns 0, or -1 when it does not fit in n bytes. */
int npr_ab_cell_spec(const npr_cell *c, char *out, size_t n);

/* Which of this build's harness keys a binary knows, read from its
 * `nprbench list keys` output in text: the section that opens with a line
 * starting "harness keys" and runs to the next blank or unindented line,
 * where each key is a line indented by exactly two spaces, its name the
 * first word (deeper-indented lines are help text; names this build does
 * not have are ignored). known[k] is set to 1 for each key found, 0 for
 * the others. Returns 0, or -1 when text holds no such section (known is
 * then all 0). */
int npr_ab_parse_keys(const char *text, unsigned char known[NPR_KEY_COUNT]);

/* The spec binary (named in messages only) gets for cell c, from its
 * CELL_SPEC (npr_ab_cell_spec): each key the binary lacks (known[k] == 0)
 * is left out where c holds the value builds without it implied
 * (npr_cell_key_is_implied: a late key's implied value within its
 * tolerance, results/spec_keys.h). known NULL: the binary knows every
 * key. Returns 0; 1 when a key the binary lacks holds another value, or
 * is not a late key at all, so that the binary cannot run the cell as
 * this build would (why says which key, value and binary); -1 when the
 * spec does not fit in n bytes. */
int npr_ab_binary_spec(const npr_cell *c, const unsigned char *known,
                       const char *params, const char *binary, char *out,
                       size_t n, char *why, size_t nwhy);

/* Which variant parameters a `nprbench list` text shows: each variant a
 * line indented by two spaces, "NAME: summary" (a name with a dot), each
 * of its parameters a line below it indented by four, its name the first
 * word. Returns a malloc'd "variant.param\n..." list, or NULL when text
 * shows none (or on no memory). npr_ab_binary_spec's params: where it is
 * not NULL, each parameter of the cell's variants that it lacks is left
 * out where the cell holds the value the variant's `late` says builds
 * without it implied, and refused (1, why naming variant, parameter and
 * value) otherwise. params NULL: the binary knows every parameter. */
char *npr_ab_parse_params(const char *text);

/* npr_ab_parse_params of the binary's whole `list` (NULL where it shows
 * no parameters: every one is then taken as known). */
char *npr_ab_query_params(const char *path);

/* Which keys the binary at path (a bare name is looked up on PATH) knows:
 * npr_ab_parse_keys of its `list keys`, or of its whole `list` where it
 * takes no topic. Returns 0, or -1 when neither shows a key section:
 * known is then all 1, the binary taken to know every key (a key it lacks
 * then fails its repetitions, by name, in their logs). */
int npr_ab_query_keys(const char *path, unsigned char known[NPR_KEY_COUNT]);

/* `nprbench ab`: argv[0..argc-1] are the arguments after the word `ab`.
 * Returns 0 when every cell ran, 1 when a cell failed (stderr names it),
 * 2 for bad arguments, 3 when the output could not be written (cli.h's
 * NPR_EXIT_ numbers). argv is only read. */
int npr_ab_main(int argc, char **argv);

#endif
