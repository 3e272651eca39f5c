/*
 * Inside the report (results/report*.c; report.h is its interface): the
 * run as read back, the report's context, the accessors and helpers that
 * several sections use (defined in report.c) and the sections, one a file
 * (results/report_<section>.c), which report.c calls from its table in
 * page order.
 */
#ifndef NPR_REPORT_INT_H
#define NPR_REPORT_INT_H

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "labels.h"
#include "ratios.h"
#include "report_doc.h"
#include "run_dir.h"
#include "runs_csv.h"
#include "table.h"

/* ---- the run as read back ---------------------------------------------- */

typedef npr_run_dir run; /* results/run_dir.h */

static inline const char *fld(const run *r, size_t i, npr_runs_column c)
{
    return npr_table_get(&r->t, i, r->col[c]);
}

/* A numeric field, NaN when empty or not a number. */
static inline double num(const run *r, size_t i, npr_runs_column c)
{
    const char *s = fld(r, i, c);
    char *end;
    double v = strtod(s, &end);
    return *s && !*end ? v : NAN;
}

static inline long cell_no(const run *r, size_t i)
{
    return strtol(fld(r, i, NPR_RUNS_COL_cell), NULL, 10);
}

static inline int is_ok(const run *r, size_t i)
{
    return strcmp(fld(r, i, NPR_RUNS_COL_status), "ok") == 0;
}

static inline int has_lines(const run *r, size_t i)
{
    const char *l = fld(r, i, NPR_RUNS_COL_lines);
    return *l && strcmp(l, "none") != 0;
}

enum { LABEL_LEN = NPR_LABEL_LEN };

/* Short labels for the cells idx[0..n-1] (npr_label_cells on their
 * specs): "pencil.shader space=object textures=1". */
void label_cells(const run *r, const size_t *idx, size_t n, int show_model,
                 char (*out)[LABEL_LEN]);

/* The ok cells for which keep(r, i) holds. Returns their count; *idx is
 * malloc'd, for the caller to free (NULL only when memory ran out). */
size_t select_cells(const run *r, int (*keep)(const run *, size_t),
                    size_t **idx);

/* Distinct values of column c among idx, in order of first appearance. */
size_t distinct(const run *r, const size_t *idx, size_t n, npr_runs_column c,
                const char **out, size_t max);

int file_exists(const char *path);

/* Where capture k of cell i was saved: in the run directory, or for a
 * merged run in the shard's directory that ran it. */
void capture_path(const run *r, size_t i, int k, char *out, size_t n);

/* ---- the report's context ---------------------------------------------- */

typedef struct report {
    run r;
    npr_doc d;
    char out[4096], plots[4200], sheets[4200];
    int gnuplot; /* gnuplot found on PATH */
    FILE *log;
    npr_ratio_run *rr;  /* runs.csv and reps.csv for ratios; NULL when
                           they could not be read (rr_err says why) */
    npr_ratio *ratio;   /* each runs.csv row's ratio to its base, or NULL */
    char rr_err[600];
    int explained;      /* the page has said how a ratio is computed */
} report;

/* Ends plots/name.gp (gp, npr_gp_begin), renders it and puts the image on
 * the page, or says why not. */
void show_plot(report *rp, npr_atomic *gp, const char *name,
               const char *caption);

/* v with fmt, "" when NaN. */
void fmt_g(char *out, size_t n, double v, const char *fmt);

/* ---- speed ratios ------------------------------------------------------ */

/* A ratio for when none could be computed: the reason in its note. */
void ratio_missing(const report *rp, long cell, npr_ratio *q);

/* Row i's ratio to its base cell. */
npr_ratio row_ratio(const report *rp, size_t i);

/* The ratio as the tables show it, and what goes beside it. */
void ratio_text(const npr_ratio *q, char *fig, size_t nf, char *why,
                size_t nw);

/* Once on the page, before the first table of ratios: how they are
 * computed. */
void explain_ratios(report *rp);

/* ---- the sections ------------------------------------------------------ */

/* One section of the page: its anchor and heading (title NULL: it writes
 * none), and what writes it into rp->d, or nothing when it has nothing
 * to show. */
typedef struct report_section {
    const char *id, *title;
    void (*write)(report *rp, const struct report_section *sec);
} report_section;

/* section_NAME is in report_NAME.c. */
void section_run(report *rp, const report_section *sec);
void section_problems(report *rp, const report_section *sec);
void section_seed(report *rp, const report_section *sec);
void section_tradeoff(report *rp, const report_section *sec);
void section_stability(report *rp, const report_section *sec);
void section_scaling(report *rp, const report_section *sec);
void section_frame_times(report *rp, const report_section *sec);
void section_sheets(report *rp, const report_section *sec);
void section_cells(report *rp, const report_section *sec);

#endif
