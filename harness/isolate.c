#include "isolate.h"

#ifdef NPR_SANITIZE
#include <sanitizer/lsan_interface.h>
#endif

#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "clock.h"
#include "model.h"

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

/* Reads n bytes before `deadline` (npr_now_s). Returns 0, -1 on EOF or
 * error, -2 on timeout. */
static int read_all(int fd, void *p, size_t n, double deadline)
{
    char *c = p;
    while (n > 0) {
        double left = deadline - npr_now_s();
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

static const char *signal_name(int sig)
{
    const char *s = strsignal(sig);
    return s ? s : "unknown signal";
}

/* The child the parent waits for, for npr_isolate_kill_in_flight (0:
 * none). One at a time: units run one after another. */
static volatile sig_atomic_t in_flight;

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
    pid_t parent = getpid(), pid = fork();
    if (pid < 0) {
        snprintf(cell->error, sizeof cell->error, "fork: %s", strerror(errno));
        close(fds[0]);
        close(fds[1]);
        return -1;
    }
    if (pid == 0) {
        /* Ctrl-C, SIGTERM and SIGHUP are the parent's to act on: the
         * terminal sends the first and last to the whole process group,
         * and a first one lets the unit finish (harness/run.c). */
        signal(SIGINT, SIG_IGN);
        signal(SIGTERM, SIG_IGN);
        signal(SIGHUP, SIG_IGN);
        /* A parent that is killed takes its child along: an orphan would
         * go on writing frames into a run being resumed. */
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent)
            _exit(1);
        static const int faults[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL,
                                     SIGABRT};
        for (size_t i = 0; i < sizeof faults / sizeof faults[0]; i++)
            signal(faults[i], SIG_DFL);
        struct rlimit no_core = {0, 0};
        setrlimit(RLIMIT_CORE, &no_core);
        close(fds[0]);
    } else {
        close(fds[1]);
        in_flight = pid;
    }
    return pid;
}

void npr_isolate_kill_in_flight(void)
{
    pid_t pid = in_flight;
    if (pid > 0)
        kill(pid, SIGKILL);
}

int npr_isolate_unit(npr_unit_fn fn, void *arg, double seconds,
                     npr_cell_result *cell, npr_cell_result *got,
                     double **got_ms, int *got_frames)
{
    int fds[2];
    pid_t pid = fork_child(fds, cell);
    if (pid < 0)
        return -1;
    if (pid == 0) {
        reply rp;
        double *ms;
        int rc = fn(arg, &rp.res, &ms, &rp.frames);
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
    double deadline = npr_now_s() + seconds;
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
    in_flight = 0;
    if (rc == -2) {
        free(ms);
        cell->status = NPR_CELL_TIMEOUT;
        snprintf(cell->error, sizeof cell->error, "no result within "
                 "cell_timeout=%gs; the cell's process was killed", seconds);
        return -1;
    }
    if (rc != 0) {
        free(ms);
        cell->status = NPR_CELL_CRASHED;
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
    *got = rp.res;
    *got_ms = ms;
    *got_frames = rp.frames;
    return 0;
}

int npr_isolate_probe_model(const npr_cell *c, double seconds,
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
        if (npr_model_load(name, &m, err, sizeof err) == 0) {
            /* The parent's load reads the entry this one wrote: it says
             * where the mesh came from. */
            if (strcmp(m.source, "file") == 0)
                write_all(fds[1], "file", 4);
            _exit(0);
        }
        write_all(fds[1], err, strlen(err));
        _exit(1);
    }
    double deadline = npr_now_s() + seconds;
    char msg[sizeof cell->error];
    size_t got = 0;
    int timed_out = 0;
    for (;;) {
        double left = deadline - npr_now_s();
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
    in_flight = 0;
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
    if (strcmp(msg, "file") == 0)
        cell->model_source = "file";
    return 0;
}
