/*
 * Speed ratios of a run's cells to their base cells (ratios.h says what
 * they are and how the base is chosen).
 */
#include "ratios.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "cell_family.h"
#include "csv.h"
#include "spec_text.h"
#include "stats.h"
#include "run_dir.h"

/* One cell's repetitions as reps.csv gives them. */
typedef struct rep_set {
    double *logm; /* log of each repetition's median_ms */
    double *logc; /* log of its cpu_ms; NaN where it has none */
    long *round;  /* its round; 0 when the field is empty */
    size_t n, cap;
    int all_rounds;  /* every repetition has a round number */
    char shard[16];  /* reps.csv's shard field (merged runs), or "" */
} rep_set;

/* A cell number and the runs.csv row that holds it. */
typedef struct cell_row {
    long cell;
    size_t row;
} cell_row;

struct npr_ratio_run {
    npr_run_dir d; /* runs.csv, reps.csv */
    /* each cell number's first row, by cell number: looked up, not
     * indexed, as the numbers (a shard's, or any) can be far apart */
    cell_row *cells;
    size_t ncells;
    int has_reps;
    rep_set *reps;  /* indexed by runs.csv row, one per row */
};

static const char *fld(const npr_ratio_run *run, size_t i,
                       npr_runs_column c)
{
    return npr_run_dir_get(&run->d, i, c);
}

static long cell_at(const npr_ratio_run *run, size_t i)
{
    return npr_run_dir_cell(&run->d, i);
}

static int row_is_ok(const npr_ratio_run *run, size_t i)
{
    return strcmp(fld(run, i, NPR_RUNS_COL_status), "ok") == 0;
}

static int row_has_lines(const npr_ratio_run *run, size_t i)
{
    const char *l = fld(run, i, NPR_RUNS_COL_lines);
    return *l && strcmp(l, "none") != 0;
}

static int by_cell_number(const void *a, const void *b)
{
    long x = ((const cell_row *)a)->cell, y = ((const cell_row *)b)->cell;
    return (x > y) - (x < y);
}

/* By cell number, then row: a cell's first row first. */
static int by_cell(const void *a, const void *b)
{
    const cell_row *x = a, *y = b;
    if (x->cell != y->cell)
        return (x->cell > y->cell) - (x->cell < y->cell);
    return (x->row > y->row) - (x->row < y->row);
}

/* The row of cell number c, or -1. */
static long row_of(const npr_ratio_run *run, long c)
{
    cell_row key = {c, 0};
    const cell_row *at = c < 1 ? NULL
                               : bsearch(&key, run->cells, run->ncells,
                                         sizeof key, by_cell_number);
    return at ? (long)at->row : -1;
}

static double parse_num(const char *s)
{
    char *end;
    double v = strtod(s, &end);
    return *s && !*end ? v : NAN;
}

static int rep_push(rep_set *s, double logm, double logc, long round)
{
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 8;
        double *l = realloc(s->logm, cap * sizeof *l);
        if (!l)
            return -1;
        s->logm = l;
        l = realloc(s->logc, cap * sizeof *l);
        if (!l)
            return -1;
        s->logc = l;
        long *r = realloc(s->round, cap * sizeof *r);
        if (!r)
            return -1;
        s->round = r;
        s->cap = cap;
    }
    s->logm[s->n] = logm;
    s->logc[s->n] = logc;
    s->round[s->n] = round;
    s->n++;
    return 0;
}

/* The run's reps.csv (read by npr_run_dir_read_reps) into run->reps. */
static int read_reps(npr_ratio_run *run, char *err, size_t errlen)
{
    const npr_table *t = &run->d.reps;
    if (!run->d.has_reps)
        return 0; /* no reps.csv: no repetition medians to pair */
    int ccell = npr_table_col(t, "cell"), cround = npr_table_col(t, "round");
    int cms = npr_table_col(t, "median_ms");
    int ccpu = npr_table_col(t, "cpu_ms"); /* -1 in an older reps.csv */
    int cshard = npr_table_col(t, "shard");
    run->has_reps = 1;
    for (size_t i = 0; i < run->d.t.nrows; i++)
        run->reps[i].all_rounds = 1;
    for (size_t r = 0; r < t->nrows; r++) {
        long i = row_of(run, strtol(t->rows[r][ccell], NULL, 10));
        double ms = parse_num(t->rows[r][cms]);
        if (i < 0 || !(ms > 0) || !isfinite(ms))
            continue; /* no cell of runs.csv, or a repetition without time */
        rep_set *s = &run->reps[i];
        const char *rs = t->rows[r][cround];
        long round = *rs ? strtol(rs, NULL, 10) : 0;
        if (round < 1) {
            round = 0;
            s->all_rounds = 0;
        }
        if (cshard >= 0)
            snprintf(s->shard, sizeof s->shard, "%s", t->rows[r][cshard]);
        double cpu = ccpu >= 0 ? parse_num(t->rows[r][ccpu]) : NAN;
        double logc = cpu > 0 && isfinite(cpu) ? log(cpu) : NAN;
        if (rep_push(s, log(ms), logc, round) != 0) {
            snprintf(err, errlen, "%s/reps.csv: out of memory", run->d.dir);
            return -1;
        }
    }
    return 0;
}

void npr_ratio_run_free(npr_ratio_run *run)
{
    if (!run)
        return;
    for (size_t i = 0; run->reps && i < run->d.t.nrows; i++) {
        free(run->reps[i].logm);
        free(run->reps[i].logc);
        free(run->reps[i].round);
    }
    free(run->reps);
    free(run->cells);
    npr_run_dir_close(&run->d);
    free(run);
}

int npr_ratio_run_read(const char *run_dir, npr_ratio_run **out, char *err,
                       size_t errlen)
{
    *out = NULL;
    npr_ratio_run *run = calloc(1, sizeof *run);
    if (!run) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (npr_run_dir_open(run_dir, &run->d, err, errlen) != 0) {
        free(run);
        return -1;
    }
    if (npr_run_dir_read_reps(&run->d, err, errlen) != 0) {
        npr_run_dir_close(&run->d);
        free(run);
        return -1;
    }
    size_t n = run->d.t.nrows ? run->d.t.nrows : 1;
    run->cells = malloc(n * sizeof *run->cells);
    run->reps = calloc(n, sizeof *run->reps);
    if (!run->cells || !run->reps) {
        snprintf(err, errlen, "out of memory");
        npr_ratio_run_free(run);
        return -1;
    }
    for (size_t i = 0; i < run->d.t.nrows; i++)
        if (cell_at(run, i) >= 1)
            run->cells[run->ncells++] = (cell_row){cell_at(run, i), i};
    qsort(run->cells, run->ncells, sizeof *run->cells, by_cell);
    size_t k = 0; /* a cell's first row counts */
    for (size_t j = 0; j < run->ncells; j++)
        if (k == 0 || run->cells[j].cell != run->cells[k - 1].cell)
            run->cells[k++] = run->cells[j];
    run->ncells = k;
    if (read_reps(run, err, errlen) != 0) {
        npr_ratio_run_free(run);
        return -1;
    }
    *out = run;
    return 0;
}

int npr_ratio_run_has_reps(const npr_ratio_run *run)
{
    return run->has_reps;
}

int npr_ratio_within_noise(const npr_ratio *r)
{
    return r->has_ci && r->lo <= 1.0 && r->hi >= 1.0;
}

void npr_ratio_cpu_text(const npr_ratio *r, char *out, size_t n)
{
    if (!r->has_cpu)
        snprintf(out, n, "%s", "");
    else if (r->has_cpu_ci)
        snprintf(out, n, "%.2f [%.2f, %.2f]", r->cpu_ratio, r->cpu_lo,
                 r->cpu_hi);
    else
        snprintf(out, n, "%.2f", r->cpu_ratio);
}

const char *npr_pairing_name(npr_pairing p)
{
    return p == NPR_PAIRING_ROUNDS     ? "rounds"
           : p == NPR_PAIRING_UNPAIRED ? "unpaired"
                                       : "";
}

/* ---- the base cell ----------------------------------------------------- */

/* The variant row i's base is looked for as, into out ("" when none),
 * and whether as lines= (*as_lines; else as shade= without lines):
 * ratio_base= (as lines= when it names a line variant, else as shade=
 * without lines, so that a line cell's ratio_base=gooch.vertex is the
 * cost of its lines over gooch.vertex), or for auto its family's base (results/cell_family.h; a
 * composite cell's is its shade= without lines). */
static void base_variant_of(const npr_ratio_run *run, size_t i, char *out,
                            size_t n, int *as_lines)
{
    char b[128];
    npr_spec_value(fld(run, i, NPR_RUNS_COL_spec), "ratio_base", b, sizeof b);
    const char *shade = fld(run, i, NPR_RUNS_COL_shade);
    const char *lines = fld(run, i, NPR_RUNS_COL_lines);
    *as_lines = row_has_lines(run, i);
    if (strcmp(b, "full") == 0) { /* its own variant, at lod=1 */
        snprintf(out, n, "%s", *as_lines ? lines : shade);
        return;
    }
    if (b[0] && strcmp(b, "auto") != 0) {
        /* a shade= variant names the cell with that shading and no lines
         * (what lines over it cost), a lines= one a line cell */
        const npr_family *f = npr_family_of_variant(b);
        *as_lines = f && f->kind == NPR_FAMILY_LINES;
        snprintf(out, n, "%s", b);
        return;
    }
    npr_cell_family f;
    const char *v;
    npr_cell_family_of_row(shade, lines, fld(run, i, NPR_RUNS_COL_params),
                           &f);
    npr_cell_family_base(&f, shade, &v, as_lines);
    snprintf(out, n, "%s", v ? v : "");
}

/* A key=value token of a spec: len bytes at p. */
typedef struct token {
    const char *p;
    size_t len;
} token;

static int cmp_token(const void *a, const void *b)
{
    const token *x = a, *y = b;
    int c = memcmp(x->p, y->p, x->len < y->len ? x->len : y->len);
    return c ? c : (x->len > y->len) - (x->len < y->len);
}

/* spec's tokens, sorted, into a malloc'd array of *n; NULL (and *n 0)
 * when memory is short. Sorted once for the cell whose base is looked
 * for, so that scoring each candidate is t log t, not the t^2 of
 * comparing token by token (a damaged spec may hold thousands). */
static token *sorted_tokens(const char *spec, size_t *n)
{
    size_t cap = 1;
    for (const char *p = spec; *p; p++)
        cap += *p == ':';
    token *t = malloc(cap * sizeof *t);
    *n = 0;
    for (const char *p = spec; t && *p;) {
        size_t len = strcspn(p, ":");
        t[(*n)++] = (token){p, len};
        p += len;
        if (*p == ':')
            p++;
    }
    if (t)
        qsort(t, *n, sizeof *t, cmp_token);
    return t;
}

/* How many of spec a's key=value tokens are among b[0..n-1] (sorted). */
static int shared_tokens(const char *a, const token *b, size_t n)
{
    int count = 0;
    for (const char *p = a; *p;) {
        token key = {p, strcspn(p, ":")};
        count += n && bsearch(&key, b, n, sizeof *b, cmp_token) != NULL;
        p += key.len;
        if (*p == ':')
            p++;
    }
    return count;
}

static int same_field(const npr_ratio_run *run, size_t i, size_t j, int c)
{
    return strcmp(fld(run, i, c), fld(run, j, c)) == 0;
}

static int same_spec_value(const npr_ratio_run *run, size_t i, size_t j,
                           const char *key)
{
    char a[128], b[128];
    npr_spec_value(fld(run, i, NPR_RUNS_COL_spec), key, a, sizeof a);
    npr_spec_value(fld(run, j, NPR_RUNS_COL_spec), key, b, sizeof b);
    return strcmp(a, b) == 0;
}

/* Whether row j can be the base of row i, whose base variant is v, as
 * lines= (as_lines) or as shade= without lines. */
static int base_candidate(const npr_ratio_run *run, size_t i, size_t j,
                          const char *v, int as_lines)
{
    if (!row_is_ok(run, j) || !same_field(run, i, j, NPR_RUNS_COL_model) ||
        !same_field(run, i, j, NPR_RUNS_COL_width) || !same_field(run, i, j, NPR_RUNS_COL_height) ||
        !same_field(run, i, j, NPR_RUNS_COL_backend) || !same_field(run, i, j, NPR_RUNS_COL_samples))
        return 0;
    char b[128];
    npr_spec_value(fld(run, i, NPR_RUNS_COL_spec), "ratio_base", b, sizeof b);
    if (strcmp(b, "full") == 0 && strcmp(fld(run, j, NPR_RUNS_COL_lod), "1") != 0)
        return 0; /* the same cell drawing the full model */
    if (as_lines)
        return row_has_lines(run, j) && strcmp(fld(run, j, NPR_RUNS_COL_lines), v) == 0 &&
               same_field(run, i, j, NPR_RUNS_COL_shade) &&
               same_spec_value(run, i, j, "faces");
    return !row_has_lines(run, j) && strcmp(fld(run, j, NPR_RUNS_COL_shade), v) == 0;
}

long npr_ratio_base_of(const npr_ratio_run *run, long cell, char *variant,
                       size_t n)
{
    char v[64];
    v[0] = '\0';
    long i = row_of(run, cell), best = 0;
    int as_lines = 0;
    if (i >= 0 && row_is_ok(run, (size_t)i))
        base_variant_of(run, (size_t)i, v, sizeof v, &as_lines);
    if (variant)
        snprintf(variant, n, "%s", v);
    if (!v[0])
        return 0;
    int best_score = -1;
    size_t ntok; /* short of memory, every score is 0: the lowest cell */
    token *tok = sorted_tokens(fld(run, (size_t)i, NPR_RUNS_COL_spec), &ntok);
    for (size_t j = 0; j < run->d.t.nrows; j++) {
        if (!base_candidate(run, (size_t)i, j, v, as_lines))
            continue;
        int score = shared_tokens(fld(run, j, NPR_RUNS_COL_spec), tok, ntok);
        long c = cell_at(run, j);
        if (score > best_score || (score == best_score && c < best)) {
            best_score = score;
            best = c;
        }
    }
    free(tok);
    return best;
}

/* ---- ratios ------------------------------------------------------------ */

static void ratio_empty(npr_ratio *out, long cell, long base)
{
    memset(out, 0, sizeof *out);
    out->cell = cell;
    out->base_cell = base;
    out->ratio = out->lo = out->hi = out->p = NAN;
    out->cpu_ratio = out->cpu_lo = out->cpu_hi = NAN;
}

/* runs.csv's fps of the cell over the base's: the ratio without reps. */
static void fps_ratio(const npr_ratio_run *run, size_t i, size_t b,
                      npr_ratio *out, const char *why)
{
    double f = parse_num(fld(run, i, NPR_RUNS_COL_fps));
    double fb = parse_num(fld(run, b, NPR_RUNS_COL_fps));
    if (f > 0 && fb > 0) {
        out->has_ratio = 1;
        out->ratio = f / fb;
        snprintf(out->note, sizeof out->note,
                 "%s: runs.csv's fps ratio, no interval", why);
    } else {
        snprintf(out->note, sizeof out->note, "%s, and no fps in runs.csv",
                 why);
    }
}

/* Sets the ratio from a shift of log median frame time. */
static void from_shift(npr_ratio *out, const npr_shift *s)
{
    out->has_ratio = !isnan(s->est);
    out->ratio = exp(-s->est);
    out->p = s->p;
    if (s->has_ci) {
        /* a larger frame time is a smaller fps: the ends swap */
        out->has_ci = 1;
        out->lo = exp(-s->hi);
        out->hi = exp(-s->lo);
    }
}

/* Sets the cpu ratio from a shift of log cpu_ms over n values. */
static void cpu_from_shift(npr_ratio *out, const npr_shift *s, size_t n)
{
    out->cpu_n = n;
    out->has_cpu = !isnan(s->est);
    out->cpu_ratio = exp(-s->est);
    if (s->has_ci) {
        out->has_cpu_ci = 1;
        out->cpu_lo = exp(-s->hi);
        out->cpu_hi = exp(-s->lo);
    }
}

/* The log values a repetition set is compared on: median_ms, or cpu_ms. */
static const double *values(const rep_set *s, int cpu)
{
    return cpu ? s->logc : s->logm;
}

/* The paired shift of a against b on their rounds in common (a round
 * counts once, with its first repetition), over the values that both
 * sides of a round have: into *s, with the count in *k. Returns 0, 1
 * when no round has both, -1 when memory is short. */
static int paired_shift(const rep_set *a, const rep_set *b, int cpu,
                        npr_shift *s, size_t *k)
{
    const double *va = values(a, cpu), *vb = values(b, cpu);
    double *d = malloc((a->n ? a->n : 1) * sizeof *d);
    if (!d)
        return -1;
    *k = 0;
    for (size_t x = 0; x < a->n; x++) {
        int dup = 0;
        for (size_t y = 0; y < x && !dup; y++)
            dup = a->round[y] == a->round[x];
        for (size_t y = 0; !dup && y < b->n; y++)
            if (b->round[y] == a->round[x]) {
                if (!isnan(va[x]) && !isnan(vb[y]))
                    d[(*k)++] = va[x] - vb[y];
                break;
            }
    }
    int rc = *k == 0 ? 1 : npr_shift_paired(d, *k, NPR_LEVEL, s) != 0 ? -1 : 0;
    free(d);
    return rc;
}

/* The cpu ratio, paired (or unpaired) as the fps ratio was. */
static int cpu_paired(const rep_set *a, const rep_set *b, npr_ratio *out)
{
    npr_shift s;
    size_t k;
    int rc = paired_shift(a, b, 1, &s, &k);
    if (rc == 0)
        cpu_from_shift(out, &s, k);
    return rc < 0 ? -1 : 0;
}

/* s's values that are set (not NaN), into a malloc'd array of *n. */
static double *finite_values(const rep_set *s, int cpu, size_t *n)
{
    const double *v = values(s, cpu);
    double *o = malloc((s->n ? s->n : 1) * sizeof *o);
    *n = 0;
    for (size_t i = 0; o && i < s->n; i++)
        if (!isnan(v[i]))
            o[(*n)++] = v[i];
    return o;
}

static int cpu_unpaired(const rep_set *a, const rep_set *b, npr_ratio *out)
{
    size_t na, nb;
    double *va = finite_values(a, 1, &na), *vb = finite_values(b, 1, &nb);
    int rc = va && vb ? 0 : -1;
    npr_shift s;
    if (rc == 0 && na > 0 && nb > 0) {
        rc = npr_shift_unpaired(vb, nb, va, na, NPR_LEVEL, &s) != 0 ? -1 : 0;
        if (rc == 0)
            cpu_from_shift(out, &s, na < nb ? na : nb);
    }
    free(va);
    free(vb);
    return rc;
}

static int paired_ratio(const rep_set *a, const rep_set *b, npr_ratio *out)
{
    npr_shift s;
    size_t k;
    int rc = paired_shift(a, b, 0, &s, &k);
    if (rc != 0)
        return rc; /* 1: no round in common */
    if (cpu_paired(a, b, out) != 0)
        return -1;
    out->pairing = NPR_PAIRING_ROUNDS;
    out->n = k;
    from_shift(out, &s);
    size_t need = npr_paired_min_n(NPR_LEVEL);
    if (!s.has_ci)
        snprintf(out->note, sizeof out->note,
                 "%zu round%s in common; a 95%% interval needs %zu", k,
                 k == 1 ? "" : "s", need);
    return 0;
}

static int unpaired_ratio(const rep_set *a, const rep_set *b, npr_ratio *out,
                          const char *why)
{
    npr_shift s;
    if (npr_shift_unpaired(b->logm, b->n, a->logm, a->n, NPR_LEVEL, &s) != 0 ||
        cpu_unpaired(a, b, out) != 0)
        return -1;
    out->pairing = NPR_PAIRING_UNPAIRED;
    out->n = a->n < b->n ? a->n : b->n;
    from_shift(out, &s);
    size_t need = npr_unpaired_min_n(NPR_LEVEL);
    if (!s.has_ci)
        snprintf(out->note, sizeof out->note,
                 "unpaired (%s): %zu and %zu repetitions; a 95%% interval "
                 "needs %zu a side",
                 why, a->n, b->n, need);
    else
        snprintf(out->note, sizeof out->note, "unpaired: %s", why);
    return 0;
}

int npr_ratio_between(const npr_ratio_run *run, long cell, long base,
                      npr_ratio *out)
{
    ratio_empty(out, cell, base);
    long i = row_of(run, cell), b = row_of(run, base);
    if (i < 0 || b < 0) {
        snprintf(out->note, sizeof out->note, "cell %ld is not in runs.csv",
                 i < 0 ? cell : base);
        return 0;
    }
    if (!row_is_ok(run, (size_t)i) || !row_is_ok(run, (size_t)b)) {
        long c = !row_is_ok(run, (size_t)i) ? i : b;
        snprintf(out->note, sizeof out->note, "cell %ld did not run (%s)",
                 cell_at(run, (size_t)c), fld(run, (size_t)c, NPR_RUNS_COL_status));
        return 0;
    }
    if (cell == base) {
        out->has_ratio = 1;
        out->ratio = 1.0; /* exactly: the same repetitions */
        const rep_set *self = run->has_reps ? &run->reps[i] : NULL;
        for (size_t k = 0; self && k < self->n && !out->has_cpu; k++)
            if (!isnan(self->logc[k])) {
                out->has_cpu = 1;
                out->cpu_ratio = 1.0;
            }
        snprintf(out->note, sizeof out->note, "the base cell");
        return 0;
    }
    if (!run->has_reps) {
        fps_ratio(run, (size_t)i, (size_t)b, out, "no reps.csv");
        return 0;
    }
    const rep_set *rc = &run->reps[i], *rb = &run->reps[b];
    if (rc->n == 0 || rb->n == 0) {
        char why[64];
        snprintf(why, sizeof why, "no repetitions of cell %ld in reps.csv",
                 rc->n == 0 ? cell : base);
        fps_ratio(run, (size_t)i, (size_t)b, out, why);
        return 0;
    }
    const char *why = NULL;
    char buf[64];
    if (!rc->all_rounds || !rb->all_rounds) {
        why = "a --sequential run, no rounds";
    } else if (strcmp(rc->shard, rb->shard) != 0) {
        snprintf(buf, sizeof buf, "shards %s and %s", rc->shard, rb->shard);
        why = buf;
    } else {
        int p = paired_ratio(rc, rb, out);
        if (p <= 0)
            return p;
        why = "no round in common";
    }
    return unpaired_ratio(rc, rb, out, why);
}

int npr_ratio_of(const npr_ratio_run *run, long cell, npr_ratio *out)
{
    char v[64];
    long base = npr_ratio_base_of(run, cell, v, sizeof v);
    if (base == 0) {
        ratio_empty(out, cell, 0);
        long i = row_of(run, cell);
        snprintf(out->base_variant, sizeof out->base_variant, "%s", v);
        if (i < 0)
            snprintf(out->note, sizeof out->note, "not in runs.csv");
        else if (!row_is_ok(run, (size_t)i))
            snprintf(out->note, sizeof out->note, "did not run (%s)",
                     fld(run, (size_t)i, NPR_RUNS_COL_status));
        else if (!v[0])
            snprintf(out->note, sizeof out->note,
                     "no base: its family has no 2004 variant (set ratio_base=)");
        else {
            char w[64];
            int as_lines;
            base_variant_of(run, (size_t)i, w, sizeof w, &as_lines);
            snprintf(out->note, sizeof out->note,
                     as_lines ? "no base: no ok %s cell of this model, size, "
                                "backend, samples, shade= and faces="
                              : "no base: no ok %s cell without lines of "
                                "this model, size, backend and samples",
                     v);
        }
        return 0;
    }
    if (npr_ratio_between(run, cell, base, out) != 0)
        return -1;
    snprintf(out->base_variant, sizeof out->base_variant, "%s", v);
    return 0;
}

int npr_ratios_compute(const char *run_dir, npr_ratio **out, size_t *n,
                       char *err, size_t errlen)
{
    *out = NULL;
    *n = 0;
    npr_ratio_run *run;
    if (npr_ratio_run_read(run_dir, &run, err, errlen) != 0)
        return -1;
    npr_ratio *r = calloc(run->d.t.nrows ? run->d.t.nrows : 1, sizeof *r);
    int rc = r ? 0 : -1;
    for (size_t i = 0; r && i < run->d.t.nrows && rc == 0; i++)
        rc = npr_ratio_of(run, cell_at(run, i), &r[i]);
    if (rc != 0) {
        snprintf(err, errlen, "out of memory");
        free(r);
    } else {
        *out = r;
        *n = run->d.t.nrows;
    }
    npr_ratio_run_free(run);
    return rc;
}

static void fmt_num(char *out, size_t n, double v, const char *fmt)
{
    if (isnan(v))
        out[0] = '\0';
    else
        snprintf(out, n, fmt, v);
}

int npr_ratios_write(const char *run_dir, const npr_ratio *r, size_t n,
                     char *err, size_t errlen)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/ratios.csv", run_dir);
    npr_atomic out;
    if (npr_atomic_open(&out, path) != 0) {
        snprintf(err, errlen, "cannot write %s: %s", path, strerror(errno));
        return -1;
    }
    FILE *f = out.f;
    static const char *const cols[] = {
        "cell",  "base_cell",   "base_variant", "pairing",      "n",
        "ratio", "ratio_ci_lo", "ratio_ci_hi",  "within_noise", "note",
        "cpu_n", "cpu_ratio",   "cpu_ratio_ci_lo", "cpu_ratio_ci_hi"};
    enum { NCOLS = sizeof cols / sizeof *cols };
    int bad = npr_csv_write_row(f, cols, NCOLS) != 0;
    for (size_t k = 0; !bad && k < n; k++) {
        const npr_ratio *q = &r[k];
        char cell[24], base[24], cnt[24], ratio[32], lo[32], hi[32];
        char ccnt[24], cratio[32], clo[32], chi[32];
        snprintf(cell, sizeof cell, "%ld", q->cell);
        fmt_num(base, sizeof base, q->base_cell ? (double)q->base_cell : NAN,
                "%.0f");
        fmt_num(cnt, sizeof cnt, q->pairing ? (double)q->n : NAN, "%.0f");
        fmt_num(ratio, sizeof ratio, q->has_ratio ? q->ratio : NAN, "%.4f");
        fmt_num(lo, sizeof lo, q->has_ci ? q->lo : NAN, "%.4f");
        fmt_num(hi, sizeof hi, q->has_ci ? q->hi : NAN, "%.4f");
        fmt_num(ccnt, sizeof ccnt,
                q->has_cpu && q->cell != q->base_cell ? (double)q->cpu_n
                                                      : NAN,
                "%.0f");
        fmt_num(cratio, sizeof cratio, q->has_cpu ? q->cpu_ratio : NAN,
                "%.4f");
        fmt_num(clo, sizeof clo, q->has_cpu_ci ? q->cpu_lo : NAN, "%.4f");
        fmt_num(chi, sizeof chi, q->has_cpu_ci ? q->cpu_hi : NAN, "%.4f");
        const char *v[] = {cell,
                           base,
                           q->base_variant,
                           npr_pairing_name(q->pairing),
                           cnt,
                           ratio,
                           lo,
                           hi,
                           q->has_ci ? (npr_ratio_within_noise(q) ? "1" : "0")
                                     : "",
                           q->note,
                           ccnt,
                           cratio,
                           clo,
                           chi};
        bad = npr_csv_write_row(f, v, NCOLS) != 0;
    }
    /* a row that failed has failed the file (out.err) */
    if (npr_atomic_close(&out) != 0) {
        snprintf(err, errlen, "cannot write %s: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}
