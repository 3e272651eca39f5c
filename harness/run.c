#include "run.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "capture.h"
#include "cell_files.h"
#include "clock.h"
#include "csv.h"
#include "env.h"
#include "exit_codes.h"
#include "isolate.h"
#include "model.h"
#include "pareto.h"
#include "plugin.h"
#include "plugin_variant.h"
#include "runner.h"
#include "report.h"
#include "resume.h"
#include "labels.h"
#include "ratios.h"
#include "rng.h"
#include "runs_csv.h"
#include "runs_metrics.h"
#include "runs_row.h"
#include "run_table.h"
#include "unit_merge.h"
#include "scorer.h"
#include "stats.h"

/* ---- the run's state --------------------------------------------------- */

enum { CAPTURE_UNIT = -1 };

/* One unit of work: repetition `rep` of a cell, or its capture pass. */
typedef struct unit {
    size_t cell;
    int rep; /* a repetition (0-based), or CAPTURE_UNIT */
} unit;

/* Where a cell stands. Its repetitions' rounds and start times go into
 * reps.csv with its row. */
typedef struct cell_state {
    int started;  /* prepared (model loaded, derived data built) */
    int reps;     /* repetitions done */
    int done;     /* wants no more repetitions */
    int failed;   /* a unit failed: the row says why */
    int written;  /* its row is out */
    int capped;   /* repeat=auto stopped at repeat_max */
    double spent; /* seconds its units took, against cell_timeout */
    int *round;   /* per repetition: 1-based round, 0 with --sequential */
    double *start_s; /* per repetition: seconds since the run started */
    int kept;      /* --resume: its row from before stands (resume.h) */
    int recovered; /* --resume: repetitions kept from before */
    npr_runs_metrics rep_m; /* the last repetition's own metrics */
} cell_state;

typedef struct run_ctx {
    const npr_cell_list *cells;
    const npr_run_opts *o;
    npr_runner *r;
    npr_cell_result *res;
    cell_state *st;
    char **row_spec;     /* each written cell's full spec, for labels */
    FILE *csv, *frames, *reps;
    npr_env_info env;
    npr_env_file *files; /* env.json's shader_files */
    char gl_strings[4][256];
    int tty;
    double t0;
    size_t units_done, units;
    int failed, write_failed;
    char write_error[1024]; /* the first failed write: "FILE failed: " and
                             * errno's text */
    size_t cells_done;
    npr_resumed_cell *resumed; /* --resume: what the directory held */
} run_ctx;

/* Set by a signal (on_stop_signal) or a failed write: the run ends at the
 * end of the round. */
static volatile sig_atomic_t interrupted;

static int cell_number(const run_ctx *x, size_t i)
{
    /* Shards number their cells as the whole suite does. */
    return x->o->numbers ? x->o->numbers[i] : (int)i + 1;
}

/* ---- progress ----------------------------------------------------------- */

/* One progress line: rewritten on a terminal, plain lines otherwise. The
 * estimate assumes the units left cost what the ones done did. */
static void progress(run_ctx *x, size_t i, int round, int rep)
{
    const npr_cell *c = &x->cells->cells[i];
    double elapsed = npr_now_s() - x->t0;
    char eta[32] = "?", what[64], where[32] = "";
    if (x->units_done > 0 && x->units > x->units_done)
        snprintf(eta, sizeof eta, "%.0fs",
                 elapsed / x->units_done * (double)(x->units - x->units_done));
    if (rep < 0)
        snprintf(what, sizeof what, "capture pass");
    else if (c->opts.repeat == NPR_REPEAT_AUTO)
        snprintf(what, sizeof what, "repetition %d, auto to at most %d",
                 rep + 1, npr_cell_max_reps(c));
    else
        snprintf(what, sizeof what, "repetition %d/%d", rep + 1,
                 npr_cell_max_reps(c));
    if (round > 0)
        snprintf(where, sizeof where, "round %d, ", round);
    fprintf(stderr, "%s[%scell %zu/%zu, %s] model=%s shade=%s lines=%s "
            "backend=%s size=%s  elapsed %.0fs, about %s left%s",
            x->tty ? "\r\033[K" : "", where, i + 1, x->cells->count, what,
            c->key[NPR_KEY_MODEL].text, c->key[NPR_KEY_SHADE].text,
            c->key[NPR_KEY_LINES].text, c->key[NPR_KEY_BACKEND].text,
            c->key[NPR_KEY_SIZE].text, elapsed, eta, x->tty ? "" : "\n");
    fflush(stderr);
}

/* Units a cell is expected to take: repeat= (repeat=auto: its minimum)
 * and the capture pass. */
static size_t expected_units(const npr_cell *c)
{
    long rep = c->opts.repeat;
    return (size_t)(rep == NPR_REPEAT_AUTO ? NPR_REPEAT_AUTO_MIN : rep) +
           (c->opts.captures > 0);
}

/* Does one unit in this process: opens the cell, runs the repetition or
 * the capture pass, closes it. Fills `out` (its own result) and, for a
 * repetition, *ms with the frame times (malloc'd). Returns 0 or -1. */
static int do_unit(npr_runner *r, const npr_cell *c, const unit *u,
                   const char *save_dir, npr_cell_result *out, double **ms,
                   int *frames)
{
    memset(out, 0, sizeof *out);
    *ms = NULL;
    *frames = 0;
    if (npr_cell_result_init(out, c) != 0)
        return -1;
    npr_cell_ctx *x = npr_cell_open(r, c, out);
    int rc = x ? 0 : -1;
    if (rc == 0 && u->rep >= 0) {
        rc = npr_cell_run_rep(x, u->rep, out);
        if (rc == 0) {
            *ms = out->rep_ms[u->rep];
            *frames = out->rep_frames[u->rep];
            out->rep_ms[u->rep] = NULL;
        }
    } else if (rc == 0) {
        rc = npr_cell_capture(x, save_dir, out);
    }
    npr_cell_close(x);
    return rc;
}

typedef struct unit_call {
    npr_runner *r;
    const npr_cell *c;
    const unit *u;
    const char *save_dir;
} unit_call;

static int call_unit(void *arg, npr_cell_result *out, double **ms,
                     int *frames)
{
    const unit_call *k = arg;
    return do_unit(k->r, k->c, k->u, k->save_dir, out, ms, frames);
}

/* A crashed or hung cell whose variants come from a plugin: its error
 * says which, as the plugin's code is the first suspect. */
static void plugin_crash_note(const npr_cell *c, npr_cell_result *cell)
{
    if (cell->status != NPR_CELL_CRASHED && cell->status != NPR_CELL_TIMEOUT)
        return;
    for (int k = 0; k < NPR_CELL_SLOTS; k++) {
        const char *file = npr_plugin_variant_file(c->variant[k]);
        size_t used = strlen(cell->error);
        if (file)
            snprintf(cell->error + used, sizeof cell->error - used,
                     "; variant %s is plugin %s's", c->variant[k]->name,
                     file);
    }
}

/* Runs a unit in a child process with `seconds` to finish. On success the
 * reply is merged into cell; otherwise cell gets status and error. */
static int run_unit_isolated(npr_runner *r, const npr_cell *c, const unit *u,
                             const char *save_dir, double seconds,
                             npr_cell_result *cell, npr_runs_metrics *rep_m)
{
    unit_call k = {r, c, u, save_dir};
    npr_cell_result res;
    double *ms;
    int frames;
    if (npr_isolate_unit(call_unit, &k, seconds, cell, &res, &ms, &frames) !=
        0) {
        plugin_crash_note(c, cell);
        return -1;
    }
    npr_unit_merge(cell, &res, u->rep, ms, frames, rep_m);
    return 0;
}

static int run_unit_in_process(npr_runner *r, const npr_cell *c,
                               const unit *u, const char *save_dir,
                               npr_cell_result *cell, npr_runs_metrics *rep_m)
{
    npr_cell_result res;
    double *ms;
    int frames;
    int rc = do_unit(r, c, u, save_dir, &res, &ms, &frames);
    if (rc != 0)
        snprintf(cell->error, sizeof cell->error, "%s", res.error);
    else
        npr_unit_merge(cell, &res, u->rep, ms, frames, rep_m);
    npr_cell_result_free(&res);
    return rc;
}

/* ---- writing --------------------------------------------------------- */

static npr_run_summary *summaries; /* one per cell, for the closing table */

/* Repetition r of a cell, as it ends: its frames into frames.csv, then
 * its line in reps.csv (round, start time, median frame time and fps,
 * what every statistic about speed takes as its unit, and its own
 * metrics), each file's lines in one write. A kill leaves at most this
 * repetition half-recorded, which --resume runs again (resume.h). */
static int write_frames(FILE *f, int index, const npr_cell_result *res, int r)
{
    long start = ftell(f);
    for (int i = 0; i < res->rep_frames[r]; i++)
        /* Plain numbers: no quoting needed. */
        fprintf(f, "%d,%d,%d,%.6f\n", index, r + 1, i, res->rep_ms[r][i]);
    return npr_csv_commit(f, start);
}

static int write_rep(FILE *f, int index, const npr_cell_result *res,
                     const cell_state *st, int r)
{
    long start = ftell(f);
    int n = res->rep_frames[r];
    double median = 0.0;
    if (n > 0 && npr_median_of_copy(res->rep_ms[r], (size_t)n, &median) != 0)
        return -1;
    char round[16] = "";
    if (st->round[r] > 0)
        snprintf(round, sizeof round, "%d", st->round[r]);
    fprintf(f, "%d,%d,%s,%.3f,%d,%.6f,%.3f", index, r + 1, round,
            st->start_s[r], n, median, res->rep_fps[r]);
    /* Ten digits: a resumed cell's means, merged back from these, print
     * in runs.csv as the uninterrupted run's do. */
    const npr_runs_metrics *m = &st->rep_m;
#define REP_FMT_D "%.10g"
#define REP_FMT_Z "%zu"
#define REP_FMT_L "%ld"
#define NPR_REP_METRIC(col, type, merge, fields)                             \
    fputc(',', f);                                                           \
    if (m->has_##col)                                                        \
        fprintf(f, REP_FMT_##type, m->col);
    NPR_REP_METRICS
#undef NPR_REP_METRIC
#undef REP_FMT_L
#undef REP_FMT_Z
#undef REP_FMT_D
    fputc('\n', f);
    return npr_csv_commit(f, start);
}

/* Appends the scorers' tidy rows of a cell (npr_tidy_add) to their files
 * in dir, each "cell,ROW", a file's header first when it is new. Returns 0
 * or -1 (I/O). */
static int write_tidy(const char *dir, int index, const npr_cell_result *res)
{
    if (res->tidy.dropped)
        fprintf(stderr, "nprbench: cell %d: %d rows of its scorers' tidy "
                "files did not fit in %d bytes and were left out\n", index,
                res->tidy.dropped, NPR_TIDY_BYTES);
    const char *p = res->tidy.text;
    while (*p) {
        const char *tab = strchr(p, '\t'), *end = strchr(p, '\n');
        if (!tab || !end || tab > end)
            return -1;
        char name[128], path[4400];
        snprintf(name, sizeof name, "%.*s", (int)(tab - p), p);
        const char *header =
            strcmp(name, NPR_BUILT_CSV) == 0 ? NPR_BUILT_CSV_HEADER : NULL;
        for (int i = 0; npr_scorers[i]; i++)
            if (npr_scorers[i]->tidy_file &&
                strcmp(npr_scorers[i]->tidy_file, name) == 0)
                header = npr_scorers[i]->tidy_header;
        snprintf(path, sizeof path, "%s/%s", dir, name);
        int fresh = access(path, F_OK) != 0;
        FILE *f = fopen(path, "a");
        if (!f)
            return -1;
        if (fresh && header)
            fprintf(f, "cell,%s\n", header);
        fprintf(f, "%d,%.*s\n", index, (int)(end - tab - 1), tab + 1);
        if (fclose(f) != 0)
            return -1;
        p = end + 1;
    }
    return 0;
}

/* Notes a failed write into the run directory's `file` with errno's text,
 * as it is right after the call that failed; the first one is what the
 * run reports at its end (a later failure is usually that one's echo).
 * The run then stops at the end of the round, as if interrupted. */
static void write_fail(run_ctx *x, const char *file)
{
    if (!x->write_failed)
        snprintf(x->write_error, sizeof x->write_error, "%s/%s failed: %s",
                 x->o->dir, file, strerror(errno));
    x->write_failed = 1;
    interrupted = 1; /* nothing more it measures could be kept */
}

/* Writes cell i's tidy rows and then its row, and frees its result. */
static void write_cell(run_ctx *x, size_t i)
{
    const npr_cell *c = &x->cells->cells[i];
    npr_cell_result *cr = &x->res[i];
    cell_state *st = &x->st[i];
    int number = cell_number(x, i);
    if (!cr->ok) {
        x->failed++;
        fprintf(stderr, "%snprbench: cell %d (%s): %s: %s\n",
                x->tty ? "\n" : "", number, c->origin,
                npr_cell_status_name(cr->status), cr->error);
    }
    /* The row last: once it is in runs.csv the cell is done, for --resume
     * too (its repetitions went out as they ended: write_rep). */
    if (cr->ok && write_tidy(x->o->dir, number, cr) != 0)
        write_fail(x, "a scorer's file (lines.csv, built.csv, ...)");
    else if (npr_runs_csv_row(x->csv, number, c, cr, x->o->malloc_tuning) !=
             0)
        write_fail(x, "runs.csv");
    if (cr->ok && !x->env.gl_renderer) {
        snprintf(x->gl_strings[0], sizeof x->gl_strings[0], "%s", cr->backend);
        snprintf(x->gl_strings[1], sizeof x->gl_strings[1], "%s",
                 cr->gl_vendor);
        snprintf(x->gl_strings[2], sizeof x->gl_strings[2], "%s",
                 cr->gl_renderer);
        snprintf(x->gl_strings[3], sizeof x->gl_strings[3], "%s",
                 cr->gl_version);
        x->env.backend = x->gl_strings[0];
        x->env.gl_vendor = x->gl_strings[1];
        x->env.gl_renderer = x->gl_strings[2];
        x->env.gl_version = x->gl_strings[3];
    }
    npr_run_summary *s = &summaries[i];
    s->number = number;
    s->status = cr->status;
    snprintf(s->error, sizeof s->error, "%s", cr->error);
    s->fps = cr->fps;
    s->fps_lo = cr->ok ? cr->fps_ci_lo : NAN;
    s->fps_hi = cr->ok ? cr->fps_ci_hi : NAN;
    s->median_ms = cr->ft.median;
    const npr_runs_metrics *m = &cr->scored;
    if (cr->ok && m->has_rmse_ref)
        snprintf(s->rmse, sizeof s->rmse, "%.4f", m->rmse_ref);
    else if (cr->ok && m->has_tone_err)
        snprintf(s->rmse, sizeof s->rmse, "%.4f", m->tone_err);
    if (cr->ok && m->has_line_recall)
        snprintf(s->recall, sizeof s->recall, "%.4f", m->line_recall);
    if (cr->ok && m->has_shower_door)
        snprintf(s->shower_door, sizeof s->shower_door, "%.3f",
                 m->shower_door);
    char spec[8192];
    npr_cell_spec_text(c, spec, sizeof spec);
    x->row_spec[i] = strdup(spec);
    npr_cell_result_free(cr);
    st->written = 1;
    x->cells_done++;
}

/* ---- running the units -------------------------------------------------- */

/* Ctrl-C, SIGTERM and SIGHUP end the run at the end of the round (with
 * --sequential, before the next cell), its rows written; a second one of
 * any stops it at once: the child in flight is killed and the process
 * exits, leaving what was written, every line whole, for --resume. Only
 * async-signal-safe calls here. */
static const int stop_signals[] = {SIGINT, SIGTERM, SIGHUP};
static char stop_now_msg[4400]; /* set before the handler is installed */

static void say(const char *s) { (void)!write(STDERR_FILENO, s, strlen(s)); }

static void on_stop_signal(int sig)
{
    if (interrupted) {
        npr_isolate_kill_in_flight();
        say(stop_now_msg);
        _exit(NPR_EXIT_CELLS);
    }
    interrupted = 1;
    say(sig == SIGINT    ? "\nnprbench: interrupt"
        : sig == SIGTERM ? "\nnprbench: SIGTERM"
                         : "\nnprbench: SIGHUP");
    say(": stopping after this round (or cell); send it again to stop at "
        "once\n");
}

/* --resume: cell i's repetitions from before, taken as done (run_one
 * skips them) and merged into its result. */
static void resume_reps(run_ctx *x, size_t i)
{
    cell_state *st = &x->st[i];
    npr_resumed_cell *rc = x->resumed ? &x->resumed[i] : NULL;
    int max = npr_cell_max_reps(&x->cells->cells[i]);
    for (int r = 0; rc && r < rc->nreps && r < max; r++) {
        npr_unit_merge_resumed(&x->res[i], r, &rc->rep[r]);
        st->round[r] = rc->rep[r].round;
        st->start_s[r] = rc->rep[r].start_s;
        st->recovered = r + 1;
    }
    x->res[i].resumed_reps = st->recovered;
}

/* Prepares cell i before its first unit: result arrays, the model (read
 * once in a child first, when it is a file the runner does not hold) and
 * the derived data. A failure fails the cell. */
static void start_cell(run_ctx *x, size_t i)
{
    const npr_cell *c = &x->cells->cells[i];
    npr_cell_result *cr = &x->res[i];
    cell_state *st = &x->st[i];
    int max = npr_cell_max_reps(c);
    st->started = 1;
    cr->status = NPR_CELL_RUNNING;
    st->round = calloc((size_t)max, sizeof *st->round);
    st->start_s = calloc((size_t)max, sizeof *st->start_s);
    if (!st->round || !st->start_s) {
        snprintf(cr->error, sizeof cr->error, "out of memory");
        st->failed = 1;
    } else if (npr_cell_result_init(cr, c) != 0) {
        st->failed = 1;
    }
    if (!st->failed)
        resume_reps(x, i);
    if (!st->failed &&
        ((!x->o->in_process &&
          !npr_runner_has_model(x->r, c->key[NPR_KEY_MODEL].text) &&
          npr_isolate_probe_model(c, c->opts.cell_timeout, cr) != 0) ||
         npr_cell_prepare(x->r, c, cr) != 0))
        st->failed = 1;
    if (st->failed) {
        cr->status = NPR_CELL_ERROR;
        st->done = 1;
    }
}

/* Runs one unit of cell i in a child (or in process), within what is left
 * of the cell's cell_timeout. Returns 0, or -1 with the cell failed. */
static int run_one(run_ctx *x, size_t i, int rep, int round)
{
    const npr_cell *c = &x->cells->cells[i];
    npr_cell_result *cr = &x->res[i];
    cell_state *st = &x->st[i];
    unit u = {i, rep};
    if (rep >= 0 && rep < st->recovered) { /* done before the resume */
        st->reps = rep + 1;
        return 0;
    }
    progress(x, i, round, rep);
    char save_dir[4300] = "";
    if (c->opts.save != NPR_SAVE_NONE)
        snprintf(save_dir, sizeof save_dir, "%s/frames/cell-%03d", x->o->dir,
                 cell_number(x, i));
    double t0 = npr_now_s();
    double left = c->opts.cell_timeout - st->spent;
    int rc = x->o->in_process
                 ? run_unit_in_process(x->r, c, &u, save_dir, cr, &st->rep_m)
                 : run_unit_isolated(x->r, c, &u, save_dir,
                                     left > 0 ? left : 0.001, cr,
                                     &st->rep_m);
    st->spent += npr_now_s() - t0;
    x->units_done++;
    if (rc != 0) {
        if (cr->status == NPR_CELL_RUNNING)
            cr->status = NPR_CELL_ERROR;
        st->failed = st->done = 1;
        return -1;
    }
    if (rep >= 0) {
        st->round[rep] = round;
        st->start_s[rep] = t0 - x->t0;
        st->reps = rep + 1;
        int number = cell_number(x, i);
        if (write_frames(x->frames, number, cr, rep) != 0)
            write_fail(x, "frames.csv");
        else if (write_rep(x->reps, number, cr, st, rep) != 0)
            write_fail(x, "reps.csv");
    }
    return 0;
}

/* Whether cell i has all the repetitions it wants: repeat= of them, or for
 * repeat=auto, when npr_auto_done says the median's interval is narrow
 * enough (or repeat_max is reached). */
static void update_done(run_ctx *x, size_t i)
{
    const npr_cell *c = &x->cells->cells[i];
    cell_state *st = &x->st[i];
    if (st->done)
        return;
    if (c->opts.repeat != NPR_REPEAT_AUTO) {
        st->done = st->reps >= c->opts.repeat;
        return;
    }
    double *med = malloc(((size_t)st->reps + 1) * sizeof *med);
    npr_cell_result *cr = &x->res[i];
    for (int r = 0; med && r < st->reps; r++)
        if (npr_median_of_copy(cr->rep_ms[r], (size_t)cr->rep_frames[r],
                               &med[r]) != 0) {
            free(med);
            med = NULL;
        }
    int rc = med ? npr_auto_done(med, (size_t)st->reps,
                                 c->opts.target, NPR_REPEAT_AUTO_MIN, (size_t)npr_cell_max_reps(c),
                                 &st->capped)
                 : -1;
    free(med);
    if (rc < 0) {
        snprintf(cr->error, sizeof cr->error, "out of memory");
        cr->status = NPR_CELL_ERROR;
        st->failed = 1;
    }
    st->done = rc != 0;
    if (!st->done && st->reps >= NPR_REPEAT_AUTO_MIN)
        x->units++; /* one more repetition than the estimate had */
}

/* Cell i wants nothing more: its capture pass (unless it failed or the run
 * was interrupted), its statistics, and its row. */
static void finish_cell(run_ctx *x, size_t i, int cut_short)
{
    const npr_cell *c = &x->cells->cells[i];
    npr_cell_result *cr = &x->res[i];
    cell_state *st = &x->st[i];
    if (!st->failed && !cut_short && c->opts.captures > 0)
        run_one(x, i, CAPTURE_UNIT, 0);
    if (!st->failed) {
        cr->repeats = st->reps;
        cr->auto_capped = c->opts.repeat == NPR_REPEAT_AUTO
                              ? st->capped
                              : -1;
        if (npr_cell_result_finish(c, cr) != 0)
            cr->status = NPR_CELL_ERROR;
        else if (cut_short)
            cr->status = NPR_CELL_INTERRUPTED;
    }
    write_cell(x, i);
}

/* --sequential: each cell's repetitions, then its capture pass and row,
 * before the next cell; Ctrl-C stops before the next cell. */
static void run_sequential(run_ctx *x)
{
    for (size_t i = 0; i < x->cells->count && !interrupted; i++) {
        if (x->st[i].kept)
            continue; /* --resume: its row stands */
        start_cell(x, i);
        while (!x->st[i].done) {
            run_one(x, i, x->st[i].reps, 0);
            update_done(x, i);
        }
        finish_cell(x, i, 0);
    }
}

/* --resume: a round's visit to cell i, whose row from before stands. It
 * takes the round the cell took then, so that the rounds' orders are the
 * ones the seed gave: a repetition it had, or the failure its row
 * records; it wants no more once it has all it had (its row written at
 * the end of that round). */
static void keep_step(run_ctx *x, size_t i)
{
    const npr_cell *c = &x->cells->cells[i];
    cell_state *st = &x->st[i];
    if (st->reps < st->recovered)
        st->reps++;
    else
        st->done = 1; /* it failed here */
    if (c->opts.repeat != NPR_REPEAT_AUTO ? st->reps >= c->opts.repeat
                                          : x->resumed[i].kept_ok &&
                                                st->reps >= st->recovered)
        st->done = 1;
}

/* Rounds: each round runs one repetition of every cell that wants one, in
 * a fresh order shuffled from the run's seed; a cell's capture pass and
 * row follow the round in which it got its last repetition. Ctrl-C stops
 * at the end of the round: cells with 2 or more repetitions by then get
 * their rows, marked interrupted. */
static void run_rounds(run_ctx *x)
{
    size_t n = x->cells->count;
    size_t *order = malloc((n + 1) * sizeof *order);
    uint64_t seed = x->o->interleave_seed;
    if (!order) {
        fprintf(stderr, "nprbench: out of memory\n");
        snprintf(x->write_error, sizeof x->write_error,
                 "into %s failed: out of memory before the first round",
                 x->o->dir);
        x->write_failed = 1;
        return;
    }
    for (int round = 1;; round++) {
        size_t m = 0;
        for (size_t i = 0; i < n; i++)
            if (!x->st[i].done)
                order[m++] = i;
        if (m == 0)
            break;
        npr_shuffle(order, m, &seed);
        for (size_t k = 0; k < m; k++) {
            size_t i = order[k];
            if (x->st[i].kept) {
                keep_step(x, i);
                continue;
            }
            if (!x->st[i].started)
                start_cell(x, i);
            if (x->st[i].failed || run_one(x, i, x->st[i].reps, round) != 0) {
                x->units_done += expected_units(&x->cells->cells[i]);
                finish_cell(x, i, 0); /* its row says why */
            }
        }
        /* rows in cell order, whatever order the round ran in */
        for (size_t i = 0; i < n; i++) {
            if (x->st[i].written || !x->st[i].started)
                continue;
            update_done(x, i);
            if (x->st[i].done)
                finish_cell(x, i, 0);
        }
        if (interrupted)
            break;
    }
    for (size_t i = 0; interrupted && i < n; i++)
        if (!x->st[i].written && x->st[i].reps >= 2)
            finish_cell(x, i, 1);
    free(order);
}

/* Opens runs.csv, frames.csv and reps.csv with their headers; with
 * --resume, after what npr_resume_load kept of them. */
static int open_outputs(run_ctx *x)
{
    char path[4200];
    const char *dir = x->o->dir, *mode = x->o->resume ? "a" : "w";
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    x->csv = fopen(path, mode);
    snprintf(path, sizeof path, "%s/frames.csv", dir);
    x->frames = fopen(path, mode);
    snprintf(path, sizeof path, "%s/reps.csv", dir);
    x->reps = fopen(path, mode);
    FILE *f[3] = {x->csv, x->frames, x->reps};
    for (int k = 0; x->o->resume && k < 3; k++)
        if (f[k] && fseek(f[k], 0, SEEK_END) != 0) /* npr_csv_commit's start */
            f[k] = NULL;
    if (x->o->resume && f[0] && f[1] && f[2])
        return 0;
    /* Big buffers: each row reaches the file in one write at its flush, so
     * even kill -9 leaves whole rows. */
    if (x->csv)
        setvbuf(x->csv, NULL, _IOFBF, 1 << 16);
    if (x->frames)
        setvbuf(x->frames, NULL, _IOFBF, 1 << 20);
    if (x->o->resume || !x->csv || !x->frames || !x->reps ||
        npr_runs_csv_header(x->csv) != 0 ||
        fprintf(x->frames, "cell,repetition,frame,ms\n") < 0 ||
        fprintf(x->reps, "%s\n", npr_reps_csv_header) < 0 ||
        fflush(x->frames) != 0 || fflush(x->reps) != 0) {
        fprintf(stderr, "nprbench: cannot write into %s: %s\n", dir,
                strerror(errno));
        return -1;
    }
    return 0;
}

static int close_outputs(run_ctx *x)
{
    int bad = 0;
    FILE *f[3] = {x->csv, x->frames, x->reps};
    static const char *const name[3] = {"runs.csv", "frames.csv",
                                        "reps.csv"};
    for (int k = 0; k < 3; k++)
        if (f[k] && fclose(f[k]) != 0) {
            write_fail(x, name[k]);
            bad = 1;
        }
    x->csv = x->frames = x->reps = NULL;
    return bad ? -1 : 0;
}

static void free_ctx(run_ctx *x)
{
    for (size_t i = 0; i < x->cells->count; i++) {
        if (x->res)
            npr_cell_result_free(&x->res[i]);
        if (x->st) {
            free(x->st[i].round);
            free(x->st[i].start_s);
        }
        if (x->row_spec)
            free(x->row_spec[i]);
    }
    npr_runner_destroy(x->r);
    npr_resume_free(x->resumed, x->cells->count);
    free(x->res);
    free(x->st);
    free(x->row_spec);
    npr_cell_files_free(x->files, x->env.file_count);
    free(summaries);
    summaries = NULL;
}

/* The plugins loaded, for env.json. */
static void env_plugins(npr_env_info *env)
{
    static const char *paths[NPR_PLUGINS_MAX], *hashes[NPR_PLUGINS_MAX];
    env->plugins = npr_plugin_count();
    for (int i = 0; i < env->plugins; i++) {
        paths[i] = npr_plugin_path(i);
        hashes[i] = npr_plugin_hash(i);
    }
    env->plugin_paths = paths;
    env->plugin_hashes = hashes;
}

int npr_run_cells(const npr_cell_list *cells, const npr_run_opts *o)
{
    run_ctx x = {.cells = cells, .o = o, .tty = isatty(STDERR_FILENO)};
    interrupted = 0;
    char runs_path[4200], env_path[4200];
    snprintf(runs_path, sizeof runs_path, "%s/runs.csv", o->dir);
    snprintf(env_path, sizeof env_path, "%s/env.json", o->dir);
    char err[4600];
    if (o->resume && npr_resume_load(o->dir, o->numbers, cells->count,
                                     &x.resumed, err, sizeof err) != 0) {
        fprintf(stderr, "nprbench: cannot resume: %s\n", err);
        return NPR_EXIT_OUTPUT;
    }
    if (open_outputs(&x) != 0) {
        close_outputs(&x);
        return NPR_EXIT_OUTPUT;
    }
    /* env.json now, so that even an interrupted run has it, and again at
     * the end with the GL strings of the first cell that ran. */
    char now[NPR_ENV_TIME_LEN];
    npr_env_format_time(time(NULL), now);
    x.env = (npr_env_info){.argc = o->argc, .argv = o->argv,
                           .malloc_tuning = o->malloc_tuning,
                           .start_time = o->resume ? o->start_time : now,
                           .resumes = o->resumes,
                           .resume_time = o->resume ? now : NULL,
                           .resume_forced = o->resume_forced,
                           .shard = o->shard,
                           .cells_total = o->cells_total,
                           .suite_digest = o->suite_digest,
                           .schedule = o->interleave ? "rounds" : "sequential",
                           .schedule_seed = o->interleave_seed};
    env_plugins(&x.env);
    /* the shaders' hashes as the run starts: what its cells will time */
    long nfiles = npr_cell_files(cells, o->numbers, &x.files);
    x.env.files = x.files;
    x.env.file_count = nfiles > 0 ? (size_t)nfiles : 0;
    if (npr_env_write(env_path, &x.env) != 0)
        write_fail(&x, "env.json");

    size_t n = cells->count;
    x.r = npr_runner_create();
    x.res = calloc(n + 1, sizeof *x.res);
    x.st = calloc(n + 1, sizeof *x.st);
    x.row_spec = calloc(n + 1, sizeof *x.row_spec);
    summaries = calloc(n + 1, sizeof *summaries);
    if (!x.r || !x.res || !x.st || !x.row_spec || !summaries) {
        fprintf(stderr, "nprbench: out of memory\n");
        close_outputs(&x);
        free_ctx(&x);
        return NPR_EXIT_OUTPUT;
    }
    for (size_t i = 0; i < n; i++) {
        size_t want = expected_units(&cells->cells[i]);
        const npr_resumed_cell *rc = x.resumed ? &x.resumed[i] : NULL;
        if (rc && rc->kept) { /* its row stands: nothing of it runs */
            x.st[i].kept = x.st[i].started = x.st[i].written = 1;
            x.st[i].recovered = rc->nreps;
            x.cells_done++;
            x.failed += !rc->kept_ok;
            want = 0;
        } else if (rc) { /* the repetitions it has are not to run again */
            size_t reps = want - (cells->cells[i].opts.captures > 0);
            size_t had = (size_t)rc->nreps;
            want -= had < reps ? had : reps;
        }
        x.units += want;
    }

    /* The message a second signal leaves, made now: the handler may only
     * write it (on_stop_signal). */
    snprintf(stop_now_msg, sizeof stop_now_msg, "nprbench: stopped at once; "
             "every line written is whole: continue with nprbench run "
             "--resume %s\n", o->dir);
    struct sigaction sa = {0}, old_sa[3];
    sa.sa_handler = on_stop_signal;
    sa.sa_flags = SA_RESTART; /* a write is finished, not failed (EINTR) */
    sigemptyset(&sa.sa_mask);
    for (int k = 0; k < 3; k++)
        sigaddset(&sa.sa_mask, stop_signals[k]);
    for (int k = 0; k < 3; k++)
        sigaction(stop_signals[k], &sa, &old_sa[k]);
    x.t0 = npr_now_s();
    if (o->interleave)
        run_rounds(&x);
    else
        run_sequential(&x);
    for (int k = 0; k < 3; k++)
        sigaction(stop_signals[k], &old_sa[k], NULL);
    if (x.tty)
        fprintf(stderr, "\r\033[K");
    fprintf(stderr, "%zu of %zu cells in %.1fs\n", x.cells_done, n,
            npr_now_s() - x.t0);
    close_outputs(&x);
    if (!x.write_failed && npr_pareto_fill(o->dir) != 0)
        fprintf(stderr, "nprbench: could not fill the pareto column of %s\n",
                runs_path);
    if (npr_env_write(env_path, &x.env) != 0)
        write_fail(&x, "env.json");
    npr_run_table(cells, x.row_spec, summaries, o->dir);
    printf("\nresults: %s\n", runs_path);
    /* the report reads back what was written; it failing loses nothing */
    if (!x.write_failed && npr_report_write(o->dir, NULL, stderr) == 0)
        printf("report: %s/report/index.html\n", o->dir);
    int failed = x.failed, write_failed = x.write_failed;
    char write_error[sizeof x.write_error];
    snprintf(write_error, sizeof write_error, "%s", x.write_error);
    size_t done = x.cells_done;
    free_ctx(&x);
    if (write_failed) {
        fprintf(stderr, "nprbench: writing %s\n", write_error);
        return NPR_EXIT_OUTPUT;
    }
    if (interrupted && done < n) {
        fprintf(stderr, "nprbench: interrupted: %zu of %zu cells not run; "
                "the rows of those that ran are in %s\n", n - done, n,
                runs_path);
        return NPR_EXIT_CELLS;
    }
    if (interrupted) {
        fprintf(stderr, "nprbench: interrupted: rows marked interrupted "
                "have fewer repetitions than asked for\n");
        return NPR_EXIT_CELLS;
    }
    if (failed)
        fprintf(stderr, "nprbench: %d of %zu cells failed; their rows in "
                "runs.csv say why\n", failed, n);
    return failed ? NPR_EXIT_CELLS : NPR_EXIT_OK;
}
