/*
 * The report's contact sheets (report_int.h): the first captured frame of
 * every cell, a sheet per model, with the tiles' labels in full below.
 */
#include "report_int.h"

#include "image.h"

enum { SHEET_TILES = 35, SHEET_COLUMNS = 5, SHEET_TILE = 224 };

static int has_first_capture(const run *r, size_t i)
{
    char p[4400];
    capture_path(r, i, 0, p, sizeof p);
    return file_exists(p);
}

void section_sheets(report *rp, const report_section *sec)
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
            npr_doc_h(d, 2, sec->id, sec->title);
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
