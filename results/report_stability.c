/*
 * The report's image stability (report_int.h): flicker against
 * shower_door, marker size by tex_bytes, the table of the stability
 * columns, and strips of consecutive frames for the cells that kept them.
 */
#include "report_int.h"

#include "image.h"
#include "report_plot.h"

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

enum { STRIP_FRAMES = 6 };

void section_stability(report *rp, const report_section *sec)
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
    npr_doc_h(d, 2, sec->id, sec->title);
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
    npr_atomic gp;
    FILE *f = npr_gp_begin(&gp, rp->plots, "stability", "image stability",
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
        show_plot(rp, &gp, "stability",
                  "flicker against shower_door; marker area grows with "
                  "tex_bytes; labels are cell numbers");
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
