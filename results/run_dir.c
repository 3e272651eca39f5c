#include "run_dir.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "csv.h"
#include "json.h"
#include "sil_score.h"

/* s as a count 0..10^9 into *out; -1 when it is not one. */
static int parse_count(const char *s, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno || v < 0 || v > 1000000000)
        return -1;
    *out = v;
    return 0;
}

/* The runs.csv schemas this reader reads: the one results/runs_csv.h
 * writes, any earlier one less columns added since (found by name, they
 * read as empty), and the one whose line scores were named sil_precision,
 * sil_recall and sil_scoring. That one is read as the current: those
 * columns renamed line_*, and line_f1 and line_tol_px added, worked out
 * from them as the harness works them out (its pixel scoring had a
 * tolerance of 1 pixel). Nothing after this reader sees the old names. */
static const struct {
    npr_runs_column now;
    const char *before;
} line_renamed[] = {
    {NPR_RUNS_COL_line_precision, "sil_precision"},
    {NPR_RUNS_COL_line_recall, "sil_recall"},
    {NPR_RUNS_COL_line_scoring, "sil_scoring"},
};

/* Appends a column called name to t, empty in every row. Returns its
 * index, or -1 (out of memory; t is as it was, less spare capacity). */
static int table_add_col(npr_table *t, const char *name)
{
    char *h = strdup(name);
    char **g = h ? realloc(t->header, ((size_t)t->ncols + 1) * sizeof *g)
                 : NULL;
    if (!g) {
        free(h);
        return -1;
    }
    t->header = g;
    for (size_t r = 0; r < t->nrows; r++) {
        char *e = strdup("");
        g = e ? realloc(t->rows[r], ((size_t)t->ncols + 1) * sizeof *g)
              : NULL;
        if (!g) {
            free(e);
            for (size_t q = 0; q < r; q++)
                free(t->rows[q][t->ncols]);
            free(h);
            return -1;
        }
        t->rows[r] = g;
        g[t->ncols] = e;
    }
    t->header[t->ncols] = h;
    return t->ncols++;
}

/* A run of the sil_* schema read as the current one (line_renamed). */
static int upgrade_line_columns(npr_table *t)
{
    int col[3];
    for (int k = 0; k < 3; k++) {
        col[k] = npr_table_col(t, line_renamed[k].before);
        if (npr_table_col(t, npr_runs_column_names[line_renamed[k].now]) >=
                0 ||
            col[k] < 0)
            return 0; /* the current schema, or no line scores at all */
    }
    for (int k = 0; k < 3; k++) {
        char *name = strdup(npr_runs_column_names[line_renamed[k].now]);
        if (!name)
            return -1;
        free(t->header[col[k]]);
        t->header[col[k]] = name;
    }
    int f1 = table_add_col(t, npr_runs_column_names[NPR_RUNS_COL_line_f1]);
    int tol = f1 < 0 ? -1
                     : table_add_col(t, npr_runs_column_names
                                            [NPR_RUNS_COL_line_tol_px]);
    if (tol < 0)
        return -1;
    for (size_t r = 0; r < t->nrows; r++) {
        char **row = t->rows[r], *end0, *end1, text[32] = "";
        double p = strtod(row[col[0]], &end0), rc = strtod(row[col[1]], &end1);
        double v = npr_line_f1(p, rc);
        if (row[col[0]][0] && !*end0 && row[col[1]][0] && !*end1 && !isnan(v))
            snprintf(text, sizeof text, "%.6f", v);
        char *a = strdup(text);
        char *b = strdup(strcmp(row[col[2]], "pixels") == 0 ? "1" : "");
        if (!a || !b) {
            free(a);
            free(b);
            return -1;
        }
        free(row[f1]);
        row[f1] = a;
        free(row[tol]);
        row[tol] = b;
    }
    return 0;
}

int npr_run_dir_open(const char *dir, npr_run_dir *d, char *err,
                     size_t errlen)
{
    char path[4400];
    memset(d, 0, sizeof *d);
    d->dir = dir;
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    if (npr_table_read(path, &d->t, err, errlen) != 0)
        return -1;
    if (upgrade_line_columns(&d->t) != 0) {
        snprintf(err, errlen, "%s: out of memory", path);
        npr_table_free(&d->t);
        return -1;
    }
    for (int c = 0; c < NPR_RUNS_COLUMN_COUNT; c++)
        d->col[c] = npr_table_col(&d->t, npr_runs_column_names[c]);
    snprintf(path, sizeof path, "%s/env.json", dir);
    size_t len;
    long line;
    const char *why;
    d->env = npr_file_slurp_n(path, &len);
    if (d->env && (npr_json_check(d->env, len, &line, &why) != 0 ||
                   d->env[strspn(d->env, " \t\r\n")] != '{')) {
        /* never appended to, so one that is not JSON is damage (a
         * truncated copy, another file), and none of its values can be
         * trusted */
        snprintf(err, errlen, "%s: line %ld: %s", path, why ? line : 1L,
                 why ? why : "not a JSON object");
        npr_run_dir_close(d);
        return -1;
    }
    return 0;
}

/* d's file name into *t, its path into path: 1, 0 when there is no such
 * file (t untouched), or -1 with a message. */
static int read_optional(const npr_run_dir *d, const char *name,
                         npr_table *t, char *path, size_t n, char *err,
                         size_t errlen)
{
    struct stat st;
    snprintf(path, n, "%s/%s", d->dir, name);
    if (stat(path, &st) != 0)
        return 0;
    return npr_table_read(path, t, err, errlen) != 0 ? -1 : 1;
}

int npr_run_dir_read_shards(npr_run_dir *d, char *err, size_t errlen)
{
    char path[4400];
    int rc = read_optional(d, "shards.csv", &d->shards, path, sizeof path,
                           err, errlen);
    return rc < 0 ? -1 : 0;
}

/* s as a number >= 0 (a repetition's median_ms; 0 when it timed no
 * frame). */
static int parse_ms(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(v) || v < 0.0)
        return -1;
    *out = v;
    return 0;
}

typedef struct cell_row {
    long cell;
    size_t row;
} cell_row;

static int by_cell_row(const void *a, const void *b)
{
    const cell_row *x = a, *y = b;
    if (x->cell != y->cell)
        return (x->cell > y->cell) - (x->cell < y->cell);
    return (x->row > y->row) - (x->row < y->row);
}

/* reps.csv's rows checked: the fields its readers use well-formed, and no
 * cell with more repetitions than a run makes. 0, or -1 with a message. */
static int check_reps(const npr_table *t, const char *path, char *err,
                      size_t errlen)
{
    int col[3] = {npr_table_col(t, "cell"), npr_table_col(t, "round"),
                  npr_table_col(t, "median_ms")};
    cell_row *cr = malloc((t->nrows ? t->nrows : 1) * sizeof *cr);
    if (!cr) {
        snprintf(err, errlen, "%s: out of memory", path);
        return -1;
    }
    for (size_t r = 0; r < t->nrows; r++) {
        const char *v[3] = {t->rows[r][col[0]], t->rows[r][col[1]],
                            t->rows[r][col[2]]};
        long round;
        double ms;
        int bad = parse_count(v[0], &cr[r].cell) != 0          ? 0
                  : v[1][0] && parse_count(v[1], &round) != 0 ? 1
                  : parse_ms(v[2], &ms) != 0                  ? 2
                                                              : -1;
        if (bad >= 0) {
            static const char *const name[3] = {"cell", "round",
                                                "median_ms"};
            snprintf(err, errlen, "%s: line %ld: %s '%s' is not %s", path,
                     t->line[r], name[bad], v[bad],
                     bad == 2 ? "a number >= 0" : "a count");
            free(cr);
            return -1;
        }
        cr[r].row = r;
    }
    qsort(cr, t->nrows, sizeof *cr, by_cell_row);
    for (size_t r = NPR_RUN_REPS_MAX; r < t->nrows; r++)
        if (cr[r].cell == cr[r - NPR_RUN_REPS_MAX].cell) {
            snprintf(err, errlen, "%s: line %ld: cell %ld's repetition "
                     "%d: no run makes more than %d (repeat='s largest)",
                     path, t->line[cr[r].row], cr[r].cell,
                     NPR_RUN_REPS_MAX + 1, NPR_RUN_REPS_MAX);
            free(cr);
            return -1;
        }
    free(cr);
    return 0;
}

int npr_run_dir_read_reps(npr_run_dir *d, char *err, size_t errlen)
{
    char path[4400];
    int rc = read_optional(d, "reps.csv", &d->reps, path, sizeof path, err,
                           errlen);
    if (rc <= 0)
        return rc;
    if (npr_table_col(&d->reps, "cell") < 0 ||
        npr_table_col(&d->reps, "round") < 0 ||
        npr_table_col(&d->reps, "median_ms") < 0) {
        snprintf(err, errlen, "%s: line 1: no cell, round and median_ms "
                 "columns in the header", path);
        npr_table_free(&d->reps);
        return -1;
    }
    if (check_reps(&d->reps, path, err, errlen) != 0) {
        npr_table_free(&d->reps);
        return -1;
    }
    d->has_reps = 1;
    return 0;
}

/* One row of frames.csv into *fr; -1 with a message naming it. */
static int frame_of(char **row, const int col[3], const char *path,
                    long line, npr_run_frame *fr, char *err, size_t errlen)
{
    static const char *const name[3] = {"cell", "repetition", "ms"};
    const char *v[3] = {row[col[0]], row[col[1]], row[col[2]]};
    long rep;
    char *end;
    errno = 0;
    fr->ms = strtod(v[2], &end);
    int bad = parse_count(v[0], &fr->cell) != 0 ? 0
              : parse_count(v[1], &rep) != 0 || rep > NPR_RUN_REPS_MAX
                  ? 1
              : end == v[2] || *end || errno || !isfinite(fr->ms) ||
                      fr->ms <= 0.0
                  ? 2
                  : -1;
    if (bad >= 0) {
        char bound[48] = "";
        if (bad == 1)
            snprintf(bound, sizeof bound, " up to repeat='s largest, %d",
                     NPR_RUN_REPS_MAX);
        snprintf(err, errlen, "%s: line %ld: %s '%s' is not %s%s", path,
                 line, name[bad], v[bad],
                 bad == 2 ? "a positive number" : "a count", bound);
        return -1;
    }
    fr->rep = (int)rep;
    return 0;
}

int npr_run_dir_frames(const npr_run_dir *d, npr_run_frame_fn fn, void *ctx,
                       char *err, size_t errlen)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/frames.csv", d->dir);
    npr_table_rows s;
    int rc = npr_table_rows_open(&s, path, err, errlen);
    if (rc != 0)
        return rc == 1 ? 1 : -1;
    static const char *const need[3] = {"cell", "repetition", "ms"};
    int col[3] = {-1, -1, -1};
    for (int c = 0; c < s.ncols; c++)
        for (int k = 0; k < 3; k++)
            col[k] = col[k] < 0 && strcmp(s.header[c], need[k]) == 0
                         ? c
                         : col[k];
    if (s.ncols > 0 && (col[0] < 0 || col[1] < 0 || col[2] < 0)) {
        snprintf(err, errlen, "%s: line 1: no cell, repetition and ms "
                 "columns in the header", path);
        rc = -1;
    }
    char **row;
    long line;
    while (rc == 0 &&
           (rc = npr_table_rows_next(&s, &row, &line, err, errlen)) > 0) {
        npr_run_frame fr;
        rc = frame_of(row, col, path, line, &fr, err, errlen) != 0
                 ? -1
                 : fn(ctx, &fr);
        npr_csv_free_row(row, s.ncols);
    }
    npr_table_rows_close(&s);
    return rc;
}

long npr_run_dir_cell(const npr_run_dir *d, size_t i)
{
    long c;
    return parse_count(npr_run_dir_get(d, i, NPR_RUNS_COL_cell), &c) == 0
               ? c
               : -1;
}

const char *npr_run_dir_get(const npr_run_dir *d, size_t i,
                            npr_runs_column c)
{
    return npr_table_get(&d->t, i, d->col[c]);
}

void npr_run_dir_metrics(const npr_run_dir *d, size_t i,
                         npr_runs_metrics *m)
{
    const char *field[NPR_RUNS_COLUMN_COUNT];
    for (int c = 0; c < NPR_RUNS_COLUMN_COUNT; c++)
        field[c] = npr_run_dir_get(d, i, (npr_runs_column)c);
    /* Parse column by column so that one bad field unsets only itself. */
    npr_runs_column bad;
    while (npr_runs_metrics_parse(field, m, &bad) != 0)
        field[bad] = "";
}

void npr_run_dir_close(npr_run_dir *d)
{
    npr_table_free(&d->t);
    npr_table_free(&d->shards);
    npr_table_free(&d->reps);
    free(d->env);
    memset(d, 0, sizeof *d);
}
