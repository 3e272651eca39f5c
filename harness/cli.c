#include "cli.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "backend.h"
#include "malloc_tuning.h"
#include "model.h"
#include "runner.h"
#include "runs_csv.h"
#include "spec.h"

#define SUITES_DIR NPR_SOURCE_DIR "/harness/suites"
#define RUNS_DIR NPR_SOURCE_DIR "/results/runs"

static const char usage_main[] =
    "usage: nprbench COMMAND [options]\n"
    "\n"
    "A benchmarking harness for non-photorealistic rendering variants.\n"
    "\n"
    "commands:\n"
    "  run SUITE...       run suites (a file, or a name in harness/suites/)\n"
    "  run -b SPEC ...    run specs given on the command line\n"
    "  list               variants with their parameters, models, suites\n"
    "\n"
    "`nprbench COMMAND --help` tells more.\n";

static const char usage_run[] =
    "usage: nprbench run [options] SUITE...\n"
    "       nprbench run [options] -b SPEC [-b SPEC ...]\n"
    "\n"
    "Runs every cell of the suites or specs, writes runs.csv into the run\n"
    "directory and prints a table of cells and fps.\n"
    "\n"
    "A spec is key=value pairs joined by ':', e.g.\n"
    "  model=bunny:shade=gooch.vertex:frames=300\n"
    "A value with commas is a sweep (size=256x256,512x512 makes two cells).\n"
    "`nprbench list` shows every key, variant and parameter.\n"
    "\n"
    "options:\n"
    "  -b, --bench SPEC     run SPEC (repeatable)\n"
    "  --backend NAME       default backend for cells that name none:\n"
    "                       egl (default), egl-device, egl-surfaceless, osmesa\n"
    "  --out DIR            write the run into DIR (created; must not hold a\n"
    "                       run already). Default: results/runs/NAME-UTCTIME\n"
    "  --no-malloc-tuning   leave glibc's allocator as it is (see README)\n"
    "  -h, --help           this text\n"
    "\n"
    "exit status: 0 every cell ran, 1 some cells failed (their rows say why),\n"
    "2 bad command line, suite or spec, 3 the output could not be written.\n";

static const char usage_list[] =
    "usage: nprbench list [keys|variants|models|suites]\n"
    "\n"
    "With no argument: the harness keys, every variant with its parameters\n"
    "(type, range, default), the model sets with their models, and the\n"
    "suites. `list models` also loads every built-in model and prints its\n"
    "counts (vertices, faces, edges, border, non-manifold and degenerate,\n"
    "components, closed, oriented).\n";

static void list_keys(void)
{
    char allowed[256];
    printf("harness keys (any spec):\n");
    for (const npr_param_def *d = npr_harness_params; d->name; d++) {
        npr_param_describe(d, allowed, sizeof allowed);
        printf("  %-8s %s; default %s\n           %s\n", d->name, allowed,
               d->def, d->help);
    }
    printf("  %-8s a model set (below); sweeps model= over its models\n",
           "set");
}

static void list_variants(void)
{
    char allowed[256];
    static const char *const kind_names[] = {"shading (shade=)",
                                             "line (lines=)"};
    for (int kind = 0; kind < NPR_KIND_COUNT; kind++) {
        printf("%s%s variants:\n", kind ? "\n" : "", kind_names[kind]);
        int any = 0;
        for (int i = 0; npr_variants[i]; i++) {
            const npr_variant *v = npr_variants[i];
            if ((int)v->kind != kind)
                continue;
            any = 1;
            printf("  %s: %s [%s]\n", v->name, v->summary, v->cite);
            for (const npr_param_def *d = v->params; d && d->name; d++) {
                npr_param_describe(d, allowed, sizeof allowed);
                printf("    %-8s %s; default %s\n             %s\n", d->name,
                       allowed, d->def, d->help);
            }
        }
        if (!any)
            printf("  (none yet)\n");
    }
}

/* The sets and their models; with counts, each model is loaded. */
static void list_models(int counts)
{
    printf("model sets (set=NAME; model= also takes a mesh file path):\n");
    if (counts)
        printf("  %-14s %9s %9s %9s %7s %7s %7s %5s %6s %8s\n", "model",
               "vertices", "faces", "edges", "border", "nonman", "degen",
               "comp", "closed", "oriented");
    for (const npr_model_set *set = npr_model_sets; set->name; set++) {
        printf("%s: %s\n", set->name, set->about);
        for (int i = 0; set->models[i]; i++) {
            const npr_model_info *m = npr_model_find(set->models[i]);
            if (!counts) {
                printf("  %-14s %s\n", m->name, m->about);
                continue;
            }
            npr_mesh mesh;
            char err[1024];
            if (npr_model_load(m->name, &mesh, err, sizeof err) != 0 ||
                npr_mesh_topology(&mesh) != 0) {
                printf("  %-14s rejected: %s\n", m->name, err);
                npr_mesh_free(&mesh);
                continue;
            }
            const npr_mesh_stats *st = &mesh.stats;
            printf("  %-14s %9u %9u %9u %7u %7u %7u %5u %6s %8s\n", m->name,
                   mesh.vertex_count, mesh.face_count, st->edges,
                   st->border_edges, st->nonmanifold_edges,
                   st->degenerate_faces, st->components,
                   st->closed ? "yes" : "no", st->oriented ? "yes" : "no");
            npr_mesh_free(&mesh);
        }
    }
}

static void list_suites(void)
{
    printf("suites (%s):\n", SUITES_DIR);
    DIR *d = opendir(SUITES_DIR);
    for (struct dirent *e; d && (e = readdir(d));) {
        size_t n = strlen(e->d_name);
        if (n > 6 && strcmp(e->d_name + n - 6, ".suite") == 0)
            printf("  %.*s\n", (int)(n - 6), e->d_name);
    }
    if (d)
        closedir(d);
}

static int cmd_list(int argc, char **argv)
{
    if (argc > 1) {
        fprintf(stderr, "nprbench list: one topic at most\n%s", usage_list);
        return NPR_EXIT_USAGE;
    }
    const char *what = argc ? argv[0] : NULL;
    if (what && (strcmp(what, "-h") == 0 || strcmp(what, "--help") == 0)) {
        fputs(usage_list, stdout);
        return NPR_EXIT_OK;
    }
    if (!what) {
        list_keys();
        printf("\n");
        list_variants();
        printf("\n");
        list_models(0);
        printf("\n");
        list_suites();
    } else if (strcmp(what, "keys") == 0) {
        list_keys();
    } else if (strcmp(what, "variants") == 0) {
        list_variants();
    } else if (strcmp(what, "models") == 0) {
        list_models(1);
    } else if (strcmp(what, "suites") == 0) {
        list_suites();
    } else {
        fprintf(stderr, "nprbench list: unknown topic '%s'\n%s", what,
                usage_list);
        return NPR_EXIT_USAGE;
    }
    return NPR_EXIT_OK;
}

/* A suite argument: an existing path, or a name in harness/suites/. */
static void suite_path(const char *arg, char *out, size_t n)
{
    struct stat st;
    if (stat(arg, &st) == 0 || strchr(arg, '/'))
        snprintf(out, n, "%s", arg);
    else
        snprintf(out, n, "%s/%s.suite", SUITES_DIR, arg);
}

static void suite_label(const char *arg, char *out, size_t n)
{
    const char *base = strrchr(arg, '/');
    base = base ? base + 1 : arg;
    snprintf(out, n, "%s", base);
    char *dot = strstr(out, ".suite");
    if (dot && dot[6] == '\0')
        *dot = '\0';
}

static int mkdir_p(const char *path)
{
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s", path);
    for (char *p = tmp + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(tmp, 0777) != 0 && errno != EEXIST)
                return -1;
            *p = '/';
        }
    return mkdir(tmp, 0777) != 0 && errno != EEXIST ? -1 : 0;
}

/* Creates the run directory; never reuses one that holds a run. */
static int make_run_dir(const char *out_opt, const char *label, char *dir,
                        size_t n)
{
    if (out_opt) {
        char csv[4200];
        snprintf(dir, n, "%s", out_opt);
        snprintf(csv, sizeof csv, "%s/runs.csv", dir);
        if (access(csv, F_OK) == 0) {
            fprintf(stderr, "nprbench: %s already holds a run (runs.csv); "
                    "choose another --out\n", dir);
            return -1;
        }
        if (mkdir_p(dir) != 0) {
            fprintf(stderr, "nprbench: cannot create %s: %s\n", dir,
                    strerror(errno));
            return -1;
        }
        return 0;
    }
    char stamp[32];
    time_t t = time(NULL);
    strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", gmtime(&t));
    if (mkdir_p(RUNS_DIR) != 0) {
        fprintf(stderr, "nprbench: cannot create %s: %s\n", RUNS_DIR,
                strerror(errno));
        return -1;
    }
    for (int i = 1; i < 1000; i++) {
        if (i == 1)
            snprintf(dir, n, "%s/%s-%s", RUNS_DIR, label, stamp);
        else
            snprintf(dir, n, "%s/%s-%s-%d", RUNS_DIR, label, stamp, i);
        if (mkdir(dir, 0777) == 0)
            return 0;
        if (errno != EEXIST)
            break;
    }
    fprintf(stderr, "nprbench: cannot create a run directory under %s: %s\n",
            RUNS_DIR, strerror(errno));
    return -1;
}

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec / 1e9;
}

/* Where the run is, for the progress line. */
typedef struct progress_state {
    int tty;
    size_t index, count; /* the cell being run, 0-based, of count */
    const npr_cell *cell;
    double t0;
} progress_state;

/* One progress line: a rewritten line on a terminal, plain lines (one per
 * cell) otherwise. The estimate assumes the cells left cost what the ones
 * done did. */
static void progress(void *user, int rep_done, int reps)
{
    const progress_state *p = user;
    if (!p->tty && rep_done > 0)
        return;
    const npr_cell *c = p->cell;
    const npr_variant *s = c->variant[NPR_KIND_SHADE];
    const npr_variant *l = c->variant[NPR_KIND_LINES];
    double elapsed = wall_s() - p->t0;
    double done = (double)p->index + (double)rep_done / reps;
    char eta[32] = "?";
    if (done > 0)
        snprintf(eta, sizeof eta, "%.0fs",
                 elapsed / done * ((double)p->count - done));
    fprintf(stderr, "%s[cell %zu/%zu, repetition %d/%d] model=%s shade=%s "
            "lines=%s backend=%s size=%s  elapsed %.0fs, about %s left%s",
            p->tty ? "\r\033[K" : "", p->index + 1, p->count,
            rep_done < reps ? rep_done + 1 : reps, reps,
            c->key[NPR_KEY_MODEL].text, s ? s->name : "none",
            l ? l->name : "none", c->key[NPR_KEY_BACKEND].text,
            c->key[NPR_KEY_SIZE].text, elapsed, eta, p->tty ? "" : "\n");
    fflush(stderr);
}

typedef struct summary {
    char model[48], shade[24], lines[24], backend[20], size[16];
    double fps, median_ms;
    int ok;
    char error[120];
} summary;

static void print_table(const summary *rows, size_t n)
{
    printf("%-4s %-14s %-14s %-10s %-16s %-10s %9s %10s  %s\n", "cell",
           "model", "shade", "lines", "backend", "size", "fps", "median_ms",
           "status");
    for (size_t i = 0; i < n; i++) {
        const summary *r = &rows[i];
        if (r->ok)
            printf("%-4zu %-14s %-14s %-10s %-16s %-10s %9.1f %10.3f  ok\n",
                   i + 1, r->model, r->shade, r->lines, r->backend, r->size,
                   r->fps, r->median_ms);
        else
            printf("%-4zu %-14s %-14s %-10s %-16s %-10s %9s %10s  error: "
                   "%s\n", i + 1, r->model, r->shade, r->lines, r->backend,
                   r->size, "-", "-", r->error);
    }
}

static int run_cells(const npr_cell_list *cells, const char *dir,
                     const char *tuning)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    FILE *csv = fopen(path, "w");
    if (!csv || npr_runs_csv_header(csv) != 0) {
        fprintf(stderr, "nprbench: cannot write %s: %s\n", path,
                strerror(errno));
        if (csv)
            fclose(csv);
        return NPR_EXIT_OUTPUT;
    }
    npr_runner *r = npr_runner_create();
    summary *rows = calloc(cells->count, sizeof *rows);
    if (!r || !rows) {
        fprintf(stderr, "nprbench: out of memory\n");
        fclose(csv);
        npr_runner_destroy(r);
        free(rows);
        return NPR_EXIT_OUTPUT;
    }
    int tty = isatty(STDERR_FILENO), failed = 0, write_failed = 0;
    double t0 = wall_s();
    progress_state ps = {.tty = tty, .count = cells->count, .t0 = t0};
    for (size_t i = 0; i < cells->count; i++) {
        const npr_cell *c = &cells->cells[i];
        ps.index = i;
        ps.cell = c;
        progress(&ps, 0, (int)c->key[NPR_KEY_REPEAT].i);
        npr_cell_result res;
        npr_cell_time(r, c, &res, progress, &ps);
        if (npr_runs_csv_row(csv, (int)i + 1, c, &res, tuning) != 0)
            write_failed = 1;

        summary *s = &rows[i];
        const npr_variant *sv = c->variant[NPR_KIND_SHADE];
        const npr_variant *lv = c->variant[NPR_KIND_LINES];
        snprintf(s->model, sizeof s->model, "%s", c->key[NPR_KEY_MODEL].text);
        snprintf(s->shade, sizeof s->shade, "%s", sv ? sv->name : "none");
        snprintf(s->lines, sizeof s->lines, "%s", lv ? lv->name : "none");
        snprintf(s->backend, sizeof s->backend, "%s",
                 res.backend[0] ? res.backend : c->key[NPR_KEY_BACKEND].text);
        snprintf(s->size, sizeof s->size, "%s", c->key[NPR_KEY_SIZE].text);
        s->ok = res.ok;
        s->fps = res.fps;
        s->median_ms = res.ft.median;
        snprintf(s->error, sizeof s->error, "%s", res.error);
        if (!res.ok) {
            failed++;
            fprintf(stderr, "%snprbench: cell %zu (%s): %s\n", tty ? "\n" : "",
                    i + 1, c->origin, res.error);
        }
        npr_cell_result_free(&res);
    }
    if (tty)
        fprintf(stderr, "\r\033[K");
    fprintf(stderr, "%zu cells in %.1fs\n", cells->count, wall_s() - t0);
    npr_runner_destroy(r);
    if (fclose(csv) != 0)
        write_failed = 1;
    print_table(rows, cells->count);
    free(rows);
    printf("\nresults: %s\n", path);
    if (write_failed) {
        fprintf(stderr, "nprbench: writing %s failed: %s\n", path,
                strerror(errno));
        return NPR_EXIT_OUTPUT;
    }
    if (failed)
        fprintf(stderr, "nprbench: %d of %zu cells failed; their rows in "
                "runs.csv say why\n", failed, cells->count);
    return failed ? NPR_EXIT_CELLS : NPR_EXIT_OK;
}

static int cmd_run(int argc, char **argv)
{
    const char *out = NULL, *backend = NULL;
    int tuning_on = 1, nspecs = 0, nsuites = 0;
    const char **specs = calloc((size_t)argc, sizeof *specs);
    const char **suites = calloc((size_t)argc, sizeof *suites);
    npr_cell_list cells = {0};
    int rc = NPR_EXIT_USAGE;
    char err[2048];

    if (!specs || !suites) {
        fprintf(stderr, "nprbench: out of memory\n");
        goto done;
    }
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        int has_next = i + 1 < argc;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            fputs(usage_run, stdout);
            rc = NPR_EXIT_OK;
            goto done;
        } else if (strcmp(a, "-b") == 0 || strcmp(a, "--bench") == 0 ||
                   strcmp(a, "--out") == 0 || strcmp(a, "--backend") == 0) {
            if (!has_next) {
                fprintf(stderr, "nprbench run: %s needs an argument\n%s", a,
                        usage_run);
                goto done;
            }
            const char *v = argv[++i];
            if (a[1] == 'b' || strcmp(a, "--bench") == 0)
                specs[nspecs++] = v;
            else if (strcmp(a, "--out") == 0)
                out = v;
            else
                backend = v;
        } else if (strcmp(a, "--no-malloc-tuning") == 0) {
            tuning_on = 0;
        } else if (a[0] == '-') {
            fprintf(stderr, "nprbench run: unknown option %s\n%s", a,
                    usage_run);
            goto done;
        } else {
            suites[nsuites++] = a;
        }
    }
    if (nspecs == 0 && nsuites == 0) {
        fprintf(stderr, "nprbench run: name a suite or give -b SPEC\n%s",
                usage_run);
        goto done;
    }
    if (backend && npr_backend_kind_parse(backend) == NPR_BACKEND_COUNT) {
        fprintf(stderr, "nprbench run: --backend %s: no such backend (one of "
                "egl, egl-device, egl-surfaceless, osmesa)\n", backend);
        goto done;
    }
    char base[64] = "";
    if (backend)
        snprintf(base, sizeof base, "backend=%s", backend);

    char label[256] = "";
    for (int i = 0; i < nsuites; i++) {
        char path[4096], name[128];
        suite_path(suites[i], path, sizeof path);
        if (npr_suite_load(path, base, &cells, err, sizeof err) != 0) {
            fprintf(stderr, "nprbench: %s\n", err);
            goto done;
        }
        suite_label(suites[i], name, sizeof name);
        size_t used = strlen(label);
        snprintf(label + used, sizeof label - used, "%s%s", used ? "+" : "",
                 name);
    }
    for (int i = 0; i < nspecs; i++) {
        char origin[32];
        snprintf(origin, sizeof origin, "-b #%d", i + 1);
        if (npr_spec_expand(specs[i], base, origin, &cells, err,
                            sizeof err) != 0) {
            fprintf(stderr, "nprbench: %s\n", err);
            goto done;
        }
    }
    if (nsuites == 0)
        snprintf(label, sizeof label, "bench");

    char tuning[256], dir[4096];
    /* Before any GL context exists: llvmpipe's allocations follow. */
    npr_malloc_tune(tuning_on, tuning, sizeof tuning);
    if (make_run_dir(out, label, dir, sizeof dir) != 0) {
        rc = NPR_EXIT_OUTPUT;
        goto done;
    }
    rc = run_cells(&cells, dir, tuning);
done:
    npr_cell_list_free(&cells);
    free(specs);
    free(suites);
    return rc;
}

int npr_cli_main(int argc, char **argv)
{
    if (argc < 2) {
        fputs(usage_main, stderr);
        return NPR_EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "-h") == 0 || strcmp(cmd, "--help") == 0 ||
        strcmp(cmd, "help") == 0) {
        fputs(usage_main, stdout);
        return NPR_EXIT_OK;
    }
    if (strcmp(cmd, "run") == 0)
        return cmd_run(argc - 2, argv + 2);
    if (strcmp(cmd, "list") == 0)
        return cmd_list(argc - 2, argv + 2);
    fprintf(stderr, "nprbench: unknown command '%s'\n%s", cmd, usage_main);
    return NPR_EXIT_USAGE;
}
