/*
 * The report's cost against size (report_int.h): cells alike but for the
 * model or the render size, each group fitted with a power law.
 */
#include "report_int.h"

#include "report_plot.h"
#include "spec_text.h"
#include "stats.h"

/* One cost-against-size group: cells alike but for the model (x: faces)
 * or the size (x: pixels). */
typedef struct scale_group {
    const size_t *idx; /* rows, into the array scale_groups returns */
    size_t n;
} scale_group;

static double scale_x(const run *r, size_t i, int pixels)
{
    return pixels
               ? num(r, i, NPR_RUNS_COL_width) * num(r, i, NPR_RUNS_COL_height)
               : num(r, i, NPR_RUNS_COL_faces);
}

typedef struct keyed_row {
    char *key; /* the row's spec without the key the group varies */
    size_t i;
} keyed_row;

static int by_key_then_row(const void *a, const void *b)
{
    const keyed_row *x = a, *y = b;
    int c = strcmp(x->key, y->key);
    return c ? c : (x->i > y->i) - (x->i < y->i);
}

static int by_first_row(const void *a, const void *b)
{
    size_t x = ((const scale_group *)a)->idx[0];
    size_t y = ((const scale_group *)b)->idx[0];
    return (x > y) - (x < y);
}

/* Groups ok cells with a frame time by their spec without `key` (sorted,
 * so a group's rows lie together), and keeps the groups with at least 3
 * distinct x, in the order of their first rows. Returns the count; *groups
 * and *rows are malloc'd for the caller to free (the groups point into
 * *rows). */
static size_t scale_groups(const run *r, const char *key, int pixels,
                           scale_group **groups, size_t **rows)
{
    size_t nr = r->t.nrows ? r->t.nrows : 1, m = 0, ng = 0;
    keyed_row *kr = malloc(nr * sizeof *kr);
    *rows = malloc(nr * sizeof **rows);
    *groups = malloc(nr * sizeof **groups);
    for (size_t i = 0; kr && *rows && *groups && i < r->t.nrows; i++) {
        if (!is_ok(r, i) || isnan(num(r, i, NPR_RUNS_COL_ft_median_ms)) ||
            !(scale_x(r, i, pixels) > 0))
            continue;
        const char *spec = fld(r, i, NPR_RUNS_COL_spec);
        size_t len = strlen(spec) + 1;
        if (!(kr[m].key = malloc(len)))
            break;
        npr_spec_without(spec, key, kr[m].key, len);
        kr[m++].i = i;
    }
    if (kr && *rows && *groups) {
        qsort(kr, m, sizeof *kr, by_key_then_row);
        for (size_t a = 0, b; a < m; a = b) {
            double xs[3];
            size_t nx = 0;
            for (b = a; b < m && strcmp(kr[b].key, kr[a].key) == 0; b++) {
                (*rows)[b] = kr[b].i;
                double x = scale_x(r, kr[b].i, pixels);
                size_t t = 0;
                while (t < nx && xs[t] != x)
                    t++;
                if (t == nx && nx < 3)
                    xs[nx++] = x;
            }
            if (nx >= 3)
                (*groups)[ng++] = (scale_group){*rows + a, b - a};
        }
        qsort(*groups, ng, sizeof **groups, by_first_row);
    }
    for (size_t k = 0; kr && k < m; k++)
        free(kr[k].key);
    free(kr);
    return ng;
}

static void fit_column(const run *r, const scale_group *g, int pixels,
                       npr_runs_column c, double *slope, double *coef,
                       double *r2, int *used)
{
    double *x = malloc(g->n * sizeof *x), *y = malloc(g->n * sizeof *y);
    *used = 0;
    *slope = *coef = *r2 = NAN;
    if (x && y) {
        for (size_t j = 0; j < g->n; j++) {
            x[j] = scale_x(r, g->idx[j], pixels);
            y[j] = num(r, g->idx[j], c);
            if (isnan(y[j]))
                y[j] = 0; /* skipped by the fit */
        }
        *used = npr_fit_power(x, y, (int)g->n, slope, coef, r2);
    }
    free(x);
    free(y);
}

/* *header: whether the section's heading is written yet. */
static void section_scaling_axis(report *rp, const report_section *sec,
                                 int pixels, int *header)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    scale_group *g;
    size_t *rows;
    size_t ng = scale_groups(r, pixels ? "size" : "model", pixels, &g, &rows);
    if (!ng) {
        free(g);
        free(rows);
        return;
    }
    const char *axis = pixels ? "pixels" : "triangles";
    char title[128], name[64], err[4400];
    if (!(*header)++)
        npr_doc_h(d, 2, sec->id, sec->title);
    snprintf(title, sizeof title, "Cost against %s", axis);
    npr_doc_h(d, 3, pixels ? "scaling-pixels" : "scaling-triangles", title);
    npr_doc_text(
        d,
        "Cells alike but for the %s, each group fitted with a power "
        "law ms = c * %s^b by least squares on the logs (b = 1: cost "
        "in proportion; b near 0: a fixed cost dominates). ft_median_ms "
        "is the whole frame; cpu_ms the variant's CPU stage alone, "
        "where it has one.",
        pixels ? "render size (size=)" : "model (faces)",
        pixels ? "pixels" : "faces");
    /* one label per group: its first cell's, against the other groups */
    size_t *first = malloc(ng * sizeof *first);
    char(*lab)[LABEL_LEN] = calloc(ng, sizeof *lab);
    if (!first || !lab) {
        free(first);
        free(lab);
        free(g);
        free(rows);
        return;
    }
    for (size_t q = 0; q < ng; q++)
        first[q] = g[q].idx[0];
    label_cells(r, first, ng, pixels, lab);
    snprintf(name, sizeof name, "scaling-%s", axis);
    npr_atomic gp;
    FILE *f = npr_gp_begin(&gp, rp->plots, name, title,
                           pixels ? "pixels (width x height)" : "triangles",
                           "median frame time (ms)", err, sizeof err);
    static const char *const cols[] = {
        "group", "cells",      "x from",     "x to", "b (ft_median_ms)",
        "r2",    "b (cpu_ms)", "r2 (cpu_ms)"};
    if (f)
        fputs("set logscale xy\nset key outside right top font ',8'\n", f);
    for (size_t q = 0; f && q < ng; q++) {
        fprintf(f, "$g%zu << EOD\n", q);
        for (size_t j = 0; j < g[q].n; j++)
            fprintf(f, "%.9g %.9g\n", scale_x(r, g[q].idx[j], pixels),
                    num(r, g[q].idx[j], NPR_RUNS_COL_ft_median_ms));
        fputs("EOD\n", f);
    }
    if (f)
        fputs("plot ", f);
    npr_doc_table(d, "scaling", cols, 8);
    for (size_t q = 0; q < ng; q++) {
        double b, c, r2, bc, cc, r2c;
        int used, usedc;
        fit_column(r, &g[q], pixels, NPR_RUNS_COL_ft_median_ms, &b, &c, &r2,
                   &used);
        fit_column(r, &g[q], pixels, NPR_RUNS_COL_cpu_ms, &bc, &cc, &r2c,
                   &usedc);
        double lo = INFINITY, hi = 0;
        for (size_t j = 0; j < g[q].n; j++) {
            double x = scale_x(r, g[q].idx[j], pixels);
            lo = x < lo ? x : lo;
            hi = x > hi ? x : hi;
        }
        char cells[16], slo[32], shi[32], sb[32], sr2[32], sbc[32], sr2c[32];
        snprintf(cells, sizeof cells, "%zu", g[q].n);
        snprintf(slo, sizeof slo, "%.0f", lo);
        snprintf(shi, sizeof shi, "%.0f", hi);
        fmt_g(sb, sizeof sb, used >= 2 ? b : NAN, "%.3f");
        fmt_g(sr2, sizeof sr2, used >= 2 ? r2 : NAN, "%.3f");
        fmt_g(sbc, sizeof sbc, usedc >= 2 ? bc : NAN, "%.3f");
        fmt_g(sr2c, sizeof sr2c, usedc >= 2 ? r2c : NAN, "%.3f");
        const char *v[] = {lab[q], cells, slo, shi, sb, sr2, sbc, sr2c};
        npr_doc_row(d, NULL, v, 8);
        if (f) {
            char t[LABEL_LEN + 32];
            snprintf(t, sizeof t, "%s (b=%s)", lab[q], sb);
            /* gnuplot's 8 line colours repeat: the point shape changes
             * with each round of them */
            static const int shapes[] = {7, 5, 9, 11, 13};
            fprintf(f, "%s$g%zu using 1:2 with points pt %d lc %zu title ",
                    q ? ", " : "", q, shapes[q / 8 % 5], q + 1);
            npr_gp_quote(f, t);
            if (used >= 2)
                fprintf(f,
                        ", [%.9g:%.9g] %.9g*x**%.9g with lines lc %zu "
                        "notitle",
                        lo, hi, c, b, q + 1);
        }
    }
    npr_doc_table_end(d);
    if (f) {
        fputs("\n", f);
        show_plot(rp, &gp, name, "log-log, fitted power laws as lines");
    } else {
        fprintf(rp->log, "nprbench report: %s\n", err);
    }
    free(first);
    free(lab);
    free(g);
    free(rows);
}

void section_scaling(report *rp, const report_section *sec)
{
    int header = 0;
    section_scaling_axis(rp, sec, 0, &header);
    section_scaling_axis(rp, sec, 1, &header);
}
