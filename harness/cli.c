#include "cli.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "ab.h"
#include "backend.h"
#include "compare.h"
#include "complete.h"
#include "env.h"
#include "family.h"
#include "fs.h"
#include "json.h"
#include "malloc_tuning.h"
#include "merge.h"
#include "model.h"
#include "paths.h"
#include "plugin_variant.h"
#include "report.h"
#include "resume.h"
#include "run.h"
#include "spec.h"
#include "spec_text.h"
#include "table.h"

static const char usage_main[] =
    "usage: nprbench COMMAND [options]\n"
    "\n"
    "A benchmarking harness for non-photorealistic rendering variants.\n"
    "\n"
    "commands:\n"
    "  run SUITE...       run suites (a file, or a name in the suites\n"
    "                     folder: `nprbench help paths`)\n"
    "  run -b SPEC ...    run specs given on the command line\n"
    "  list [--all] [TOPIC]\n"
    "                     keys, variants and parameters, models, suites\n"
    "  compare BASE NEW   compare two run directories cell by cell\n"
    "  ab A B SUITE|-b SPEC\n"
    "                     time two builds in alternating pairs of\n"
    "                     repetitions, cell by cell\n"
    "  merge DIR... --out DIR\n"
    "                     join the run directories of a suite's shards\n"
    "  report RUN_DIR     write RUN_DIR/report/: a page with plots and\n"
    "                     contact sheets, and summary.md\n"
    "  view [SPEC]        open a window on one cell, live, with the 2004\n"
    "                     program's keys and a panel (needs a display)\n"
    "  help [COMMAND|paths]\n"
    "                     this text, a command's --help, or where this\n"
    "                     binary finds its suites and writes its runs\n"
    "  version, --version the version and the revision built from\n"
    "\n"
    "every command takes --plugin FILE.so (repeatable) to load the variants\n"
    "of a plugin built against the installed <nprbench/plugin.h>; so does\n"
    "NPR_PLUGIN_PATH, directories (':'-separated) whose *.so all load.\n"
    "\n"
    "`nprbench COMMAND --help` tells more.\n";

static const char usage_run[] =
    "usage: nprbench run [options] SUITE...\n"
    "       nprbench run [options] -b SPEC [-b SPEC ...]\n"
    "\n"
    "Runs every cell of the suites or specs, each in its own process, writes\n"
    "runs.csv, reps.csv, frames.csv and env.json into the run directory and\n"
    "prints a table of cells, fps and each cell's speed ratio to its base.\n"
    "\n"
    "Cells run in rounds: each round runs one repetition of every cell, in\n"
    "a fresh seeded order, so that the machine's drift from minute to minute\n"
    "lands on every cell alike and a cell's repetitions pair with its base\n"
    "cell's round by round. Ctrl-C stops at the end of the current round\n"
    "(with --sequential, after the current cell), and so do SIGTERM and\n"
    "SIGHUP; cells with 2 or more repetitions by then get their rows,\n"
    "marked interrupted. A second signal stops at once. Each repetition's\n"
    "lines are written as it ends, so `--resume DIR` continues a run that\n"
    "was interrupted, stopped or killed, running only what is missing.\n"
    "\n"
    "A spec is key=value pairs joined by ':', e.g.\n"
    "  model=bunny:shade=gooch.vertex:frames=300\n"
    "A value with commas is a sweep (size=256x256,512x512 makes two cells).\n"
    "`nprbench list` shows every key, variant and parameter.\n"
    "\n"
    "options:\n"
    "  -b, --bench SPEC     run SPEC (repeatable)\n"
    "  --plugin FILE.so     load a plugin's variants (repeatable; see\n"
    "                       `nprbench --help`); runs.csv's `plugin` names it\n"
    "  --backend NAME       default backend for cells that name none:\n"
    "                       egl (default), egl-device, egl-surfaceless, osmesa\n"
    "  --out DIR            write the run into DIR (created; must not hold a\n"
    "                       run already). Default: results/runs/NAME-UTCTIME\n"
    "                       in the source tree (a build-tree binary) or in\n"
    "                       the current directory (an installed one)\n"
    "  --no-malloc-tuning   leave glibc's allocator as it is (docs/benchmarking.md)\n"
    "  --sequential         run each cell's repetitions one after another,\n"
    "                       cell by cell, instead of in rounds (ratios are\n"
    "                       then unpaired, and drift lands on single cells)\n"
    "  --interleave-seed N  the seed of the rounds' orders (default 1; in\n"
    "                       env.json as schedule_seed)\n"
    "  --interleave         rounds, the default (kept for old scripts)\n"
    "  --in-process         run cells in this process, not each in its own\n"
    "                       child (faster start, but a crash ends the run)\n"
    "  --shard I/N          run only shard I of N (1 <= I <= N): the cells\n"
    "                       whose number in the whole suite is I modulo N,\n"
    "                       keeping those numbers; join the shards' run\n"
    "                       directories with `nprbench merge`\n"
    "  --resume DIR         continue the run in DIR: keep its rows (but those\n"
    "                       marked interrupted) and every repetition it\n"
    "                       wrote whole, run the rest in the same rounds,\n"
    "                       and mark the cells continued in runs.csv's\n"
    "                       `resumed`. Without a SUITE or -b, the run's own\n"
    "                       command line (env.json) is used; the suite, the\n"
    "                       schedule, the shard, this binary's revision and\n"
    "                       the machine must match env.json's\n"
    "  --force              with --resume: continue even where they do not\n"
    "                       match (env.json's resume_forced says what)\n"
    "  -h, --help           this text\n"
    "\n"
    "exit status: 0 every cell ran; 1 some cells failed (their rows say\n"
    "why) or the run was interrupted; 2 bad command line, suite or spec;\n"
    "3 the output could not be written.\n";

static const char usage_list[] =
    "usage: nprbench list [--all] [keys|variants|families|models|suites]\n"
    "\n"
    "With no argument: the harness keys, every variant with its parameters\n"
    "(type, range, default), the families with their base variants (what\n"
    "ratio_base=auto takes), references and accuracy measures, the model\n"
    "sets with their models, and the suites. `list models` also loads\n"
    "every built-in model and prints its counts (vertices, faces, edges,\n"
    "border, non-manifold and degenerate, components, closed, oriented).\n"
    "\n"
    "  --all   also the harness's own test variants and their families\n"
    "          (hidden otherwise; specs may still name them)\n";

static void list_keys(void)
{
    char allowed[256];
    printf("harness keys (any spec):\n");
    for (const npr_param_def *d = npr_harness_params; d->name; d++) {
        npr_param_describe(d, allowed, sizeof allowed);
        printf("  %-8s %s; default %s", d->name, allowed, d->def);
        /* what `nprbench ab` gives a build from before the key */
        const npr_spec_key *k = &npr_spec_keys[d - npr_harness_params];
        if (k->attrs & NPR_ATTR_LATE) {
            printf("; builds before it implied %s",
                   k->implied[0] ? k->implied : "''");
            if (k->tol > 0)
                printf(" (within %g)", k->tol);
        }
        printf("\n           %s\n", d->help);
    }
    printf("  %-8s a model set (below); sweeps model= over its models\n",
           "set");
}

/* Whether `list` leaves variant v out without --all: a hidden family's,
 * the harness's own tests' (algorithms/family.h). */
static int hidden_variant(const npr_variant *v)
{
    const npr_family *f = npr_family_of_variant(v->name);
    return f && f->hidden;
}

static void list_variants(int all)
{
    char allowed[256];
    static const char *const kind_names[] = {"shading (shade=)",
                                             "line (lines=)"};
    for (int kind = 0; kind < NPR_KIND_COUNT; kind++) {
        printf("%s%s variants:\n", kind ? "\n" : "", kind_names[kind]);
        int any = 0;
        for (int i = 0; npr_variants[i]; i++) {
            const npr_variant *v = npr_variants[i];
            if ((int)v->kind != kind || (!all && hidden_variant(v)))
                continue;
            any = 1;
            const char *file = npr_plugin_variant_file(v);
            printf("  %s: %s [%s]%s%s%s\n", v->name, v->summary, v->cite,
                   file ? " (plugin " : "", file ? file : "",
                   file ? ")" : "");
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

/* The family table (algorithms/family.c), as results/ reads it. */
static void list_families(int all)
{
    printf("families (ratio_base=auto: the base; the report judges a "
           "family's cells by its error):\n");
    for (const npr_family *f = npr_families; f->name; f++) {
        if (f->hidden && !all)
            continue;
        printf("  %s (%s, %s): base %s; %s against %s\n    variants:",
               f->name, f->title,
               f->kind == NPR_FAMILY_LINES ? "lines=" : "shade=",
               f->base ? f->base : "none",
               f->accuracy ? npr_accuracy_names[f->accuracy] : "no error",
               f->target_tone ? "the target tone (1 + n.l)/2"
               : f->reference ? f->reference
                              : "nothing");
        for (const char *const *v = f->variants; *v; v++)
            printf(" %s", *v);
        for (int i = 0; npr_variants[i]; i++) /* plugins' that joined it */
            if (npr_plugin_variant_file(npr_variants[i]) &&
                npr_family_of_variant(npr_variants[i]->name) == f)
                printf(" %s (plugin)", npr_variants[i]->name);
        printf("\n");
        if (f->family_key)
            printf("    a cell with %s=FAMILY is judged as that family\n",
                   f->family_key);
    }
}

/* Whether some model set lists the model. */
static int in_a_set(const char *name)
{
    for (const npr_model_set *set = npr_model_sets; set->name; set++)
        for (int i = 0; set->models[i]; i++)
            if (strcmp(set->models[i], name) == 0)
                return 1;
    return 0;
}

/* One model's line; with counts, the model is loaded. */
static void list_model(const npr_model_info *m, int counts)
{
    if (!counts) {
        printf("  %-19s %s\n", m->name, m->about);
        return;
    }
    npr_mesh mesh;
    char err[1024];
    if (npr_model_load(m->name, &mesh, err, sizeof err) != 0 ||
        npr_mesh_topology(&mesh) != 0) {
        printf("  %-19s rejected: %s\n", m->name, err);
        npr_mesh_free(&mesh);
        return;
    }
    const npr_mesh_stats *st = &mesh.stats;
    printf("  %-19s %9u %9u %9u %7u %7u %7u %5u %6s %8s\n", m->name,
           mesh.vertex_count, mesh.face_count, st->edges, st->border_edges,
           st->nonmanifold_edges, st->degenerate_faces, st->components,
           st->closed ? "yes" : "no", st->oriented ? "yes" : "no");
    npr_mesh_free(&mesh);
}

/* The sets and their models, then the models in no set (the closed-form
 * tori and height field, which suites name one by one); with counts,
 * each model is loaded. */
static void list_models(int counts)
{
    printf("model sets (set=NAME; model= also takes a mesh file path):\n");
    if (counts)
        printf("  %-19s %9s %9s %9s %7s %7s %7s %5s %6s %8s\n", "model",
               "vertices", "faces", "edges", "border", "nonman", "degen",
               "comp", "closed", "oriented");
    for (const npr_model_set *set = npr_model_sets; set->name; set++) {
        printf("%s: %s\n", set->name, set->about);
        for (int i = 0; set->models[i]; i++)
            list_model(npr_model_find(set->models[i]), counts);
    }
    printf("in no set (model=NAME):\n");
    for (const npr_model_info *m = npr_models; m->name; m++)
        if (!in_a_set(m->name))
            list_model(m, counts);
}

/* What a suite file's opening comment says it is for: its first sentence,
 * after the "The NAME suite:" that opens it, cut at about 70 characters. */
static void suite_summary(const char *path, char *out, size_t n)
{
    char text[1024] = "", line[256];
    size_t len = 0;
    FILE *f = fopen(path, "r");
    while (f && fgets(line, sizeof line, f) && line[0] == '#' &&
           len + 2 < sizeof text) {
        const char *t = line + 1 + (line[1] == ' ');
        len += (size_t)snprintf(text + len, sizeof text - len, "%s%.*s",
                                len ? " " : "", (int)strcspn(t, "\n"), t);
        if (strstr(text, ". ") || (len && text[len - 1] == '.'))
            break;
    }
    if (f)
        fclose(f);
    char *start = strstr(text, ": ");
    start = start && start - text < 40 ? start + 2 : text;
    size_t end = strcspn(start, ".");
    if (end > 70) { /* at a word's end */
        end = 70;
        while (end > 40 && start[end] != ' ')
            end--;
        snprintf(out, n, "%.*s...", (int)end, start);
    } else {
        snprintf(out, n, "%.*s", (int)end, start);
    }
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void list_suites(void)
{
    const char *dir = npr_suites_dir();
    printf("suites (%s):\n", dir);
    char *names[256];
    size_t count = 0;
    DIR *d = opendir(dir);
    for (struct dirent *e; d && (e = readdir(d)) && count < 256;) {
        size_t n = strlen(e->d_name);
        if (n > 6 && strcmp(e->d_name + n - 6, ".suite") == 0 &&
            (names[count] = strdup(e->d_name)) != NULL)
            count++;
    }
    if (d)
        closedir(d);
    qsort(names, count, sizeof *names, by_name);
    for (size_t i = 0; i < count; i++) {
        char path[4400], about[128];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        suite_summary(path, about, sizeof about);
        printf("  %-10.*s %s\n", (int)(strlen(names[i]) - 6), names[i],
               about);
        free(names[i]);
    }
}

static int cmd_list(int argc, char **argv)
{
    /* not in the usage: the words of bash's completion (complete.h) */
    if (argc >= 1 && strcmp(argv[0], "--complete") == 0)
        return npr_complete_main(argc - 1, argv + 1);
    /* --all before or after the topic */
    int all = argc && strcmp(argv[0], "--all") == 0;
    argc -= all;
    argv += all;
    if (!all && argc == 2 && strcmp(argv[1], "--all") == 0) {
        all = 1;
        argc = 1;
    }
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
        list_variants(all);
        printf("\n");
        list_families(all);
        printf("\n");
        list_models(0);
        printf("\n");
        list_suites();
    } else if (strcmp(what, "keys") == 0) {
        list_keys();
    } else if (strcmp(what, "variants") == 0) {
        list_variants(all);
    } else if (strcmp(what, "families") == 0) {
        list_families(all);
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

static void suite_label(const char *arg, char *out, size_t n)
{
    const char *base = strrchr(arg, '/');
    base = base ? base + 1 : arg;
    snprintf(out, n, "%s", base);
    char *dot = strstr(out, ".suite");
    if (dot && dot[6] == '\0')
        *dot = '\0';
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
        if (npr_mkdir_p(dir) != 0) {
            fprintf(stderr, "nprbench: cannot create %s: %s\n", dir,
                    strerror(errno));
            return -1;
        }
        return 0;
    }
    char stamp[32];
    time_t t = time(NULL);
    strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", gmtime(&t));
    const char *runs = npr_runs_dir();
    if (npr_mkdir_p(runs) != 0) {
        fprintf(stderr, "nprbench: cannot create %s: %s\n", runs,
                strerror(errno));
        return -1;
    }
    for (int i = 1; i < 1000; i++) {
        if (i == 1)
            snprintf(dir, n, "%s/%s-%s", runs, label, stamp);
        else
            snprintf(dir, n, "%s/%s-%s-%d", runs, label, stamp, i);
        if (mkdir(dir, 0777) == 0)
            return 0;
        if (errno != EEXIST)
            break;
    }
    fprintf(stderr, "nprbench: cannot create a run directory under %s: %s\n",
            runs, strerror(errno));
    return -1;
}

/* `nprbench run`'s options. */
typedef struct run_args {
    const char *out, *backend, *resume;
    int tuning_on, nspecs, nsuites, interleave, force;
    int in_process, shard_i, shard_n;
    unsigned interleave_seed;
    const char **specs, **suites; /* argc entries each */
} run_args;

/* Parses run's command line into ra (its specs and suites hold argc
 * entries). Returns 0, 1 after --help, or -1 after a message. */
static int parse_run_args(int argc, char **argv, run_args *ra)
{
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        int has_next = i + 1 < argc;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            fputs(usage_run, stdout);
            return 1;
        } else if (strcmp(a, "-b") == 0 || strcmp(a, "--bench") == 0 ||
                   strcmp(a, "--out") == 0 || strcmp(a, "--backend") == 0 ||
                   strcmp(a, "--resume") == 0) {
            if (!has_next) {
                fprintf(stderr, "nprbench run: %s needs an argument\n%s", a,
                        usage_run);
                return -1;
            }
            const char *v = argv[++i];
            if (a[1] == 'b' || strcmp(a, "--bench") == 0)
                ra->specs[ra->nspecs++] = v;
            else if (strcmp(a, "--out") == 0)
                ra->out = v;
            else if (strcmp(a, "--resume") == 0)
                ra->resume = v;
            else
                ra->backend = v;
        } else if (strcmp(a, "--force") == 0) {
            ra->force = 1;
        } else if (strcmp(a, "--no-malloc-tuning") == 0) {
            ra->tuning_on = 0;
        } else if (strcmp(a, "--interleave") == 0) {
            ra->interleave = 1;
        } else if (strcmp(a, "--sequential") == 0) {
            ra->interleave = 0;
        } else if (strcmp(a, "--interleave-seed") == 0) {
            char *end;
            if (!has_next) {
                fprintf(stderr, "nprbench run: %s needs an argument\n%s", a,
                        usage_run);
                return -1;
            }
            unsigned long v = strtoul(argv[++i], &end, 10);
            if (*end || end == argv[i] || v > 4294967295ul) {
                fprintf(stderr, "nprbench run: --interleave-seed %s: not an "
                        "integer in 0..4294967295\n", argv[i]);
                return -1;
            }
            ra->interleave_seed = (unsigned)v;
        } else if (strcmp(a, "--in-process") == 0) {
            ra->in_process = 1;
        } else if (strcmp(a, "--shard") == 0) {
            char *end;
            if (!has_next) {
                fprintf(stderr, "nprbench run: %s needs an argument\n%s", a,
                        usage_run);
                return -1;
            }
            const char *v = argv[++i];
            long si = strtol(v, &end, 10), sn = 0;
            if (*end == '/')
                sn = strtol(end + 1, &end, 10);
            if (*end || si < 1 || sn < si || sn > NPR_MAX_CELLS) {
                fprintf(stderr, "nprbench run: --shard %s: give I/N with "
                        "1 <= I <= N <= %d, e.g. --shard 2/4\n", v,
                        NPR_MAX_CELLS);
                return -1;
            }
            ra->shard_i = (int)si;
            ra->shard_n = (int)sn;
        } else if (a[0] == '-') {
            fprintf(stderr, "nprbench run: unknown option %s\n%s", a,
                    usage_run);
            return -1;
        } else {
            ra->suites[ra->nsuites++] = a;
        }
    }
    if (ra->resume && ra->out) {
        fprintf(stderr, "nprbench run: --resume %s continues the run in %s; "
                "leave out --out\n", ra->resume, ra->resume);
        return -1;
    }
    if (ra->force && !ra->resume) {
        fprintf(stderr, "nprbench run: --force goes with --resume DIR\n");
        return -1;
    }
    if (ra->nspecs == 0 && ra->nsuites == 0 && !ra->resume) {
        fprintf(stderr, "nprbench run: name a suite or give -b SPEC\n%s",
                usage_run);
        return -1;
    }
    if (ra->backend &&
        npr_backend_kind_parse(ra->backend) == NPR_BACKEND_COUNT) {
        fprintf(stderr, "nprbench run: --backend %s: no such backend (one of "
                "egl, egl-device, egl-surfaceless, osmesa)\n", ra->backend);
        return -1;
    }
    return 0;
}

/* The whole suite's identity for env.json into digest, then this shard's
 * cells (shard_i of shard_n; all when shard_n is 0) with their numbers in
 * it: numbers holds cells->count + 1, spec is 8192 bytes of scratch. */
static void shard_cells(npr_cell_list *cells, int shard_i, int shard_n,
                        int *numbers, char *spec, char digest[17],
                        char shard[32])
{
    unsigned long long h = NPR_ENV_DIGEST_INIT;
    for (size_t k = 0; k < cells->count; k++) {
        npr_cell_spec_text(&cells->cells[k], spec, 8192);
        h = npr_env_digest_add(h, spec);
    }
    npr_env_digest_format(h, digest);
    size_t kept = 0;
    for (size_t k = 0; k < cells->count; k++)
        if (!shard_n || (int)(k % (size_t)shard_n) == shard_i - 1) {
            if (kept != k)
                cells->cells[kept] = cells->cells[k];
            numbers[kept++] = (int)k + 1;
        }
    cells->count = kept;
    if (shard_n)
        snprintf(shard, 32, "%d/%d", shard_i, shard_n);
}

/* --resume DIR: reads DIR/env.json into *env and, when the command line
 * names no suite or spec, parses the run's own (env.json's command_line,
 * less --out, --resume and --force) into ra, its specs and suites
 * reallocated to fit; *old holds that command line. Returns 0, or -1
 * after a message. */
static int resume_args(run_args *ra, char **env, char ***old)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/env.json", ra->resume);
    if (!(*env = npr_file_slurp(path))) {
        fprintf(stderr, "nprbench run: --resume %s: cannot read %s: %s; it "
                "is not a run directory, or its run stopped before it "
                "began: start it again with --out\n", ra->resume, path,
                strerror(errno));
        return -1;
    }
    if (ra->nspecs || ra->nsuites)
        return 0;
    int n = npr_json_strings(*env, "command_line", old);
    if (n < 2 || strcmp((*old)[1], "run") != 0) {
        fprintf(stderr, "nprbench run: --resume %s: %s holds no `nprbench "
                "run` command line; give the run's suites or -b specs "
                "again\n", ra->resume, path);
        return -1;
    }
    char **args = calloc((size_t)n + 1, sizeof *args);
    const char **specs = calloc((size_t)n + 1, sizeof *specs);
    const char **suites = calloc((size_t)n + 1, sizeof *suites);
    int k = 0, rc = -1;
    if (!args || !specs || !suites) {
        fprintf(stderr, "nprbench: out of memory\n");
        goto done;
    }
    for (int i = 2; i < n; i++) {
        const char *a = (*old)[i];
        if (strcmp(a, "--out") == 0 || strcmp(a, "--resume") == 0)
            i++; /* and its directory */
        else if (strcmp(a, "--force") != 0)
            args[k++] = (*old)[i];
    }
    run_args again = {.tuning_on = 1, .interleave = 1, .interleave_seed = 1,
                      .specs = specs, .suites = suites};
    if (parse_run_args(k, args, &again) != 0) {
        fprintf(stderr, "nprbench run: --resume %s: the run's command line "
                "in %s does not parse (above)\n", ra->resume, path);
        goto done;
    }
    again.resume = ra->resume;
    again.force = ra->force;
    free(ra->specs);
    free(ra->suites);
    *ra = again;
    specs = suites = NULL;
    rc = 0;
done:
    free(args);
    free(specs);
    free(suites);
    return rc;
}

/* --resume: what of env.json does not match this run; refuses unless
 * --force. Fills the resume's fields of o (their text in forced and
 * start, which must outlive o). Returns 0, or -1 after a message. */
static int resume_check(const run_args *ra, const char *env,
                        const char *digest, long total, const char *shard,
                        npr_run_opts *o, char *forced, size_t nforced,
                        char start[NPR_ENV_TIME_LEN])
{
    char what[2048], was[1024], count[32];
    int bad = npr_resume_mismatch(env, digest, total, shard,
                                  ra->interleave ? "rounds" : "sequential",
                                  ra->interleave_seed, what, sizeof what);
    if (bad && !ra->force) {
        fprintf(stderr, "nprbench run: --resume %s: the run cannot be "
                "continued as it began: %s. Give the same suites, specs and "
                "options with the build that began it, on its machine; or "
                "add --force to continue anyway (env.json records it)\n",
                ra->resume, what);
        return -1;
    }
    npr_json_flat_value(env, "resume_forced", was, sizeof was);
    snprintf(forced, nforced, "%s%s%s", was, *was && bad ? "; " : "",
             bad ? what : "");
    npr_json_flat_value(env, "start_time", start, NPR_ENV_TIME_LEN);
    npr_json_flat_value(env, "resumes", count, sizeof count);
    o->resume = 1;
    o->start_time = start;
    o->resumes = strtol(count, NULL, 10) + 1;
    o->resume_forced = *forced ? forced : NULL;
    if (bad)
        fprintf(stderr, "nprbench run: --resume %s --force: continuing "
                "although %s\n", ra->resume, what);
    return 0;
}

static int cmd_run(int argc, char **argv, int full_argc, char **full_argv)
{
    run_args ra = {.tuning_on = 1, .interleave = 1, .interleave_seed = 1};
    int *numbers = NULL;
    char *spec = NULL; /* a cell's full spec, for the digest */
    const char **specs = calloc((size_t)argc, sizeof *specs);
    const char **suites = calloc((size_t)argc, sizeof *suites);
    npr_cell_list cells = {0};
    int rc = NPR_EXIT_USAGE;
    char err[2048];
    char *env = NULL;  /* --resume: the run's env.json */
    char **old = NULL; /* ... and its command line, when it gives it */

    if (!specs || !suites) {
        fprintf(stderr, "nprbench: out of memory\n");
        goto done;
    }
    ra.specs = specs;
    ra.suites = suites;
    int parsed = parse_run_args(argc, argv, &ra);
    if (parsed != 0) {
        rc = parsed > 0 ? NPR_EXIT_OK : NPR_EXIT_USAGE;
        goto done;
    }
    if (ra.resume) {
        int got = resume_args(&ra, &env, &old);
        specs = ra.specs; /* reallocated when env.json gave them */
        suites = ra.suites;
        if (got != 0)
            goto done;
        if (old) { /* env.json keeps the run's own command line */
            for (full_argc = 0; old[full_argc]; full_argc++)
                ;
            full_argv = old;
        }
    }
    char base[64] = "";
    if (ra.backend)
        snprintf(base, sizeof base, "backend=%s", ra.backend);

    char label[256] = "";
    for (int i = 0; i < ra.nsuites; i++) {
        char path[4096], name[128];
        npr_suite_path(suites[i], path, sizeof path);
        if (npr_suite_load(path, base, &cells, err, sizeof err) != 0) {
            fprintf(stderr, "nprbench: %s\n", err);
            goto done;
        }
        suite_label(suites[i], name, sizeof name);
        size_t used = strlen(label);
        snprintf(label + used, sizeof label - used, "%s%s", used ? "+" : "",
                 name);
    }
    for (int i = 0; i < ra.nspecs; i++) {
        char origin[32];
        snprintf(origin, sizeof origin, "-b #%d", i + 1);
        if (npr_spec_expand(specs[i], base, origin, &cells, err,
                            sizeof err) != 0) {
            fprintf(stderr, "nprbench: %s\n", err);
            goto done;
        }
    }
    if (ra.nsuites == 0)
        snprintf(label, sizeof label, "bench");

    /* The whole suite's identity for env.json, then this shard's cells
     * with their numbers in it. */
    char digest[17], shard[32] = "";
    long total = (long)cells.count;
    numbers = calloc(cells.count + 1, sizeof *numbers);
    spec = malloc(8192);
    if (!numbers || !spec) {
        fprintf(stderr, "nprbench: out of memory\n");
        goto done;
    }
    shard_cells(&cells, ra.shard_i, ra.shard_n, numbers, spec, digest, shard);

    char tuning[256], dir[4096];
    /* Before any GL context exists: llvmpipe's allocations follow. */
    npr_malloc_tune(ra.tuning_on, tuning, sizeof tuning);
    npr_run_opts opts = {.dir = dir, .malloc_tuning = tuning,
                         .interleave = ra.interleave,
                         .interleave_seed = ra.interleave_seed,
                         .in_process = ra.in_process, .argc = full_argc,
                         .argv = full_argv, .numbers = numbers,
                         .shard = ra.shard_n ? shard : NULL,
                         .cells_total = total, .suite_digest = digest};
    char forced[4096], start[NPR_ENV_TIME_LEN];
    if (ra.resume) {
        if (resume_check(&ra, env, digest, total, opts.shard, &opts, forced,
                         sizeof forced, start) != 0)
            goto done;
        snprintf(dir, sizeof dir, "%s", ra.resume);
    } else if (make_run_dir(ra.out, label, dir, sizeof dir) != 0) {
        rc = NPR_EXIT_OUTPUT;
        goto done;
    }
    rc = npr_run_cells(&cells, &opts);
done:
    for (int i = 0; old && old[i]; i++)
        free(old[i]);
    free(old);
    free(env);
    free(spec);
    free(numbers);
    npr_cell_list_free(&cells);
    free(specs);
    free(suites);
    return rc;
}

/* `nprbench help paths`: where this binary reads and writes (paths.h). */
static void print_paths(void)
{
    const char *self = npr_self_path(), *env = getenv("NPR_SUITES_DIR");
    printf("binary  %s\n        %s\n", self[0] ? self : "(unknown)",
           npr_build_tree() ? "of its build tree: reads the source tree "
                              NPR_SOURCE_DIR
                            : "installed: reads only its install tree");
    printf("suites  %s%s\n", npr_suites_dir(),
           env && *env ? " (NPR_SUITES_DIR)" : "");
    printf("runs    %s\n        (where `run` puts a run without --out)\n",
           npr_runs_dir());
}

/* `nprbench help [TOPIC]`: a command's own --help, or paths. */
static int cmd_help(int argc, char **argv)
{
    if (argc < 3) {
        fputs(usage_main, stdout);
        return NPR_EXIT_OK;
    }
    if (strcmp(argv[2], "paths") == 0) {
        print_paths();
        return NPR_EXIT_OK;
    }
    if (strcmp(argv[2], "help") != 0) {
        char *again[] = {argv[0], argv[2], "--help", NULL};
        return npr_cli_main(3, again);
    }
    fputs(usage_main, stdout);
    return NPR_EXIT_OK;
}

int npr_cli_main(int argc, char **argv)
{
    if (argc < 2) {
        fputs(usage_main, stderr);
        return NPR_EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "-h") == 0 || strcmp(cmd, "--help") == 0)
        cmd = "help";
    if (strcmp(cmd, "help") == 0)
        return cmd_help(argc, argv);
    if (strcmp(cmd, "version") == 0 || strcmp(cmd, "--version") == 0) {
        /* NPR_VERSION: CMake's project VERSION, compiled into this file */
        printf("nprbench %s (revision %s)\n", NPR_VERSION,
               npr_env_binary_revision());
        return NPR_EXIT_OK;
    }
    if (strcmp(cmd, "run") == 0)
        return cmd_run(argc - 2, argv + 2, argc, argv);
    if (strcmp(cmd, "compare") == 0)
        return npr_compare_main(argc - 2, argv + 2);
    if (strcmp(cmd, "ab") == 0)
        return npr_ab_main(argc - 2, argv + 2);
    if (strcmp(cmd, "merge") == 0)
        return npr_merge_main(argc - 2, argv + 2);
    if (strcmp(cmd, "report") == 0)
        return npr_report_main(argc - 2, argv + 2);
    if (strcmp(cmd, "list") == 0)
        return cmd_list(argc - 2, argv + 2);
    fprintf(stderr, "nprbench: unknown command '%s'\n%s", cmd, usage_main);
    return NPR_EXIT_USAGE;
}
