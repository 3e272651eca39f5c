/*
 * A run: every cell of a suite, each in its own child process, with rows
 * written as cells finish.
 *
 * The parent loads models and builds derived data (no GL), then forks one
 * child per unit of work (one repetition, or the capture pass) which opens
 * its own GL context, does the work and sends its numbers back through a
 * pipe. A child that crashes, aborts or outlives cell_timeout becomes a
 * row with status crashed or timeout; the run carries on.
 */
#ifndef NPR_RUN_H
#define NPR_RUN_H

#include "spec.h"

typedef struct npr_run_opts {
    const char *dir;           /* the run directory, created by the caller */
    const char *malloc_tuning; /* what npr_malloc_tune applied */
    int interleave;            /* shuffle the repetitions of all cells */
    unsigned interleave_seed;
    int in_process;            /* no child processes (debugging; no crash
                                  safety) */
    int argc;                  /* the command line, for env.json */
    char **argv;
    /* --shard: the cells' numbers in the whole suite (1-based, one per
     * cell; NULL: 1, 2, ...), the shard as "i/N", the whole suite's cell
     * count and digest (env.json). All NULL/0 for an unsharded run, which
     * still records its count and digest when suite_digest is set. */
    const int *numbers;
    const char *shard;
    long cells_total;
    const char *suite_digest;
    /* --resume: continue the run in dir (harness/resume.h), whose env.json
     * gave its first start_time, how many resumes came before this one
     * (resumes counts this one) and the forced ones' mismatches. */
    int resume;
    const char *start_time;
    long resumes;
    const char *resume_forced;
} npr_run_opts;

/* Runs every cell, writing runs.csv, frames.csv and env.json into o->dir,
 * printing progress on stderr and the table of cells on stdout. Returns the
 * exit status: 0 when every cell succeeded, 1 when some did not or the run
 * was interrupted (Ctrl-C stops after the current cell), 3 when the output
 * could not be written. */
int npr_run_cells(const npr_cell_list *cells, const npr_run_opts *o);

#endif
