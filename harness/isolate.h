/*
 * Process isolation for the run: a unit of work, or a first read of a
 * model file, in a child process with a deadline, so that a crash, an
 * abort or a hang ends that cell and not the whole run.
 */
#ifndef NPR_ISOLATE_H
#define NPR_ISOLATE_H

#include "runner.h"

/* A unit of work as done in the child: fills out (its own result) and,
 * for a repetition, *ms (malloc'd frame times) and *frames. Returns 0 or
 * -1. */
typedef int (*npr_unit_fn)(void *arg, npr_cell_result *out, double **ms,
                           int *frames);

/* Runs fn(arg) in a child process with `seconds` to finish. On success
 * returns 0 with the child's result in *got (its pointers meaningless
 * here) and its frame times in *got_ms (malloc'd, *got_frames of them),
 * for the caller to merge; otherwise -1 with cell's status and error set. */
int npr_isolate_unit(npr_unit_fn fn, void *arg, double seconds,
                     npr_cell_result *cell, npr_cell_result *got,
                     double **got_ms, int *got_frames);

/* Reads a model file once in a child process before the parent loads it
 * (only while the runner does not hold it already).
 * The parent loads each model for all the children of its cells, so a
 * file that makes assimp abort (an ai_assert on a PLY cut short in its
 * vertex list) or loop would otherwise end or hang the whole run. A load
 * that succeeds fills the mesh cache, so the parent's own load that
 * follows reads the cache; when the child read the file, cell's
 * model_source is set to "file", for the parent's load to keep (it reads
 * the cache the child filled). Generated models are not probed. Returns 0,
 * or -1 with cell's error set. */
int npr_isolate_probe_model(const npr_cell *c, double seconds,
                            npr_cell_result *cell);

/* Kills the child the parent is waiting for, if any, with SIGKILL.
 * Async-signal-safe: for a signal handler that stops the run at once. */
void npr_isolate_kill_in_flight(void);

#endif
