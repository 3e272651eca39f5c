#include "resume.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "atomic_file.h"
#include "csv.h"
#include "env.h"
#include "run_dir.h"
#include "runner.h"
#include "scorer.h"

#define NPR_REP_METRIC(col, type, merge, fields) "," #col
const char npr_reps_csv_header[] =
    "cell,repetition,round,start_s,frames,median_ms,fps" NPR_REP_METRICS;
#undef NPR_REP_METRIC

void npr_resume_free(npr_resumed_cell *cells, size_t n)
{
    for (size_t i = 0; cells && i < n; i++) {
        for (int r = 0; r < cells[i].nreps; r++)
            free(cells[i].rep[r].ms);
        free(cells[i].rep);
    }
    free(cells);
}

/* What a load works with: the run's cells by their numbers, and the
 * repetitions' frame times as frames.csv gives them. */
typedef struct loader {
    npr_resumed_cell *cell;
    size_t n;
    long *index_of; /* a cell number's index in cell[], or -1 */
    long max_number;
    size_t *got;    /* per cell and kept repetition: frames read */
    size_t *cap;
    size_t *first;  /* cell i's first entry in got and cap */
    size_t total;   /* entries in got and cap: the kept repetitions */
} loader;

static long index_of(const loader *l, long number)
{
    return number >= 1 && number <= l->max_number ? l->index_of[number] : -1;
}

/* A frame of frames.csv onto its repetition, when that one is kept. */
static int take_frame(void *ctx, const npr_run_frame *fr)
{
    loader *l = ctx;
    long i = index_of(l, fr->cell);
    int rep = fr->rep - 1;
    if (i < 0 || rep < 0 || rep >= l->cell[i].nreps)
        return 0;
    npr_resumed_rep *r = &l->cell[i].rep[rep];
    size_t k = l->first[i] + (size_t)rep;
    if (l->got[k] >= (size_t)r->frames)
        return 0; /* more than reps.csv says: its first ones are the ones */
    if (l->got[k] == l->cap[k]) {
        size_t cap = l->cap[k] ? 2 * l->cap[k] : 64;
        double *ms = realloc(r->ms, cap * sizeof *ms);
        if (!ms)
            return 2; /* out of memory: npr_resume_load says so */
        r->ms = ms;
        l->cap[k] = cap;
    }
    r->ms[l->got[k]++] = fr->ms;
    return 0;
}

/* Whether a table's header is this build's, `want` being its names joined
 * by commas. */
static int header_is(const npr_table *t, const char *want)
{
    const char *p = want;
    for (int c = 0; c < t->ncols; c++) {
        size_t len = strlen(t->header[c]);
        char after = c + 1 < t->ncols ? ',' : '\0';
        if (strncmp(p, t->header[c], len) != 0 || p[len] != after)
            return 0;
        p += len + 1;
    }
    return t->ncols > 0;
}

/* Opens path's temporary twin (results/atomic_file.h): a kill during a
 * rewrite leaves the old file whole. */
static int open_tmp(npr_atomic *a, const char *path, char *err,
                    size_t errlen)
{
    if (npr_atomic_open(a, path) == 0)
        return 0;
    snprintf(err, errlen, "rewriting %s failed: %s", path, strerror(errno));
    return -1;
}

/* Renames it over path unless bad (a write failed, or memory ran out)
 * or a write failed unseen. */
static int commit_file(npr_atomic *a, int bad, char *err, size_t errlen)
{
    if (bad) {
        int e = a->err ? a->err : ENOMEM;
        npr_atomic_discard(a);
        snprintf(err, errlen, "rewriting %s failed: %s", a->path,
                 strerror(e));
        return -1;
    }
    if (npr_atomic_close(a) == 0)
        return 0;
    snprintf(err, errlen, "rewriting %s failed: %s", a->path, strerror(errno));
    return -1;
}

/* The kept runs.csv rows (the table read back, its header this build's). */
static int rewrite_runs(const char *dir, const npr_run_dir *d,
                        const loader *l, char *err, size_t errlen)
{
    char path[4200];
    npr_atomic a;
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    if (open_tmp(&a, path, err, errlen) != 0)
        return -1;
    FILE *f = a.f;
    int bad = npr_runs_csv_header(f) != 0;
    for (size_t r = 0; !bad && r < d->t.nrows; r++) {
        long i = index_of(l, npr_run_dir_cell(d, r));
        if (i < 0 || l->cell[i].kept == (int)r + 1) /* not ours, or stands */
            bad = npr_csv_write_row(f, (const char *const *)d->t.rows[r],
                                    d->t.ncols) != 0;
    }
    return commit_file(&a, bad, err, errlen);
}

/* The kept repetitions' lines of reps.csv and frames.csv. */
static int rewrite_reps(const char *dir, const npr_table *t, const int *row,
                        size_t nrows, const loader *l, char *err,
                        size_t errlen)
{
    char path[4200];
    npr_atomic a;
    snprintf(path, sizeof path, "%s/reps.csv", dir);
    if (open_tmp(&a, path, err, errlen) != 0)
        return -1;
    FILE *f = a.f;
    int bad = fprintf(f, "%s\n", npr_reps_csv_header) < 0;
    for (size_t r = 0; !bad && r < nrows; r++)
        if (row[r])
            bad = npr_csv_write_row(f, (const char *const *)t->rows[r],
                                    t->ncols) != 0;
    if (commit_file(&a, bad, err, errlen) != 0)
        return -1;

    /* frames.csv line by line, as written: the kept repetitions' first
     * `frames` lines, and every line of a cell not in this run */
    snprintf(path, sizeof path, "%s/frames.csv", dir);
    FILE *in = fopen(path, "rb");
    if (!in)
        return 0; /* none: every repetition runs again */
    if (open_tmp(&a, path, err, errlen) != 0) {
        fclose(in);
        return -1;
    }
    f = a.f;
    size_t *seen = calloc(l->total + 1, sizeof *seen), cap = 0;
    char *line = NULL;
    ssize_t len;
    bad = !seen;
    for (long no = 1; !bad && (len = getline(&line, &cap, in)) > 0; no++) {
        if (line[len - 1] != '\n')
            break; /* cut off by the kill */
        char *end;
        long number = strtol(line, &end, 10);
        long r = *end == ',' ? strtol(end + 1, NULL, 10) - 1 : -1;
        long i = index_of(l, number);
        int keep = no == 1 || (i < 0 && number > 0);
        if (i >= 0 && r >= 0 && r < l->cell[i].nreps) {
            size_t k = l->first[i] + (size_t)r;
            keep = seen[k]++ < (size_t)l->cell[i].rep[r].frames;
        }
        if (keep)
            bad = fwrite(line, 1, (size_t)len, f) != (size_t)len;
    }
    free(line);
    free(seen);
    fclose(in);
    return commit_file(&a, bad, err, errlen);
}

/* A tidy file (built.csv, a scorer's): its header and the lines of cells
 * whose rows stand; a line without its newline is left out. */
static int rewrite_tidy(const char *dir, const char *name, const loader *l,
                        char *err, size_t errlen)
{
    char path[4200];
    npr_atomic a;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *text = npr_file_slurp(path);
    if (!text)
        return 0; /* the run wrote none */
    if (open_tmp(&a, path, err, errlen) != 0) {
        free(text);
        return -1;
    }
    int first = 1;
    for (char *p = text, *end; (end = strchr(p, '\n')); p = end + 1) {
        long i = index_of(l, strtol(p, NULL, 10));
        if (first || i < 0 || l->cell[i].kept)
            fwrite(p, 1, (size_t)(end - p + 1), a.f);
        first = 0;
    }
    free(text);
    return commit_file(&a, 0, err, errlen);
}

/* The tidy files a run can write: built.csv and the scorers'. */
static int rewrite_tidy_files(const char *dir, const loader *l, char *err,
                              size_t errlen)
{
    if (rewrite_tidy(dir, NPR_BUILT_CSV, l, err, errlen) != 0)
        return -1;
    for (int s = 0; npr_scorers[s]; s++) {
        const char *name = npr_scorers[s]->tidy_file;
        int seen = 0;
        for (int q = 0; name && q < s; q++)
            seen |= npr_scorers[q]->tidy_file &&
                    strcmp(npr_scorers[q]->tidy_file, name) == 0;
        if (name && !seen && rewrite_tidy(dir, name, l, err, errlen) != 0)
            return -1;
    }
    return 0;
}

/* A repetition's metrics from its reps.csv row. */
static void rep_metrics(const npr_table *t, size_t r, npr_runs_metrics *m)
{
    memset(m, 0, sizeof *m);
#define NPR_REP_METRIC(col, type, merge, fields)                             \
    {                                                                        \
        const char *s = npr_table_get(t, r, npr_table_col(t, #col));         \
        char *end;                                                           \
        double v = strtod(s, &end);                                          \
        if (*s && !*end) {                                                   \
            m->col = (NPR_RUNS_CTYPE_##type)v;                               \
            m->has_##col = 1;                                                \
        }                                                                    \
    }
    NPR_REP_METRICS
#undef NPR_REP_METRIC
}

/* Cell i's repetitions from reps.csv: 1, 2, ... while each comes next;
 * row[r] is set for each reps.csv row taken. */
static int take_reps(const npr_table *t, loader *l, int *row)
{
    int ccell = npr_table_col(t, "cell"), crep = npr_table_col(t, "repetition");
    int cround = npr_table_col(t, "round"), cstart = npr_table_col(t, "start_s");
    int cframes = npr_table_col(t, "frames");
    for (size_t r = 0; r < t->nrows; r++) {
        long i = index_of(l, strtol(npr_table_get(t, r, ccell), NULL, 10));
        long rep = strtol(npr_table_get(t, r, crep), NULL, 10);
        long frames = strtol(npr_table_get(t, r, cframes), NULL, 10);
        if (i < 0) {
            row[r] = 1; /* a cell not in this run (--force): kept as it is */
            continue;
        }
        if (rep != l->cell[i].nreps + 1 || frames < 1)
            continue; /* out of order, or no frames */
        npr_resumed_cell *c = &l->cell[i];
        npr_resumed_rep *g = realloc(c->rep, (size_t)rep * sizeof *g);
        if (!g)
            return -1;
        c->rep = g;
        npr_resumed_rep *p = &c->rep[c->nreps++];
        memset(p, 0, sizeof *p);
        p->round = (int)strtol(npr_table_get(t, r, cround), NULL, 10);
        p->start_s = strtod(npr_table_get(t, r, cstart), NULL);
        p->frames = (int)frames;
        rep_metrics(t, r, &p->m);
        row[r] = 1;
    }
    return 0;
}

/* Drops each cell's repetitions from the first one whose frames frames.csv
 * does not hold whole, and the reps.csv rows that go with them. */
static void drop_short(const npr_table *t, loader *l, int *row)
{
    for (size_t i = 0; i < l->n; i++) {
        npr_resumed_cell *c = &l->cell[i];
        for (int r = 0; r < c->nreps; r++)
            if (l->got[l->first[i] + (size_t)r] != (size_t)c->rep[r].frames) {
                for (int q = r; q < c->nreps; q++)
                    free(c->rep[q].ms);
                c->nreps = r;
            }
    }
    int ccell = npr_table_col(t, "cell"), crep = npr_table_col(t, "repetition");
    for (size_t r = 0; r < t->nrows; r++) {
        long i = index_of(l, strtol(npr_table_get(t, r, ccell), NULL, 10));
        if (row[r] && i >= 0 &&
            strtol(npr_table_get(t, r, crep), NULL, 10) > l->cell[i].nreps)
            row[r] = 0;
    }
}

/* The rows of runs.csv that stand: the first of each of the run's cells
 * whose status is not interrupted. */
static void take_rows(const npr_run_dir *d, loader *l)
{
    for (size_t r = 0; r < d->t.nrows; r++) {
        long i = index_of(l, npr_run_dir_cell(d, r));
        const char *status = npr_run_dir_get(d, r, NPR_RUNS_COL_status);
        if (i < 0 || l->cell[i].kept || strcmp(status, "interrupted") == 0)
            continue;
        l->cell[i].kept = (int)r + 1; /* 1-based: 0 is "none" */
        l->cell[i].kept_ok = strcmp(status, "ok") == 0;
    }
}

int npr_resume_load(const char *dir, const int *numbers, size_t n,
                    npr_resumed_cell **out, char *err, size_t errlen)
{
    *out = NULL;
    loader l = {.n = n};
    npr_run_dir d;
    int rc = -1, *row = NULL;
    if (npr_run_dir_open(dir, &d, err, errlen) != 0)
        return -1;
    char names[8192] = "";
    for (int c = 0; c < NPR_RUNS_COLUMN_COUNT; c++)
        snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s",
                 c ? "," : "", npr_runs_column_names[c]);
    if (!header_is(&d.t, names)) {
        snprintf(err, errlen, "%s/runs.csv: line 1: its columns are not "
                 "this build's, so its rows cannot be continued", dir);
        goto done;
    }
    if (npr_run_dir_read_reps(&d, err, errlen) != 0)
        goto done;
    if (d.has_reps && !header_is(&d.reps, npr_reps_csv_header)) {
        snprintf(err, errlen, "%s/reps.csv: line 1: its columns are not "
                 "this build's, so its repetitions cannot be continued",
                 dir);
        goto done;
    }
    for (size_t i = 0; i < n; i++) {
        long number = numbers ? numbers[i] : (long)i + 1;
        l.max_number = number > l.max_number ? number : l.max_number;
    }
    l.cell = calloc(n + 1, sizeof *l.cell);
    l.index_of = malloc(((size_t)l.max_number + 1) * sizeof *l.index_of);
    row = calloc(d.reps.nrows + 1, sizeof *row);
    if (!l.cell || !l.index_of || !row)
        goto oom;
    for (long k = 0; k <= l.max_number; k++)
        l.index_of[k] = -1;
    for (size_t i = 0; i < n; i++)
        l.index_of[numbers ? numbers[i] : (long)i + 1] = (long)i;
    take_rows(&d, &l);
    if (take_reps(&d.reps, &l, row) != 0)
        goto oom;
    l.first = malloc((n + 1) * sizeof *l.first);
    for (size_t i = 0; l.first && i < n; i++) {
        l.first[i] = l.total;
        l.total += (size_t)l.cell[i].nreps;
    }
    l.got = calloc(l.total + 1, sizeof *l.got);
    l.cap = calloc(l.total + 1, sizeof *l.cap);
    if (!l.first || !l.got || !l.cap)
        goto oom;
    int fr = npr_run_dir_frames(&d, take_frame, &l, err, errlen);
    if (fr < 0)
        goto done;
    if (fr == 2)
        goto oom; /* take_frame's; 1 is a run without frames.csv */
    drop_short(&d.reps, &l, row);
    if (rewrite_tidy_files(dir, &l, err, errlen) != 0 ||
        rewrite_reps(dir, &d.reps, row, d.reps.nrows, &l, err, errlen) != 0 ||
        rewrite_runs(dir, &d, &l, err, errlen) != 0)
        goto done;
    *out = l.cell;
    l.cell = NULL;
    rc = 0;
    goto done;
oom:
    snprintf(err, errlen, "%s: out of memory reading the run back", dir);
done:
    npr_resume_free(l.cell, n);
    free(l.index_of);
    free(l.first);
    free(l.got);
    free(l.cap);
    free(row);
    npr_run_dir_close(&d);
    return rc;
}

/* One "KEY was OLD, now NEW" onto out when the two differ. */
static int differ(const char *key, const char *was, const char *now,
                  char *out, size_t n)
{
    if (strcmp(was, now) == 0)
        return 0;
    size_t used = strlen(out);
    snprintf(out + used, n - used, "%s%s was %s, now %s", used ? "; " : "",
             key, *was ? was : "(none)", *now ? now : "(none)");
    return 1;
}

int npr_resume_mismatch(const char *env_json, const char *suite_digest,
                        long cells_total, const char *shard,
                        const char *schedule, unsigned long seed, char *out,
                        size_t n)
{
    char was[512], now[512];
    int count = 0;
    out[0] = '\0';
#define CHECK(key, value)                                                    \
    do {                                                                     \
        npr_json_flat_value(env_json, key, was, sizeof was);                 \
        count += differ(key, was, value, out, n);                            \
    } while (0)
    CHECK("binary_revision", npr_env_binary_revision());
    CHECK("suite_digest", suite_digest ? suite_digest : "");
    snprintf(now, sizeof now, "%ld", cells_total);
    CHECK("cells_total", now);
    CHECK("shard", shard ? shard : "");
    CHECK("schedule", schedule);
    snprintf(now, sizeof now, "%lu", seed);
    if (strcmp(schedule, "rounds") == 0)
        CHECK("schedule_seed", now);
    if (gethostname(now, sizeof now) != 0)
        now[0] = '\0';
    now[sizeof now - 1] = '\0';
    CHECK("hostname", now);
    if (npr_env_cpu_model(now, sizeof now) != 0)
        now[0] = '\0';
    CHECK("cpu_model", now);
    snprintf(now, sizeof now, "%ld", sysconf(_SC_NPROCESSORS_ONLN));
    CHECK("cpu_count", now);
#undef CHECK
    return count;
}
