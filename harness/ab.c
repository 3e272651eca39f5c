#include "ab.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "atomic_file.h"
#include "clock.h"
#include "compare.h"
#include "csv.h"
#include "exit_codes.h"
#include "fs.h"
#include "json.h"
#include "labels.h"
#include "params.h"
#include "plugin.h"
#include "rng.h"
#include "run_dir.h"
#include "spec_text.h"
#include "stats.h"
#include "table.h"


enum { SPEC_MAX = 8192, AB_PAIRS_DEFAULT = 10, AB_PAIRS_MAX = 1000 };

static const char usage[] =
    "usage: nprbench ab BINARY_A BINARY_B [options] SUITE...\n"
    "       nprbench ab BINARY_A BINARY_B [options] -b SPEC [-b SPEC ...]\n"
    "\n"
    "Did my change make this variant faster? Times two builds of nprbench\n"
    "(A: before, B: after) in alternation on the cells of the suites or\n"
    "specs, so that the machine's drift lands on both alike and cancels.\n"
    "\n"
    "Each repetition is its own process: BINARY run -b CELL_SPEC --out\n"
    "DIR/runs/<a|b>-cell-NNN-rep-RR (its output in log.txt there), where\n"
    "CELL_SPEC is the cell's full spec with repeat=1 and captures=0 put in\n"
    "place of its own, and the keys added after runs were recorded left out\n"
    "where they hold a default that older builds implied too (ratio_base=,\n"
    "target= and repeat_max= at auto, 3 and 30), so that a build from\n"
    "before those keys existed accepts it. The time of a repetition is its\n"
    "median frame time (runs.csv's ft_median_ms).\n"
    "\n"
    "Older builds: before anything runs, ab reads the keys each binary\n"
    "knows from its `list keys` (or `list`). A key a binary lacks is left\n"
    "out of its spec where the cell holds the value builds without the key\n"
    "implied, within the key's tolerance (`implied` and `tol` in\n"
    "results/spec_keys.h: light_azimuth=-16.70 and light_elevation=25.59\n"
    "within 0.01, the light (-0.3, 0.5, 1) of builds before those keys;\n"
    "lod_px=0.5, ...). Otherwise ab refuses the cell: its row is\n"
    "not-compared, the note names the binary, the keys, the cell's values\n"
    "and the implied ones, and the exit status is 1. To time a build from\n"
    "before the light keys, give the cells\n"
    "light_azimuth=-16.70:light_elevation=25.59.\n"
    "\n"
    "Order: --pairs N rounds; in round r the cells go in a shuffled order\n"
    "(--seed), and each cell runs A then B in even rounds, B then A in odd\n"
    "ones (A B, B A, A B, ...), so that a trend inside a pair cancels too.\n"
    "\n"
    "Per cell, each pair gives d = log(ms_B) - log(ms_A); the change is\n"
    "exp(est) - 1, est the median of the Walsh averages (d_i + d_j) / 2,\n"
    "with the 95% interval inverted from the exact Wilcoxon signed-rank\n"
    "distribution and the signed-rank test's p. Fewer than 6 pairs give no\n"
    "interval. The verdict is compare's: regressed / improved only when\n"
    "p < 0.05 and the whole interval lies beyond the noise threshold on\n"
    "that side; within-noise when it lies inside [-noise, +noise];\n"
    "no-change otherwise (cannot tell: the note says about how many pairs\n"
    "would tell, from the spread of d).\n"
    "\n"
    "options:\n"
    "  --out DIR      write everything there (required; must not exist or\n"
    "                 be empty)\n"
    "  -b, --bench SPEC\n"
    "                 a spec to time (repeatable), instead of or besides\n"
    "                 suites (a file, or a name in harness/suites/)\n"
    "  --pairs N      pairs of repetitions per cell (default 10; at least 6\n"
    "                 for an interval)\n"
    "  --seed S       seed of the rounds' cell orders (default 1)\n"
    "  --noise PCT    noise threshold in percent (default 2)\n"
    "  -h, --help     this text\n"
    "\n"
    "DIR holds compare.csv (compare's columns; base is A, new is B, reps\n"
    "are pairs), ab.csv (every repetition: cell, pair, binary, order within\n"
    "the pair, ms, status, error, run_dir), ab.json (each binary's path,\n"
    "revision built from, git_dirty and build type) and runs/. Progress goes to\n"
    "stderr, the table to stdout.\n"
    "\n"
    "exit status: 0 every cell ran; 1 a cell failed (stderr names it; its\n"
    "row is not-compared); 2 bad arguments, suite or spec; 3 the output\n"
    "could not be written.\n";

/* ---- one repetition ------------------------------------------------------ */

typedef struct binary {
    const char *path;
    char name;                   /* 'a' or 'b' */
    int have_env;                /* env.json read */
    char revision[128], dirty[16], build_type[64];
} binary;

typedef struct rep_result {
    int ok;
    double ms;
    char error[512];
} rep_result;

/* Runs `BINARY run -b spec --out dir` (no shell), its stdout and stderr
 * into dir/log.txt, and reads back its runs.csv row. */
static void run_rep(binary *bin, const char *spec, const char *dir,
                    rep_result *res)
{
    char log[4200];
    memset(res, 0, sizeof *res);
    res->ms = NAN;
    snprintf(log, sizeof log, "%s/log.txt", dir);
    if (npr_mkdir_p(dir) != 0) {
        snprintf(res->error, sizeof res->error, "cannot create %s: %s", dir,
                 strerror(errno));
        return;
    }
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        snprintf(res->error, sizeof res->error, "cannot start %s: %s",
                 bin->path, strerror(errno));
        return;
    }
    if (pid == 0) {
        int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        int in = open("/dev/null", O_RDONLY);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
            close(fd);
        }
        if (in >= 0) {
            dup2(in, 0);
            close(in);
        }
        /* the plugins this process loaded, so that both builds know
         * their variants */
        char *argv[7 + 2 * NPR_PLUGINS_MAX] = {(char *)bin->path, "run"};
        int k = 2 + npr_plugin_argv(argv + 2);
        argv[k++] = "-b";
        argv[k++] = (char *)spec;
        argv[k++] = "--out";
        argv[k++] = (char *)dir;
        argv[k] = NULL;
        execvp(bin->path, argv);
        dprintf(2, "nprbench ab: cannot execute %s: %s\n", bin->path,
                strerror(errno));
        _exit(127);
    }
    int st = 0;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
        ;
    char err[4400];
    npr_run_dir d;
    if (npr_run_dir_open(dir, &d, err, sizeof err) != 0 || d.t.nrows < 1) {
        if (WIFEXITED(st))
            snprintf(res->error, sizeof res->error, "%s exited with status "
                     "%d and left no runs.csv row (see %s)", bin->path,
                     WEXITSTATUS(st), log);
        else
            snprintf(res->error, sizeof res->error, "%s was killed by "
                     "signal %d and left no runs.csv row (see %s)",
                     bin->path, WIFSIGNALED(st) ? WTERMSIG(st) : 0, log);
        npr_run_dir_close(&d);
        return;
    }
    const char *status = npr_run_dir_get(&d, 0, NPR_RUNS_COL_status);
    const char *ms = npr_run_dir_get(&d, 0, NPR_RUNS_COL_ft_median_ms);
    const char *error = npr_run_dir_get(&d, 0, NPR_RUNS_COL_error);
    char *end;
    double v = strtod(ms, &end);
    if (strcmp(status, "ok") != 0) {
        snprintf(res->error, sizeof res->error, "status %s%s%s (see %s)",
                 status[0] ? status : "missing", error[0] ? ": " : "", error,
                 log);
    } else if (end == ms || *end || !(v > 0.0) || !isfinite(v)) {
        snprintf(res->error, sizeof res->error, "ft_median_ms '%s' in %s is "
                 "not a positive number", ms, dir);
    } else {
        res->ok = 1;
        res->ms = v;
    }
    if (res->ok && !bin->have_env && d.env) {
        /* The revision the binary was built from (env.json's
         * binary_revision, compiled in); git_revision is the source
         * tree's at run time, which a copied binary has moved on from.
         * Builds before binary_revision have git_revision only. */
        npr_json_flat_value(d.env, "binary_revision", bin->revision,
                            sizeof bin->revision);
        if (bin->revision[0]) {
            snprintf(bin->dirty, sizeof bin->dirty, "%s",
                     strstr(bin->revision, "-dirty") ? "true" : "false");
        } else {
            npr_json_flat_value(d.env, "git_revision", bin->revision,
                                sizeof bin->revision);
            npr_json_flat_value(d.env, "git_dirty", bin->dirty,
                                sizeof bin->dirty);
        }
        npr_json_flat_value(d.env, "build_type", bin->build_type,
                            sizeof bin->build_type);
        bin->have_env = 1;
    }
    npr_run_dir_close(&d);
}

/* ---- the command ---------------------------------------------------------- */

typedef struct ab_cell {
    char *spec;    /* CELL_SPEC */
    char *bspec[2]; /* what each binary runs (npr_ab_binary_spec) */
    char model[256], shade[128], lines[128];
    double *ms[2]; /* [binary][pair] */
    int failed;
    char why[600];
} ab_cell;

/* 0: dir does not exist or is an empty directory; 1: it holds something;
 * -1: it is not a directory. */
static int dir_state(const char *dir)
{
    struct stat st;
    if (stat(dir, &st) != 0)
        return 0;
    if (!S_ISDIR(st.st_mode))
        return -1;
    DIR *d = opendir(dir);
    if (!d)
        return 1;
    int any = 0;
    for (struct dirent *e; !any && (e = readdir(d));)
        any = strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return any;
}

static void fmt_duration(double s, char *out, size_t n)
{
    if (s < 60.0)
        snprintf(out, n, "%.0f s", s);
    else if (s < 3600.0)
        snprintf(out, n, "%.0f min %.0f s", floor(s / 60.0),
                 fmod(s, 60.0));
    else
        snprintf(out, n, "%.0f h %.0f min", floor(s / 3600.0),
                 fmod(s, 3600.0) / 60.0);
}

static int write_ab_json(const char *path, const binary *bins, int pairs,
                         unsigned long seed, double noise, size_t ncells)
{
    npr_atomic out;
    if (npr_atomic_open(&out, path) != 0)
        return -1;
    FILE *f = out.f;
    fprintf(f, "{\n");
    for (int k = 0; k < 2; k++) {
        const binary *b = &bins[k];
        fprintf(f, "  \"%c\": {\"binary\": ", b->name);
        npr_json_string(f, b->path);
        fprintf(f, ", \"git_revision\": ");
        if (b->revision[0])
            npr_json_string(f, b->revision);
        else
            fputs("null", f);
        fprintf(f, ", \"git_dirty\": %s, \"build_type\": ",
                strcmp(b->dirty, "true") == 0    ? "true"
                : strcmp(b->dirty, "false") == 0 ? "false"
                                                 : "null");
        if (b->build_type[0])
            npr_json_string(f, b->build_type);
        else
            fputs("null", f);
        fprintf(f, "},\n");
    }
    fprintf(f, "  \"pairs\": %d,\n  \"seed\": %lu,\n  \"noise\": %g,\n"
               "  \"cells\": %zu\n}\n", pairs, seed, noise, ncells);
    return npr_atomic_close(&out);
}

static int parse_count(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

/* The per-cell rows of compare.csv from the pairs. Returns -1 on memory. */
static int judge_cells(ab_cell *cells, size_t n, int pairs, double noise,
                       npr_compare_row *rows)
{
    double *d = malloc((size_t)pairs * sizeof *d);
    if (!d)
        return -1;
    for (size_t i = 0; i < n; i++) {
        ab_cell *c = &cells[i];
        npr_compare_row *r = &rows[i];
        *r = (npr_compare_row){.spec = c->spec, .model = c->model,
                               .shade = c->shade, .lines = c->lines,
                               .base_ms = NAN, .new_ms = NAN, .change = NAN,
                               .lo = NAN, .hi = NAN, .p = NAN,
                               .raw_change = NAN};
        if (c->failed) {
            r->verdict = NPR_VERDICT_NOT_COMPARED;
            snprintf(r->note, sizeof r->note, "%s", c->why);
            continue;
        }
        if (npr_median_of_copy(c->ms[0], (size_t)pairs, &r->base_ms) != 0 ||
            npr_median_of_copy(c->ms[1], (size_t)pairs, &r->new_ms) != 0) {
            free(d);
            return -1;
        }
        for (int p = 0; p < pairs; p++)
            d[p] = log(c->ms[1][p]) - log(c->ms[0][p]);
        npr_shift sh;
        if (npr_shift_paired(d, (size_t)pairs, NPR_LEVEL, &sh) != 0) {
            free(d);
            return -1;
        }
        double sd = pairs < 2 ? NAN
                              : sqrt(npr_sum_sq_dev(d, (size_t)pairs) /
                                     (double)(pairs - 1));
        npr_compare_judge(r, &sh, sd, 1, noise);
        r->base_reps = r->new_reps = (size_t)pairs;
    }
    free(d);
    return 0;
}

/* npr_ab_main's state, from the command line to the verdicts. */
typedef struct ab_main {
    const char *bin_path[2], *out;
    const char **specs, **suites;
    int nspecs, nsuites, nbins;
    long pairs, seed;
    double noise;
    npr_cell_list list;
    ab_cell *cells;
    npr_compare_row *rows;
    size_t *order, ncells;
    char (*label)[NPR_LABEL_LEN];
    FILE *csv;
    binary bins[2];
    unsigned char known[2][NPR_KEY_COUNT]; /* the keys each binary knows */
    char *params[2]; /* the variant parameters each shows (NULL: all) */
} ab_main;

/* Parses the command line into m. Returns 0, 1 after --help, or -1 after
 * a message. */
static int ab_parse(int argc, char **argv, ab_main *m)
{
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        int has_next = i + 1 < argc;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            fputs(usage, stdout);
            return 1;
        } else if (strcmp(a, "-b") == 0 || strcmp(a, "--bench") == 0 ||
                   strcmp(a, "--out") == 0 || strcmp(a, "--pairs") == 0 ||
                   strcmp(a, "--seed") == 0 || strcmp(a, "--noise") == 0) {
            if (!has_next) {
                fprintf(stderr, "nprbench ab: %s needs an argument\n%s", a,
                        usage);
                return -1;
            }
            const char *v = argv[++i];
            if (strcmp(a, "--out") == 0) {
                m->out = v;
            } else if (strcmp(a, "--pairs") == 0) {
                if (parse_count(v, 1, AB_PAIRS_MAX, &m->pairs) != 0) {
                    fprintf(stderr, "nprbench ab: --pairs %s: not an integer "
                            "in 1..%d (6 or more for an interval)\n", v,
                            AB_PAIRS_MAX);
                    return -1;
                }
            } else if (strcmp(a, "--seed") == 0) {
                if (parse_count(v, 0, 2147483647L, &m->seed) != 0) {
                    fprintf(stderr, "nprbench ab: --seed %s: not an integer "
                            "in 0..2147483647\n", v);
                    return -1;
                }
            } else if (strcmp(a, "--noise") == 0) {
                if (npr_compare_parse_noise(v, &m->noise) != 0) {
                    fprintf(stderr, "nprbench ab: --noise %s: not a "
                            "percentage >= 0 (e.g. 2 for 2%%)\n", v);
                    return -1;
                }
            } else {
                m->specs[m->nspecs++] = v;
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "nprbench ab: unknown option %s\n%s", a, usage);
            return -1;
        } else if (m->nbins < 2) {
            m->bin_path[m->nbins++] = a;
        } else {
            m->suites[m->nsuites++] = a;
        }
    }
    if (m->nbins < 2) {
        fprintf(stderr, "nprbench ab: name BINARY_A and BINARY_B (two "
                "nprbench builds)\n%s", usage);
        return -1;
    }
    if (m->nspecs == 0 && m->nsuites == 0) {
        fprintf(stderr, "nprbench ab: name a suite or give -b SPEC\n%s",
                usage);
        return -1;
    }
    if (!m->out) {
        fprintf(stderr, "nprbench ab: --out DIR is required: ab writes a "
                "run directory per repetition\n");
        return -1;
    }
    for (int k = 0; k < 2; k++)
        /* A bare name is looked up on PATH by execvp. */
        if (strchr(m->bin_path[k], '/') && access(m->bin_path[k], X_OK) != 0) {
            fprintf(stderr, "nprbench ab: BINARY_%c %s: %s: give the path "
                    "of an nprbench build\n", 'A' + k, m->bin_path[k],
                    strerror(errno));
            return -1;
        }
    return 0;
}

/* The plan: the cells of the suites and specs, their specs and labels,
 * room for their times. Returns 0, or -1 after a message. */
static int ab_plan(ab_main *m)
{
    char err[2048];
    for (int b = 0; b < 2; b++) {
        if (npr_ab_query_keys(m->bin_path[b], m->known[b]) != 0)
            fprintf(stderr, "nprbench ab: BINARY_%c %s: `list keys` and "
                    "`list` show no \"harness keys\" section; taking it to "
                    "know every key this build does\n", 'A' + b,
                    m->bin_path[b]);
        m->params[b] = npr_ab_query_params(m->bin_path[b]);
    }
    for (int i = 0; i < m->nsuites; i++) {
        char sp[4096];
        npr_suite_path(m->suites[i], sp, sizeof sp);
        if (npr_suite_load(sp, "", &m->list, err, sizeof err) != 0) {
            fprintf(stderr, "nprbench ab: %s\n", err);
            return -1;
        }
    }
    for (int i = 0; i < m->nspecs; i++) {
        char origin[32];
        snprintf(origin, sizeof origin, "-b #%d", i + 1);
        if (npr_spec_expand(m->specs[i], "", origin, &m->list, err,
                            sizeof err) != 0) {
            fprintf(stderr, "nprbench ab: %s\n", err);
            return -1;
        }
    }
    m->ncells = m->list.count;
    if (m->ncells == 0) {
        fprintf(stderr, "nprbench ab: the suites hold no cells\n");
        return -1;
    }
    m->cells = calloc(m->ncells, sizeof *m->cells);
    m->rows = calloc(m->ncells, sizeof *m->rows);
    m->order = calloc(m->ncells, sizeof *m->order);
    m->label = calloc(m->ncells, sizeof *m->label);
    const char **cspecs = calloc(m->ncells, sizeof *cspecs);
    if (!m->cells || !m->rows || !m->order || !m->label || !cspecs) {
        free(cspecs);
        fprintf(stderr, "nprbench ab: out of memory\n");
        return -1;
    }
    for (size_t i = 0; i < m->ncells; i++) {
        ab_cell *c = &m->cells[i];
        c->spec = malloc(SPEC_MAX);
        c->bspec[0] = malloc(SPEC_MAX);
        c->bspec[1] = malloc(SPEC_MAX);
        c->ms[0] = calloc((size_t)m->pairs, sizeof *c->ms[0]);
        c->ms[1] = calloc((size_t)m->pairs, sizeof *c->ms[1]);
        if (!c->spec || !c->bspec[0] || !c->bspec[1] || !c->ms[0] ||
            !c->ms[1]) {
            free(cspecs);
            fprintf(stderr, "nprbench ab: out of memory\n");
            return -1;
        }
        if (npr_ab_cell_spec(&m->list.cells[i], c->spec, SPEC_MAX) != 0) {
            free(cspecs);
            fprintf(stderr, "nprbench ab: %s: the cell's spec is longer "
                    "than %d bytes\n", m->list.cells[i].origin, SPEC_MAX);
            return -1;
        }
        /* A cell a binary cannot run as this build would is refused
         * before anything runs: its row is not compared. */
        for (int b = 0; b < 2 && !c->failed; b++) {
            int r = npr_ab_binary_spec(&m->list.cells[i], m->known[b],
                                       m->params[b], m->bin_path[b],
                                       c->bspec[b], SPEC_MAX, c->why,
                                       sizeof c->why);
            if (r < 0) {
                free(cspecs);
                fprintf(stderr, "nprbench ab: %s: the cell's spec is longer "
                        "than %d bytes\n", m->list.cells[i].origin,
                        SPEC_MAX);
                return -1;
            }
            c->failed = r > 0;
        }
        npr_spec_value(c->spec, "model", c->model, sizeof c->model);
        npr_spec_value(c->spec, "shade", c->shade, sizeof c->shade);
        npr_spec_value(c->spec, "lines", c->lines, sizeof c->lines);
        cspecs[i] = c->spec;
    }
    npr_label_cells(cspecs, m->ncells, 1, m->label);
    free(cspecs);
    for (size_t i = 0; i < m->ncells; i++)
        if (m->cells[i].failed)
            fprintf(stderr, "nprbench ab: cell %zu (%s) refused: %s\n", i + 1,
                    m->label[i], m->cells[i].why);

    return 0;
}

/* Makes the output directory and starts ab.csv. Returns 0 or
 * NPR_EXIT_OUTPUT after a message. */
static int ab_open_out(ab_main *m)
{
    char path[4300];
    /* The output directory: new, or empty, never another run's. */
    int state = dir_state(m->out);
    if (state != 0) {
        fprintf(stderr, "nprbench ab: --out %s %s; choose a new directory\n",
                m->out, state < 0 ? "is not a directory" : "is not empty");
        return NPR_EXIT_OUTPUT;
    }
    snprintf(path, sizeof path, "%s/runs", m->out);
    if (npr_mkdir_p(path) != 0) {
        fprintf(stderr, "nprbench ab: cannot create %s: %s\n", path,
                strerror(errno));
        return NPR_EXIT_OUTPUT;
    }
    snprintf(path, sizeof path, "%s/ab.csv", m->out);
    m->csv = fopen(path, "w");
    static const char *const ab_header[] = {"cell",  "pair",   "binary",
                                            "order", "ms",     "status",
                                            "error", "run_dir"};
    if (!m->csv || npr_csv_write_row(m->csv, ab_header, 8) != 0) {
        fprintf(stderr, "nprbench ab: cannot write %s: %s\n", path,
                strerror(errno));
        return NPR_EXIT_OUTPUT;
    }
    return 0;
}

/* Runs the pairs: each round in a new random cell order, A B and B A
 * alternating. Returns 0 or NPR_EXIT_OUTPUT after a message. */
static int ab_run_pairs(ab_main *m)
{
    m->bins[0] = (binary){.path = m->bin_path[0], .name = 'a'};
    m->bins[1] = (binary){.path = m->bin_path[1], .name = 'b'};
    if ((size_t)m->pairs < npr_paired_min_n(NPR_LEVEL))
        fprintf(stderr, "nprbench ab: --pairs %ld: fewer than %zu pairs give "
                "no 95%% interval, so no cell can get a verdict\n", m->pairs,
                npr_paired_min_n(NPR_LEVEL));
    size_t nrun = 0;
    for (size_t i = 0; i < m->ncells; i++)
        nrun += !m->cells[i].failed;
    fprintf(stderr, "nprbench ab: %zu cell%s x %ld pairs = %zu runs, A %s, "
            "B %s\n", nrun, nrun == 1 ? "" : "s", m->pairs,
            nrun * (size_t)m->pairs * 2, m->bin_path[0], m->bin_path[1]);

    uint64_t rng = (uint64_t)m->seed;
    double start = npr_now_s();
    size_t done_runs = 0, total_runs = nrun * (size_t)m->pairs * 2;
    for (long r = 0; r < m->pairs; r++) {
        for (size_t k = 0; k < m->ncells; k++)
            m->order[k] = k;
        npr_shuffle(m->order, m->ncells, &rng);
        for (size_t k = 0; k < m->ncells; k++) {
            size_t i = m->order[k];
            ab_cell *c = &m->cells[i];
            if (c->failed)
                continue;
            /* A B in even rounds, B A in odd: a trend inside the pair
             * falls on each binary as often first as second. */
            int first = (int)(r % 2);
            for (int o = 0; o < 2 && !c->failed; o++) {
                int which = o == 0 ? first : 1 - first;
                binary *bin = &m->bins[which];
                char dir[4300], cellno[16], pairno[16], order_s[4], ms[32];
                snprintf(dir, sizeof dir, "%s/runs/%c-cell-%03zu-rep-%02ld",
                         m->out, bin->name, i + 1, r + 1);
                rep_result res;
                run_rep(bin, c->bspec[which], dir, &res);
                done_runs++;
                snprintf(cellno, sizeof cellno, "%zu", i + 1);
                snprintf(pairno, sizeof pairno, "%ld", r + 1);
                snprintf(order_s, sizeof order_s, "%d", o + 1);
                if (res.ok)
                    snprintf(ms, sizeof ms, "%.6f", res.ms);
                else
                    ms[0] = '\0';
                const char *v[8] = {cellno,  pairno, which ? "b" : "a",
                                    order_s, ms,     res.ok ? "ok" : "error",
                                    res.error, dir};
                if (npr_csv_write_row(m->csv, v, 8) != 0) {
                    fprintf(stderr, "nprbench ab: cannot write %s/ab.csv: "
                            "%s\n", m->out, strerror(errno));
                    return NPR_EXIT_OUTPUT;
                }
                if (res.ok) {
                    c->ms[which][r] = res.ms;
                } else {
                    c->failed = 1;
                    snprintf(c->why, sizeof c->why, "%c failed in pair %ld: "
                             "%s", bin->name, r + 1, res.error);
                    fprintf(stderr, "nprbench ab: cell %zu (%s): %s; its "
                            "other pairs are skipped\n", i + 1, m->label[i],
                            c->why);
                    /* what it would have run is not waited for */
                    total_runs -= 2 * (size_t)(m->pairs - r) - (size_t)(o + 1);
                }
            }
            double el = npr_now_s() - start, left = done_runs
                                                    ? el / (double)done_runs *
                                                          (double)(total_runs -
                                                                   done_runs)
                                                    : 0.0;
            char els[32], lefts[32];
            fmt_duration(el, els, sizeof els);
            fmt_duration(left, lefts, sizeof lefts);
            fprintf(stderr, "nprbench ab: pair %ld/%ld, cell %zu/%zu (%s), "
                    "%s: %s elapsed, about %s left\n", r + 1, m->pairs, k + 1,
                    m->ncells, m->label[i], first ? "B A" : "A B", els, lefts);
        }
    }
    return 0;
}

/* Judges the cells and writes ab.json and compare.csv. Returns 0, or an
 * exit status after a message. */
static int ab_judge_write(ab_main *m)
{
    char path[4300];
    if (judge_cells(m->cells, m->ncells, (int)m->pairs, m->noise, m->rows) !=
        0) {
        fprintf(stderr, "nprbench ab: out of memory\n");
        return NPR_EXIT_USAGE;
    }
    snprintf(path, sizeof path, "%s/ab.json", m->out);
    if (write_ab_json(path, m->bins, (int)m->pairs, (unsigned long)m->seed,
                      m->noise, m->ncells) != 0) {
        fprintf(stderr, "nprbench ab: cannot write %s: %s\n", path,
                strerror(errno));
        return NPR_EXIT_OUTPUT;
    }
    snprintf(path, sizeof path, "%s/compare.csv", m->out);
    if (npr_compare_save_csv(path, m->rows, m->ncells) != 0) {
        fprintf(stderr, "nprbench ab: cannot write %s: %s\n", path,
                strerror(errno));
        return NPR_EXIT_OUTPUT;
    }
    return 0;
}

/* Prints the binaries and the table. Returns NPR_EXIT_OK or, when a cell
 * failed, NPR_EXIT_CELLS. */
static int ab_print(const ab_main *m)
{
    const binary *bins = m->bins;
    for (int k = 0; k < 2; k++)
        printf("%c: %s (%s%s, %s)\n", 'A' + k, bins[k].path,
               bins[k].revision[0] ? bins[k].revision : "revision unknown",
               strcmp(bins[k].dirty, "true") == 0 ? ", dirty" : "",
               bins[k].build_type[0] ? bins[k].build_type
                                     : "build type unknown");
    if (bins[0].revision[0] && strcmp(bins[0].revision, bins[1].revision) == 0 &&
        strcmp(bins[0].dirty, "false") == 0 &&
        strcmp(bins[1].dirty, "false") == 0)
        fprintf(stderr, "nprbench ab: A and B are builds of the same clean "
                "revision: any change below is the machine's\n");
    printf("%ld pairs a cell, alternating A B / B A, noise %g%%\n", m->pairs,
           100.0 * m->noise);
    npr_compare_print_table(stdout, m->rows, m->ncells, "A", "B");
    printf("wrote %s/compare.csv, %s/ab.csv, %s/ab.json\n", m->out, m->out,
           m->out);
    int rc = NPR_EXIT_OK;
    for (size_t i = 0; i < m->ncells; i++)
        if (m->cells[i].failed) {
            fprintf(stderr, "nprbench ab: cell %zu (%s) failed: %s\n", i + 1,
                    m->label[i], m->cells[i].why);
            rc = NPR_EXIT_CELLS;
        }
    return rc;
}

int npr_ab_main(int argc, char **argv)
{
    ab_main m = {.pairs = AB_PAIRS_DEFAULT, .seed = 1,
                 .noise = NPR_COMPARE_NOISE};
    int rc = NPR_EXIT_USAGE, step;
    m.specs = calloc((size_t)argc + 1, sizeof *m.specs);
    m.suites = calloc((size_t)argc + 1, sizeof *m.suites);

    if (!m.specs || !m.suites) {
        fprintf(stderr, "nprbench ab: out of memory\n");
        goto done;
    }
    step = ab_parse(argc, argv, &m);
    if (step != 0) {
        rc = step > 0 ? NPR_EXIT_OK : NPR_EXIT_USAGE;
        goto done;
    }
    if (ab_plan(&m) != 0)
        goto done;
    if ((step = ab_open_out(&m)) != 0 || (step = ab_run_pairs(&m)) != 0) {
        rc = step;
        goto done;
    }
    fclose(m.csv);
    m.csv = NULL;

    if ((step = ab_judge_write(&m)) != 0) {
        rc = step;
        goto done;
    }
    rc = ab_print(&m);
done:
    if (m.csv)
        fclose(m.csv);
    for (size_t i = 0; m.cells && i < m.ncells; i++) {
        free(m.cells[i].spec);
        free(m.cells[i].bspec[0]);
        free(m.cells[i].bspec[1]);
        free(m.cells[i].ms[0]);
        free(m.cells[i].ms[1]);
    }
    free(m.cells);
    free(m.rows);
    free(m.order);
    free(m.label);
    npr_cell_list_free(&m.list);
    free(m.params[0]);
    free(m.params[1]);
    free(m.specs);
    free(m.suites);
    return rc;
}
