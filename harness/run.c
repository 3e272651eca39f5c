#include "run.h"

#ifdef NPR_SANITIZE
#include <sanitizer/lsan_interface.h>
#endif

#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "capture.h"
#include "csv.h"
#include "env.h"
#include "model.h"
#include "pareto.h"
#include "runner.h"
#include "report.h"
#include "runs_csv.h"

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec / 1e9;
}

/* ---- progress and the closing table ---------------------------------- */

typedef struct progress_state {
    int tty;
    size_t done_units, units;
    double t0;
} progress_state;

/* One progress line: rewritten on a terminal, plain lines otherwise. The
 * estimate assumes the units left cost what the ones done did. */
static void progress(progress_state *p, size_t index, size_t count,
                     const npr_cell *c, int rep, int reps)
{
    const npr_variant *s = c->variant[NPR_KIND_SHADE];
    const npr_variant *l = c->variant[NPR_KIND_LINES];
    double elapsed = wall_s() - p->t0;
    char eta[32] = "?", what[48];
    if (p->done_units > 0)
        snprintf(eta, sizeof eta, "%.0fs",
                 elapsed / p->done_units * (double)(p->units - p->done_units));
    if (rep >= 0)
        snprintf(what, sizeof what, "repetition %d/%d", rep + 1, reps);
    else
        snprintf(what, sizeof what, "capture pass");
    fprintf(stderr, "%s[cell %zu/%zu, %s] model=%s shade=%s lines=%s "
            "backend=%s size=%s  elapsed %.0fs, about %s left%s",
            p->tty ? "\r\033[K" : "", index + 1, count, what,
            c->key[NPR_KEY_MODEL].text, s ? s->name : "none",
            l ? l->name : "none", c->key[NPR_KEY_BACKEND].text,
            c->key[NPR_KEY_SIZE].text, elapsed, eta, p->tty ? "" : "\n");
    fflush(stderr);
}

typedef struct summary {
    char model[48], shade[24], lines[24], backend[20], size[16];
    char status[16], error[120];
    double fps, median_ms;
    char rmse[16], shower_door[16], recall[16]; /* "" when not measured */
    int number;          /* the cell's number in the whole suite */
} summary;

/* The closing table: the accuracy of shading cells is rmse_ref, that of
 * line cells sil_recall. */
static void print_table(const summary *rows, size_t n)
{
    printf("%-4s %-12s %-13s %-21s %-16s %-9s %8s %9s %8s %6s %7s  %s\n",
           "cell", "model", "shade", "lines", "backend", "size", "fps",
           "median_ms", "rmse_ref", "recall", "shower", "status");
    for (size_t i = 0; i < n; i++) {
        const summary *r = &rows[i];
        if (!r->status[0])
            continue; /* not run: interrupted */
        if (strcmp(r->status, "ok") == 0)
            printf("%-4zu %-12s %-13s %-21s %-16s %-9s %8.1f %9.3f %8s %6s "
                   "%7s  ok\n", (size_t)r->number, r->model, r->shade, r->lines,
                   r->backend, r->size, r->fps, r->median_ms, r->rmse,
                   r->recall, r->shower_door);
        else
            printf("%-4zu %-12s %-13s %-21s %-16s %-9s %8s %9s %8s %6s %7s  "
                   "%s: %s\n", (size_t)r->number, r->model, r->shade, r->lines,
                   r->backend, r->size, "-", "-", "", "", "", r->status,
                   r->error);
    }
}

/* ---- the schedule ---------------------------------------------------- */

enum { CAPTURE_UNIT = -1 };

typedef struct unit {
    size_t cell;
    int rep; /* a repetition, or CAPTURE_UNIT */
} unit;

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* Each cell's repetitions, then its capture pass; with interleave, the
 * repetitions of all cells shuffled (seeded) and each capture pass placed
 * right after its cell's last repetition. Returns the unit count, or 0 on
 * OOM. */
static size_t make_schedule(const npr_cell_list *cells, int interleave,
                            unsigned seed, unit **out)
{
    size_t n = 0;
    for (size_t i = 0; i < cells->count; i++)
        n += (size_t)cells->cells[i].key[NPR_KEY_REPEAT].i +
             (cells->cells[i].key[NPR_KEY_CAPTURES].i > 0);
    unit *reps = malloc((n + 1) * sizeof *reps);
    unit *u = malloc((n + 1) * sizeof *u);
    if (!reps || !u) {
        free(reps);
        free(u);
        return 0;
    }
    size_t nr = 0, k = 0;
    for (size_t i = 0; i < cells->count; i++)
        for (int r = 0; r < cells->cells[i].key[NPR_KEY_REPEAT].i; r++)
            reps[nr++] = (unit){i, r};
    if (interleave) {
        uint64_t s = seed;
        for (size_t i = nr; i > 1; i--) { /* Fisher-Yates */
            size_t j = (size_t)(splitmix64(&s) % i);
            unit t = reps[i - 1];
            reps[i - 1] = reps[j];
            reps[j] = t;
        }
    }
    /* A cell's capture pass goes after its last repetition. */
    for (size_t i = 0; i < nr; i++) {
        u[k++] = reps[i];
        size_t c = reps[i].cell;
        int last = 1;
        for (size_t j = i + 1; j < nr && last; j++)
            last = reps[j].cell != c;
        if (last && cells->cells[c].key[NPR_KEY_CAPTURES].i > 0)
            u[k++] = (unit){c, CAPTURE_UNIT};
    }
    free(reps);
    *out = u;
    return k;
}

/* ---- one unit in a child --------------------------------------------- */

/* What a child sends back: the result's plain fields, then for a
 * repetition its frame times. */
typedef struct reply {
    npr_cell_result res; /* pointers are meaningless here */
    int frames;
} reply;

static int write_all(int fd, const void *p, size_t n)
{
    const char *c = p;
    while (n > 0) {
        ssize_t w = write(fd, c, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        c += w;
        n -= (size_t)w;
    }
    return 0;
}

/* Reads n bytes before `deadline` (wall_s). Returns 0, -1 on EOF or
 * error, -2 on timeout. */
static int read_all(int fd, void *p, size_t n, double deadline)
{
    char *c = p;
    while (n > 0) {
        double left = deadline - wall_s();
        if (left <= 0)
            return -2;
        struct pollfd pfd = {fd, POLLIN, 0};
        int rc = poll(&pfd, 1, (int)(left * 1000) + 1);
        if (rc < 0 && errno == EINTR)
            continue;
        if (rc == 0)
            return -2;
        ssize_t r = read(fd, c, n);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return -1;
        c += r;
        n -= (size_t)r;
    }
    return 0;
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

static void merge_fields(npr_cell_result *cell, const npr_cell_result *u,
                         const unit *un, double *ms, int frames);

/* Merges a unit's result into the cell's. */
static void merge(npr_cell_result *cell, const npr_cell_result *u,
                  const unit *un, double *ms, int frames)
{
    /* A repetition's fps from its frame times: the child's rep_fps array
     * lived in the child's memory. */
    double total = 0.0;
    for (int i = 0; i < frames; i++)
        total += ms[i];
    if (un->rep >= 0)
        cell->rep_fps[un->rep] = total > 0.0 ? frames / (total / 1e3) : 0.0;
    merge_fields(cell, u, un, ms, frames);
}

static void merge_fields(npr_cell_result *cell, const npr_cell_result *u,
                         const unit *un, double *ms, int frames)
{
    if (!cell->backend[0]) {
        memcpy(cell->backend, u->backend, sizeof cell->backend);
        memcpy(cell->gl_vendor, u->gl_vendor, sizeof cell->gl_vendor);
        memcpy(cell->gl_renderer, u->gl_renderer, sizeof cell->gl_renderer);
        memcpy(cell->gl_version, u->gl_version, sizeof cell->gl_version);
        cell->setup_ms = u->setup_ms;
    }
    /* The most any unit's process held (buffers grow with the frames). */
    if (u->gpu_bytes > cell->gpu_bytes)
        cell->gpu_bytes = u->gpu_bytes;
    if (u->tex_bytes > cell->tex_bytes)
        cell->tex_bytes = u->tex_bytes;
    if (un->rep >= 0) {
        free(cell->rep_ms[un->rep]);
        cell->rep_ms[un->rep] = ms;
        cell->rep_frames[un->rep] = frames;
        cell->gpu_ms_sum += u->gpu_ms_sum;
        cell->gpu_frames += u->gpu_frames;
        cell->cpu_ms_sum += u->cpu_ms_sum;
        cell->cpu_frames += u->cpu_frames;
        cell->tested_sum += u->tested_sum;
        cell->tested_frames += u->tested_frames;
        return;
    }
    cell->has_stability = u->has_stability;
    cell->has_line_pop = u->has_line_pop;
    cell->has_ref = u->has_ref;
    cell->has_sil = u->has_sil;
    cell->has_nan = u->has_nan;
    cell->nan_pixels = u->nan_pixels;
    cell->sil_precision = u->sil_precision;
    cell->sil_recall = u->sil_recall;
    cell->flicker = u->flicker;
    cell->static_diff = u->static_diff;
    cell->shower_door = u->shower_door;
    cell->flicker_tone = u->flicker_tone;
    cell->line_pop = u->line_pop;
    cell->rmse_ref = u->rmse_ref;
    cell->psnr_ref = u->psnr_ref;
    cell->maxerr_ref = u->maxerr_ref;
    cell->fail_pct_ref = u->fail_pct_ref;
    cell->captures = u->captures;
}

static const char *signal_name(int sig)
{
    const char *s = strsignal(sig);
    return s ? s : "unknown signal";
}

/* Forks a child with a pipe to the parent: fds[1] is the child's end,
 * fds[0] the parent's (each closes the other). In the child, Ctrl-C is
 * the parent's to act on, a fault kills it whatever handlers the parent
 * installed, and it leaves no core file. Returns the pid (0 in the child),
 * or -1 with cell's error set. */
static pid_t fork_child(int fds[2], npr_cell_result *cell)
{
    if (pipe(fds) != 0) {
        snprintf(cell->error, sizeof cell->error, "pipe: %s", strerror(errno));
        return -1;
    }
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        snprintf(cell->error, sizeof cell->error, "fork: %s", strerror(errno));
        close(fds[0]);
        close(fds[1]);
        return -1;
    }
    if (pid == 0) {
        signal(SIGINT, SIG_IGN);
        static const int faults[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL,
                                     SIGABRT};
        for (size_t i = 0; i < sizeof faults / sizeof faults[0]; i++)
            signal(faults[i], SIG_DFL);
        struct rlimit no_core = {0, 0};
        setrlimit(RLIMIT_CORE, &no_core);
        close(fds[0]);
    } else {
        close(fds[1]);
    }
    return pid;
}

/* Runs a unit in a child process with `seconds` to finish. On success the
 * reply is merged into cell; otherwise cell gets status and error. */
static int run_unit_isolated(npr_runner *r, const npr_cell *c, const unit *u,
                             const char *save_dir, double seconds,
                             npr_cell_result *cell)
{
    int fds[2];
    pid_t pid = fork_child(fds, cell);
    if (pid < 0)
        return -1;
    if (pid == 0) {
        reply rp;
        double *ms;
        int rc = do_unit(r, c, u, save_dir, &rp.res, &ms, &rp.frames);
        rp.res.ok = rc == 0;
        if (write_all(fds[1], &rp, sizeof rp) != 0 ||
            (rp.frames && write_all(fds[1], ms, (size_t)rp.frames *
                                                     sizeof(double)) != 0))
            _exit(1);
#ifdef NPR_SANITIZE
        /* _exit skips LeakSanitizer's check at exit: what the cell left
         * allocated is checked here instead (the runner's models are still
         * reachable, so only the cell's own leaks show). */
        free(ms);
        __lsan_do_recoverable_leak_check();
#endif
        _exit(0);
    }
    double deadline = wall_s() + seconds;
    reply rp;
    int rc = read_all(fds[0], &rp, sizeof rp, deadline);
    double *ms = NULL;
    if (rc == 0 && rp.frames > 0) {
        ms = malloc((size_t)rp.frames * sizeof *ms);
        rc = ms ? read_all(fds[0], ms, (size_t)rp.frames * sizeof *ms,
                           deadline)
                : -1;
    }
    if (rc == -2)
        kill(pid, SIGKILL);
    close(fds[0]);
    int wstatus = 0;
    while (waitpid(pid, &wstatus, 0) < 0 && errno == EINTR)
        ;
    if (rc == -2) {
        free(ms);
        snprintf(cell->status, sizeof cell->status, "timeout");
        snprintf(cell->error, sizeof cell->error, "no result within "
                 "cell_timeout=%gs; the cell's process was killed", seconds);
        return -1;
    }
    if (rc != 0) {
        free(ms);
        snprintf(cell->status, sizeof cell->status, "crashed");
        if (WIFSIGNALED(wstatus))
            snprintf(cell->error, sizeof cell->error, "the cell's process "
                     "died of signal %d (%s)", WTERMSIG(wstatus),
                     signal_name(WTERMSIG(wstatus)));
        else
            snprintf(cell->error, sizeof cell->error, "the cell's process "
                     "exited with status %d without a result",
                     WEXITSTATUS(wstatus));
        return -1;
    }
    if (!rp.res.ok) {
        free(ms);
        snprintf(cell->error, sizeof cell->error, "%s", rp.res.error);
        if (rp.res.backend[0])
            memcpy(cell->backend, rp.res.backend, sizeof cell->backend);
        return -1;
    }
    merge(cell, &rp.res, u, ms, rp.frames);
    return 0;
}

/* Reads a model file once in a child process before the parent loads it
 * (only while the runner does not hold it already).
 * The parent loads each model for all the children of its cells, so a
 * file that makes assimp abort (an ai_assert on a PLY cut short in its
 * vertex list) or loop would otherwise end or hang the whole run. A load
 * that succeeds fills the mesh cache, so the parent's own load that
 * follows reads the cache. Generated models are not probed. Returns 0, or
 * -1 with cell's error set. */
static int probe_model_isolated(const npr_cell *c, double seconds,
                                npr_cell_result *cell)
{
    const char *name = c->key[NPR_KEY_MODEL].text;
    const npr_model_info *info = npr_model_find(name);
    if (info && info->generate)
        return 0;
    int fds[2];
    pid_t pid = fork_child(fds, cell);
    if (pid < 0)
        return -1;
    if (pid == 0) {
        npr_mesh m;
        char err[sizeof cell->error];
        if (npr_model_load(name, &m, err, sizeof err) == 0)
            _exit(0);
        write_all(fds[1], err, strlen(err));
        _exit(1);
    }
    double deadline = wall_s() + seconds;
    char msg[sizeof cell->error];
    size_t got = 0;
    int timed_out = 0;
    for (;;) {
        double left = deadline - wall_s();
        struct pollfd pfd = {fds[0], POLLIN, 0};
        int rc = left > 0 ? poll(&pfd, 1, (int)(left * 1000) + 1) : 0;
        if (rc < 0 && errno == EINTR)
            continue;
        if (rc == 0) {
            timed_out = 1;
            break;
        }
        ssize_t r = read(fds[0], msg + got, sizeof msg - 1 - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            break;
        got += (size_t)r;
        if (got == sizeof msg - 1)
            break;
    }
    msg[got] = '\0';
    close(fds[0]);
    if (timed_out)
        kill(pid, SIGKILL);
    int wstatus = 0;
    while (waitpid(pid, &wstatus, 0) < 0 && errno == EINTR)
        ;
    if (timed_out) {
        snprintf(cell->error, sizeof cell->error, "%s: reading the model "
                 "took longer than cell_timeout=%gs; its process was killed",
                 name, seconds);
        return -1;
    }
    if (WIFSIGNALED(wstatus)) {
        snprintf(cell->error, sizeof cell->error, "%s: reading the model "
                 "killed its process with signal %d (%s): the file is "
                 "broken in a way the importer does not report", name,
                 WTERMSIG(wstatus), signal_name(WTERMSIG(wstatus)));
        return -1;
    }
    if (WEXITSTATUS(wstatus) != 0) {
        snprintf(cell->error, sizeof cell->error, "%s",
                 got ? msg : "the model's process failed without a message");
        return -1;
    }
    return 0;
}

static int run_unit_in_process(npr_runner *r, const npr_cell *c,
                               const unit *u, const char *save_dir,
                               npr_cell_result *cell)
{
    npr_cell_result res;
    double *ms;
    int frames;
    int rc = do_unit(r, c, u, save_dir, &res, &ms, &frames);
    if (rc != 0)
        snprintf(cell->error, sizeof cell->error, "%s", res.error);
    else
        merge(cell, &res, u, ms, frames);
    npr_cell_result_free(&res);
    return rc;
}

/* ---- writing --------------------------------------------------------- */

static int write_frames(FILE *f, int index, const npr_cell_result *res)
{
    char cell[16], rep[16], frame[16], ms[32];
    const char *v[4] = {cell, rep, frame, ms};
    snprintf(cell, sizeof cell, "%d", index);
    for (int r = 0; r < res->repeats; r++)
        for (int i = 0; i < res->rep_frames[r]; i++) {
            snprintf(rep, sizeof rep, "%d", r + 1);
            snprintf(frame, sizeof frame, "%d", i);
            snprintf(ms, sizeof ms, "%.6f", res->rep_ms[r][i]);
            /* Plain numbers: no quoting needed; one flush a cell. */
            fprintf(f, "%s,%s,%s,%s\n", v[0], v[1], v[2], v[3]);
        }
    return fflush(f) == 0 && !ferror(f) ? 0 : -1;
}

static volatile sig_atomic_t interrupted;

static void on_sigint(int sig)
{
    (void)sig;
    interrupted = 1;
}

int npr_run_cells(const npr_cell_list *cells, const npr_run_opts *o)
{
    char runs_path[4200], frames_path[4200], env_path[4200];
    snprintf(runs_path, sizeof runs_path, "%s/runs.csv", o->dir);
    snprintf(frames_path, sizeof frames_path, "%s/frames.csv", o->dir);
    snprintf(env_path, sizeof env_path, "%s/env.json", o->dir);
    FILE *csv = fopen(runs_path, "w");
    FILE *frames = fopen(frames_path, "w");
    /* Big buffers: each row reaches the file in one write at its flush, so
     * even kill -9 leaves whole rows. */
    if (csv)
        setvbuf(csv, NULL, _IOFBF, 1 << 16);
    if (frames)
        setvbuf(frames, NULL, _IOFBF, 1 << 20);
    if (!csv || !frames || npr_runs_csv_header(csv) != 0 ||
        fprintf(frames, "cell,repetition,frame,ms\n") < 0) {
        fprintf(stderr, "nprbench: cannot write into %s: %s\n", o->dir,
                strerror(errno));
        if (csv)
            fclose(csv);
        if (frames)
            fclose(frames);
        return 3;
    }
    fflush(frames);
    /* env.json now, so that even an interrupted run has it, and again at
     * the end with the GL strings of the first cell that ran. */
    char start[NPR_ENV_TIME_LEN], gl_strings[4][256] = {{0}};
    npr_env_format_time(time(NULL), start);
    npr_env_info env = {.argc = o->argc, .argv = o->argv,
                        .malloc_tuning = o->malloc_tuning,
                        .start_time = start, .shard = o->shard,
                        .cells_total = o->cells_total,
                        .suite_digest = o->suite_digest};
    npr_env_write(env_path, &env);

    npr_runner *r = npr_runner_create();
    summary *rows = calloc(cells->count + 1, sizeof *rows);
    npr_cell_result *res = calloc(cells->count + 1, sizeof *res);
    int *units_left = calloc(cells->count + 1, sizeof *units_left);
    double *spent = calloc(cells->count + 1, sizeof *spent);
    unit *sched = NULL;
    size_t nunits = make_schedule(cells, o->interleave, o->interleave_seed,
                                  &sched);
    if (!r || !rows || !res || !units_left || !spent ||
        (nunits == 0 && cells->count > 0)) {
        fprintf(stderr, "nprbench: out of memory\n");
        fclose(csv);
        fclose(frames);
        npr_runner_destroy(r);
        free(rows);
        free(res);
        free(units_left);
        free(spent);
        free(sched);
        return 3;
    }
    for (size_t u = 0; u < nunits; u++)
        units_left[sched[u].cell]++;

    struct sigaction sa = {0}, old_sa;
    sa.sa_handler = on_sigint;
    sigaction(SIGINT, &sa, &old_sa);
    interrupted = 0;

    progress_state ps = {.tty = isatty(STDERR_FILENO), .units = nunits,
                         .t0 = wall_s()};
    int failed = 0, write_failed = 0;
    size_t cells_done = 0;
    for (size_t k = 0; k < nunits; k++) {
        const unit *u = &sched[k];
        const npr_cell *c = &cells->cells[u->cell];
        npr_cell_result *cr = &res[u->cell];
        /* Shards number their cells as the whole suite does. */
        int number = o->numbers ? o->numbers[u->cell] : (int)u->cell + 1;
        int first = cr->repeats == 0 && !cr->status[0];
        if (first) {
            if (interrupted)
                break; /* stop between cells, never inside one */
            snprintf(cr->status, sizeof cr->status, "running");
            if (npr_cell_result_init(cr, c) != 0 ||
                (!o->in_process &&
                 !npr_runner_has_model(r, c->key[NPR_KEY_MODEL].text) &&
                 probe_model_isolated(c, c->key[NPR_KEY_CELL_TIMEOUT].f,
                                      cr) != 0) ||
                npr_cell_prepare(r, c, cr) != 0)
                snprintf(cr->status, sizeof cr->status, "error");
        }
        int failed_already = strcmp(cr->status, "running") != 0;
        if (!failed_already) {
            progress(&ps, u->cell, cells->count, c, u->rep,
                     (int)c->key[NPR_KEY_REPEAT].i);
            char save_dir[4300] = "";
            if (c->key[NPR_KEY_SAVE].i != NPR_SAVE_NONE)
                snprintf(save_dir, sizeof save_dir, "%s/frames/cell-%03d",
                         o->dir, number);
            double t0 = wall_s();
            double left = c->key[NPR_KEY_CELL_TIMEOUT].f - spent[u->cell];
            int rc = o->in_process
                         ? run_unit_in_process(r, c, u, save_dir, cr)
                         : run_unit_isolated(r, c, u, save_dir,
                                             left > 0 ? left : 0.001, cr);
            spent[u->cell] += wall_s() - t0;
            if (rc != 0 && strcmp(cr->status, "running") == 0)
                snprintf(cr->status, sizeof cr->status, "error");
        }
        ps.done_units++;
        if (--units_left[u->cell] > 0)
            continue; /* a failed cell's remaining units are skipped */

        /* The cell is complete: its row goes out now. */
        if (strcmp(cr->status, "running") == 0 &&
            npr_cell_result_finish(c, cr) != 0)
            snprintf(cr->status, sizeof cr->status, "error");
        if (!cr->ok) {
            failed++;
            fprintf(stderr, "%snprbench: cell %zu (%s): %s: %s\n",
                    ps.tty ? "\n" : "", (size_t)number, c->origin, cr->status,
                    cr->error);
        }
        if (npr_runs_csv_row(csv, number, c, cr, o->malloc_tuning) !=
                0 ||
            (cr->ok && write_frames(frames, number, cr) != 0))
            write_failed = 1;
        if (cr->ok && !env.gl_renderer) {
            snprintf(gl_strings[0], sizeof gl_strings[0], "%s", cr->backend);
            snprintf(gl_strings[1], sizeof gl_strings[1], "%s", cr->gl_vendor);
            snprintf(gl_strings[2], sizeof gl_strings[2], "%s",
                     cr->gl_renderer);
            snprintf(gl_strings[3], sizeof gl_strings[3], "%s",
                     cr->gl_version);
            env.backend = gl_strings[0];
            env.gl_vendor = gl_strings[1];
            env.gl_renderer = gl_strings[2];
            env.gl_version = gl_strings[3];
        }
        summary *s = &rows[u->cell];
        s->number = number;
        const npr_variant *sv = c->variant[NPR_KIND_SHADE];
        const npr_variant *lv = c->variant[NPR_KIND_LINES];
        snprintf(s->model, sizeof s->model, "%s", c->key[NPR_KEY_MODEL].text);
        snprintf(s->shade, sizeof s->shade, "%s", sv ? sv->name : "none");
        snprintf(s->lines, sizeof s->lines, "%s", lv ? lv->name : "none");
        snprintf(s->backend, sizeof s->backend, "%s",
                 cr->backend[0] ? cr->backend : c->key[NPR_KEY_BACKEND].text);
        snprintf(s->size, sizeof s->size, "%s", c->key[NPR_KEY_SIZE].text);
        snprintf(s->status, sizeof s->status, "%s", cr->status);
        snprintf(s->error, sizeof s->error, "%s", cr->error);
        s->fps = cr->fps;
        s->median_ms = cr->ft.median;
        if (cr->ok && cr->has_ref)
            snprintf(s->rmse, sizeof s->rmse, "%.4f", cr->rmse_ref);
        if (cr->ok && cr->has_sil)
            snprintf(s->recall, sizeof s->recall, "%.4f", cr->sil_recall);
        if (cr->ok && cr->has_stability)
            snprintf(s->shower_door, sizeof s->shower_door, "%.3f",
                     cr->shower_door);
        npr_cell_result_free(cr);
        cells_done++;
    }
    sigaction(SIGINT, &old_sa, NULL);
    if (ps.tty)
        fprintf(stderr, "\r\033[K");
    fprintf(stderr, "%zu of %zu cells in %.1fs\n", cells_done, cells->count,
            wall_s() - ps.t0);
    npr_runner_destroy(r);
    if (fclose(csv) != 0 || fclose(frames) != 0)
        write_failed = 1;
    if (!write_failed && npr_pareto_fill(runs_path) != 0)
        fprintf(stderr, "nprbench: could not fill the pareto column of %s\n",
                runs_path);
    npr_env_write(env_path, &env);
    print_table(rows, cells->count);
    printf("\nresults: %s\n", runs_path);
    /* the report reads back what was written; it failing loses nothing */
    if (!write_failed && npr_report_write(o->dir, NULL, stderr) == 0)
        printf("report: %s/report/index.html\n", o->dir);
    for (size_t i = 0; i < cells->count; i++)
        npr_cell_result_free(&res[i]);
    free(rows);
    free(res);
    free(units_left);
    free(spent);
    free(sched);
    if (write_failed) {
        fprintf(stderr, "nprbench: writing into %s failed: %s\n", o->dir,
                strerror(errno));
        return 3;
    }
    if (interrupted && cells_done < cells->count) {
        fprintf(stderr, "nprbench: interrupted: %zu of %zu cells not run; "
                "the rows of those that ran are in %s\n",
                cells->count - cells_done, cells->count, runs_path);
        return 1;
    }
    if (failed)
        fprintf(stderr, "nprbench: %d of %zu cells failed; their rows in "
                "runs.csv say why\n", failed, cells->count);
    return failed ? 1 : 0;
}
