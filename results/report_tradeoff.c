/*
 * The report's speed against accuracy (report_int.h): per family, each
 * cell's speed ratio to its base cell against its error, with the Pareto
 * front, as a plot and a table.
 */
#include "report_int.h"

#include "cell_family.h"
#include "pareto.h"
#include "report_plot.h"

/* The family cell i is placed in (results/cell_family.h). */
static npr_cell_family family_of(const run *r, size_t i)
{
    npr_cell_family f;
    npr_cell_family_of_row(fld(r, i, NPR_RUNS_COL_shade),
                           fld(r, i, NPR_RUNS_COL_lines),
                           fld(r, i, NPR_RUNS_COL_params), &f);
    return f;
}

/* The error cell i is judged by in its family; NaN when none. */
static double cell_error(const run *r, size_t i)
{
    npr_cell_family f = family_of(r, i);
    npr_runs_metrics m;
    double e;
    npr_run_dir_metrics(r, i, &m);
    return npr_cell_family_error(&f, &m, &e) ? e : NAN;
}

static int has_error(const run *r, size_t i)
{
    return !isnan(cell_error(r, i)) && !isnan(num(r, i, NPR_RUNS_COL_fps));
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

/* Whether the word w (up to a space or the end) is a key=value that more
 * than half of the n labels hold: the setting most cells share, which a
 * plot label leaves out. */
static int majority_word(const char *w, char (*lab)[LABEL_LEN], size_t n)
{
    size_t len = strcspn(w, " "), held = 0;
    if (!memchr(w, '=', len))
        return 0;
    for (size_t j = 0; j < n; j++)
        for (const char *p = lab[j]; *p; p += strcspn(p, " "), p += *p == ' ')
            if (strncmp(p, w, len) == 0 && (p[len] == ' ' || !p[len])) {
                held++;
                break;
            }
    return 2 * held > n;
}

/* A point's label on a family's plot: the cell's label without the
 * family's name before its variants ("pixel levels=8" in the cel plot)
 * and without the settings most of the family's n labels share (a sweep
 * that changes one setting at a time labels each point by that one), cut
 * short. */
static void plot_label(const char *lab, const char *fam,
                       char (*all)[LABEL_LEN], size_t nall, char *out,
                       size_t n)
{
    enum { MAX = 28 };
    size_t k = strlen(fam), o = 0;
    for (const char *p = lab; *p && o + 1 < n;) {
        /* a variant's name starts the label, follows the space of
         * NPR_LABEL_JOIN, or the '+' between line variants */
        int start = p == lab || p[-1] == ' ' || p[-1] == '+';
        if (start && strncmp(p, fam, k) == 0 && p[k] == '.') {
            p += k + 1;
            continue;
        }
        if (p != lab && p[-1] == ' ' && majority_word(p, all, nall)) {
            p += strcspn(p, " ");
            p += *p == ' ';
            continue;
        }
        out[o++] = *p++;
    }
    while (o > 0 && out[o - 1] == ' ')
        o--;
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

/* Where a point lands on a family's plot: the x range of errors (of
 * log(error) when logx) and the ratio axis's range. */
typedef struct tradeoff_axes {
    int logx;
    double x0, x1, alo, ahi;
} tradeoff_axes;

/* Writes the x axis of errors elo..ehi into f, and sets ax's x range. */
static void tradeoff_x_axis(FILE *f, double elo, double ehi,
                            tradeoff_axes *ax)
{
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
    ax->logx = logx;
    ax->x0 = x0;
    ax->x1 = x1;
}

/* Writes the labels of the cells idx, plotted of which have a ratio, into
 * f. Returns how many were left out for want of room. */
static size_t tradeoff_labels(report *rp, FILE *f, const char *fam,
                              const size_t *idx, size_t n,
                              char (*lab)[LABEL_LEN], const char *front,
                              const char *const *models, size_t nm,
                              size_t plotted, const tradeoff_axes *ax)
{
    run *r = &rp->r;
    int logx = ax->logx;
    double x0 = ax->x0, x1 = ax->x1, alo = ax->alo, ahi = ax->ahi;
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
            plot_label(lab[j], fam, lab, n, pl, sizeof pl);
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
    return unlabelled;
}

/* Writes the plot's data into f: per model a datablock of its cells and
 * one of its front; then the plot command. */
static void tradeoff_data(report *rp, FILE *f, const size_t *idx, size_t n,
                          const char *front, const char *const *models,
                          size_t nm)
{
    run *r = &rp->r;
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
    char title[128], name[96], err[4400];
    snprintf(title, sizeof title, "%s family", fam);
    snprintf(name, sizeof name, "tradeoff-%s", fam);
    npr_atomic gp;
    FILE *f = npr_gp_begin(&gp, rp->plots, name, title,
                           npr_accuracy_axes[family_of(r, idx[0]).accuracy],
                           "speed: ratio to the base cell (log scale)", err,
                           sizeof err);
    if (!f) {
        fprintf(rp->log, "nprbench report: %s\n", err);
        return;
    }
    const char *models[64];
    size_t nm = distinct(r, idx, n, NPR_RUNS_COL_model, models, 64);
    tradeoff_axes ax;
    tradeoff_x_axis(f, elo, ehi, &ax);
    npr_gp_ratio_axis(f, ylo, yhi, &ax.alo, &ax.ahi);
    size_t unlabelled = tradeoff_labels(rp, f, fam, idx, n, lab, front,
                                        models, nm, plotted, &ax);
    tradeoff_data(rp, f, idx, n, front, models, nm);
    char caption[300];
    snprintf(caption, sizeof caption,
             "speed as the ratio to the base cell against error; bars: 95%% "
             "intervals; front dashed; points labelled by variant and "
             "setting%s",
             unlabelled ? " where the label fits (the table has every cell)"
                        : "");
    show_plot(rp, &gp, name, caption);
}

/* What the section says the families are judged by, from the family
 * table: each family's base and error, then the rules for composites and
 * the front. */
static void tradeoff_intro(report *rp)
{
    char fams[1024];
    size_t used = 0;
    for (const npr_family *f = npr_families; f->name; f++) {
        if (f->hidden || used >= sizeof fams)
            continue;
        used += (size_t)snprintf(
            fams + used, sizeof fams - used, "%s%s: base %s, %s against %s",
            used ? "; " : "", f->name, f->base ? f->base : "none",
            npr_accuracy_names[f->accuracy],
            f->target_tone ? "the target tone (1 + n.l)/2"
            : f->reference ? f->reference
                           : "nothing");
    }
    npr_doc_text(&rp->d,
                 "Per family: speed, as each cell's ratio to its base cell "
                 "(the spec's ratio_base=, by default the family's base "
                 "variant, in a cell of the same model, size, backend and "
                 "samples), against the error the family is judged by (%s). "
                 "A cell whose line variants come from several families is "
                 "a family of its own, named by theirs joined by '+', judged "
                 "by 1 - line_f1 against the union of their references, "
                 "with the cell of its shade= without lines as its base. "
                 "Speed is on a log scale, so a cell twice as fast as its "
                 "base stands as far above 1 as one twice as slow stands "
                 "below; the bars are the ratios' 95%% intervals. A cell is "
                 "on the front (runs.csv's pareto column) when no other cell "
                 "of its family, model, size and backend is at least as fast "
                 "(fps) and as accurate and better in one.",
                 fams);
}

/* One family's plot and table: the cells idx[0 .. n-1] of family fam;
 * front_all: npr_pareto_front of every row. */
static void tradeoff_family(report *rp, const char *fam, size_t *idx,
                            size_t n, const signed char *front_all)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    sort_by_model_fps(r, idx, n);
    char(*lab)[LABEL_LEN] = calloc(n, sizeof *lab);
    char *front = malloc(n);
    if (!lab || !front) {
        free(lab);
        free(front);
        return;
    }
    label_cells(r, idx, n, 0, lab);
    for (size_t j = 0; j < n; j++)
        front[j] = (char)(front_all[idx[j]] == 1);
    char title[128];
    snprintf(title, sizeof title, "%s family", fam);
    npr_doc_h(d, 3, fam, title);
    tradeoff_plot(rp, fam, idx, n, lab, front);
    static const char *const cols[] = {
        "cell",          "model", "cell's variant", "fps",
        "ratio to base", "base",  "note",           "cpu ratio",
        "error",         "front"};
    npr_doc_table(d, "tradeoff", cols, 10);
    for (size_t j = 0; j < n; j++) {
        char e[32], ratio[96], note[NPR_RATIO_NOTE_LEN + 16], base[64];
        char cpu[96] = "";
        npr_ratio rq = row_ratio(rp, idx[j]);
        fmt_g(e, sizeof e, cell_error(r, idx[j]), "%.6g");
        ratio_text(&rq, ratio, sizeof ratio, note, sizeof note);
        if (rq.base_cell != rq.cell)
            npr_ratio_cpu_text(&rq, cpu, sizeof cpu);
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
                           cpu,
                           e,
                           front[j] ? "yes" : ""};
        npr_doc_row(d, NULL, v, 10);
    }
    npr_doc_table_end(d);
    free(front);
    free(lab);
}

void section_tradeoff(report *rp, const report_section *sec)
{
    run *r = &rp->r;
    size_t *all;
    size_t nall = select_cells(r, has_error, &all);
    signed char *front_all = malloc(r->t.nrows + 1);
    if (!nall || !front_all || npr_pareto_front(r, front_all) != 0) {
        free(front_all);
        free(all);
        return;
    }
    npr_doc_h(&rp->d, 2, sec->id, sec->title);
    tradeoff_intro(rp);
    explain_ratios(rp);
    /* the families in the order their first cells come */
    char fams[32][NPR_CELL_FAMILY_NAME];
    size_t nf = 0;
    for (size_t j = 0; j < nall; j++) {
        npr_cell_family f = family_of(r, all[j]);
        size_t q = 0;
        while (q < nf && strcmp(fams[q], f.name) != 0)
            q++;
        if (q == nf && nf < 32)
            snprintf(fams[nf++], sizeof fams[0], "%s", f.name);
    }
    size_t *idx = malloc(nall * sizeof *idx);
    for (size_t q = 0; idx && q < nf; q++) {
        size_t n = 0;
        for (size_t j = 0; j < nall; j++)
            if (strcmp(family_of(r, all[j]).name, fams[q]) == 0)
                idx[n++] = all[j];
        tradeoff_family(rp, fams[q], idx, n, front_all);
    }
    free(idx);
    free(front_all);
    free(all);
}
