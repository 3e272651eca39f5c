/* pipe2 is GNU (and POSIX 2024) */
#define _GNU_SOURCE
#include "report_plot.h"

#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

FILE *npr_gp_begin(npr_atomic *gp, const char *dir, const char *name,
                   const char *title, const char *xlabel, const char *ylabel,
                   char *err, size_t errlen)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.gp", dir, name);
    if (npr_atomic_open(gp, path) != 0) {
        snprintf(err, errlen, "cannot write %s: %s", path, strerror(errno));
        return NULL;
    }
    FILE *f = gp->f;
    fprintf(f, "# nprbench report plot; run `gnuplot %s.gp` in this "
            "directory to draw it again.\n", name);
    /* svg_out, png_out: set on gnuplot's command line by npr_gp_render */
    fprintf(f, "if (!exists('svg_out')) svg_out = '%s.svg'\n"
            "if (!exists('png_out')) png_out = '%s.png'\n", name, name);
    fprintf(f, "set terminal svg size 800,500 enhanced "
            "font 'sans,11' background rgb 'white'\n");
    fprintf(f, "set output svg_out\nset encoding utf8\nset title ");
    npr_gp_quote(f, title);
    fprintf(f, " noenhanced\nset xlabel ");
    npr_gp_quote(f, xlabel);
    fprintf(f, " noenhanced\nset ylabel ");
    npr_gp_quote(f, ylabel);
    fprintf(f, " noenhanced\nset grid\nset key outside right top "
            "noenhanced\n");
    return f;
}

int npr_gp_end(npr_atomic *gp, char *err, size_t errlen)
{
    fprintf(gp->f, "unset output\n"
            "set terminal pngcairo size 800,500 enhanced font 'sans,10' "
            "background rgb 'white'\n"
            "set output png_out\nreplot\nunset output\n");
    if (npr_atomic_close(gp) == 0)
        return 0;
    snprintf(err, errlen, "cannot write %s: %s", gp->path, strerror(errno));
    return -1;
}

void npr_gp_ratio_axis(FILE *f, double lo, double hi, double *axis_lo,
                       double *axis_hi)
{
    fputs("set logscale y\n", f);
    *axis_lo = lo;
    *axis_hi = hi;
    if (!(lo > 0) || !isfinite(lo) || !isfinite(hi))
        return;
    lo = lo < 1 ? lo : 1;
    hi = hi > 1 ? hi : 1;
    lo /= 1.08;
    hi *= 1.08;
    *axis_lo = lo;
    *axis_hi = hi;
    fprintf(f, "set yrange [%.9g:%.9g]\n", lo, hi);
    /* the first set of round ratios that gives 3 to 10 tics in the
     * range, from fine to coarse (a range of ratios seldom holds two
     * powers of 10, gnuplot's own tics on a log axis) */
    static const double finest[] = {0.9, 0.95, 1, 1.05, 1.1};
    static const double fine[] = {
        0.001, 0.002, 0.005, 0.01, 0.02, 0.03, 0.05, 0.1, 0.2, 0.3, 0.4,
        0.5,   0.6,   0.7,   0.8,  0.9,  1,    1.1,  1.2, 1.3, 1.5, 1.7,
        2,     2.5,   3,     4,    5,    7,    10,   20,  30,  50,  100,
        200,   500,   1000};
    static const double coarse[] = {0.001, 0.01, 0.1, 0.2, 0.5, 1, 2,
                                    5,     10,   100, 1000};
    static const double decades[] = {0.001, 0.01, 0.1, 1, 10, 100, 1000};
    const double *sets[] = {finest, fine, coarse, decades};
    const size_t sizes[] = {
        sizeof finest / sizeof *finest, sizeof fine / sizeof *fine,
        sizeof coarse / sizeof *coarse, sizeof decades / sizeof *decades};
    int pick = 3;
    for (int s = 1; s < 4; s++) {
        size_t k = 0;
        for (size_t i = 0; i < sizes[s]; i++)
            k += sets[s][i] >= lo && sets[s][i] <= hi;
        if (k < 3 && s == 1) {
            pick = 0;
            break;
        }
        if (k <= 10) {
            pick = s;
            break;
        }
    }
    fputs("set ytics (", f);
    for (size_t i = 0, first = 1; i < sizes[pick]; i++)
        if (sets[pick][i] >= lo && sets[pick][i] <= hi) {
            fprintf(f, "%s%g", first ? "" : ", ", sets[pick][i]);
            first = 0;
        }
    fputs(")\nunset mytics\n", f);
    fputs("set arrow from graph 0, first 1 to graph 1, first 1 nohead "
          "dt 3 lc rgb '#777777' back\n", f);
}

void npr_gp_quote(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'')
            fputc('\'', f);
        fputc(*s == '\n' ? ' ' : *s, f);
    }
    fputc('\'', f);
}

int npr_gp_available(void)
{
    const char *path = getenv("PATH");
    if (!path)
        return 0;
    char dir[4096];
    for (const char *p = path; *p;) {
        size_t n = strcspn(p, ":");
        snprintf(dir, sizeof dir, "%.*s/gnuplot", (int)n, n ? p : ".");
        if (access(dir, X_OK) == 0)
            return 1;
        p += n;
        if (*p == ':')
            p++;
    }
    return 0;
}

static int nonempty(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && st.st_size > 0;
}

/* Copies what gnuplot draws into the pipes from[0] (the SVG) and from[1]
 * (the PNG) into to[0] and to[1], until it closes both; closes them.
 * got[k]: bytes from from[k]. Returns 0, or -1 when reading failed. */
static int drain(int from[2], npr_atomic to[2], size_t got[2])
{
    struct pollfd p[2] = {{.fd = from[0], .events = POLLIN},
                          {.fd = from[1], .events = POLLIN}};
    char buf[1 << 15];
    int rc = 0;
    for (int left = 2; left > 0 && rc == 0;) {
        if (poll(p, 2, -1) < 0) {
            rc = errno == EINTR ? 0 : -1;
            continue;
        }
        for (int k = 0; k < 2; k++) {
            if (p[k].fd < 0 || !p[k].revents)
                continue;
            ssize_t n = read(p[k].fd, buf, sizeof buf);
            if (n < 0 && errno == EINTR)
                continue;
            if (n > 0) {
                fwrite(buf, 1, (size_t)n, to[k].f); /* to[k] keeps a failure */
                got[k] += (size_t)n;
                continue;
            }
            rc = n < 0 ? -1 : rc;
            close(p[k].fd);
            p[k].fd = -1;
            left--;
        }
    }
    for (int k = 0; k < 2; k++)
        if (p[k].fd >= 0)
            close(p[k].fd); /* gnuplot, if still writing, ends on EPIPE */
    return rc;
}

int npr_gp_render(const char *dir, const char *name, char *err,
                  size_t errlen)
{
    static const char *const ext[2] = {"svg", "png"};
    char script[300], log[4200], path[4200];
    npr_atomic out[2] = {{.f = NULL}, {.f = NULL}};
    /* gnuplot draws into pipes, [k][1] its end, and the images are written
     * here whole (atomic_file.h), so a full disk leaves no part of one and
     * is said with its error: gnuplot itself exits 0 after a failed
     * write. */
    int fd[2][2] = {{-1, -1}, {-1, -1}};
    snprintf(script, sizeof script, "%s.gp", name);
    snprintf(log, sizeof log, "%s/%s.log", dir, name);
    for (int k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s/%s.%s", dir, name, ext[k]);
        if (npr_atomic_open(&out[k], path) != 0 ||
            pipe2(fd[k], O_CLOEXEC) != 0) {
            snprintf(err, errlen, "cannot write %s: %s", path,
                     strerror(errno));
            goto fail;
        }
    }
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        snprintf(err, errlen, "cannot start gnuplot: %s", strerror(errno));
        goto fail;
    }
    if (pid == 0) {
        /* the pipes as fds 3 and 4, which svg_out and png_out name;
         * through 10 and up, as the pipes may be 3 or 4 themselves */
        int w0 = fcntl(fd[0][1], F_DUPFD_CLOEXEC, 10);
        int w1 = fcntl(fd[1][1], F_DUPFD_CLOEXEC, 10);
        if (w0 < 0 || w1 < 0 || dup2(w0, 3) < 0 || dup2(w1, 4) < 0)
            _exit(126);
        int lf = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        if (lf >= 0) {
            dup2(lf, 1);
            dup2(lf, 2);
        }
        if (chdir(dir) != 0)
            _exit(126);
        execlp("gnuplot", "gnuplot", "-e",
               "svg_out = '/dev/fd/3'; png_out = '/dev/fd/4'", script,
               (char *)NULL);
        _exit(127);
    }
    int from[2] = {fd[0][0], fd[1][0]};
    for (int k = 0; k < 2; k++) {
        close(fd[k][1]);
        fd[k][0] = fd[k][1] = -1;
    }
    size_t got[2] = {0, 0};
    int drained = drain(from, out, got) == 0;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    if (!nonempty(log))
        unlink(log);
    if (!drained || !WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
        !got[0] || !got[1]) {
        snprintf(err, errlen, "gnuplot failed on %s/%s (exit status %d): "
                 "see %s", dir, script,
                 WIFEXITED(status) ? WEXITSTATUS(status) : -1, log);
        goto fail;
    }
    for (int k = 0; k < 2; k++)
        if (npr_atomic_close(&out[k]) != 0) {
            snprintf(err, errlen, "cannot write %s: %s", out[k].path,
                     strerror(errno));
            goto fail;
        }
    return 0;
fail:
    for (int k = 0; k < 2; k++) {
        npr_atomic_discard(&out[k]);
        for (int e = 0; e < 2; e++)
            if (fd[k][e] >= 0)
                close(fd[k][e]);
    }
    return -1;
}
