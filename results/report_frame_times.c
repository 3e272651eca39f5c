/*
 * The report's frame-time distributions (report_int.h): every timed frame
 * of frames.csv, as box plots of up to FT_PER_PLOT cells each.
 */
#include "report_int.h"

#include "report_plot.h"
#include "stats.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

enum { FT_PER_PLOT = 40 };

typedef struct frame_times {
    double *ms;
    size_t n, cap;
} frame_times;

typedef struct frame_sink {
    frame_times *ft;
    long maxcell;
} frame_sink;

/* One frame onto its cell's list; frames of other cells are skipped. */
static int take_frame(void *ctx, const npr_run_frame *fr)
{
    frame_sink *s = ctx;
    if (fr->cell < 1 || fr->cell > s->maxcell)
        return 0;
    frame_times *t = &s->ft[fr->cell];
    if (t->n == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 256;
        double *g = realloc(t->ms, cap * sizeof *g);
        if (!g)
            return 2;
        t->ms = g;
        t->cap = cap;
    }
    t->ms[t->n++] = fr->ms;
    return 0;
}

/* The timed frames of cells 1..maxcell of the run's frames.csv (streamed
 * by run_dir.h), into a calloc'd array indexed by cell number. NULL when
 * there is no frames.csv, or (said on log) it cannot be read. */
static frame_times *read_frame_times(const npr_run_dir *d, long maxcell,
                                     FILE *log)
{
    char err[4600] = "out of memory";
    frame_sink s = {calloc((size_t)maxcell + 1, sizeof *s.ft), maxcell};
    int rc = s.ft ? npr_run_dir_frames(d, take_frame, &s, err, sizeof err)
                  : 2;
    if (rc == 0)
        return s.ft;
    if (rc != 1)
        fprintf(log, "nprbench report: %s%s: frame-time plots skipped\n",
                rc == 2 ? d->dir : err, rc == 2 ? ": out of memory" : "");
    for (long c = 0; s.ft && c <= maxcell; c++)
        free(s.ft[c].ms);
    free(s.ft);
    return NULL;
}

void section_frame_times(report *rp, const report_section *sec)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    long maxcell = 0;
    for (size_t i = 0; i < r->t.nrows; i++)
        maxcell = cell_no(r, i) > maxcell ? cell_no(r, i) : maxcell;
    frame_times *ft = read_frame_times(r, maxcell, rp->log);
    if (!ft)
        return;
    int any = 0;
    for (long c = 1; c <= maxcell && !any; c++)
        any = ft[c].n > 0;
    if (!any)
        goto done;
    npr_doc_h(d, 2, sec->id, sec->title);
    npr_doc_text(d,
                 "Every timed frame of every cell (frames.csv): the box "
                 "spans the quartiles, the bar inside is the median, whiskers "
                 "reach the 5th and 95th percentiles, crosses mark the slowest "
                 "frame. A cell number on the x axis is runs.csv's cell.");
    long cells[FT_PER_PLOT];
    int nplot = 0, part = 0;
    for (long c = 1; c <= maxcell + 1; c++) {
        if (c <= maxcell && ft[c].n)
            cells[nplot++] = c;
        if (nplot == 0 || (nplot < FT_PER_PLOT && c <= maxcell))
            continue;
        char name[64], title[128], err[4400];
        snprintf(name, sizeof name, "frametimes-%d", ++part);
        snprintf(title, sizeof title, "frame times, cells %ld to %ld", cells[0],
                 cells[nplot - 1]);
        npr_atomic gp;
        FILE *f = npr_gp_begin(&gp, rp->plots, name, title, "cell",
                               "frame time (ms)", err, sizeof err);
        if (!f) {
            fprintf(rp->log, "nprbench report: %s\n", err);
            break;
        }
        double lo = INFINITY, hi = 0;
        fputs("$q << EOD\n", f);
        for (int j = 0; j < nplot; j++) {
            long cc = cells[j];
            double *ms = ft[cc].ms;
            size_t count = ft[cc].n;
            qsort(ms, count, sizeof *ms, cmp_double);
            double q[7] = {npr_percentile_sorted(ms, count, 5),
                           npr_percentile_sorted(ms, count, 25),
                           npr_percentile_sorted(ms, count, 50),
                           npr_percentile_sorted(ms, count, 75),
                           npr_percentile_sorted(ms, count, 95),
                           ms[count - 1],
                           ms[0]};
            lo = q[6] < lo ? q[6] : lo;
            hi = q[5] > hi ? q[5] : hi;
            fprintf(f, "%d %ld %.6g %.6g %.6g %.6g %.6g %.6g\n", j, cc, q[0],
                    q[1], q[2], q[3], q[4], q[5]);
        }
        fputs("EOD\n", f);
        if (lo > 0 && hi / lo > 20)
            fputs("set logscale y\n", f);
        fprintf(f, "set xrange [-0.8:%g]\n", nplot - 0.2);
        fputs("set boxwidth 0.6\nset style fill solid 0.3\nset xtics "
              "rotate by -90 font ',8'\nset key off\n"
              "plot $q using 1:4:3:7:6:xtic(2) with candlesticks whiskerbars "
              "lc 1, $q using 1:5:5:5:5 with candlesticks lc rgb 'black', "
              "$q using 1:8 with points pt 2 lc rgb '#a00000'\n",
              f);
        show_plot(rp, &gp, name, title);
        nplot = 0;
    }
done:
    for (long c = 0; c <= maxcell; c++)
        free(ft[c].ms);
    free(ft);
}
