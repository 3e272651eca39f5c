#include "compare.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "table.h"
#include "spec.h"
#include "stats.h"

const char *const npr_verdict_names[] = {
#define NPR_VERDICT_NAME(id, name) name,
    NPR_VERDICTS(NPR_VERDICT_NAME)
#undef NPR_VERDICT_NAME
};

npr_verdict npr_compare_verdict(double change, double p, double noise)
{
    if (fabs(change) < noise)
        return NPR_VERDICT_WITHIN_NOISE;
    if (p >= NPR_COMPARE_ALPHA)
        return NPR_VERDICT_NO_CHANGE;
    return change > 0.0   ? NPR_VERDICT_REGRESSED
           : change < 0.0 ? NPR_VERDICT_IMPROVED
                          : NPR_VERDICT_NO_CHANGE;
}

static const char usage[] =
    "usage: nprbench compare BASE_DIR NEW_DIR [options]\n"
    "\n"
    "Compares the frame times of two runs cell by cell (cells are matched\n"
    "by their spec, save= and cell_timeout= aside): the relative change in\n"
    "median frame time with its 95% bootstrap interval, a Mann-Whitney U\n"
    "p-value, and a verdict:\n"
    "  within-noise  |change| below the noise threshold\n"
    "  no-change     p >= 0.05\n"
    "  improved      faster, regressed: slower\n"
    "checked in that order. Without frames.csv the change comes from\n"
    "runs.csv's ft_median_ms and the verdict from the noise threshold alone.\n"
    "On stderr it says where the runs' env.json differ (build, machine, GL,\n"
    "llvmpipe's threads) and when most cells moved the same way, which is\n"
    "more often the machine than the variants.\n"
    "\n"
    "options:\n"
    "  --noise PCT            noise threshold in percent (default 2)\n"
    "  --fail-on-regression   exit 1 when any cell regressed\n"
    "  --out FILE             write the table there (default\n"
    "                         NEW_DIR/compare.csv)\n"
    "  -h, --help             this text\n"
    "\n"
    "exit status: 0 done, 1 a cell regressed (with --fail-on-regression),\n"
    "2 bad arguments or an unreadable run, 3 compare.csv not written.\n";

/* ---- reading a run ----------------------------------------------------- */

typedef struct cell {
    int number; /* runs.csv `cell`, which frames.csv refers to */
    char *spec, *model, *shade, *lines, *error;
    char *key; /* spec without the keys that change nothing timed */
    int ok;
    double ft_median; /* NAN when absent */
    double *ms;       /* the cell's frame times from frames.csv */
    size_t nms, cap;
} cell;

/* What cells are matched by: the spec without save= (which frames the
 * untimed capture pass keeps) and cell_timeout= (how long a cell may
 * take), so runs that differ only there still compare. malloc'd. */
static char *match_key(const char *spec)
{
    size_t n = strlen(spec) + 1;
    char *a = malloc(n), *b = malloc(n);
    if (a && b) {
        npr_spec_without(spec, "save", a, n);
        npr_spec_without(a, "cell_timeout", b, n);
    }
    free(a);
    return b;
}

typedef struct run {
    const char *dir;
    cell *cells;
    size_t n;
    int has_frames;
} run;

static void run_free(run *r)
{
    for (size_t i = 0; i < r->n; i++) {
        cell *c = &r->cells[i];
        free(c->spec);
        free(c->key);
        free(c->model);
        free(c->shade);
        free(c->lines);
        free(c->error);
        free(c->ms);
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

enum { ERR = 1024 };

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

static int push_ms(cell *c, double ms)
{
    if (c->nms == c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 256;
        double *v = realloc(c->ms, cap * sizeof *v);
        if (!v)
            return -1;
        c->ms = v;
        c->cap = cap;
    }
    c->ms[c->nms++] = ms;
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
    if (nh > 0 && (c_cell < 0 || c_ms < 0)) {
        snprintf(err, ERR, "%s: no '%s' column in the header", path,
                 c_cell < 0 ? "cell" : "ms");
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
        double ms;
        const char *num = c_cell < n ? row[c_cell] : "";
        const char *val = c_ms < n ? row[c_ms] : "";
        if (parse_int(num, &key.number) != 0) {
            snprintf(err, ERR, "%s: row %d: cell '%s' is not a number", path,
                     line, num);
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
        if (last && push_ms(last->c, ms) != 0) {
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

static int run_load(run *r, const char *dir, char *err)
{
    memset(r, 0, sizeof *r);
    r->dir = dir;
    if (read_runs_csv(r, err) != 0 || read_frames_csv(r, err) != 0) {
        run_free(r);
        return -1;
    }
    return 0;
}

/* ---- matching and comparing ------------------------------------------- */

typedef struct result {
    const cell *base, *new_;
    double base_ms, new_ms, change, lo, hi, p; /* NAN: does not apply */
    npr_verdict verdict;
    char note[256];
} result;

static int cmp_by_spec(const void *a, const void *b)
{
    const cell *x = *(const cell *const *)a, *y = *(const cell *const *)b;
    int c = strcmp(x->key, y->key);
    /* Ties by position, so the k-th duplicate pairs with the k-th. */
    return c ? c : (x > y) - (x < y);
}

/* match[i] = the base cell paired with new cell i, or NULL. Base cells
 * left unpaired keep paired[j] == 0. */
static int match_cells(const run *base, const run *new_, const cell **match,
                       char *paired)
{
    const cell **b = malloc((base->n ? base->n : 1) * sizeof *b);
    const cell **n = malloc((new_->n ? new_->n : 1) * sizeof *n);
    if (!b || !n) {
        free(b);
        free(n);
        return -1;
    }
    for (size_t i = 0; i < base->n; i++)
        b[i] = &base->cells[i];
    for (size_t i = 0; i < new_->n; i++)
        n[i] = &new_->cells[i];
    qsort(b, base->n, sizeof *b, cmp_by_spec);
    qsort(n, new_->n, sizeof *n, cmp_by_spec);
    size_t i = 0, j = 0;
    while (i < base->n && j < new_->n) {
        int c = strcmp(b[i]->key, n[j]->key);
        if (c == 0) {
            match[n[j] - new_->cells] = b[i];
            paired[b[i] - base->cells] = 1;
            i++;
            j++;
        } else if (c < 0) {
            i++;
        } else {
            j++;
        }
    }
    free(b);
    free(n);
    return 0;
}

static double median_of(const double *v, size_t n, double *scratch)
{
    memcpy(scratch, v, n * sizeof *v);
    return npr_median(scratch, n);
}

/* Fills in r for the pair r->base, r->new_. Returns -1 on memory. */
static int compare_pair(result *r, double noise)
{
    const cell *b = r->base, *n = r->new_;
    r->base_ms = r->new_ms = r->change = r->lo = r->hi = r->p = NAN;
    r->note[0] = '\0';
    if (!b || !n) {
        const cell *c = b ? b : n;
        r->verdict = b ? NPR_VERDICT_MISSING_IN_NEW
                       : NPR_VERDICT_MISSING_IN_BASE;
        if (c->ok && c->nms > 0) {
            double *s = malloc(c->nms * sizeof *s);
            if (!s)
                return -1;
            *(b ? &r->base_ms : &r->new_ms) = median_of(c->ms, c->nms, s);
            free(s);
        } else if (c->ok) {
            *(b ? &r->base_ms : &r->new_ms) = c->ft_median;
        } else {
            snprintf(r->note, sizeof r->note, "error in %s%s%s",
                     b ? "base" : "new", c->error[0] ? ": " : "", c->error);
        }
        return 0;
    }
    r->verdict = NPR_VERDICT_NOT_COMPARED;
    if (!b->ok || !n->ok) {
        const cell *bad = !b->ok ? b : n;
        snprintf(r->note, sizeof r->note, "error in %s%s%s",
                 !b->ok && !n->ok ? "both" : !b->ok ? "base" : "new",
                 bad->error[0] ? ": " : "", bad->error);
        return 0;
    }
    if (b->nms > 0 && n->nms > 0) {
        size_t most = b->nms > n->nms ? b->nms : n->nms;
        double *s = malloc(most * sizeof *s), u;
        if (!s)
            return -1;
        r->base_ms = median_of(b->ms, b->nms, s);
        r->new_ms = median_of(n->ms, n->nms, s);
        free(s);
        r->change = r->new_ms / r->base_ms - 1.0;
        if (npr_bootstrap_ratio_ci(b->ms, b->nms, n->ms, n->nms,
                                   NPR_BOOTSTRAP_RESAMPLES, 1u, 0.95, &r->lo,
                                   &r->hi) != 0 ||
            npr_mann_whitney_u(n->ms, n->nms, b->ms, b->nms, &u, &r->p) != 0)
            return -1;
        r->verdict = npr_compare_verdict(r->change, r->p, noise);
        return 0;
    }
    r->base_ms = b->ft_median;
    r->new_ms = n->ft_median;
    if (!(r->base_ms > 0.0) || !(r->new_ms > 0.0)) {
        snprintf(r->note, sizeof r->note,
                 "no frame times and no ft_median_ms in %s",
                 !(r->base_ms > 0.0) ? "base" : "new");
        return 0;
    }
    r->change = r->new_ms / r->base_ms - 1.0;
    r->verdict = npr_compare_verdict(r->change, NAN, noise);
    const char *side = b->nms == 0 && n->nms == 0 ? "either run"
                       : b->nms == 0              ? "base"
                                                  : "new";
    snprintf(r->note, sizeof r->note,
             "no frame times in %s: change from ft_median_ms, no interval "
             "or p-value, verdict from the noise threshold alone",
             side);
    return 0;
}

/* ---- output ------------------------------------------------------------ */

static void fmt(char *out, size_t n, const char *format, double v)
{
    if (isnan(v))
        out[0] = '\0';
    else
        snprintf(out, n, format, v);
}

/* A label from NEW, or from BASE where NEW lacks the column. */
#define LABEL(r, field)                                                      \
    ((r)->new_ && ((r)->new_->field[0] || !(r)->base) ? (r)->new_->field     \
                                                      : (r)->base->field)

static int write_csv(FILE *f, const result *rs, size_t n)
{
    static const char *const header[] = {
        "spec",         "model",         "shade",  "lines",
        "base_median_ms", "new_median_ms", "change", "change_ci_lo",
        "change_ci_hi", "p_value",       "verdict", "note"};
    enum { NCOL = sizeof header / sizeof header[0] };
    if (npr_csv_write_row(f, header, NCOL) != 0)
        return -1;
    for (size_t i = 0; i < n; i++) {
        const result *r = &rs[i];
        char num[6][32];
        fmt(num[0], 32, "%.4f", r->base_ms);
        fmt(num[1], 32, "%.4f", r->new_ms);
        fmt(num[2], 32, "%.6f", r->change);
        fmt(num[3], 32, "%.6f", r->lo);
        fmt(num[4], 32, "%.6f", r->hi);
        fmt(num[5], 32, "%.6g", r->p);
        const char *v[NCOL] = {
            LABEL(r, spec), LABEL(r, model), LABEL(r, shade), LABEL(r, lines),
            num[0],         num[1],          num[2],          num[3],
            num[4],         num[5],          npr_verdict_names[r->verdict],
            r->note};
        if (npr_csv_write_row(f, v, NCOL) != 0)
            return -1;
    }
    return 0;
}

static void print_table(const result *rs, size_t n)
{
    printf("%-15s %8s  %-18s %7s %9s %9s  %s\n", "verdict", "change",
           "95% interval", "p", "base ms", "new ms", "spec");
    for (size_t i = 0; i < n; i++) {
        const result *r = &rs[i];
        const cell *c = r->new_ ? r->new_ : r->base;
        char change[16] = "-", ci[40] = "-", p[16] = "-", bms[16] = "-",
             nms[16] = "-";
        if (!isnan(r->change))
            snprintf(change, sizeof change, "%+.1f%%", 100.0 * r->change);
        if (!isnan(r->lo))
            snprintf(ci, sizeof ci, "[%+.1f%%, %+.1f%%]", 100.0 * r->lo,
                     100.0 * r->hi);
        if (!isnan(r->p))
            snprintf(p, sizeof p, r->p < 0.001 ? "<0.001" : "%.3f", r->p);
        if (!isnan(r->base_ms))
            snprintf(bms, sizeof bms, "%.3f", r->base_ms);
        if (!isnan(r->new_ms))
            snprintf(nms, sizeof nms, "%.3f", r->new_ms);
        printf("%-15s %8s  %-18s %7s %9s %9s  %s%s%s%s\n",
               npr_verdict_names[r->verdict], change, ci, p, bms, nms,
               c->spec, r->note[0] ? "  (" : "", r->note,
               r->note[0] ? ")" : "");
    }
    size_t count[NPR_VERDICT_COUNT] = {0};
    for (size_t i = 0; i < n; i++)
        count[rs[i].verdict]++;
    printf("%zu cell%s:", n, n == 1 ? "" : "s");
    const char *sep = " ";
    for (int v = 0; v < NPR_VERDICT_COUNT; v++) {
        if (count[v]) {
            printf("%s%zu %s", sep, count[v], npr_verdict_names[v]);
            sep = ", ";
        }
    }
    printf("\n");
}

/* ---- what explains a change besides the variants ---------------------- */

/* Says on stderr which of what the runs' env.json record about the build,
 * the machine and the GL differs: any of these changes speed for every
 * cell, and should be read before the verdicts. */
static void say_env_differences(const char *base_dir, const char *new_dir)
{
    static const char *const keys[] = {
        "backend",     "gl_renderer",    "gl_version",     "cpu_model",
        "cpu_count",   "LP_NUM_THREADS", "GALLIUM_DRIVER", "malloc_tuning",
        "build_type",  "compiler",       "git_revision",   "hostname",
        "os"};
    const char *dirs[2] = {base_dir, new_dir};
    char *env[2];
    for (int k = 0; k < 2; k++) {
        char path[4200];
        snprintf(path, sizeof path, "%s/env.json", dirs[k]);
        env[k] = npr_file_slurp(path);
        if (!env[k])
            fprintf(stderr, "nprbench compare: %s has no env.json: whether "
                    "the build or the machine changed is not known\n",
                    dirs[k]);
    }
    for (size_t i = 0; env[0] && env[1] && i < sizeof keys / sizeof *keys;
         i++) {
        char a[512], b[512];
        npr_json_flat_value(env[0], keys[i], a, sizeof a);
        npr_json_flat_value(env[1], keys[i], b, sizeof b);
        if (strcmp(a, b) != 0)
            fprintf(stderr, "nprbench compare: env.json: %s is %s in BASE "
                    "but %s in NEW\n", keys[i], a[0] ? a : "null",
                    b[0] ? b : "null");
    }
    free(env[0]);
    free(env[1]);
}

/* When at least 3 in 4 of the compared cells (and 4 or more) moved beyond
 * the noise threshold in one direction, says so on stderr with their
 * median change: a change every cell shares is more often the machine's
 * speed, or something every frame pays, than the variants. */
static void say_common_shift(const result *rs, size_t n, double noise)
{
    double *change = malloc((n + 1) * sizeof *change);
    size_t m = 0, up = 0, down = 0;
    for (size_t i = 0; change && i < n; i++) {
        if (!rs[i].base || !rs[i].new_ || isnan(rs[i].change))
            continue;
        change[m++] = rs[i].change;
        up += rs[i].change >= noise;
        down += rs[i].change <= -noise;
    }
    size_t same = up > down ? up : down;
    if (change && m >= 4 && 4 * same >= 3 * m)
        fprintf(stderr, "nprbench compare: %zu of %zu compared cells are %s "
                "by the noise threshold or more (median change %+.1f%%). A "
                "change every cell shares is more often the machine's speed "
                "than the variants: see the env.json lines, if any, and "
                "compare variants inside one run with --interleave (README, "
                "Run-to-run drift)\n", same, m,
                up > down ? "slower" : "faster",
                100.0 * npr_median(change, m));
    free(change);
}

/* ---- the command ------------------------------------------------------- */

static int parse_noise(const char *s, double *out)
{
    char buf[64], *end;
    snprintf(buf, sizeof buf, "%s", s);
    size_t len = strlen(buf);
    if (len > 0 && buf[len - 1] == '%')
        buf[len - 1] = '\0';
    errno = 0;
    double v = strtod(buf, &end);
    if (end == buf || *end || errno || !isfinite(v) || v < 0.0)
        return -1;
    *out = v / 100.0;
    return 0;
}

int npr_compare_main(int argc, char **argv)
{
    const char *dirs[2] = {NULL, NULL}, *out = NULL;
    double noise = NPR_COMPARE_NOISE;
    int fail_on_regression = 0, ndirs = 0;

    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            fputs(usage, stdout);
            return NPR_COMPARE_EXIT_OK;
        } else if (strcmp(a, "--noise") == 0 || strcmp(a, "--out") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "nprbench compare: %s needs an argument\n%s",
                        a, usage);
                return NPR_COMPARE_EXIT_USAGE;
            }
            const char *v = argv[++i];
            if (strcmp(a, "--out") == 0) {
                out = v;
            } else if (parse_noise(v, &noise) != 0) {
                fprintf(stderr, "nprbench compare: --noise %s: not a "
                        "percentage >= 0 (e.g. 2 for 2%%)\n", v);
                return NPR_COMPARE_EXIT_USAGE;
            }
        } else if (strcmp(a, "--fail-on-regression") == 0) {
            fail_on_regression = 1;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "nprbench compare: unknown option %s\n%s", a,
                    usage);
            return NPR_COMPARE_EXIT_USAGE;
        } else if (ndirs == 2) {
            fprintf(stderr, "nprbench compare: one BASE_DIR and one NEW_DIR, "
                    "'%s' is a third\n%s", a, usage);
            return NPR_COMPARE_EXIT_USAGE;
        } else {
            dirs[ndirs++] = a;
        }
    }
    if (ndirs < 2) {
        fprintf(stderr, "nprbench compare: name BASE_DIR and NEW_DIR\n%s",
                usage);
        return NPR_COMPARE_EXIT_USAGE;
    }

    run base, new_;
    char err[ERR], path[4096];
    int rc = NPR_COMPARE_EXIT_USAGE;
    const cell **match = NULL;
    char *paired = NULL;
    result *rs = NULL;
    if (run_load(&base, dirs[0], err) != 0) {
        fprintf(stderr, "nprbench compare: %s\n", err);
        return rc;
    }
    if (run_load(&new_, dirs[1], err) != 0) {
        fprintf(stderr, "nprbench compare: %s\n", err);
        run_free(&base);
        return rc;
    }
    match = calloc(new_.n + 1, sizeof *match);
    paired = calloc(base.n + 1, 1);
    rs = calloc(new_.n + base.n + 1, sizeof *rs);
    if (!match || !paired || !rs || match_cells(&base, &new_, match, paired))
        goto oom;

    size_t n = 0;
    for (size_t i = 0; i < new_.n; i++)
        rs[n++] = (result){.base = match[i], .new_ = &new_.cells[i]};
    for (size_t i = 0; i < base.n; i++)
        if (!paired[i])
            rs[n++] = (result){.base = &base.cells[i]};
    int regressed = 0;
    for (size_t i = 0; i < n; i++) {
        if (compare_pair(&rs[i], noise) != 0)
            goto oom;
        regressed |= rs[i].verdict == NPR_VERDICT_REGRESSED;
    }

    if (!out) {
        snprintf(path, sizeof path, "%s/compare.csv", dirs[1]);
        out = path;
    }
    printf("base %s%s, new %s%s, noise %g%%\n", dirs[0],
           base.has_frames ? "" : " (no frames.csv)", dirs[1],
           new_.has_frames ? "" : " (no frames.csv)", 100.0 * noise);
    print_table(rs, n);
    say_env_differences(dirs[0], dirs[1]);
    say_common_shift(rs, n, noise);
    FILE *f = fopen(out, "w");
    if (!f || write_csv(f, rs, n) != 0) {
        fprintf(stderr, "nprbench compare: cannot write %s: %s\n", out,
                strerror(errno));
        if (f)
            fclose(f);
        rc = NPR_COMPARE_EXIT_OUTPUT;
        goto done;
    }
    if (fclose(f) != 0) {
        fprintf(stderr, "nprbench compare: cannot write %s: %s\n", out,
                strerror(errno));
        rc = NPR_COMPARE_EXIT_OUTPUT;
        goto done;
    }
    printf("wrote %s\n", out);
    rc = fail_on_regression && regressed ? NPR_COMPARE_EXIT_REGRESSED
                                         : NPR_COMPARE_EXIT_OK;
    goto done;
oom:
    fprintf(stderr, "nprbench compare: out of memory\n");
done:
    free(match);
    free(paired);
    free(rs);
    run_free(&base);
    run_free(&new_);
    return rc;
}
