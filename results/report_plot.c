#include "report_plot.h"

#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

FILE *npr_gp_begin(const char *dir, const char *name, const char *title,
                   const char *xlabel, const char *ylabel, char *err,
                   size_t errlen)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.gp", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return NULL;
    }
    fprintf(f, "# nprbench report plot; run `gnuplot %s.gp` in this "
            "directory to draw it again.\n", name);
    fprintf(f, "set terminal svg size 800,500 enhanced "
            "font 'sans,11' background rgb 'white'\n");
    fprintf(f, "set output '%s.svg'\nset encoding utf8\nset title ", name);
    npr_gp_quote(f, title);
    fprintf(f, " noenhanced\nset xlabel ");
    npr_gp_quote(f, xlabel);
    fprintf(f, " noenhanced\nset ylabel ");
    npr_gp_quote(f, ylabel);
    fprintf(f, " noenhanced\nset grid\nset key outside right top "
            "noenhanced\n");
    return f;
}

int npr_gp_end(FILE *f, const char *name)
{
    fprintf(f, "unset output\n"
            "set terminal pngcairo size 800,500 enhanced font 'sans,10' "
            "background rgb 'white'\n"
            "set output '%s.png'\nreplot\nunset output\n", name);
    int bad = ferror(f);
    return fclose(f) != 0 || bad ? -1 : 0;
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

int npr_gp_render(const char *dir, const char *name, char *err,
                  size_t errlen)
{
    char script[300], log[4200], out[4200];
    snprintf(script, sizeof script, "%s.gp", name);
    snprintf(log, sizeof log, "%s/%s.log", dir, name);
    for (const char *ext = "svg"; ext; ext = *ext == 's' ? "png" : NULL) {
        snprintf(out, sizeof out, "%s/%s.%s", dir, name, ext);
        unlink(out);
    }
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        snprintf(err, errlen, "cannot start gnuplot: %s", strerror(errno));
        return -1;
    }
    if (pid == 0) {
        int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
        }
        if (chdir(dir) != 0)
            _exit(126);
        execlp("gnuplot", "gnuplot", script, (char *)NULL);
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    int ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    for (const char *ext = "svg"; ok && ext;
         ext = *ext == 's' ? "png" : NULL) {
        snprintf(out, sizeof out, "%s/%s.%s", dir, name, ext);
        ok = nonempty(out);
    }
    if (!nonempty(log))
        unlink(log);
    if (!ok) {
        snprintf(err, errlen, "gnuplot failed on %s/%s (exit status %d): "
                 "see %s", dir, script,
                 WIFEXITED(status) ? WEXITSTATUS(status) : -1, log);
        return -1;
    }
    return 0;
}
