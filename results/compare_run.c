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

/* What cells are matched by: the spec without the keys that change
 * nothing timed: save= (which frames the untimed capture pass keeps),
 * cell_timeout= (how long a cell may take), ratio_base= (which cell a
 * speed ratio is taken against), target= and repeat_max= (when
 * repeat=auto stops). Runs that differ only there still compare, and so
 * do runs from before ratio_base=, target= and repeat_max= existed.
 * malloc'd. */
static char *match_key(const char *spec)
{
    static const char *const untimed[] = {"save", "cell_timeout",
                                          "ratio_base", "target",
                                          "repeat_max"};
    size_t n = strlen(spec) + 1;
    char *a = malloc(n), *b = malloc(n);
    if (!a || !b) {
        free(a);
        free(b);
        return NULL;
    }
    snprintf(a, n, "%s", spec);
    for (size_t i = 0; i < sizeof untimed / sizeof *untimed; i++) {
        npr_spec_without(a, untimed[i], b, n);
        char *t = a;
        a = b;
        b = t;
    }
    free(b);
    return a;
}

void compare_run_free(run *r)
{
    for (size_t i = 0; i < r->n; i++) {
        cell *c = &r->cells[i];
        free(c->spec);
        free(c->key);
        free(c->model);
        free(c->shade);
        free(c->lines);
        free(c->error);
        free(c->fr);
        free(c->rep_ms);
    }
    free(r->cells);
    memset(r, 0, sizeof *r);
}

static int column(char **header, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (strcmp(header[i], name) == 0)
            return i;
    return -1;
}

/* A copy of field col of a row, "" when the row is short or col < 0. */
static char *field(char **row, int n, int col)
{
    return strdup(col >= 0 && col < n ? row[col] : "");
}

static int parse_int(const char *s, int *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno || v < 0 || v > 1000000000)
        return -1;
    *out = (int)v;
    return 0;
}

static int parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

static int is_blank_row(char **row, int n)
{
    return n == 1 && row[0][0] == '\0';
}

static int read_runs_csv(run *r, char *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/runs.csv", r->dir);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, ERR, "cannot read %s: %s", path, strerror(errno));
        return -1;
    }
    char **h = NULL, **row = NULL;
    int nh = npr_csv_read_row(f, &h), n = 0, rc = -1;
    if (nh <= 0) {
        snprintf(err, ERR, "%s: %s", path,
                 nh == 0 ? "empty file, no header row" : "malformed header");
        goto done;
    }
    int c_cell = column(h, nh, "cell"), c_spec = column(h, nh, "spec");
    int c_status = column(h, nh, "status");
    if (c_cell < 0 || c_spec < 0 || c_status < 0) {
        snprintf(err, ERR, "%s: no '%s' column in the header", path,
                 c_cell < 0 ? "cell" : c_spec < 0 ? "spec" : "status");
        goto done;
    }
    int c_model = column(h, nh, "model"), c_shade = column(h, nh, "shade");
    int c_lines = column(h, nh, "lines"), c_error = column(h, nh, "error");
    int c_median = column(h, nh, "ft_median_ms");
    size_t cap = 0;
    for (int line = 2; (n = npr_csv_read_row(f, &row)) != 0; line++) {
        if (n < 0) {
            snprintf(err, ERR, "%s: row %d is malformed", path, line);
            goto done;
        }
        if (is_blank_row(row, n)) {
            npr_csv_free_row(row, n);
            row = NULL;
            continue;
        }
        if (r->n == cap) {
            cap = cap ? 2 * cap : 64;
            cell *cells = realloc(r->cells, cap * sizeof *cells);
            if (!cells) {
                snprintf(err, ERR, "out of memory reading %s", path);
                goto done;
            }
            r->cells = cells;
        }
        cell *c = &r->cells[r->n];
        memset(c, 0, sizeof *c);
        r->n++;
        const char *num = c_cell < n ? row[c_cell] : "";
        if (parse_int(num, &c->number) != 0) {
            snprintf(err, ERR, "%s: row %d: cell '%s' is not a number", path,
                     line, num);
            goto done;
        }
        c->spec = field(row, n, c_spec);
        c->model = field(row, n, c_model);
        c->shade = field(row, n, c_shade);
        c->lines = field(row, n, c_lines);
        c->error = field(row, n, c_error);
        c->key = c->spec ? match_key(c->spec) : NULL;
        if (!c->spec || !c->key || !c->model || !c->shade || !c->lines ||
            !c->error) {
            snprintf(err, ERR, "out of memory reading %s", path);
            goto done;
        }
        c->ok = c_status < n && strcmp(row[c_status], "ok") == 0;
        if (c_median < 0 || c_median >= n ||
            parse_double(row[c_median], &c->ft_median) != 0)
            c->ft_median = NAN;
        npr_csv_free_row(row, n);
        row = NULL;
    }
    rc = 0;
done:
    if (row)
        npr_csv_free_row(row, n);
    npr_csv_free_row(h, nh > 0 ? nh : 0);
    fclose(f);
    return rc;
}

typedef struct cell_ref {
    int number;
    cell *c;
} cell_ref;

static int cmp_cell_ref(const void *a, const void *b)
{
    int x = ((const cell_ref *)a)->number, y = ((const cell_ref *)b)->number;
    return (x > y) - (x < y);
}

static int push_frame(cell *c, int rep, double ms)
{
    if (c->nfr == c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 256;
        frame *v = realloc(c->fr, cap * sizeof *v);
        if (!v)
            return -1;
        c->fr = v;
        c->cap = cap;
    }
    c->fr[c->nfr++] = (frame){rep, ms};
    return 0;
}

/* frames.csv, when the run has one. Rows of cells runs.csv does not hold
 * (an interrupted run's last cell) are skipped. */
static int read_frames_csv(run *r, char *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/frames.csv", r->dir);
    FILE *f = fopen(path, "r");
    if (!f) {
        if (errno == ENOENT)
            return 0;
        snprintf(err, ERR, "cannot read %s: %s", path, strerror(errno));
        return -1;
    }
    r->has_frames = 1;
    char **h = NULL, **row = NULL;
    int nh = npr_csv_read_row(f, &h), n = 0, rc = -1;
    cell_ref *refs = malloc((r->n ? r->n : 1) * sizeof *refs);
    if (!refs) {
        snprintf(err, ERR, "out of memory reading %s", path);
        goto done;
    }
    for (size_t i = 0; i < r->n; i++)
        refs[i] = (cell_ref){r->cells[i].number, &r->cells[i]};
    qsort(refs, r->n, sizeof *refs, cmp_cell_ref);
    if (nh < 0) {
        snprintf(err, ERR, "%s: malformed header", path);
        goto done;
    }
    int c_cell = column(h, nh, "cell"), c_ms = column(h, nh, "ms");
    int c_rep = column(h, nh, "repetition");
    if (nh > 0 && (c_cell < 0 || c_ms < 0 || c_rep < 0)) {
        snprintf(err, ERR, "%s: no '%s' column in the header (compare needs "
                 "cell, repetition and ms)", path,
                 c_cell < 0 ? "cell" : c_ms < 0 ? "ms" : "repetition");
        goto done;
    }
    cell_ref *last = NULL;
    for (int line = 2; nh > 0 && (n = npr_csv_read_row(f, &row)) != 0;
         line++) {
        if (n < 0) {
            snprintf(err, ERR, "%s: row %d is malformed", path, line);
            goto done;
        }
        if (is_blank_row(row, n)) {
            npr_csv_free_row(row, n);
            row = NULL;
            continue;
        }
        cell_ref key;
        int rep;
        double ms;
        const char *num = c_cell < n ? row[c_cell] : "";
        const char *val = c_ms < n ? row[c_ms] : "";
        const char *rp = c_rep < n ? row[c_rep] : "";
        if (parse_int(num, &key.number) != 0) {
            snprintf(err, ERR, "%s: row %d: cell '%s' is not a number", path,
                     line, num);
            goto done;
        }
        if (parse_int(rp, &rep) != 0) {
            snprintf(err, ERR, "%s: row %d: repetition '%s' is not a "
                     "number", path, line, rp);
            goto done;
        }
        if (parse_double(val, &ms) != 0 || ms <= 0.0) {
            snprintf(err, ERR, "%s: row %d: ms '%s' is not a positive number",
                     path, line, val);
            goto done;
        }
        /* Rows come grouped by cell: look up only when the cell changes. */
        if (!last || last->number != key.number)
            last = bsearch(&key, refs, r->n, sizeof *refs, cmp_cell_ref);
        if (last && push_frame(last->c, rep, ms) != 0) {
            snprintf(err, ERR, "out of memory reading %s", path);
            goto done;
        }
        npr_csv_free_row(row, n);
        row = NULL;
    }
    rc = 0;
done:
    if (row)
        npr_csv_free_row(row, n);
    if (nh > 0)
        npr_csv_free_row(h, nh);
    free(refs);
    fclose(f);
    return rc;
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
    r->dir = dir;
    if (read_runs_csv(r, err) != 0 || read_frames_csv(r, err) != 0)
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
