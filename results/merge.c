/*
 * nprbench merge: joins the run directories of the shards of one suite
 * (`nprbench run SUITE --shard I/N`) into one run directory, as if the
 * suite had run on one machine: runs.csv with every row in cell order and
 * the pareto column filled over all of them, frames.csv with every frame
 * (shard by shard), reps.csv with every repetition and a shard column
 * (so ratios pair two cells' rounds only when one shard ran both: rounds
 * of different shards ran at different times, often on other machines),
 * the scorers' tidy files such as lines.csv (shard by shard), env.json
 * (the first shard's, with shard null), and shards.csv naming
 * where each shard ran; then the report of the whole
 * (report.h), whose contact sheets find the frames in the shards'
 * directories. shards.csv names each shard's directory relative to the
 * merged one, so the report finds them from any working directory and
 * after the whole tree of runs is moved or copied.
 *
 * The shards must be of one suite and one build: their env.json files
 * agree on suite_digest (every cell's full spec), cells_total,
 * binary_revision (git_revision for runs made before it), build_type and
 * compiler, and their runs.csv headers are
 * the same. Machines may differ; shards.csv records each one's host, GL
 * renderer and start time, and a reader comparing fps across shards must
 * look there first.
 */
/* realpath() is an XSI extension. */
#define _XOPEN_SOURCE 700

#include "merge.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>

#include "atomic_file.h"
#include "csv.h"
#include "exit_codes.h"
#include "pareto.h"
#include "report.h"
#include "run_dir.h"


static const char usage[] =
    "usage: nprbench merge DIR... --out DIR [--partial]\n"
    "\n"
    "Joins the run directories of the shards of one suite (nprbench run\n"
    "SUITE --shard I/N) into one run directory: runs.csv in cell order with\n"
    "pareto over all rows, frames.csv, reps.csv (with a shard column),\n"
    "env.json and shards.csv.\n"
    "The shards must come from one suite and one build (env.json's\n"
    "suite_digest, cells_total, binary_revision, build_type, compiler).\n"
    "\n"
    "  --out DIR   the merged run directory (created; must not exist)\n"
    "  --partial   allow shards to be missing (their cells have no row)\n"
    "\n"
    "exit status: 0 every cell of the suite has an ok row; 1 some cell\n"
    "failed or is missing; 2 bad arguments or shards that do not match;\n"
    "3 the output could not be written.\n";

typedef struct shard {
    const char *dir;
    npr_run_dir d; /* runs.csv, env.json, reps.csv (run_dir.h) */
    int index, count;
} shard;

/* The path of directory `to` relative to directory `from`, both existing:
 * "../shard-1" for siblings, "." for the same directory. Falls back to
 * `to` as given when either cannot be resolved. */
static void relative_dir(const char *from, const char *to, char *out,
                         size_t n)
{
    char a[PATH_MAX], b[PATH_MAX];
    if (!realpath(from, a) || !realpath(to, b)) {
        snprintf(out, n, "%s", to);
        return;
    }
    /* Both are absolute, with no "." or ".." and no trailing '/'. Their
     * common part ends at a component boundary of both. */
    size_t common = 0;
    while (a[common] && a[common] == b[common])
        common++;
    if (!((a[common] == '\0' || a[common] == '/') &&
          (b[common] == '\0' || b[common] == '/')))
        while (common > 0 && a[common] != '/')
            common--;
    size_t len = 0;
    out[0] = '\0';
    for (const char *c = a + common; *c; c++) /* a ".." per component */
        if (*c == '/' && c[1] && len + 4 < n)
            len += (size_t)snprintf(out + len, n - len, "%s..",
                                    len ? "/" : "");
    const char *rest = b + common + (b[common] == '/');
    if (*rest)
        snprintf(out + len, n - len, "%s%s", len ? "/" : "", rest);
    if (!out[0])
        snprintf(out, n, ".");
}

typedef struct row {
    char **f;
    int n;
    long cell;
    const char *dir; /* the shard's, and the line of its runs.csv */
    long line;
    size_t order;    /* rows read before it */
} row;

/* By cell number, then in the order read, so that of two rows of a cell
 * the message names the later one first. */
static int by_cell(const void *a, const void *b)
{
    const row *x = a, *y = b;
    if (x->cell != y->cell)
        return (x->cell > y->cell) - (x->cell < y->cell);
    return (x->order > y->order) - (x->order < y->order);
}

/* Moves shard s's runs.csv rows onto *rows (growing it; the rows' fields
 * are theirs now), checking its header against *header (taken from the
 * first shard's, first0) and that each row has a cell number. Returns 0,
 * or -1 with a message. */
static int read_runs(shard *s, const shard *first0, char ***header,
                     int *nheader, row **rows, size_t *nrows, size_t *cap)
{
    npr_table *t = &s->d.t;
    for (size_t r = 0; r < t->nrows; r++)
        if (npr_run_dir_cell(&s->d, r) < 0) {
            fprintf(stderr, "nprbench merge: %s/runs.csv: line %ld: cell "
                    "'%s' is not a count\n", s->dir, t->line[r],
                    npr_run_dir_get(&s->d, r, NPR_RUNS_COL_cell));
            return -1;
        }
    if (!*header) {
        *header = t->header;
        *nheader = t->ncols;
        t->header = NULL;
        t->ncols = 0;
    } else {
        int same = t->ncols == *nheader;
        for (int i = 0; same && i < t->ncols; i++)
            same = strcmp(t->header[i], (*header)[i]) == 0;
        if (!same) {
            fprintf(stderr, "nprbench merge: %s/runs.csv: line 1: its "
                    "columns differ from %s/runs.csv's: not the same "
                    "build\n", s->dir, first0->dir);
            return -1;
        }
    }
    if (*nrows + t->nrows > *cap) {
        size_t c = 2 * *cap > *nrows + t->nrows ? 2 * *cap
                                                : *nrows + t->nrows;
        row *g = realloc(*rows, c * sizeof *g);
        if (!g) {
            fprintf(stderr, "nprbench merge: out of memory\n");
            return -1;
        }
        *rows = g;
        *cap = c;
    }
    for (size_t r = 0; r < t->nrows; r++, (*nrows)++)
        (*rows)[*nrows] = (row){t->rows[r], *nheader,
                                npr_run_dir_cell(&s->d, r), s->dir,
                                t->line[r], *nrows};
    t->nrows = 0; /* the rows are *rows' now */
    return 0;
}

/* Appends dir/name's rows, without its header, to out (with it when
 * first). */
static int append_csv(const char *dir, const char *name, FILE *out,
                      int first)
{
    char path[4200], line[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "nprbench merge: %s: %s\n", path, strerror(errno));
        return -1;
    }
    int header = 1;
    while (fgets(line, sizeof line, f)) {
        if (!header || first)
            fputs(line, out);
        header = header && !strchr(line, '\n');
    }
    fclose(f);
    return ferror(out) ? -1 : 0;
}

/* Ends out: renamed into place when ok, removed when not. A failed write
 * is said here, with its error; anything else that made ok 0 was said
 * where it happened. Returns 0, or -1. */
static int finish(npr_atomic *out, int ok)
{
    if (!ok && !out->err) {
        npr_atomic_discard(out);
        return -1;
    }
    if (npr_atomic_close(out) == 0 && ok)
        return 0;
    fprintf(stderr, "nprbench merge: cannot write %s: %s\n", out->path,
            strerror(errno));
    return -1;
}

/* Opens out for path, or says why not. Returns 0 or -1. */
static int start(npr_atomic *out, const char *path)
{
    if (npr_atomic_open(out, path) == 0)
        return 0;
    fprintf(stderr, "nprbench merge: cannot write %s: %s\n", path,
            strerror(errno));
    return -1;
}

/* The run directory's own files, which merge writes by their own rules;
 * every other .csv a shard holds is a scorer's tidy file (lines.csv ...):
 * rows that start with the cell's suite-wide number, merged by
 * appending. */
static int is_tidy(const char *name)
{
    static const char *const own[] = {"runs.csv", "frames.csv", "reps.csv",
                                      "ratios.csv", "compare.csv",
                                      "shards.csv", NULL};
    size_t n = strlen(name);
    if (n < 5 || strcmp(name + n - 4, ".csv") != 0)
        return 0;
    for (int i = 0; own[i]; i++)
        if (strcmp(name, own[i]) == 0)
            return 0;
    return 1;
}

/* Writes each tidy file any shard holds into out: the shards' rows, shard
 * by shard, under the first one's header. Returns 0 or -1 (I/O). */
static int merge_tidy(shard *sh, int nshards, const char *out)
{
    for (int s = 0; s < nshards; s++) {
        DIR *d = opendir(sh[s].dir);
        for (struct dirent *de; d && (de = readdir(d));) {
            char path[4200];
            snprintf(path, sizeof path, "%s/%s", out, de->d_name);
            if (!is_tidy(de->d_name) || access(path, F_OK) == 0)
                continue; /* done with an earlier shard */
            npr_atomic f;
            if (start(&f, path) != 0) {
                closedir(d);
                return -1;
            }
            int bad = 0, first = 1;
            for (int t = s; !bad && t < nshards; t++) {
                char in[4200];
                snprintf(in, sizeof in, "%s/%s", sh[t].dir, de->d_name);
                if (access(in, F_OK) != 0)
                    continue; /* a shard whose cells wrote none */
                bad = append_csv(sh[t].dir, de->d_name, f.f, first) != 0;
                first = 0;
            }
            if (finish(&f, !bad) != 0) {
                closedir(d);
                return -1;
            }
        }
        if (d)
            closedir(d);
    }
    return 0;
}

/* Writes out/reps.csv: every shard's repetitions (read by check_shards),
 * shard by shard, with a last column `shard` (the shard's 1-based index),
 * the columns of the first shard's file (a column another shard lacks is
 * left empty there). Shards without reps.csv are named on stderr, and
 * without any none is written. Returns 0 or -1 (said on stderr). */
static int merge_reps(shard *sh, int nshards, const char *out)
{
    char path[4200];
    npr_atomic f = {.f = NULL};
    int rc = -1, ncols = 0, *map = NULL;
    char **names = NULL; /* the output's columns but shard */
    snprintf(path, sizeof path, "%s/reps.csv", out);
    for (int s = 0; s < nshards; s++) {
        if (!sh[s].d.has_reps) {
            fprintf(stderr, "nprbench merge: %s has no reps.csv (made by an "
                    "older nprbench): its cells' ratios have no interval\n",
                    sh[s].dir);
            continue;
        }
        const npr_table *t = &sh[s].d.reps;
        int bad = 0;
        if (!f.f) {
            /* the first shard's columns, less any shard column of its own */
            if (start(&f, path) != 0)
                goto done;
            names = calloc((size_t)t->ncols + 1, sizeof *names);
            map = malloc(((size_t)t->ncols + 1) * sizeof *map);
            bad = !names || !map;
            for (int c = 0; !bad && c < t->ncols; c++)
                if (strcmp(t->header[c], "shard") != 0 &&
                    !(names[ncols++] = strdup(t->header[c])))
                    bad = 1;
            if (!bad) {
                names[ncols] = "shard";
                bad = npr_csv_write_row(f.f, (const char *const *)names,
                                        ncols + 1) != 0;
                names[ncols] = NULL;
            }
        }
        /* where each output column is in this shard's file */
        for (int o = 0; !bad && o < ncols; o++)
            map[o] = npr_table_col(t, names[o]);
        char idx[16];
        snprintf(idx, sizeof idx, "%d", sh[s].index);
        const char **v = malloc(((size_t)ncols + 1) * sizeof *v);
        bad = bad || !v;
        for (size_t r = 0; !bad && r < t->nrows; r++) {
            for (int o = 0; o < ncols; o++)
                v[o] = npr_table_get(t, r, map[o]);
            v[ncols] = idx;
            bad = npr_csv_write_row(f.f, v, ncols + 1) != 0;
        }
        free(v);
        npr_table_free(&sh[s].d.reps);
        if (bad) {
            if (!f.err) /* else said by finish */
                fprintf(stderr, "nprbench merge: out of memory\n");
            goto done;
        }
    }
    rc = 0;
done:
    if (f.f && finish(&f, rc == 0) != 0)
        rc = -1;
    for (int c = 0; names && c < ncols; c++)
        free(names[c]);
    free(names);
    free(map);
    return rc;
}

/* One suite, one build, each shard once, and all of them unless partial:
 * reads each shard's runs.csv, env.json and reps.csv into sh[s].d, its
 * place in the suite, and first[k] the first shard's value of the k-th
 * key that must agree; so that a bad file is refused before anything is
 * written. Returns 0, or -1 said on stderr. */
static int check_shards(shard *sh, int nshards, int partial,
                        char first[5][256])
{
    static const char *const same[] = {"suite_digest", "cells_total",
                                       "git_revision", "build_type",
                                       "compiler"};
    for (int s = 0; s < nshards; s++) {
        char path[4200], v[256], err[4400];
        if (npr_run_dir_open(sh[s].dir, &sh[s].d, err, sizeof err) != 0) {
            fprintf(stderr, "nprbench merge: %s (not a run directory?)\n",
                    err);
            return -1;
        }
        if (npr_run_dir_read_reps(&sh[s].d, err, sizeof err) != 0) {
            fprintf(stderr, "nprbench merge: %s\n", err);
            return -1;
        }
        snprintf(path, sizeof path, "%s/env.json", sh[s].dir);
        if (!sh[s].d.env) {
            fprintf(stderr, "nprbench merge: %s: missing or unreadable (not "
                    "a run directory?)\n", path);
            return -1;
        }
        for (int k = 0; k < 5; k++) {
            /* the build: the revision the binary was built from where the
             * runs say it (a shard resumed after a commit keeps it), else
             * the source tree's when the run began */
            const char *key = k == 2 && strstr(sh[0].d.env,
                                               "\"binary_revision\"")
                                  ? "binary_revision"
                                  : same[k];
            npr_json_flat_value(sh[s].d.env, key, v, sizeof v);
            if (k < 2 && !v[0]) {
                fprintf(stderr, "nprbench merge: %s has no %s: made by an "
                        "older nprbench, it cannot be matched\n", path,
                        same[k]);
                return -1;
            }
            if (s == 0) {
                snprintf(first[k], sizeof first[k], "%s", v);
            } else if (strcmp(v, first[k]) != 0) {
                fprintf(stderr, "nprbench merge: %s: line %ld: %s is %s, but "
                        "%s/env.json (line %ld) says %s: not shards of one "
                        "suite and build\n", path,
                        npr_json_flat_line(sh[s].d.env, key), key,
                        v[0] ? v : "null", sh[0].dir,
                        npr_json_flat_line(sh[0].d.env, key), first[k]);
                return -1;
            }
        }
        npr_json_flat_value(sh[s].d.env, "shard", v, sizeof v);
        if (sscanf(v, "%d/%d", &sh[s].index, &sh[s].count) != 2) {
            sh[s].index = 1; /* an unsharded run: the one shard of one */
            sh[s].count = 1;
        }
        long at = npr_json_flat_line(sh[s].d.env, "shard");
        if (sh[s].count != sh[0].count) {
            fprintf(stderr, "nprbench merge: %s: line %ld: shard %d/%d, but "
                    "%s/env.json (line %ld) is of %d shards\n", path, at,
                    sh[s].index, sh[s].count, sh[0].dir,
                    npr_json_flat_line(sh[0].d.env, "shard"), sh[0].count);
            return -1;
        }
        for (int t = 0; t < s; t++)
            if (sh[t].index == sh[s].index) {
                fprintf(stderr, "nprbench merge: %s: line %ld: shard %d/%d, "
                        "as is %s's\n", path, at, sh[s].index, sh[s].count,
                        sh[t].dir);
                return -1;
            }
    }
    if (nshards < sh[0].count && !partial) {
        fprintf(stderr, "nprbench merge: %d of %d shards given; name them "
                "all, or --partial to merge what there is\n", nshards,
                sh[0].count);
        return -1;
    }
    return 0;
}

/* runs.csv of the merged run: the header and rows, with pareto filled
 * over all of them; *ok_rows: how many rows are ok. Returns 0, or -1 said
 * on stderr. */
static int write_runs(const char *out, char **header, int nheader,
                      const row *rows, size_t nrows, long *ok_rows)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/runs.csv", out);
    npr_atomic f;
    if (start(&f, path) != 0)
        return -1;
    int bad = npr_csv_write_row(f.f, (const char *const *)header,
                                nheader) != 0;
    int status_col = -1;
    for (int i = 0; i < nheader; i++)
        if (strcmp(header[i], "status") == 0)
            status_col = i;
    long ok = 0;
    for (size_t i = 0; !bad && i < nrows; i++) {
        bad = npr_csv_write_row(f.f, (const char *const *)rows[i].f,
                                rows[i].n) != 0;
        ok += status_col >= 0 && strcmp(rows[i].f[status_col], "ok") == 0;
    }
    if (finish(&f, !bad) != 0)
        return -1;
    if (npr_pareto_fill(out) != 0) {
        fprintf(stderr, "nprbench merge: cannot fill the pareto column of "
                "%s: %s\n", path, strerror(errno));
        return -1;
    }
    *ok_rows = ok;
    return 0;
}

/* shards.csv: where each shard ran, its directory relative to out.
 * Returns 0, or -1 said on stderr. */
static int write_shards_csv(const shard *sh, int nshards, const char *out)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/shards.csv", out);
    npr_atomic f;
    if (start(&f, path) != 0)
        return -1;
    static const char *const cols[] = {"shard", "dir", "hostname",
                                       "gl_renderer", "start_time"};
    int bad = npr_csv_write_row(f.f, cols, 5) != 0;
    for (int s = 0; !bad && s < nshards; s++) {
        char v[4][512], idx[32], rel[PATH_MAX];
        snprintf(idx, sizeof idx, "%d/%d", sh[s].index, sh[s].count);
        relative_dir(out, sh[s].dir, rel, sizeof rel);
        npr_json_flat_value(sh[s].d.env, "hostname", v[1], sizeof v[1]);
        npr_json_flat_value(sh[s].d.env, "gl_renderer", v[2], sizeof v[2]);
        npr_json_flat_value(sh[s].d.env, "start_time", v[3], sizeof v[3]);
        const char *fields[] = {idx, rel, v[1], v[2], v[3]};
        bad = npr_csv_write_row(f.f, fields, 5) != 0;
    }
    return finish(&f, !bad);
}

/* env.json: the first shard's, as the whole is of its suite and build;
 * the machines of all of them are in shards.csv. Returns 0, or -1 said on
 * stderr. */
static int write_env(const shard *sh, const char *out)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/env.json", out);
    npr_atomic f;
    if (start(&f, path) != 0)
        return -1;
    char *shard_at = strstr(sh[0].d.env, "\"shard\": ");
    if (shard_at) {
        const char *after = shard_at + strlen("\"shard\": ");
        after += strcspn(after, ",\n}");
        fprintf(f.f, "%.*s\"shard\": null%s", (int)(shard_at - sh[0].d.env),
                sh[0].d.env, after);
    } else {
        fputs(sh[0].d.env, f.f);
    }
    return finish(&f, 1);
}

int npr_merge_main(int argc, char **argv)
{
    const char *out = NULL;
    int partial = 0, nshards = 0, rc = NPR_EXIT_USAGE;
    shard *sh = calloc((size_t)argc + 1, sizeof *sh);
    row *rows = NULL;
    size_t nrows = 0, cap = 0;
    char **header = NULL;
    int nheader = 0;
    if (!sh) {
        fprintf(stderr, "nprbench merge: out of memory\n");
        return NPR_EXIT_USAGE;
    }
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            fputs(usage, stdout);
            rc = NPR_EXIT_OK;
            goto done;
        } else if (strcmp(argv[i], "--out") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "nprbench merge: --out needs an argument\n%s",
                        usage);
                goto done;
            }
            out = argv[++i];
        } else if (strcmp(argv[i], "--partial") == 0) {
            partial = 1;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "nprbench merge: unknown option %s\n%s", argv[i],
                    usage);
            goto done;
        } else {
            sh[nshards++].dir = argv[i];
        }
    }
    if (!out || nshards == 0) {
        fprintf(stderr, "nprbench merge: give the shards' run directories "
                "and --out DIR\n%s", usage);
        goto done;
    }

    char first[5][256];
    if (check_shards(sh, nshards, partial, first) != 0)
        goto done;
    for (int s = 0; s < nshards; s++)
        if (read_runs(&sh[s], &sh[0], &header, &nheader, &rows, &nrows,
                      &cap) != 0)
            goto done;
    if (nrows) /* no shard may have a whole row: rows is then NULL */
        qsort(rows, nrows, sizeof *rows, by_cell);
    for (size_t i = 1; i < nrows; i++)
        if (rows[i].cell == rows[i - 1].cell) {
            fprintf(stderr, "nprbench merge: %s/runs.csv: line %ld: cell %ld "
                    "has a row already, %s/runs.csv's line %ld\n",
                    rows[i].dir, rows[i].line, rows[i].cell,
                    rows[i - 1].dir, rows[i - 1].line);
            goto done;
        }

    rc = NPR_EXIT_OUTPUT;
    if (mkdir(out, 0777) != 0) {
        fprintf(stderr, "nprbench merge: cannot create %s: %s\n", out,
                strerror(errno));
        goto done;
    }
    long ok = 0;
    if (write_runs(out, header, nheader, rows, nrows, &ok) != 0)
        goto done;
    char path[4200];
    snprintf(path, sizeof path, "%s/frames.csv", out);
    npr_atomic f;
    if (start(&f, path) != 0)
        goto done;
    int bad = 0;
    for (int s = 0; !bad && s < nshards; s++)
        bad = append_csv(sh[s].dir, "frames.csv", f.f, s == 0) != 0;
    if (finish(&f, !bad) != 0)
        goto done;
    if (merge_reps(sh, nshards, out) != 0 ||
        merge_tidy(sh, nshards, out) != 0)
        goto done;
    if (write_shards_csv(sh, nshards, out) != 0 || write_env(sh, out) != 0)
        goto done;
    long total = strtol(first[1], NULL, 10);
    printf("merged %d shard%s of %ld cells: %zu rows, %ld ok, %ld failed, "
           "%ld missing\nresults: %s/runs.csv\n", nshards,
           nshards == 1 ? "" : "s", total, nrows, ok, (long)nrows - ok,
           total - (long)nrows, out);
    rc = ok == total ? NPR_EXIT_OK : NPR_EXIT_CELLS;
    if (npr_report_write(out, NULL, stderr) == 0)
        printf("report: %s/report/index.html\n", out);
done:
    for (size_t i = 0; i < nrows; i++)
        npr_csv_free_row(rows[i].f, rows[i].n);
    free(rows);
    if (header)
        npr_csv_free_row(header, nheader);
    for (int s = 0; s < nshards; s++)
        npr_run_dir_close(&sh[s].d);
    free(sh);
    return rc;
}
