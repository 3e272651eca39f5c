/*
 * The report's last section (report_int.h): every cell, with runs.csv's
 * fields as the run wrote them.
 */
#include "report_int.h"

/* The columns of the table of all cells: each as runs.csv writes it. */
static const npr_runs_column cell_cols[] = {
    NPR_RUNS_COL_cell,          NPR_RUNS_COL_model,
    NPR_RUNS_COL_shade,         NPR_RUNS_COL_lines,
    NPR_RUNS_COL_width,         NPR_RUNS_COL_height,
    NPR_RUNS_COL_fps,           NPR_RUNS_COL_fps_ci_lo,
    NPR_RUNS_COL_fps_ci_hi,     NPR_RUNS_COL_ft_median_ms,
    NPR_RUNS_COL_ft_p95_ms,     NPR_RUNS_COL_cpu_ms,
    NPR_RUNS_COL_gpu_ms,        NPR_RUNS_COL_rmse_ref,
    NPR_RUNS_COL_psnr_ref,      NPR_RUNS_COL_tone_err,
    NPR_RUNS_COL_tone_rank,     NPR_RUNS_COL_flicker,
    NPR_RUNS_COL_shower_door,   NPR_RUNS_COL_line_pop,
    NPR_RUNS_COL_line_precision, NPR_RUNS_COL_line_recall,
    NPR_RUNS_COL_edges_tested,  NPR_RUNS_COL_nan_pixels,
    NPR_RUNS_COL_pareto,        NPR_RUNS_COL_status,
    NPR_RUNS_COL_params,
};
#define NCELL_COLS ((int)(sizeof cell_cols / sizeof *cell_cols))

void section_cells(report *rp, const report_section *sec)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    npr_doc_h(d, 2, sec->id, sec->title);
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
