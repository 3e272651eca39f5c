/*
 * A run directory as `nprbench compare` reads it back (compare_int.h).
 */
#include "compare_int.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "spec_text.h"
#include "stats.h"

/* What cells are matched by: the spec without its untimed keys
 * (NPR_ATTR_UNTIMED, spec_keys.h), so that runs that differ only there
 * still compare, and so do runs whose spec text lacks one of them.
 * malloc'd. */
static char *match_key(const char *spec)
{
    size_t n = strlen(spec) + 1;
    char *a = malloc(n);
    if (a)
        npr_spec_without_attrs(spec, NPR_ATTR_UNTIMED, a, n);
    return a;
}

void compare_run_free(run *r)
{
    for (size_t i = 0; i < r->n; i++) {
        free(r->cells[i].key);
        free(r->cells[i].fr);
        free(r->cells[i].rep_ms);
    }
    free(r->cells);
    npr_run_dir_close(&r->d);
    memset(r, 0, sizeof *r);
}

/* runs.csv's rows as cells: compare needs its cell, spec and status. */
static int read_cells(run *r, char *err)
{
    const npr_run_dir *d = &r->d;
    static const npr_runs_column need[] = {NPR_RUNS_COL_cell,
                                           NPR_RUNS_COL_spec,
                                           NPR_RUNS_COL_status};
    for (size_t k = 0; k < sizeof need / sizeof *need; k++)
        if (d->col[need[k]] < 0) {
            snprintf(err, ERR, "%s/runs.csv: line 1: no '%s' column in "
                     "the header", d->dir, npr_runs_column_names[need[k]]);
            return -1;
        }
    r->cells = calloc(d->t.nrows ? d->t.nrows : 1, sizeof *r->cells);
    if (!r->cells) {
        snprintf(err, ERR, "out of memory reading %s", d->dir);
        return -1;
    }
    for (size_t i = 0; i < d->t.nrows; i++) {
        cell *c = &r->cells[r->n++];
        c->number = npr_run_dir_cell(d, i);
        if (c->number < 0) {
            snprintf(err, ERR, "%s/runs.csv: line %ld: cell '%s' is not "
                     "a count", d->dir, d->t.line[i],
                     npr_run_dir_get(d, i, NPR_RUNS_COL_cell));
            return -1;
        }
        c->spec = npr_run_dir_get(d, i, NPR_RUNS_COL_spec);
        c->model = npr_run_dir_get(d, i, NPR_RUNS_COL_model);
        c->shade = npr_run_dir_get(d, i, NPR_RUNS_COL_shade);
        c->lines = npr_run_dir_get(d, i, NPR_RUNS_COL_lines);
        c->error = npr_run_dir_get(d, i, NPR_RUNS_COL_error);
        c->ok = strcmp(npr_run_dir_get(d, i, NPR_RUNS_COL_status), "ok") == 0;
        npr_runs_metrics m;
        npr_run_dir_metrics(d, i, &m);
        c->ft_median = m.has_ft_median_ms ? m.ft_median_ms : NAN;
        if (!(c->key = match_key(c->spec))) {
            snprintf(err, ERR, "out of memory reading %s", d->dir);
            return -1;
        }
    }
    return 0;
}

typedef struct cell_ref {
    long number;
    cell *c;
} cell_ref;

static int cmp_cell_ref(const void *a, const void *b)
{
    long x = ((const cell_ref *)a)->number, y = ((const cell_ref *)b)->number;
    return (x > y) - (x < y);
}

typedef struct frame_sink {
    cell_ref *refs;
    size_t n;
    cell_ref *last;
} frame_sink;

/* One frame onto its cell; frames of cells runs.csv does not hold (an
 * interrupted run's last cell) are skipped. */
static int take_frame(void *ctx, const npr_run_frame *fr)
{
    frame_sink *s = ctx;
    cell_ref key = {fr->cell, NULL};
    /* Rows come grouped by cell: look up only when the cell changes. */
    if (!s->last || s->last->number != key.number)
        s->last = bsearch(&key, s->refs, s->n, sizeof *s->refs, cmp_cell_ref);
    if (!s->last)
        return 0;
    cell *c = s->last->c;
    if (c->nfr == c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 256;
        frame *v = realloc(c->fr, cap * sizeof *v);
        if (!v)
            return 2;
        c->fr = v;
        c->cap = cap;
    }
    c->fr[c->nfr++] = (frame){fr->rep, fr->ms};
    return 0;
}

/* frames.csv, when the run has one, onto the cells. */
static int read_frames(run *r, char *err)
{
    frame_sink s = {malloc((r->n ? r->n : 1) * sizeof *s.refs), r->n, NULL};
    if (!s.refs) {
        snprintf(err, ERR, "out of memory reading %s", r->d.dir);
        return -1;
    }
    for (size_t i = 0; i < r->n; i++)
        s.refs[i] = (cell_ref){r->cells[i].number, &r->cells[i]};
    qsort(s.refs, r->n, sizeof *s.refs, cmp_cell_ref);
    int rc = npr_run_dir_frames(&r->d, take_frame, &s, err, ERR);
    free(s.refs);
    if (rc == 2)
        snprintf(err, ERR, "out of memory reading %s/frames.csv", r->d.dir);
    r->has_frames = rc != 1;
    return rc == 0 || rc == 1 ? 0 : -1;
}

static int cmp_frame(const void *a, const void *b)
{
    const frame *x = a, *y = b;
    if (x->rep != y->rep)
        return (x->rep > y->rep) - (x->rep < y->rep);
    return (x->ms > y->ms) - (x->ms < y->ms);
}

/* Each repetition of c summarised by its median frame time: the one
 * number per repetition every comparison takes. The frames are freed. */
static int summarise_reps(cell *c)
{
    if (c->nfr == 0)
        return 0;
    qsort(c->fr, c->nfr, sizeof *c->fr, cmp_frame);
    double *v = malloc(c->nfr * sizeof *v);
    c->rep_ms = malloc(c->nfr * sizeof *c->rep_ms);
    if (!v || !c->rep_ms) {
        free(v);
        return -1;
    }
    for (size_t i = 0; i < c->nfr;) {
        size_t j = i;
        while (j < c->nfr && c->fr[j].rep == c->fr[i].rep) {
            v[j - i] = c->fr[j].ms;
            j++;
        }
        c->rep_ms[c->nreps++] = npr_median(v, j - i);
        i = j;
    }
    free(v);
    free(c->fr);
    c->fr = NULL;
    c->nfr = c->cap = 0;
    return 0;
}

int compare_run_load(run *r, const char *dir, char *err)
{
    memset(r, 0, sizeof *r);
    if (npr_run_dir_open(dir, &r->d, err, ERR) != 0)
        return -1;
    if (read_cells(r, err) != 0 || read_frames(r, err) != 0)
        goto fail;
    for (size_t i = 0; i < r->n; i++)
        if (summarise_reps(&r->cells[i]) != 0) {
            snprintf(err, ERR, "out of memory reading %s", dir);
            goto fail;
        }
    return 0;
fail:
    compare_run_free(r);
    return -1;
}
