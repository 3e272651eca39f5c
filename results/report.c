/*
 * nprbench report: a run directory turned into a page and a Markdown
 * summary (see report.h for what goes where).
 *
 * Every number shown is a runs.csv or frames.csv field as the run wrote
 * it, or is computed from them and says how: speed ratios to a base cell
 * with their intervals, from reps.csv's repetitions (ratios.h, which also
 * writes them to the run's ratios.csv), the Pareto front over (fps,
 * error), power-law exponents fitted by least squares on the logs
 * (npr_fit_power), frame-time quantiles. Nothing is rounded away in the
 * table of all cells.
 */
#include "report.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "csv.h"
#include "image.h"
#include "labels.h"
#include "ratios.h"
#include "report_doc.h"
#include "report_plot.h"
#include "runs_csv.h"
#include "stats.h"
#include "table.h"

enum { EXIT_OK = 0, EXIT_USAGE = 2, EXIT_OUTPUT = 3 };

static const char usage[] =
    "usage: nprbench report RUN_DIR [--out DIR]\n"
    "\n"
    "Writes RUN_DIR/report/: index.html (one self-contained page),\n"
    "summary.md (its tables), plots/ (gnuplot scripts with their SVG and\n"
    "PNG) and sheets/ (contact sheets of the captured frames), and\n"
    "RUN_DIR/ratios.csv (each cell's speed ratio to its base). Every\n"
    "`nprbench run` writes its report when it ends; this command writes it\n"
    "again, e.g. after `nprbench merge` or for a run made before.\n"
    "results/README.md tells how to read it.\n"
    "\n"
    "  --out DIR   write the report there instead of RUN_DIR/report\n"
    "\n"
    "exit status: 0 written (plots or sheets that could not be made are\n"
    "named on the page); 2 bad arguments or no readable runs.csv; 3 the\n"
    "report could not be written.\n";

/* ---- the run as read back ---------------------------------------------- */

typedef struct run {
    const char *dir;
    npr_table t;
    int col[NPR_RUNS_COLUMN_COUNT];
    npr_table shards; /* a merged run's shards.csv, else empty */
    char *env;        /* env.json, or NULL */
} run;

static const char *fld(const run *r, size_t i, npr_runs_column c)
{
    return npr_table_get(&r->t, i, r->col[c]);
}

/* A numeric field, NaN when empty or not a number. */
static double num(const run *r, size_t i, npr_runs_column c)
{
    const char *s = fld(r, i, c);
    char *end;
    double v = strtod(s, &end);
    return *s && !*end ? v : NAN;
}

static long cell_no(const run *r, size_t i)
{
    return strtol(fld(r, i, NPR_RUNS_COL_cell), NULL, 10);
}

static int is_ok(const run *r, size_t i)
{
    return strcmp(fld(r, i, NPR_RUNS_COL_status), "ok") == 0;
}

static int has_lines(const run *r, size_t i)
{
    const char *l = fld(r, i, NPR_RUNS_COL_lines);
    return *l && strcmp(l, "none") != 0;
}

/* The family a cell is judged in: its line variant's when it has one,
 * else its shading variant's; the name up to the dot. */
static void family_of(const run *r, size_t i, char *out, size_t n)
{
    const char *v = has_lines(r, i) ? fld(r, i, NPR_RUNS_COL_lines)
                                    : fld(r, i, NPR_RUNS_COL_shade);
    snprintf(out, n, "%.*s", (int)strcspn(v, "."), v);
}

enum { LABEL_LEN = NPR_LABEL_LEN };

/* Short labels for the cells idx[0..n-1] (npr_label_cells on their
 * specs): "pencil.shader space=object textures=1". */
static void label_cells(const run *r, const size_t *idx, size_t n,
                        int show_model, char (*out)[LABEL_LEN])
{
    const char **specs = malloc((n ? n : 1) * sizeof *specs);
    if (!specs) {
        for (size_t j = 0; j < n; j++)
            snprintf(out[j], LABEL_LEN, "%s", fld(r, idx[j], NPR_RUNS_COL_shade));
        return;
    }
    for (size_t j = 0; j < n; j++)
        specs[j] = fld(r, idx[j], NPR_RUNS_COL_spec);
    npr_label_cells(specs, n, show_model, out);
    free(specs);
}

/* ---- the report's context ---------------------------------------------- */

typedef struct report {
    run r;
    npr_doc d;
    char out[4096], plots[4200], sheets[4200];
    int gnuplot; /* gnuplot found on PATH */
    FILE *log;
    npr_ratio_run *rr;  /* runs.csv and reps.csv for ratios; NULL when
                           they could not be read (rr_err says why) */
    npr_ratio *ratio;   /* each runs.csv row's ratio to its base, or NULL */
    char rr_err[600];
    int explained;      /* the page has said how a ratio is computed */
} report;

/* A range around one value for an axis whose points all share it
 * (gnuplot warns of an empty range and picks its own); nothing else. */
static void gp_range(FILE *f, char axis, double lo, double hi)
{
    if (!(lo == hi) || !isfinite(lo))
        return;
    double pad = lo != 0 ? 0.1 * fabs(lo) : 0.01;
    fprintf(f, "set %crange [%.9g:%.9g]\n", axis, lo - pad, hi + pad);
}

/* The least and greatest of v over the cells idx (NaNs aside). */
static void span(const run *r, const size_t *idx, size_t n,
                 double (*v)(const run *, size_t), double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t j = 0; j < n; j++) {
        double x = v(r, idx[j]);
        *lo = x < *lo ? x : *lo;
        *hi = x > *hi ? x : *hi;
    }
}

/* Renders plots/name.gp and puts the image on the page, or says why not. */
static void show_plot(report *rp, const char *name, const char *caption)
{
    char src[300], err[4600];
    snprintf(src, sizeof src, "plots/%s.svg", name);
    if (!rp->gnuplot)
        return; /* said once, at the top */
    if (npr_gp_render(rp->plots, name, err, sizeof err) != 0) {
        fprintf(rp->log, "nprbench report: %s\n", err);
        npr_doc_text(&rp->d, "Plot %s could not be drawn: %s", name, err);
        return;
    }
    npr_doc_img(&rp->d, src, caption);
}

/* The ok cells for which keep(r, i) holds. Returns their count; *idx is
 * malloc'd, for the caller to free (NULL only when memory ran out). */
static size_t select_cells(const run *r, int (*keep)(const run *, size_t),
                           size_t **idx)
{
    *idx = malloc((r->t.nrows ? r->t.nrows : 1) * sizeof **idx);
    size_t n = 0;
    for (size_t i = 0; *idx && i < r->t.nrows; i++)
        if (is_ok(r, i) && keep(r, i))
            (*idx)[n++] = i;
    return n;
}

static void fmt_g(char *out, size_t n, double v, const char *fmt)
{
    if (isnan(v))
        snprintf(out, n, "%s", "");
    else
        snprintf(out, n, fmt, v);
}

/* ---- speed ratios ------------------------------------------------------ */

/* A ratio for when none could be computed: the reason in its note. */
static void ratio_missing(const report *rp, long cell, npr_ratio *q)
{
    memset(q, 0, sizeof *q);
    q->cell = cell;
    q->ratio = q->lo = q->hi = q->p = NAN;
    snprintf(q->note, sizeof q->note, "no ratios: %s", rp->rr_err);
}

/* Row i's ratio to its base cell. */
static npr_ratio row_ratio(const report *rp, size_t i)
{
    npr_ratio q;
    if (rp->ratio)
        return rp->ratio[i];
    ratio_missing(rp, cell_no(&rp->r, i), &q);
    return q;
}

/* The ratio as the tables show it: "0.95 [0.91, 0.99]" with its 95%
 * interval, the ratio alone without one, "" without a ratio; and what
 * goes beside it: "within noise" where the interval includes 1, and why
 * there is no interval (or why the repetitions were not paired). */
static void ratio_text(const npr_ratio *q, char *fig, size_t nf, char *why,
                       size_t nw)
{
    if (!q->has_ratio)
        fig[0] = '\0';
    else if (q->has_ci)
        snprintf(fig, nf, "%.2f [%.2f, %.2f]", q->ratio, q->lo, q->hi);
    else
        snprintf(fig, nf, "%.2f", q->ratio);
    if (npr_ratio_within_noise(q))
        snprintf(why, nw, "within noise%s%s%s", q->note[0] ? " (" : "",
                 q->note, q->note[0] ? ")" : "");
    else
        snprintf(why, nw, "%s", q->note);
}

/* Once on the page, before the first table of ratios: how they are
 * computed, and what is missing when the run has no reps.csv. */
static void explain_ratios(report *rp)
{
    npr_doc *d = &rp->d;
    if (rp->explained++)
        return;
    if (!rp->rr) {
        char w[800];
        snprintf(w, sizeof w,
                 "The speed ratios could not be computed: %s. The tables "
                 "show none.",
                 rp->rr_err);
        npr_doc_warn(d, w);
        return;
    }
    if (!npr_ratio_run_has_reps(rp->rr))
        npr_doc_text(d,
                     "This run has no reps.csv (it was made before nprbench "
                     "wrote one), so each ratio below is runs.csv's fps over "
                     "the base cell's, without an interval: whether two "
                     "cells differ beyond the noise cannot be told.");
    npr_doc_text(
        d,
        "How a speed ratio is computed: the ratio of cell C to base cell B "
        "is fps(C) / fps(B), above 1 when C is faster. The unit is the "
        "repetition, never the frame (frames of one repetition share a "
        "process and a minute of the machine, so they are not independent): "
        "each repetition is its median frame time m, from reps.csv. When "
        "both cells ran in interleave rounds (and, in a merged run, in the "
        "same shard), the rounds are paired: d_r = log m_C,r - log m_B,r, so "
        "a round in which the machine is slow slows both cells and drops "
        "out of d_r; the ratio is exp(-median of the Walsh averages (d_a + "
        "d_b) / 2), and its 95%% interval comes from the exact distribution "
        "of Wilcoxon's signed-rank statistic (it needs 6 rounds). Otherwise "
        "(a --sequential run, or cells of different shards) the two cells' "
        "repetitions are two samples: the Hodges-Lehmann shift of log m "
        "with its Mann-Whitney interval (4 repetitions a side always "
        "suffice, 3 against 3 never do). "
        "Where the interval includes 1 the table says within noise: at 95%% "
        "the run cannot tell the two speeds apart. The run's ratios.csv "
        "holds every cell's ratio to its base.");
}

/* ---- sections ---------------------------------------------------------- */

static void section_run(report *rp)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    static const char *const keys[] = {
        "start_time",    "command_line", "shard",     "backend",
        "gl_renderer",   "gl_version",   "cpu_model", "cpu_count",
        "malloc_tuning", "build_type",   "compiler",  "git_revision",
        "git_dirty",     "hostname",     "os"};
    npr_doc_h(d, 1, "top", "nprbench report");
    size_t ok = 0, failed = 0;
    for (size_t i = 0; i < r->t.nrows; i++)
        is_ok(r, i) ? ok++ : failed++;
    npr_doc_text(d, "Run directory %s: %zu cell%s, %zu ok, %zu failed.", r->dir,
                 r->t.nrows, r->t.nrows == 1 ? "" : "s", ok, failed);
    if (!r->env) {
        npr_doc_text(d, "No env.json in the run directory: what the run ran on "
                        "is not known.");
        return;
    }
    static const char *const cols[] = {"env.json", "value"};
    npr_doc_table(d, "env", cols, 2);
    for (size_t k = 0; k < sizeof keys / sizeof *keys; k++) {
        char v[2048];
        npr_json_flat_value(r->env, keys[k], v, sizeof v);
        if (!v[0])
            continue;
        const char *row[] = {keys[k], v};
        npr_doc_row(d, NULL, row, 2);
    }
    npr_doc_table_end(d);
}

static int exact_line_variant(const char *lines)
{
    return strcmp(lines, "silhouette.perframe") == 0 ||
           strcmp(lines, "silhouette.cached") == 0 ||
           strcmp(lines, "silhouette.tree") == 0;
}

static void section_problems(report *rp)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    npr_doc_h(d, 2, "problems", "Problems");

    size_t failed = 0;
    for (size_t i = 0; i < r->t.nrows; i++)
        failed += !is_ok(r, i);
    if (failed) {
        npr_doc_text(d,
                     "%zu cell%s did not run to the end (status error, "
                     "crashed or timeout):",
                     failed, failed == 1 ? "" : "s");
        static const char *const cols[] = {"cell",  "model",  "shade",
                                           "lines", "status", "error"};
        npr_doc_table(d, "failed", cols, 6);
        for (size_t i = 0; i < r->t.nrows; i++) {
            if (is_ok(r, i))
                continue;
            const char *v[] = {
                fld(r, i, NPR_RUNS_COL_cell),   fld(r, i, NPR_RUNS_COL_model),
                fld(r, i, NPR_RUNS_COL_shade),  fld(r, i, NPR_RUNS_COL_lines),
                fld(r, i, NPR_RUNS_COL_status), fld(r, i, NPR_RUNS_COL_error)};
            npr_doc_row(d, NULL, v, 6);
        }
        npr_doc_table_end(d);
    } else {
        npr_doc_text(d, "Every cell ran: no errors, crashes or timeouts.");
    }

    /* NaN pixels: must be 0 */
    double nan_total = 0;
    size_t counted = 0, with_nan = 0;
    for (size_t i = 0; i < r->t.nrows; i++) {
        double v = num(r, i, NPR_RUNS_COL_nan_pixels);
        if (isnan(v))
            continue;
        counted++;
        nan_total += v;
        with_nan += v > 0;
    }
    if (counted)
        npr_doc_text(d,
                     "NaN or infinite pixels (nan_pixels, must be 0): %.0f, "
                     "in %zu of the %zu cells that counted them.",
                     nan_total, with_nan, counted);
    else
        npr_doc_text(d, "No cell counted NaN pixels (no captures, or a run "
                        "from before the nan_pixels column).");
    if (with_nan) {
        static const char *const cols[] = {"cell", "model", "shade", "lines",
                                           "nan_pixels"};
        npr_doc_table(d, "nan", cols, 5);
        for (size_t i = 0; i < r->t.nrows; i++)
            if (num(r, i, NPR_RUNS_COL_nan_pixels) > 0) {
                const char *v[] = {fld(r, i, NPR_RUNS_COL_cell),
                                   fld(r, i, NPR_RUNS_COL_model),
                                   fld(r, i, NPR_RUNS_COL_shade),
                                   fld(r, i, NPR_RUNS_COL_lines),
                                   fld(r, i, NPR_RUNS_COL_nan_pixels)};
                npr_doc_row(d, NULL, v, 5);
            }
        npr_doc_table_end(d);
    }

    /* exact line variants against the double-precision edge set */
    size_t exact = 0, differ = 0;
    for (size_t i = 0; i < r->t.nrows; i++) {
        if (!is_ok(r, i) || !exact_line_variant(fld(r, i, NPR_RUNS_COL_lines)))
            continue;
        double p = num(r, i, NPR_RUNS_COL_sil_precision);
        double rc = num(r, i, NPR_RUNS_COL_sil_recall);
        if (isnan(p) || isnan(rc))
            continue;
        exact++;
        differ += p < 1 || rc < 1;
    }
    if (exact) {
        npr_doc_text(
            d,
            "Exact line variants (perframe, cached, tree) whose "
            "silhouette edges differ from the double-precision "
            "reference (silhouette.exact) in some captured frame: %zu "
            "of %zu cells. With precision=float these are float/double "
            "disagreements.",
            differ, exact);
        if (differ) {
            static const char *const cols[] = {"cell",          "model",
                                               "lines",         "precision",
                                               "sil_precision", "sil_recall"};
            npr_doc_table(d, "disagree", cols, 6);
            for (size_t i = 0; i < r->t.nrows; i++) {
                if (!is_ok(r, i) ||
                    !exact_line_variant(fld(r, i, NPR_RUNS_COL_lines)))
                    continue;
                double p = num(r, i, NPR_RUNS_COL_sil_precision);
                double rc = num(r, i, NPR_RUNS_COL_sil_recall);
                if (!(p < 1 || rc < 1))
                    continue;
                char prec[32];
                npr_spec_value(fld(r, i, NPR_RUNS_COL_spec), "precision", prec,
                               sizeof prec);
                const char *v[] = {fld(r, i, NPR_RUNS_COL_cell),
                                   fld(r, i, NPR_RUNS_COL_model),
                                   fld(r, i, NPR_RUNS_COL_lines),
                                   prec,
                                   fld(r, i, NPR_RUNS_COL_sil_precision),
                                   fld(r, i, NPR_RUNS_COL_sil_recall)};
                npr_doc_row(d, NULL, v, 6);
            }
            npr_doc_table_end(d);
        }
    }

    size_t warned = 0;
    for (size_t i = 0; i < r->t.nrows; i++)
        warned += fld(r, i, NPR_RUNS_COL_warning)[0] != '\0';
    if (warned) {
        npr_doc_text(d,
                     "%zu cell%s a warning to read the numbers with:", warned,
                     warned == 1 ? " carries" : "s carry");
        static const char *const cols[] = {"cell", "model", "shade", "lines",
                                           "warning"};
        npr_doc_table(d, "warnings", cols, 5);
        for (size_t i = 0; i < r->t.nrows; i++)
            if (fld(r, i, NPR_RUNS_COL_warning)[0]) {
                const char *v[] = {fld(r, i, NPR_RUNS_COL_cell),
                                   fld(r, i, NPR_RUNS_COL_model),
                                   fld(r, i, NPR_RUNS_COL_shade),
                                   fld(r, i, NPR_RUNS_COL_lines),
                                   fld(r, i, NPR_RUNS_COL_warning)};
                npr_doc_row(d, NULL, v, 5);
            }
        npr_doc_table_end(d);
    }
}

/* The 2004 write-up's table (Radeon 9700, Stanford bunny): what each
 * technique's row matches in a run, and its fps then. */
typedef struct seed_row {
    const char *technique;
    double fps_2004;
    const char *family; /* variant name prefix, of lines= for lines */
    const char *variant_2004;
    const char *param; /* spec key=value the cell must have, or NULL */
} seed_row;

static const seed_row seed_rows[] = {
    {"silhouettes only (faces=off)", 112, "silhouette.", "silhouette.cached",
     "faces=off"},
    {"cool-to-warm (Gooch)", 88, "gooch.", "gooch.vertex", NULL},
    {"cartoon, 4 levels", 80, "cel.", "cel.texture", "levels=4"},
    {"pencil, 5 textures", 24, "pencil.", "pencil.bins", "textures=5"},
};
#define SEED_BASE_2004 88.0 /* the table's cool-to-warm: the ratios' base */

static int spec_has(const char *spec, const char *kv)
{
    char key[64];
    snprintf(key, sizeof key, "%.*s", (int)strcspn(kv, "="), kv);
    char v[128];
    npr_spec_value(spec, key, v, sizeof v);
    return strcmp(v, kv + strlen(key) + 1) == 0;
}

static int seed_lines_row(const seed_row *s)
{
    return strcmp(s->family, "silhouette.") == 0;
}

/* The variant of cell i that technique s is about: lines= for the lines
 * row, shade= for the others. */
static const char *seed_variant(const run *r, size_t i, const seed_row *s)
{
    return fld(r, i,
               seed_lines_row(s) ? NPR_RUNS_COL_lines : NPR_RUNS_COL_shade);
}

static int seed_is_2004(const run *r, size_t i, const seed_row *s)
{
    return strcmp(seed_variant(r, i, s), s->variant_2004) == 0;
}

/* Whether cell i is one of technique s's cells: on the bunny, of its
 * family, lines only for the lines row and shading only for the others. */
static int seed_match(const run *r, size_t i, const seed_row *s)
{
    if (!is_ok(r, i) || strcmp(fld(r, i, NPR_RUNS_COL_model), "bunny") != 0)
        return 0;
    if (strncmp(seed_variant(r, i, s), s->family, strlen(s->family)) != 0)
        return 0;
    if (seed_lines_row(s) ? strcmp(fld(r, i, NPR_RUNS_COL_shade), "none") != 0
                          : has_lines(r, i))
        return 0;
    return !s->param || spec_has(fld(r, i, NPR_RUNS_COL_spec), s->param);
}

/* Where cell i goes in technique s's rows: the 2004 variant first. */
static long seed_order(const run *r, const seed_row *s, size_t i)
{
    return cell_no(r, i) + (seed_is_2004(r, i, s) ? 0 : 1L << 40);
}

static void section_seed(report *rp)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    /* the base: the first bunny gooch.vertex cell, the 2004 cool-to-warm
     * (seed_rows[1]) */
    long base = -1;
    int any = 0;
    for (size_t i = 0; i < r->t.nrows; i++) {
        for (size_t s = 0; s < sizeof seed_rows / sizeof *seed_rows; s++)
            any |= seed_match(r, i, &seed_rows[s]);
        if (base < 0 && seed_match(r, i, &seed_rows[1]) &&
            strcmp(fld(r, i, NPR_RUNS_COL_shade), "gooch.vertex") == 0)
            base = (long)i;
    }
    if (!any || base < 0)
        return;
    long base_cell = cell_no(r, (size_t)base);
    npr_doc_h(d, 2, "seed", "The 2004 table, re-run");
    npr_doc_text(
        d,
        "The 2004 program's frame rates on the Stanford bunny "
        "(Radeon 9700) beside this run's, as ratios to cool-to-warm "
        "shading (the 2004 method, gooch.vertex: cell %s, %s fps here, "
        "%.0f fps then), since absolute fps on different hardware do "
        "not compare. Rows marked 2004 are the 2004 program's own "
        "variants; the others are later methods of the same technique. "
        "This run's ratio is shown with its 95%% interval in brackets.",
        fld(r, (size_t)base, NPR_RUNS_COL_cell),
        fld(r, (size_t)base, NPR_RUNS_COL_fps), SEED_BASE_2004);
    explain_ratios(rp);
    static const char *const cols[] = {
        "technique", "2004 fps", "2004 ratio", "cell", "variant",
        "method",    "fps",      "ratio",      "note"};
    npr_doc_table(d, "seed", cols, 9);
    for (size_t s = 0; s < sizeof seed_rows / sizeof *seed_rows; s++) {
        const seed_row *sr = &seed_rows[s];
        size_t *idx = malloc(r->t.nrows * sizeof *idx), n = 0;
        if (!idx)
            return;
        /* the 2004 variant's cells first, then the later ones, each in
         * cell order (an interleaved run writes rows as cells finish) */
        for (size_t i = 0; i < r->t.nrows; i++)
            if (seed_match(r, i, sr))
                idx[n++] = i;
        for (size_t a = 1; a < n; a++)
            for (size_t b = a; b > 0 && seed_order(r, sr, idx[b - 1]) >
                                            seed_order(r, sr, idx[b]);
                 b--) {
                size_t t = idx[b];
                idx[b] = idx[b - 1];
                idx[b - 1] = t;
            }
        char(*lab)[LABEL_LEN] = calloc(n ? n : 1, sizeof *lab);
        if (lab)
            label_cells(r, idx, n, 0, lab);
        char f04[32], q04[32];
        snprintf(f04, sizeof f04, "%.0f", sr->fps_2004);
        snprintf(q04, sizeof q04, "%.2f", sr->fps_2004 / SEED_BASE_2004);
        if (n == 0) {
            const char *v[] = {sr->technique, f04, q04, "",
                               "not in this run", "", "", "", ""};
            npr_doc_row(d, NULL, v, 9);
        }
        for (size_t j = 0; j < n && lab; j++) {
            size_t i = idx[j];
            npr_ratio q;
            if (!rp->rr)
                ratio_missing(rp, cell_no(r, i), &q);
            else if (npr_ratio_between(rp->rr, cell_no(r, i), base_cell,
                                       &q) != 0)
                snprintf(q.note, sizeof q.note, "out of memory");
            char ratio[96], note[NPR_RATIO_NOTE_LEN + 16];
            ratio_text(&q, ratio, sizeof ratio, note, sizeof note);
            const char *row[] = {j ? "" : sr->technique,
                                 j ? "" : f04,
                                 j ? "" : q04,
                                 fld(r, i, NPR_RUNS_COL_cell),
                                 lab[j],
                                 seed_is_2004(r, i, sr) ? "2004" : "later",
                                 fld(r, i, NPR_RUNS_COL_fps),
                                 ratio,
                                 note};
            npr_doc_row(d, NULL, row, 9);
        }
        free(lab);
        free(idx);
    }
    npr_doc_table_end(d);
}

/* The error a cell is judged by in its family: rmse_ref for shading, and
 * for lines 1 - F1 of sil_precision and sil_recall. NaN when none. */
static double cell_error(const run *r, size_t i)
{
    if (!has_lines(r, i))
        return num(r, i, NPR_RUNS_COL_rmse_ref);
    double p = num(r, i, NPR_RUNS_COL_sil_precision);
    double rc = num(r, i, NPR_RUNS_COL_sil_recall);
    if (isnan(p) || isnan(rc))
        return NAN;
    return p + rc > 0 ? 1.0 - 2.0 * p * rc / (p + rc) : 1.0;
}

static int has_error(const run *r, size_t i)
{
    return !isnan(cell_error(r, i)) && !isnan(num(r, i, NPR_RUNS_COL_fps));
}

/* Whether cell i is on the front of the cells idx: no cell of its model
 * (and size and backend) is at least as fast and as accurate and better
 * in one. */
static int on_front(const run *r, const size_t *idx, size_t n, size_t i)
{
    double f = num(r, i, NPR_RUNS_COL_fps), e = cell_error(r, i);
    for (size_t j = 0; j < n; j++) {
        size_t k = idx[j];
        if (k == i ||
            strcmp(fld(r, k, NPR_RUNS_COL_model),
                   fld(r, i, NPR_RUNS_COL_model)) != 0 ||
            strcmp(fld(r, k, NPR_RUNS_COL_width),
                   fld(r, i, NPR_RUNS_COL_width)) != 0 ||
            strcmp(fld(r, k, NPR_RUNS_COL_height),
                   fld(r, i, NPR_RUNS_COL_height)) != 0 ||
            strcmp(fld(r, k, NPR_RUNS_COL_backend),
                   fld(r, i, NPR_RUNS_COL_backend)) != 0)
            continue;
        double fk = num(r, k, NPR_RUNS_COL_fps), ek = cell_error(r, k);
        if (fk >= f && ek <= e && (fk > f || ek < e))
            return 0;
    }
    return 1;
}

static int by_fps_desc_ctx_cmp(const run *r, size_t a, size_t b)
{
    int m =
        strcmp(fld(r, a, NPR_RUNS_COL_model), fld(r, b, NPR_RUNS_COL_model));
    if (m)
        return m;
    double fa = num(r, a, NPR_RUNS_COL_fps), fb = num(r, b, NPR_RUNS_COL_fps);
    return (fa < fb) - (fa > fb);
}

/* Sorts idx by model, then fps falling (insertion sort: families hold
 * tens to hundreds of cells). */
static void sort_by_model_fps(const run *r, size_t *idx, size_t n)
{
    for (size_t a = 1; a < n; a++)
        for (size_t b = a;
             b > 0 && by_fps_desc_ctx_cmp(r, idx[b - 1], idx[b]) > 0; b--) {
            size_t t = idx[b];
            idx[b] = idx[b - 1];
            idx[b - 1] = t;
        }
}

/* Distinct values of column c among idx, in order of first appearance. */
static size_t distinct(const run *r, const size_t *idx, size_t n,
                       npr_runs_column c, const char **out, size_t max)
{
    size_t k = 0;
    for (size_t j = 0; j < n; j++) {
        const char *v = fld(r, idx[j], c);
        size_t q = 0;
        while (q < k && strcmp(out[q], v) != 0)
            q++;
        if (q == k && k < max)
            out[k++] = v;
    }
    return k;
}

/* A point's label on a family's plot: the cell's label without the
 * family's name before its variants ("pixel levels=8" in the cel plot),
 * cut short. */
static void plot_label(const char *lab, const char *fam, char *out, size_t n)
{
    enum { MAX = 28 };
    size_t k = strlen(fam), o = 0;
    for (const char *p = lab; *p && o + 1 < n;) {
        int start = p == lab || p[-1] == ' ' || p[-1] == '+';
        if (start && strncmp(p, fam, k) == 0 && p[k] == '.') {
            p += k + 1;
            continue;
        }
        out[o++] = *p++;
    }
    out[o] = '\0';
    if (o > MAX && n > MAX)
        snprintf(out + MAX - 2, n - (MAX - 2), "..");
}

/* Sorts cells idx[0..n-1] by error (insertion: fronts are short). */
static void sort_by_error(const run *r, size_t *idx, size_t n)
{
    for (size_t a = 1; a < n; a++)
        for (size_t b = a; b > 0 && cell_error(r, idx[b - 1]) >
                                        cell_error(r, idx[b]);
             b--) {
            size_t t = idx[b];
            idx[b] = idx[b - 1];
            idx[b - 1] = t;
        }
}

/* Where a point's label may go on a plot, in fractions of the plot area
 * (0..1 across and up), and the sizes that estimate: the terminals draw
 * 800x500 with the key outside, a plot area of about 620x410 pixels, and
 * a label at font size 8 takes about 5 pixels a character and 12 in
 * height; offsets are in characters of the default font (7x14). */
typedef struct label_box {
    double u0, u1, v0, v1;
} label_box;

#define LABEL_CHAR_U (5.0 / 620)
#define LABEL_H_V (12.0 / 410)
#define OFFSET_U (7.0 / 620)
#define OFFSET_V (14.0 / 410)

/* Places a label of len characters beside the point at (u, v): the
 * first of right-above, right-below, left-above, left-below that stays in
 * the plot area and overlaps no label placed before (placed[0..*n-1]).
 * Returns the position's index (0-3, onto placed), or -1 when none is
 * free: the label is then left out rather than drawn over another. */
static int place_label(double u, double v, size_t len, label_box *placed,
                       size_t *n)
{
    static const double dx[] = {0.7, 0.7, -0.7, -0.7};
    static const double dy[] = {0.5, -0.6, 0.5, -0.6};
    double w = (double)len * LABEL_CHAR_U;
    for (int k = 0; k < 4; k++) {
        label_box b;
        double at = u + dx[k] * OFFSET_U, vc = v + dy[k] * OFFSET_V;
        b.u0 = dx[k] > 0 ? at : at - w;
        b.u1 = dx[k] > 0 ? at + w : at;
        b.v0 = vc - LABEL_H_V / 2;
        b.v1 = vc + LABEL_H_V / 2;
        int ok = b.u0 >= 0 && b.u1 <= 1 && b.v0 >= 0 && b.v1 <= 1;
        for (size_t j = 0; ok && j < *n; j++)
            ok = b.u1 <= placed[j].u0 || b.u0 >= placed[j].u1 ||
                 b.v1 <= placed[j].v0 || b.v0 >= placed[j].v1;
        if (ok) {
            placed[(*n)++] = b;
            return k;
        }
    }
    return -1;
}

/* One family's plot: each cell's ratio to its base (log y, the 95%
 * interval as an error bar) against its error, one colour a model, the
 * front dashed, points labelled where a label fits. lab: the cells'
 * labels; front: which are on it. */
static void tradeoff_plot(report *rp, const char *fam, const size_t *idx,
                          size_t n, char (*lab)[LABEL_LEN],
                          const char *front)
{
    run *r = &rp->r;
    size_t plotted = 0;
    double elo = INFINITY, ehi = -INFINITY, ylo = INFINITY, yhi = 0;
    for (size_t j = 0; j < n; j++) {
        npr_ratio q = row_ratio(rp, idx[j]);
        if (!q.has_ratio || !(q.ratio > 0))
            continue;
        plotted++;
        double e = cell_error(r, idx[j]);
        elo = e < elo ? e : elo;
        ehi = e > ehi ? e : ehi;
        double lo = q.has_ci ? q.lo : q.ratio, hi = q.has_ci ? q.hi : q.ratio;
        ylo = lo < ylo ? lo : ylo;
        yhi = hi > yhi ? hi : yhi;
    }
    if (!plotted) {
        npr_doc_text(&rp->d, "No cell of the %s family has a ratio to a base "
                             "cell (see the table), so there is no plot.",
                     fam);
        return;
    }
    int lines = has_lines(r, idx[0]);
    char title[128], name[96], err[4400];
    snprintf(title, sizeof title, "%s family", fam);
    snprintf(name, sizeof name, "tradeoff-%s", fam);
    FILE *f = npr_gp_begin(rp->plots, name, title,
                           lines ? "error: 1 - F1 of silhouette edges"
                                 : "error: rmse_ref",
                           "speed: ratio to the base cell (log scale)", err,
                           sizeof err);
    if (!f) {
        fprintf(rp->log, "nprbench report: %s\n", err);
        return;
    }
    const char *models[64];
    size_t nm = distinct(r, idx, n, NPR_RUNS_COL_model, models, 64);
    /* the x range set here, not by gnuplot's rounding to tics, so labels
     * can be placed; room at the sides keeps points and their labels off
     * the border */
    int logx = elo > 0 && ehi / elo > 50; /* no error of 0, for the log */
    double x0 = logx ? log(elo) : elo, x1 = logx ? log(ehi) : ehi;
    double w = x1 - x0;
    if (!(w > 0)) {
        /* one error for all (lines that all match the reference: 0) */
        double pad = x0 != 0 ? 0.1 * fabs(x0) : 0.01;
        x0 -= x0 != 0 ? pad : 0.2 * pad; /* no error is below 0 */
        x1 += pad;
    } else {
        x0 -= 0.06 * w;
        x1 += 0.12 * w;
    }
    if (logx)
        fputs("set logscale x\n", f);
    fprintf(f, "set xrange [%.9g:%.9g]\nset xtics font ',9'\n",
            logx ? exp(x0) : x0, logx ? exp(x1) : x1);
    /* errors that differ only in their 4th digit (the same method at two
     * settings) need more digits than gnuplot's tic labels show */
    double big = fabs(x0) > fabs(x1) ? fabs(x0) : fabs(x1);
    if (!logx && big > 0 && x1 > x0) {
        int digits = (int)ceil(log10(big / (x1 - x0))) + 2;
        if (digits > 4)
            fprintf(f, "set format x '%%.%dg'\n", digits < 9 ? digits : 9);
    }
    double alo, ahi;
    npr_gp_ratio_axis(f, ylo, yhi, &alo, &ahi);
    /* labels: the front's first, then the rest, each where it covers no
     * other label and no point (the points go in first, as boxes of 8
     * pixels) */
    label_box *placed = malloc(2 * plotted * sizeof *placed);
    size_t nplaced = 0, unlabelled = 0;
    for (size_t j = 0; placed && j < n; j++) {
        npr_ratio q = row_ratio(rp, idx[j]);
        if (!q.has_ratio || !(q.ratio > 0))
            continue;
        double e = cell_error(r, idx[j]);
        double u = ((logx ? log(e) : e) - x0) / (x1 - x0);
        double v = (log(q.ratio) - log(alo)) / (log(ahi) - log(alo));
        placed[nplaced++] = (label_box){u - 4.0 / 620, u + 4.0 / 620,
                                        v - 4.0 / 410, v + 4.0 / 410};
    }
    for (int pass = 0; pass < 2; pass++)
        for (size_t j = 0; j < n; j++) {
            npr_ratio q = row_ratio(rp, idx[j]);
            if (!q.has_ratio || !(q.ratio > 0) || (front[j] != 0) != !pass)
                continue;
            double e = cell_error(r, idx[j]);
            double u = ((logx ? log(e) : e) - x0) / (x1 - x0);
            double v = (log(q.ratio) - log(alo)) / (log(ahi) - log(alo));
            char pl[LABEL_LEN];
            plot_label(lab[j], fam, pl, sizeof pl);
            int k = placed ? place_label(u, v, strlen(pl), placed, &nplaced)
                           : -1;
            if (k < 0) {
                unlabelled++;
                continue;
            }
            size_t m = 0;
            while (m + 1 < nm &&
                   strcmp(fld(r, idx[j], NPR_RUNS_COL_model), models[m]) != 0)
                m++;
            fputs("set label ", f);
            npr_gp_quote(f, pl);
            fprintf(f,
                    " at first %.9g, first %.9g %s offset %.1f,%.1f font "
                    "',8' tc lt %zu noenhanced front\n",
                    e, q.ratio, k < 2 ? "left" : "right", k < 2 ? 0.7 : -0.7,
                    k % 2 ? -0.6 : 0.5, m + 1);
        }
    free(placed);
    for (size_t m = 0; m < nm; m++) {
        fprintf(f, "$cells%zu << EOD\n", m);
        for (size_t j = 0; j < n; j++) {
            npr_ratio q = row_ratio(rp, idx[j]);
            if (strcmp(fld(r, idx[j], NPR_RUNS_COL_model), models[m]) != 0 ||
                !q.has_ratio || !(q.ratio > 0))
                continue;
            fprintf(f, "%.9g %.9g %.9g %.9g\n", cell_error(r, idx[j]),
                    q.ratio, q.has_ci ? q.lo : q.ratio,
                    q.has_ci ? q.hi : q.ratio);
        }
        fprintf(f, "EOD\n$front%zu << EOD\n", m);
        /* the front from accurate to fast: sorted by error */
        size_t *fr = malloc(n * sizeof *fr), nfr = 0;
        for (size_t j = 0; fr && j < n; j++)
            if (front[j] && row_ratio(rp, idx[j]).has_ratio &&
                strcmp(fld(r, idx[j], NPR_RUNS_COL_model), models[m]) == 0)
                fr[nfr++] = idx[j];
        if (fr)
            sort_by_error(r, fr, nfr);
        for (size_t j = 0; j < nfr; j++)
            fprintf(f, "%.9g %.9g\n", cell_error(r, fr[j]),
                    row_ratio(rp, fr[j]).ratio);
        free(fr);
        fputs("EOD\n", f);
    }
    fputs("plot ", f);
    for (size_t m = 0; m < nm; m++) {
        fprintf(f,
                "%s$cells%zu using 1:2:3:4 with yerrorbars pt 7 ps 1.0 "
                "lc %zu title ",
                m ? ", " : "", m, m + 1);
        npr_gp_quote(f, models[m]);
        fprintf(f, ", $front%zu using 1:2 with steps dt 2 lc %zu title ", m,
                m + 1);
        npr_gp_quote(f, m ? "" : "front");
    }
    fputs("\n", f);
    char caption[300];
    snprintf(caption, sizeof caption,
             "speed as the ratio to the base cell against error; bars: 95%% "
             "intervals; front dashed; points labelled by variant and "
             "setting%s",
             unlabelled ? " where the label fits (the table has every cell)"
                        : "");
    if (npr_gp_end(f, name) == 0)
        show_plot(rp, name, caption);
}

static void section_tradeoff(report *rp)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    size_t *all;
    size_t nall = select_cells(r, has_error, &all);
    if (!nall) {
        free(all);
        return;
    }
    npr_doc_h(d, 2, "tradeoff", "Speed against accuracy");
    npr_doc_text(d,
                 "Per family: speed, as each cell's ratio to its base cell "
                 "(the spec's ratio_base=, by default the family's 2004 variant: "
                 "gooch.vertex, cel.texture, pencil.bins, silhouette.cached, "
                 "in a cell of the same model, size, backend and samples), "
                 "against the error the family is judged by (rmse_ref "
                 "against the family's reference for shading; 1 - F1 of "
                 "sil_precision and sil_recall against silhouette.exact for "
                 "lines). Speed is on a log scale, so a cell twice as fast "
                 "as its base stands as far above 1 as one twice as slow "
                 "stands below; the bars are the ratios' 95%% intervals. A "
                 "cell is on the front when no cell of the same model, size "
                 "and backend is at least as fast (fps) and as accurate "
                 "(for shading, runs.csv's pareto column).");
    explain_ratios(rp);
    const char *fams[32];
    char fambuf[32][64];
    size_t nf = 0;
    for (size_t j = 0; j < nall; j++) {
        char f[64];
        family_of(r, all[j], f, sizeof f);
        size_t q = 0;
        while (q < nf && strcmp(fams[q], f) != 0)
            q++;
        if (q == nf && nf < 32) {
            snprintf(fambuf[nf], sizeof fambuf[nf], "%s", f);
            fams[nf] = fambuf[nf];
            nf++;
        }
    }
    for (size_t q = 0; q < nf; q++) {
        size_t *idx = malloc(nall * sizeof *idx), n = 0;
        if (!idx)
            break;
        for (size_t j = 0; j < nall; j++) {
            char f[64];
            family_of(r, all[j], f, sizeof f);
            if (strcmp(f, fams[q]) == 0)
                idx[n++] = all[j];
        }
        sort_by_model_fps(r, idx, n);
        char(*lab)[LABEL_LEN] = calloc(n, sizeof *lab);
        if (!lab) {
            free(idx);
            break;
        }
        label_cells(r, idx, n, 0, lab);
        char *front = malloc(n);
        if (!front) {
            free(lab);
            free(idx);
            break;
        }
        for (size_t j = 0; j < n; j++)
            front[j] = (char)on_front(r, idx, n, idx[j]);
        char title[128];
        snprintf(title, sizeof title, "%s family", fams[q]);
        npr_doc_h(d, 3, fams[q], title);
        tradeoff_plot(rp, fams[q], idx, n, lab, front);
        static const char *const cols[] = {
            "cell",          "model", "cell's variant", "fps",
            "ratio to base", "base",  "note",           "error",
            "front"};
        npr_doc_table(d, "tradeoff", cols, 9);
        for (size_t j = 0; j < n; j++) {
            char e[32], ratio[96], note[NPR_RATIO_NOTE_LEN + 16], base[64];
            npr_ratio rq = row_ratio(rp, idx[j]);
            fmt_g(e, sizeof e, cell_error(r, idx[j]), "%.6g");
            ratio_text(&rq, ratio, sizeof ratio, note, sizeof note);
            if (rq.base_cell)
                snprintf(base, sizeof base, "%ld %s", rq.base_cell,
                         rq.base_variant);
            else
                base[0] = '\0';
            const char *v[] = {fld(r, idx[j], NPR_RUNS_COL_cell),
                               fld(r, idx[j], NPR_RUNS_COL_model),
                               lab[j],
                               fld(r, idx[j], NPR_RUNS_COL_fps),
                               ratio,
                               base,
                               note,
                               e,
                               front[j] ? "yes" : ""};
            npr_doc_row(d, NULL, v, 9);
        }
        npr_doc_table_end(d);
        free(front);
        free(lab);
        free(idx);
    }
    free(all);
}

static double shower_door_of(const run *r, size_t i)
{
    return num(r, i, NPR_RUNS_COL_shower_door);
}

static double flicker_of(const run *r, size_t i)
{
    return num(r, i, NPR_RUNS_COL_flicker);
}

static int has_stability(const run *r, size_t i)
{
    return !isnan(shower_door_of(r, i)) && !isnan(flicker_of(r, i));
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* Where capture k of cell i was saved: in the run directory, or for a
 * merged run in the shard's directory that ran it. shards.csv names that
 * directory relative to the merged one; merges before that named it as
 * given on their command line, which is tried last. */
static void capture_path(const run *r, size_t i, int k, char *out, size_t n)
{
    long cell = cell_no(r, i);
    snprintf(out, n, "%s/frames/cell-%03ld/capture-%04d.png", r->dir, cell, k);
    int dir = npr_table_col(&r->shards, "dir");
    for (size_t s = 0; dir >= 0 && !file_exists(out) && s < r->shards.nrows;
         s++) {
        const char *d = r->shards.rows[s][dir];
        if (d[0] != '/')
            snprintf(out, n, "%s/%s/frames/cell-%03ld/capture-%04d.png",
                     r->dir, d, cell, k);
        if (d[0] == '/' || !file_exists(out))
            snprintf(out, n, "%s/frames/cell-%03ld/capture-%04d.png", d, cell,
                     k);
    }
    if (!file_exists(out)) /* the name to report as missing */
        snprintf(out, n, "%s/frames/cell-%03ld/capture-%04d.png", r->dir, cell,
                 k);
}

enum { STRIP_FRAMES = 6 };

static void section_stability(report *rp)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    size_t *idx;
    size_t n = select_cells(r, has_stability, &idx);
    if (!n) {
        free(idx);
        return;
    }
    char(*lab)[LABEL_LEN] = calloc(n, sizeof *lab);
    if (!lab) {
        free(idx);
        return;
    }
    label_cells(r, idx, n, 0, lab);
    npr_doc_h(d, 2, "stability", "Image stability");
    npr_doc_text(
        d, "flicker against shower_door (results/README.md defines "
           "them): a "
           "pattern fixed to the screen has shower_door near 1, one fixed "
           "to the surface near 0, one redrawn at random about 0.5. "
           "Marker size grows with tex_bytes, the texture memory of the "
           "cell's variants (stroke textures, tone ramps, G-buffers).");
    double maxb = 0;
    for (size_t j = 0; j < n; j++) {
        double b = num(r, idx[j], NPR_RUNS_COL_tex_bytes);
        maxb = b > maxb ? b : maxb;
    }
    char err[4400];
    FILE *f = npr_gp_begin(rp->plots, "stability", "image stability",
                           "shower_door", "flicker", err, sizeof err);
    if (f) {
        const char *models[64];
        size_t nm = distinct(r, idx, n, NPR_RUNS_COL_model, models, 64);
        double xlo, xhi, ylo, yhi;
        span(r, idx, n, shower_door_of, &xlo, &xhi);
        span(r, idx, n, flicker_of, &ylo, &yhi);
        gp_range(f, 'x', xlo, xhi);
        gp_range(f, 'y', ylo, yhi);
        for (size_t m = 0; m < nm; m++) {
            fprintf(f, "$m%zu << EOD\n", m);
            for (size_t j = 0; j < n; j++) {
                size_t i = idx[j];
                if (strcmp(fld(r, i, NPR_RUNS_COL_model), models[m]) != 0)
                    continue;
                double b = num(r, i, NPR_RUNS_COL_tex_bytes);
                double ps =
                    maxb > 0 && !isnan(b) ? 0.6 + 2.4 * sqrt(b / maxb) : 1.0;
                fprintf(f, "%.9g %.9g %.3f \"%s\"\n",
                        num(r, i, NPR_RUNS_COL_shower_door),
                        num(r, i, NPR_RUNS_COL_flicker), ps,
                        fld(r, i, NPR_RUNS_COL_cell));
            }
            fputs("EOD\n", f);
        }
        fputs("plot ", f);
        for (size_t m = 0; m < nm; m++) {
            fprintf(f,
                    "%s$m%zu using 1:2:3 with points pt 6 ps variable "
                    "lc %zu title ",
                    m ? ", " : "", m, m + 1);
            npr_gp_quote(f, models[m]);
            if (n <= 40)
                fprintf(f,
                        ", $m%zu using 1:2:4 with labels offset 0.8,0.8 "
                        "font ',8' notitle",
                        m);
        }
        fputs("\n", f);
        if (npr_gp_end(f, "stability") == 0)
            show_plot(rp, "stability",
                      "flicker against shower_door; marker "
                      "area grows with tex_bytes; labels are cell numbers");
    } else {
        fprintf(rp->log, "nprbench report: %s\n", err);
    }
    static const char *const cols[] = {
        "cell",        "model",        "cell's variant",
        "flicker",     "flicker_tone", "static_diff",
        "shower_door", "line_pop",     "tex_bytes"};
    npr_doc_table(d, "stability", cols, 9);
    for (size_t j = 0; j < n; j++) {
        size_t i = idx[j];
        const char *v[] = {fld(r, i, NPR_RUNS_COL_cell),
                           fld(r, i, NPR_RUNS_COL_model),
                           lab[j],
                           fld(r, i, NPR_RUNS_COL_flicker),
                           fld(r, i, NPR_RUNS_COL_flicker_tone),
                           fld(r, i, NPR_RUNS_COL_static_diff),
                           fld(r, i, NPR_RUNS_COL_shower_door),
                           fld(r, i, NPR_RUNS_COL_line_pop),
                           fld(r, i, NPR_RUNS_COL_tex_bytes)};
        npr_doc_row(d, NULL, v, 9);
    }
    npr_doc_table_end(d);

    /* strips of consecutive frames, for the cells that kept several */
    int strips = 0;
    for (size_t j = 0; j < n; j++) {
        size_t i = idx[j];
        char paths[STRIP_FRAMES][4400];
        const char *pp[STRIP_FRAMES], *ll[STRIP_FRAMES];
        char labels[STRIP_FRAMES][32];
        int k = 0;
        while (k < STRIP_FRAMES) {
            capture_path(r, i, k, paths[k], sizeof paths[k]);
            if (!file_exists(paths[k]))
                break;
            pp[k] = paths[k];
            snprintf(labels[k], sizeof labels[k], "capture %d", k);
            ll[k] = labels[k];
            k++;
        }
        if (k < 2)
            continue;
        if (!strips++)
            npr_doc_text(
                d, "Consecutive captured frames of the cells that kept "
                   "them (save=frames), so the numbers above can be seen:");
        char out[4400], src[128], alt[LABEL_LEN + 64];
        snprintf(src, sizeof src, "sheets/strip-cell-%s.png",
                 fld(r, i, NPR_RUNS_COL_cell));
        snprintf(out, sizeof out, "%s/%s", rp->out, src);
        int sheet = npr_image_sheet(out, pp, ll, k, k, 160, err, sizeof err);
        if (sheet > 0) /* written, without labels: no font */
            fprintf(rp->log, "nprbench report: %s\n", err);
        if (sheet < 0) {
            fprintf(rp->log, "nprbench report: %s\n", err);
            npr_doc_text(d, "Strip of cell %s could not be made: %s",
                         fld(r, i, NPR_RUNS_COL_cell), err);
            continue;
        }
        snprintf(alt, sizeof alt, "cell %s, %s: %s",
                 fld(r, i, NPR_RUNS_COL_cell), fld(r, i, NPR_RUNS_COL_model),
                 lab[j]);
        npr_doc_img(d, src, alt);
    }
    free(lab);
    free(idx);
}

/* One cost-against-size group: cells alike but for the model (x: faces)
 * or the size (x: pixels). */
typedef struct scale_group {
    const size_t *idx; /* rows, into the array scale_groups returns */
    size_t n;
} scale_group;

static double scale_x(const run *r, size_t i, int pixels)
{
    return pixels
               ? num(r, i, NPR_RUNS_COL_width) * num(r, i, NPR_RUNS_COL_height)
               : num(r, i, NPR_RUNS_COL_faces);
}

typedef struct keyed_row {
    char *key; /* the row's spec without the key the group varies */
    size_t i;
} keyed_row;

static int by_key_then_row(const void *a, const void *b)
{
    const keyed_row *x = a, *y = b;
    int c = strcmp(x->key, y->key);
    return c ? c : (x->i > y->i) - (x->i < y->i);
}

static int by_first_row(const void *a, const void *b)
{
    size_t x = ((const scale_group *)a)->idx[0];
    size_t y = ((const scale_group *)b)->idx[0];
    return (x > y) - (x < y);
}

/* Groups ok cells with a frame time by their spec without `key` (sorted,
 * so a group's rows lie together), and keeps the groups with at least 3
 * distinct x, in the order of their first rows. Returns the count; *groups
 * and *rows are malloc'd for the caller to free (the groups point into
 * *rows). */
static size_t scale_groups(const run *r, const char *key, int pixels,
                           scale_group **groups, size_t **rows)
{
    size_t nr = r->t.nrows ? r->t.nrows : 1, m = 0, ng = 0;
    keyed_row *kr = malloc(nr * sizeof *kr);
    *rows = malloc(nr * sizeof **rows);
    *groups = malloc(nr * sizeof **groups);
    for (size_t i = 0; kr && *rows && *groups && i < r->t.nrows; i++) {
        if (!is_ok(r, i) || isnan(num(r, i, NPR_RUNS_COL_ft_median_ms)) ||
            !(scale_x(r, i, pixels) > 0))
            continue;
        const char *spec = fld(r, i, NPR_RUNS_COL_spec);
        size_t len = strlen(spec) + 1;
        if (!(kr[m].key = malloc(len)))
            break;
        npr_spec_without(spec, key, kr[m].key, len);
        kr[m++].i = i;
    }
    if (kr && *rows && *groups) {
        qsort(kr, m, sizeof *kr, by_key_then_row);
        for (size_t a = 0, b; a < m; a = b) {
            double xs[3];
            size_t nx = 0;
            for (b = a; b < m && strcmp(kr[b].key, kr[a].key) == 0; b++) {
                (*rows)[b] = kr[b].i;
                double x = scale_x(r, kr[b].i, pixels);
                size_t t = 0;
                while (t < nx && xs[t] != x)
                    t++;
                if (t == nx && nx < 3)
                    xs[nx++] = x;
            }
            if (nx >= 3)
                (*groups)[ng++] = (scale_group){*rows + a, b - a};
        }
        qsort(*groups, ng, sizeof **groups, by_first_row);
    }
    for (size_t k = 0; kr && k < m; k++)
        free(kr[k].key);
    free(kr);
    return ng;
}

static void fit_column(const run *r, const scale_group *g, int pixels,
                       npr_runs_column c, double *slope, double *coef,
                       double *r2, int *used)
{
    double *x = malloc(g->n * sizeof *x), *y = malloc(g->n * sizeof *y);
    *used = 0;
    *slope = *coef = *r2 = NAN;
    if (x && y) {
        for (size_t j = 0; j < g->n; j++) {
            x[j] = scale_x(r, g->idx[j], pixels);
            y[j] = num(r, g->idx[j], c);
            if (isnan(y[j]))
                y[j] = 0; /* skipped by the fit */
        }
        *used = npr_fit_power(x, y, (int)g->n, slope, coef, r2);
    }
    free(x);
    free(y);
}

/* *header: whether the section's heading is written yet. */
static void section_scaling_axis(report *rp, int pixels, int *header)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    scale_group *g;
    size_t *rows;
    size_t ng = scale_groups(r, pixels ? "size" : "model", pixels, &g, &rows);
    if (!ng) {
        free(g);
        free(rows);
        return;
    }
    const char *axis = pixels ? "pixels" : "triangles";
    char title[128], name[64], err[4400];
    if (!(*header)++)
        npr_doc_h(d, 2, "scaling", "Cost against size");
    snprintf(title, sizeof title, "Cost against %s", axis);
    npr_doc_h(d, 3, pixels ? "scaling-pixels" : "scaling-triangles", title);
    npr_doc_text(
        d,
        "Cells alike but for the %s, each group fitted with a power "
        "law ms = c * %s^b by least squares on the logs (b = 1: cost "
        "in proportion; b near 0: a fixed cost dominates). ft_median_ms "
        "is the whole frame; cpu_ms the variant's CPU stage alone, "
        "where it has one.",
        pixels ? "render size (size=)" : "model (faces)",
        pixels ? "pixels" : "faces");
    /* one label per group: its first cell's, against the other groups */
    size_t *first = malloc(ng * sizeof *first);
    char(*lab)[LABEL_LEN] = calloc(ng, sizeof *lab);
    if (!first || !lab) {
        free(first);
        free(lab);
        free(g);
        free(rows);
        return;
    }
    for (size_t q = 0; q < ng; q++)
        first[q] = g[q].idx[0];
    label_cells(r, first, ng, pixels, lab);
    snprintf(name, sizeof name, "scaling-%s", axis);
    FILE *f = npr_gp_begin(rp->plots, name, title,
                           pixels ? "pixels (width x height)" : "triangles",
                           "median frame time (ms)", err, sizeof err);
    static const char *const cols[] = {
        "group", "cells",      "x from",     "x to", "b (ft_median_ms)",
        "r2",    "b (cpu_ms)", "r2 (cpu_ms)"};
    if (f)
        fputs("set logscale xy\nset key outside right top font ',8'\n", f);
    for (size_t q = 0; f && q < ng; q++) {
        fprintf(f, "$g%zu << EOD\n", q);
        for (size_t j = 0; j < g[q].n; j++)
            fprintf(f, "%.9g %.9g\n", scale_x(r, g[q].idx[j], pixels),
                    num(r, g[q].idx[j], NPR_RUNS_COL_ft_median_ms));
        fputs("EOD\n", f);
    }
    if (f)
        fputs("plot ", f);
    npr_doc_table(d, "scaling", cols, 8);
    for (size_t q = 0; q < ng; q++) {
        double b, c, r2, bc, cc, r2c;
        int used, usedc;
        fit_column(r, &g[q], pixels, NPR_RUNS_COL_ft_median_ms, &b, &c, &r2,
                   &used);
        fit_column(r, &g[q], pixels, NPR_RUNS_COL_cpu_ms, &bc, &cc, &r2c,
                   &usedc);
        double lo = INFINITY, hi = 0;
        for (size_t j = 0; j < g[q].n; j++) {
            double x = scale_x(r, g[q].idx[j], pixels);
            lo = x < lo ? x : lo;
            hi = x > hi ? x : hi;
        }
        char cells[16], slo[32], shi[32], sb[32], sr2[32], sbc[32], sr2c[32];
        snprintf(cells, sizeof cells, "%zu", g[q].n);
        snprintf(slo, sizeof slo, "%.0f", lo);
        snprintf(shi, sizeof shi, "%.0f", hi);
        fmt_g(sb, sizeof sb, used >= 2 ? b : NAN, "%.3f");
        fmt_g(sr2, sizeof sr2, used >= 2 ? r2 : NAN, "%.3f");
        fmt_g(sbc, sizeof sbc, usedc >= 2 ? bc : NAN, "%.3f");
        fmt_g(sr2c, sizeof sr2c, usedc >= 2 ? r2c : NAN, "%.3f");
        const char *v[] = {lab[q], cells, slo, shi, sb, sr2, sbc, sr2c};
        npr_doc_row(d, NULL, v, 8);
        if (f) {
            char t[LABEL_LEN + 32];
            snprintf(t, sizeof t, "%s (b=%s)", lab[q], sb);
            /* gnuplot's 8 line colours repeat: the point shape changes
             * with each round of them */
            static const int shapes[] = {7, 5, 9, 11, 13};
            fprintf(f, "%s$g%zu using 1:2 with points pt %d lc %zu title ",
                    q ? ", " : "", q, shapes[q / 8 % 5], q + 1);
            npr_gp_quote(f, t);
            if (used >= 2)
                fprintf(f,
                        ", [%.9g:%.9g] %.9g*x**%.9g with lines lc %zu "
                        "notitle",
                        lo, hi, c, b, q + 1);
        }
    }
    npr_doc_table_end(d);
    if (f) {
        fputs("\n", f);
        if (npr_gp_end(f, name) == 0)
            show_plot(rp, name, "log-log, fitted power laws as lines");
    } else {
        fprintf(rp->log, "nprbench report: %s\n", err);
    }
    free(first);
    free(lab);
    free(g);
    free(rows);
}

static void section_scaling(report *rp)
{
    int header = 0;
    section_scaling_axis(rp, 0, &header);
    section_scaling_axis(rp, 1, &header);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

enum { FT_PER_PLOT = 40 };

typedef struct frame_times {
    double *ms;
    size_t n, cap;
} frame_times;

/* The timed frames of cells 1..maxcell from run_dir/frames.csv, read a row
 * at a time (a large suite's file holds millions), into a calloc'd array
 * indexed by cell number; rows of other cells are skipped. NULL when there
 * is no frames.csv, or (said on log) it cannot be read. */
static frame_times *read_frame_times(const char *run_dir, long maxcell,
                                     FILE *log)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/frames.csv", run_dir);
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    frame_times *ft = calloc((size_t)maxcell + 1, sizeof *ft);
    char **h = NULL, **row = NULL;
    int nh = npr_csv_read_row(f, &h), n = 0, ccell = -1, cms = -1;
    for (int c = 0; c < nh; c++) {
        ccell = strcmp(h[c], "cell") == 0 ? c : ccell;
        cms = strcmp(h[c], "ms") == 0 ? c : cms;
    }
    const char *why = ccell < 0 || cms < 0 ? "no cell and ms columns" : NULL;
    for (size_t line = 2; ft && !why && (n = npr_csv_read_row(f, &row)) != 0;
         line++) {
        if (n < 0 || n != nh) {
            why = "a malformed row";
            break;
        }
        long c = strtol(row[ccell], NULL, 10);
        if (c >= 1 && c <= maxcell) {
            frame_times *t = &ft[c];
            if (t->n == t->cap) {
                size_t cap = t->cap ? 2 * t->cap : 256;
                double *g = realloc(t->ms, cap * sizeof *g);
                if (!g) {
                    why = "out of memory";
                    break;
                }
                t->ms = g;
                t->cap = cap;
            }
            t->ms[t->n++] = strtod(row[cms], NULL);
        }
        npr_csv_free_row(row, n);
        row = NULL;
    }
    if (row)
        npr_csv_free_row(row, n);
    if (h && nh > 0)
        npr_csv_free_row(h, nh);
    fclose(f);
    if (why || !ft) {
        fprintf(log, "nprbench report: %s: %s: frame-time plots skipped\n",
                path, why ? why : "out of memory");
        for (long c = 0; ft && c <= maxcell; c++)
            free(ft[c].ms);
        free(ft);
        return NULL;
    }
    return ft;
}

static void section_frame_times(report *rp)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    long maxcell = 0;
    for (size_t i = 0; i < r->t.nrows; i++)
        maxcell = cell_no(r, i) > maxcell ? cell_no(r, i) : maxcell;
    frame_times *ft = read_frame_times(r->dir, maxcell, rp->log);
    if (!ft)
        return;
    int any = 0;
    for (long c = 1; c <= maxcell && !any; c++)
        any = ft[c].n > 0;
    if (!any)
        goto done;
    npr_doc_h(d, 2, "frametimes", "Frame-time distributions");
    npr_doc_text(d,
                 "Every timed frame of every cell (frames.csv): the box "
                 "spans the quartiles, the bar inside is the median, whiskers "
                 "reach the 5th and 95th percentiles, crosses mark the slowest "
                 "frame. A cell number on the x axis is runs.csv's cell.");
    long cells[FT_PER_PLOT];
    int nplot = 0, part = 0;
    for (long c = 1; c <= maxcell + 1; c++) {
        if (c <= maxcell && ft[c].n)
            cells[nplot++] = c;
        if (nplot == 0 || (nplot < FT_PER_PLOT && c <= maxcell))
            continue;
        char name[64], title[128], err[4400];
        snprintf(name, sizeof name, "frametimes-%d", ++part);
        snprintf(title, sizeof title, "frame times, cells %ld to %ld", cells[0],
                 cells[nplot - 1]);
        FILE *f = npr_gp_begin(rp->plots, name, title, "cell",
                               "frame time (ms)", err, sizeof err);
        if (!f) {
            fprintf(rp->log, "nprbench report: %s\n", err);
            break;
        }
        double lo = INFINITY, hi = 0;
        fputs("$q << EOD\n", f);
        for (int j = 0; j < nplot; j++) {
            long cc = cells[j];
            double *ms = ft[cc].ms;
            size_t count = ft[cc].n;
            qsort(ms, count, sizeof *ms, cmp_double);
            double q[7] = {npr_percentile_sorted(ms, count, 5),
                           npr_percentile_sorted(ms, count, 25),
                           npr_percentile_sorted(ms, count, 50),
                           npr_percentile_sorted(ms, count, 75),
                           npr_percentile_sorted(ms, count, 95),
                           ms[count - 1],
                           ms[0]};
            lo = q[6] < lo ? q[6] : lo;
            hi = q[5] > hi ? q[5] : hi;
            fprintf(f, "%d %ld %.6g %.6g %.6g %.6g %.6g %.6g\n", j, cc, q[0],
                    q[1], q[2], q[3], q[4], q[5]);
        }
        fputs("EOD\n", f);
        if (lo > 0 && hi / lo > 20)
            fputs("set logscale y\n", f);
        fprintf(f, "set xrange [-0.8:%g]\n", nplot - 0.2);
        fputs("set boxwidth 0.6\nset style fill solid 0.3\nset xtics "
              "rotate by -90 font ',8'\nset key off\n"
              "plot $q using 1:4:3:7:6:xtic(2) with candlesticks whiskerbars "
              "lc 1, $q using 1:5:5:5:5 with candlesticks lc rgb 'black', "
              "$q using 1:8 with points pt 2 lc rgb '#a00000'\n",
              f);
        if (npr_gp_end(f, name) == 0)
            show_plot(rp, name, title);
        nplot = 0;
    }
done:
    for (long c = 0; c <= maxcell; c++)
        free(ft[c].ms);
    free(ft);
}

enum { SHEET_TILES = 35, SHEET_COLUMNS = 5, SHEET_TILE = 224 };

static int has_first_capture(const run *r, size_t i)
{
    char p[4400];
    capture_path(r, i, 0, p, sizeof p);
    return file_exists(p);
}

static void section_sheets(report *rp)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    size_t *all;
    size_t nall = select_cells(r, has_first_capture, &all);
    const char *models[256];
    size_t nm = distinct(r, all, nall, NPR_RUNS_COL_model, models, 256);
    int shown = 0;
    for (size_t m = 0; m < nm; m++) {
        size_t *idx = malloc((nall ? nall : 1) * sizeof *idx), n = 0;
        if (!idx)
            break;
        for (size_t j = 0; j < nall; j++)
            if (strcmp(fld(r, all[j], NPR_RUNS_COL_model), models[m]) == 0)
                idx[n++] = all[j];
        char(*lab)[LABEL_LEN] = calloc(n ? n : 1, sizeof *lab);
        if (!lab || !n) {
            free(lab);
            free(idx);
            continue;
        }
        label_cells(r, idx, n, 0, lab);
        if (!shown++) {
            npr_doc_h(d, 2, "sheets", "Contact sheets");
            npr_doc_text(d,
                         "The first captured frame of every cell that kept it "
                         "(save=first, the default, or more), one sheet per "
                         "model, each tile labelled with its cell number and "
                         "what sets it apart.");
        }
        for (size_t start = 0, part = 1; start < n;
             start += SHEET_TILES, part++) {
            size_t k = n - start < SHEET_TILES ? n - start : SHEET_TILES;
            char paths[SHEET_TILES][4400], labels[SHEET_TILES][LABEL_LEN + 16];
            const char *pp[SHEET_TILES], *ll[SHEET_TILES];
            for (size_t t = 0; t < k; t++) {
                capture_path(r, idx[start + t], 0, paths[t], sizeof paths[t]);
                snprintf(labels[t], sizeof labels[t], "%s: %s",
                         fld(r, idx[start + t], NPR_RUNS_COL_cell),
                         lab[start + t]);
                pp[t] = paths[t];
                ll[t] = labels[t];
            }
            char safe[80], src[200], out[4400], err[4400], alt[200];
            size_t s = 0;
            for (const char *c = models[m]; *c && s + 1 < sizeof safe; c++)
                safe[s++] = (*c >= 'a' && *c <= 'z') ||
                                    (*c >= 'A' && *c <= 'Z') ||
                                    (*c >= '0' && *c <= '9') || *c == '-'
                                ? *c
                                : '_';
            safe[s] = '\0';
            snprintf(src, sizeof src, "sheets/model-%s-%zu.png", safe, part);
            snprintf(out, sizeof out, "%s/%s", rp->out, src);
            int cols = k < SHEET_COLUMNS ? (int)k : SHEET_COLUMNS;
            int sheet = npr_image_sheet(out, pp, ll, (int)k, cols, SHEET_TILE,
                                        err, sizeof err);
            if (sheet > 0) /* written, without labels: no font */
                fprintf(rp->log, "nprbench report: %s\n", err);
            if (sheet < 0) {
                fprintf(rp->log, "nprbench report: %s\n", err);
                npr_doc_text(d, "Contact sheet %s could not be made: %s", src,
                             err);
                continue;
            }
            snprintf(alt, sizeof alt, "%s, sheet %zu: %zu cells", models[m],
                     part, k);
            npr_doc_img(d, src, alt);
            /* the tiles' labels in full: a long one is cut short there */
            static const char *const legend[] = {"cell", "cell's variant"};
            npr_doc_table(d, "sheet", legend, 2);
            for (size_t t = 0; t < k; t++) {
                const char *v[] = {fld(r, idx[start + t], NPR_RUNS_COL_cell),
                                   lab[start + t]};
                npr_doc_row(d, NULL, v, 2);
            }
            npr_doc_table_end(d);
        }
        free(lab);
        free(idx);
    }
    free(all);
}

/* The columns of the table of all cells: each as runs.csv writes it. */
static const npr_runs_column cell_cols[] = {
    NPR_RUNS_COL_cell,          NPR_RUNS_COL_model,
    NPR_RUNS_COL_shade,         NPR_RUNS_COL_lines,
    NPR_RUNS_COL_width,         NPR_RUNS_COL_height,
    NPR_RUNS_COL_fps,           NPR_RUNS_COL_fps_ci_lo,
    NPR_RUNS_COL_fps_ci_hi,     NPR_RUNS_COL_ft_median_ms,
    NPR_RUNS_COL_ft_p95_ms,     NPR_RUNS_COL_cpu_ms,
    NPR_RUNS_COL_gpu_ms,        NPR_RUNS_COL_rmse_ref,
    NPR_RUNS_COL_psnr_ref,      NPR_RUNS_COL_flicker,
    NPR_RUNS_COL_shower_door,   NPR_RUNS_COL_line_pop,
    NPR_RUNS_COL_sil_precision, NPR_RUNS_COL_sil_recall,
    NPR_RUNS_COL_edges_tested,  NPR_RUNS_COL_nan_pixels,
    NPR_RUNS_COL_pareto,        NPR_RUNS_COL_status,
    NPR_RUNS_COL_params,
};
#define NCELL_COLS ((int)(sizeof cell_cols / sizeof *cell_cols))

static void section_cells(report *rp)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    npr_doc_h(d, 2, "cells", "Every cell");
    npr_doc_text(d,
                 "runs.csv's fields as the run wrote them "
                 "(results/README.md defines each column; the file has more).");
    const char *cols[NCELL_COLS];
    for (int c = 0; c < NCELL_COLS; c++)
        cols[c] = npr_runs_column_names[cell_cols[c]];
    npr_doc_table(d, "cells", cols, NCELL_COLS);
    for (size_t i = 0; i < r->t.nrows; i++) {
        const char *v[NCELL_COLS];
        for (int c = 0; c < NCELL_COLS; c++)
            v[c] = fld(r, i, cell_cols[c]);
        npr_doc_row(d, fld(r, i, NPR_RUNS_COL_cell), v, NCELL_COLS);
    }
    npr_doc_table_end(d);
}

/* ---- the whole ---------------------------------------------------------- */

static int make_dir(const char *path, FILE *log)
{
    if (mkdir(path, 0777) == 0 || errno == EEXIST)
        return 0;
    fprintf(log, "nprbench report: cannot create %s: %s\n", path,
            strerror(errno));
    return -1;
}

int npr_report_write(const char *run_dir, const char *out_dir, FILE *log)
{
    report rp;
    memset(&rp, 0, sizeof rp);
    rp.log = log;
    rp.r.dir = run_dir;
    char path[4400], err[4600];
    snprintf(path, sizeof path, "%s/runs.csv", run_dir);
    if (npr_table_read(path, &rp.r.t, err, sizeof err) != 0) {
        fprintf(log, "nprbench report: %s\n", err);
        return -1;
    }
    for (int c = 0; c < NPR_RUNS_COLUMN_COUNT; c++)
        rp.r.col[c] = npr_table_col(&rp.r.t, npr_runs_column_names[c]);
    snprintf(path, sizeof path, "%s/env.json", run_dir);
    rp.r.env = npr_file_slurp(path);
    snprintf(path, sizeof path, "%s/shards.csv", run_dir);
    if (file_exists(path) &&
        npr_table_read(path, &rp.r.shards, err, sizeof err) != 0)
        fprintf(log,
                "nprbench report: %s: the shards' frames are not "
                "looked for\n",
                err);

    /* every cell's ratio to its base, for the tables and ratios.csv */
    if (npr_ratio_run_read(run_dir, &rp.rr, rp.rr_err, sizeof rp.rr_err) !=
        0) {
        fprintf(log, "nprbench report: %s: no speed ratios\n", rp.rr_err);
    } else {
        rp.ratio = calloc(rp.r.t.nrows ? rp.r.t.nrows : 1, sizeof *rp.ratio);
        for (size_t i = 0; rp.ratio && i < rp.r.t.nrows; i++)
            if (npr_ratio_of(rp.rr, cell_no(&rp.r, i), &rp.ratio[i]) != 0) {
                free(rp.ratio);
                rp.ratio = NULL;
            }
        if (!rp.ratio) {
            snprintf(rp.rr_err, sizeof rp.rr_err, "out of memory");
            npr_ratio_run_free(rp.rr);
            rp.rr = NULL;
        } else if (npr_ratios_write(run_dir, rp.ratio, rp.r.t.nrows, err,
                                    sizeof err) != 0) {
            fprintf(log, "nprbench report: %s\n", err);
        }
    }

    int rc = -1;
    if (out_dir)
        snprintf(rp.out, sizeof rp.out, "%s", out_dir);
    else
        snprintf(rp.out, sizeof rp.out, "%s/report", run_dir);
    snprintf(rp.plots, sizeof rp.plots, "%s/plots", rp.out);
    snprintf(rp.sheets, sizeof rp.sheets, "%s/sheets", rp.out);
    if (make_dir(rp.out, log) || make_dir(rp.plots, log) ||
        make_dir(rp.sheets, log))
        goto done;
    char html_path[4400], md_path[4400];
    snprintf(html_path, sizeof html_path, "%s/index.html", rp.out);
    snprintf(md_path, sizeof md_path, "%s/summary.md", rp.out);
    rp.d.html = fopen(html_path, "w");
    rp.d.md = fopen(md_path, "w");
    if (!rp.d.html || !rp.d.md) {
        fprintf(log, "nprbench report: cannot write %s: %s\n",
                rp.d.html ? md_path : html_path, strerror(errno));
        goto done;
    }
    fputs(npr_doc_page_head, rp.d.html);
    rp.gnuplot = npr_gp_available();
    section_run(&rp);
    if (!rp.gnuplot) {
        fprintf(log,
                "nprbench report: gnuplot was not found on PATH: the "
                "plots are skipped (their scripts are in %s; Debian package "
                "gnuplot-nox, which harness/setup.sh installs)\n",
                rp.plots);
        npr_doc_warn(&rp.d,
                     "gnuplot was not found on PATH, so the plots were "
                     "skipped: the tables are complete, and each plot's script "
                     "is in plots/ (install the Debian package gnuplot-nox, as "
                     "harness/setup.sh does, and run nprbench report again).");
    }
    section_problems(&rp);
    section_seed(&rp);
    section_tradeoff(&rp);
    section_stability(&rp);
    section_scaling(&rp);
    section_frame_times(&rp);
    section_sheets(&rp);
    section_cells(&rp);
    fputs("</body></html>\n", rp.d.html);
    rc = 0;
done:
    if (rp.d.html && (ferror(rp.d.html) | fclose(rp.d.html)) && rc == 0) {
        fprintf(log, "nprbench report: writing %s failed\n", html_path);
        rc = -1;
    }
    if (rp.d.md && (ferror(rp.d.md) | fclose(rp.d.md)) && rc == 0) {
        fprintf(log, "nprbench report: writing %s failed\n", md_path);
        rc = -1;
    }
    npr_table_free(&rp.r.t);
    npr_table_free(&rp.r.shards);
    free(rp.r.env);
    npr_ratio_run_free(rp.rr);
    free(rp.ratio);
    return rc;
}

int npr_report_main(int argc, char **argv)
{
    const char *dir = NULL, *out = NULL;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            fputs(usage, stdout);
            return EXIT_OK;
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (argv[i][0] == '-' || dir) {
            fprintf(stderr, "nprbench report: unexpected argument '%s'\n%s",
                    argv[i], usage);
            return EXIT_USAGE;
        } else {
            dir = argv[i];
        }
    }
    if (!dir) {
        fprintf(stderr, "nprbench report: give a run directory\n%s", usage);
        return EXIT_USAGE;
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    if (!file_exists(path)) {
        fprintf(stderr,
                "nprbench report: %s: no runs.csv there: give a "
                "directory that `nprbench run` or `nprbench merge` wrote\n",
                dir);
        return EXIT_USAGE;
    }
    if (npr_report_write(dir, out, stderr) != 0)
        return EXIT_OUTPUT;
    if (out)
        printf("report: %s/index.html\n", out);
    else
        printf("report: %s/report/index.html\n", dir);
    return EXIT_OK;
}
