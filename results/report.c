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
 *
 * This file reads the run, holds the report's context and what several
 * sections share (report_int.h), and writes the page from the table
 * `sections`, in page order; each section is in report_<section>.c.
 */
#include "report.h"

#include <errno.h>
#include <sys/stat.h>

#include "atomic_file.h"
#include "exit_codes.h"
#include "report_int.h"
#include "report_plot.h"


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

/* ---- for the sections (report_int.h) ---------------------------------- */

/* Short labels for the cells idx[0..n-1] (npr_label_cells on their
 * specs): "pencil.shader space=object textures=1". */
void label_cells(const run *r, const size_t *idx, size_t n, int show_model,
                 char (*out)[LABEL_LEN])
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

/* Ends plots/name.gp (gp, npr_gp_begin), renders it and puts the image on
 * the page, or says why not. */
void show_plot(report *rp, npr_atomic *gp, const char *name,
               const char *caption)
{
    char src[300], err[4600];
    snprintf(src, sizeof src, "plots/%s.svg", name);
    if (npr_gp_end(gp, err, sizeof err) != 0) {
        fprintf(rp->log, "nprbench report: %s\n", err);
        npr_doc_text(&rp->d, "Plot %s could not be written: %s", name, err);
        return;
    }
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
size_t select_cells(const run *r, int (*keep)(const run *, size_t),
                    size_t **idx)
{
    *idx = malloc((r->t.nrows ? r->t.nrows : 1) * sizeof **idx);
    size_t n = 0;
    for (size_t i = 0; *idx && i < r->t.nrows; i++)
        if (is_ok(r, i) && keep(r, i))
            (*idx)[n++] = i;
    return n;
}

void fmt_g(char *out, size_t n, double v, const char *fmt)
{
    if (isnan(v))
        snprintf(out, n, "%s", "");
    else
        snprintf(out, n, fmt, v);
}

/* Distinct values of column c among idx, in order of first appearance. */
size_t distinct(const run *r, const size_t *idx, size_t n, npr_runs_column c,
                const char **out, size_t max)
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

int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* Where capture k of cell i was saved: in the run directory, or for a
 * merged run in the shard's directory that ran it. shards.csv names that
 * directory relative to the merged one; merges before that named it as
 * given on their command line, which is tried last. */
void capture_path(const run *r, size_t i, int k, char *out, size_t n)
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

/* ---- speed ratios ------------------------------------------------------ */

/* A ratio for when none could be computed: the reason in its note. */
void ratio_missing(const report *rp, long cell, npr_ratio *q)
{
    memset(q, 0, sizeof *q);
    q->cell = cell;
    q->ratio = q->lo = q->hi = q->p = NAN;
    snprintf(q->note, sizeof q->note, "no ratios: %s", rp->rr_err);
}

/* Row i's ratio to its base cell. */
npr_ratio row_ratio(const report *rp, size_t i)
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
void ratio_text(const npr_ratio *q, char *fig, size_t nf, char *why,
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
void explain_ratios(report *rp)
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

/* Not a section of its own: said below the run's, before any plot, when
 * gnuplot is missing. */
static void note_no_gnuplot(report *rp, const report_section *sec)
{
    if (rp->gnuplot)
        return;
    fprintf(rp->log,
            "nprbench report: gnuplot was not found on PATH: the "
            "plots are skipped (their scripts are in %s; Debian package "
            "gnuplot-nox, which harness/setup.sh installs)\n",
            rp->plots);
    npr_doc_warn(&rp->d,
                 "gnuplot was not found on PATH, so the plots were "
                 "skipped: the tables are complete, and each plot's script "
                 "is in plots/ (install the Debian package gnuplot-nox, as "
                 "harness/setup.sh does, and run nprbench report again).");
}

/* The page, in order (report_int.h; section_NAME is in report_NAME.c). */
static const report_section sections[] = {
    {"top", "nprbench report", section_run},
    {"gnuplot", NULL, note_no_gnuplot},
    {"problems", "Problems", section_problems},
    {"seed", "The 2004 table, re-run", section_seed},
    {"tradeoff", "Speed against accuracy", section_tradeoff},
    {"stability", "Image stability", section_stability},
    {"scaling", "Cost against size", section_scaling},
    {"frametimes", "Frame-time distributions", section_frame_times},
    {"sheets", "Contact sheets", section_sheets},
    {"cells", "Every cell", section_cells},
};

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
    npr_atomic doc[2] = {{.f = NULL}, {.f = NULL}}; /* the page, the md */
    rp.log = log;
    rp.r.dir = run_dir;
    char err[4600];
    if (npr_run_dir_open(run_dir, &rp.r, err, sizeof err) != 0) {
        fprintf(log, "nprbench report: %s\n", err);
        return -1;
    }
    if (npr_run_dir_read_shards(&rp.r, err, sizeof err) != 0)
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
    if (npr_atomic_open(&doc[0], html_path) != 0 ||
        npr_atomic_open(&doc[1], md_path) != 0) {
        fprintf(log, "nprbench report: cannot write %s: %s\n",
                doc[0].f ? md_path : html_path, strerror(errno));
        goto done;
    }
    rp.d.html = doc[0].f;
    rp.d.md = doc[1].f;
    fputs(npr_doc_page_head, rp.d.html);
    rp.gnuplot = npr_gp_available();
    for (size_t k = 0; k < sizeof sections / sizeof *sections; k++)
        sections[k].write(&rp, &sections[k]);
    fputs("</body></html>\n", rp.d.html);
    rc = 0;
done:
    for (int k = 0; k < 2; k++) {
        if (rc == 0 && npr_atomic_close(&doc[k]) != 0) {
            fprintf(log, "nprbench report: cannot write %s: %s\n",
                    doc[k].path, strerror(errno));
            rc = -1;
        }
        npr_atomic_discard(&doc[k]); /* one not closed: a failed report */
    }
    npr_run_dir_close(&rp.r);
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
            return NPR_EXIT_OK;
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (argv[i][0] == '-' || dir) {
            fprintf(stderr, "nprbench report: unexpected argument '%s'\n%s",
                    argv[i], usage);
            return NPR_EXIT_USAGE;
        } else {
            dir = argv[i];
        }
    }
    if (!dir) {
        fprintf(stderr, "nprbench report: give a run directory\n%s", usage);
        return NPR_EXIT_USAGE;
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    if (!file_exists(path)) {
        fprintf(stderr,
                "nprbench report: %s: no runs.csv there: give a "
                "directory that `nprbench run` or `nprbench merge` wrote\n",
                dir);
        return NPR_EXIT_USAGE;
    }
    if (npr_report_write(dir, out, stderr) != 0)
        return NPR_EXIT_OUTPUT;
    if (out)
        printf("report: %s/index.html\n", out);
    else
        printf("report: %s/report/index.html\n", dir);
    return NPR_EXIT_OK;
}
