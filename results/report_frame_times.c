/*
 * The report's frame-time distributions (report_int.h): every timed frame
 * of frames.csv, as box plots of up to FT_PER_PLOT cells each.
 */
#include "report_int.h"

#include "csv.h"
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

/* The timed frames of cells 1..maxcell from run_dir/frames.csv, read a row
 * at a time (a large suite's file holds millions), into a calloc'd array
 * indexed by cell number; rows of other cells are skipped. NULL when there
 * is no frames.csv, or (said on log) it cannot be read. */
static frame_times *read_frame_times(const char *run_dir, long maxcell,
                                     FILE *log)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/frames.csv", run_dir);
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    frame_times *ft = calloc((size_t)maxcell + 1, sizeof *ft);
    char **h = NULL, **row = NULL;
    int nh = npr_csv_read_row(f, &h), n = 0, ccell = -1, cms = -1;
    for (int c = 0; c < nh; c++) {
        ccell = strcmp(h[c], "cell") == 0 ? c : ccell;
        cms = strcmp(h[c], "ms") == 0 ? c : cms;
    }
    const char *why = ccell < 0 || cms < 0 ? "no cell and ms columns" : NULL;
    for (size_t line = 2; ft && !why && (n = npr_csv_read_row(f, &row)) != 0;
         line++) {
        if (n < 0 || n != nh) {
            why = "a malformed row";
            break;
        }
        long c = strtol(row[ccell], NULL, 10);
        if (c >= 1 && c <= maxcell) {
            frame_times *t = &ft[c];
            if (t->n == t->cap) {
                size_t cap = t->cap ? 2 * t->cap : 256;
                double *g = realloc(t->ms, cap * sizeof *g);
                if (!g) {
                    why = "out of memory";
                    break;
                }
                t->ms = g;
                t->cap = cap;
            }
            t->ms[t->n++] = strtod(row[cms], NULL);
        }
        npr_csv_free_row(row, n);
        row = NULL;
    }
    if (row)
        npr_csv_free_row(row, n);
    if (h && nh > 0)
        npr_csv_free_row(h, nh);
    fclose(f);
    if (why || !ft) {
        fprintf(log, "nprbench report: %s: %s: frame-time plots skipped\n",
                path, why ? why : "out of memory");
        for (long c = 0; ft && c <= maxcell; c++)
            free(ft[c].ms);
        free(ft);
        return NULL;
    }
    return ft;
}

void section_frame_times(report *rp, const report_section *sec)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    long maxcell = 0;
    for (size_t i = 0; i < r->t.nrows; i++)
        maxcell = cell_no(r, i) > maxcell ? cell_no(r, i) : maxcell;
    frame_times *ft = read_frame_times(r->dir, maxcell, rp->log);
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
        FILE *f = npr_gp_begin(rp->plots, name, title, "cell",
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
        if (npr_gp_end(f, name) == 0)
            show_plot(rp, name, title);
        nplot = 0;
    }
done:
    for (long c = 0; c <= maxcell; c++)
        free(ft[c].ms);
    free(ft);
}
