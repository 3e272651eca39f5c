/*
 * `nprbench run --resume DIR`: what an interrupted or killed run left in
 * its directory, read back so that the run goes on where it stopped.
 *
 * A run writes each repetition's lines into reps.csv and frames.csv as it
 * ends, and a cell's runs.csv row last, after its tidy rows (run.c), so
 * that the files on disk always say how far each cell got. A resume keeps:
 *   - every runs.csv row but those marked interrupted: those cells stand
 *     as they are and do not run again;
 *   - for every other cell, its repetitions 1..k that reps.csv and
 *     frames.csv both hold whole (a repetition with a line in one file but
 *     not the other, or fewer frames than reps.csv says, and every one
 *     after it, runs again);
 * and rewrites the files, and the scorers' tidy files, with only those
 * lines, each whole. The run then replays its schedule from round 1,
 * taking the kept repetitions as done, so every repetition it runs gets
 * the round an uninterrupted run gives it, and each round's order is the
 * one the seed gives.
 */
#ifndef NPR_RESUME_H
#define NPR_RESUME_H

#include <stddef.h>

#include "runs_metrics.h"

/* The metrics each repetition has a value of its own (merge rule MEAN,
 * MAX or FIRST: results/runs_metrics.h). reps.csv carries them per
 * repetition, each in a column named as runs.csv's (a MEAN as the mean
 * over that repetition's frames), so a resumed cell merges them as the
 * uninterrupted run did. Use: define NPR_REP_METRIC(col, type, merge,
 * fields), then NPR_REP_METRICS, then undefine it. */
#define NPR_REP_PICK_MEAN(col, type, merge, fields)                          \
    NPR_REP_METRIC(col, type, merge, fields)
#define NPR_REP_PICK_MAX NPR_REP_PICK_MEAN
#define NPR_REP_PICK_FIRST NPR_REP_PICK_MEAN
#define NPR_REP_PICK_FINISH(col, type, merge, fields)
#define NPR_REP_PICK_PREPARE(col, type, merge, fields)
#define NPR_REP_PICK_CAPTURE(col, type, merge, fields)
#define NPR_REP_PICK_(col, type, fmt, when, merge, fields)                   \
    NPR_REP_PICK_##merge(col, type, merge, fields)
#define NPR_REP_METRICS NPR_RUNS_METRICS(NPR_REP_PICK_)

/* reps.csv's header, without its newline. */
extern const char npr_reps_csv_header[];

/* One repetition kept from before the resume. */
typedef struct npr_resumed_rep {
    int round;          /* reps.csv's round: 0 with --sequential */
    double start_s;     /* seconds after the start of the run that ran it */
    int frames;
    double *ms;         /* its frame times, from frames.csv */
    npr_runs_metrics m; /* its NPR_REP_METRICS, from reps.csv */
} npr_resumed_rep;

typedef struct npr_resumed_cell {
    int kept;    /* its runs.csv row stands: the cell does not run */
    int kept_ok; /* ... and its status is ok */
    int nreps;   /* repetitions 1..nreps kept */
    npr_resumed_rep *rep;
} npr_resumed_cell;

/* Reads dir's runs.csv, reps.csv and frames.csv for the n cells numbered
 * numbers[0..n) in the whole suite (NULL: 1..n), and rewrites them and the
 * tidy files with only what is kept (above). The header of each must be
 * this build's. *out gets n cells. Returns 0, or -1 with a message naming
 * the file in err (nothing is rewritten then). Free with
 * npr_resume_free. */
int npr_resume_load(const char *dir, const int *numbers, size_t n,
                    npr_resumed_cell **out, char *err, size_t errlen);

void npr_resume_free(npr_resumed_cell *cells, size_t n);

/* What in env.json (its text) does not match the run about to resume it:
 * the binary's revision, the suite's digest and cell count, the shard, the
 * schedule and its seed, and the machine (hostname, CPU model and count),
 * each "KEY was OLD, now NEW", joined with "; " into out. Returns how many
 * differ. */
int npr_resume_mismatch(const char *env_json, const char *suite_digest,
                        long cells_total, const char *shard,
                        const char *schedule, unsigned long seed, char *out,
                        size_t n);

#endif
