/*
 * The report's section of problems (report_int.h): failed cells, NaN
 * pixels, exact line variants that disagree with the double-precision
 * reference, and the cells' warnings.
 */
#include "report_int.h"

#include "check.h"
#include "spec_text.h"

/* A line variant whose edge set is exact (runs.csv's lines_exact, from the
 * variant's `exact` field). Where runs.csv has no such column it reads
 * as empty (run_dir.h), and no row is exact. */
static int exact_line_variant(const run *r, size_t i)
{
    return strcmp(fld(r, i, NPR_RUNS_COL_lines_exact), "1") == 0;
}

static int failed_cell(const run *r, size_t i)
{
    return !is_ok(r, i);
}

static int nan_cell(const run *r, size_t i)
{
    return num(r, i, NPR_RUNS_COL_nan_pixels) > 0;
}

static int warned_cell(const run *r, size_t i)
{
    return fld(r, i, NPR_RUNS_COL_warning)[0] != '\0';
}

/* A table (class cls) of the cells that pick selects: their cell, model,
 * shade and lines, then the n runs.csv columns in more, headed by their
 * runs.csv names. */
static void cell_table(npr_doc *d, const run *r, const char *cls,
                       int (*pick)(const run *, size_t),
                       const npr_runs_column *more, int n)
{
    enum { FIRST = 4, MAX = 8 };
    static const npr_runs_column first[FIRST] = {
        NPR_RUNS_COL_cell, NPR_RUNS_COL_model, NPR_RUNS_COL_shade,
        NPR_RUNS_COL_lines};
    NPR_CHECK(n >= 0 && n <= MAX - FIRST, "a cell table of %d more columns",
              n);
    npr_runs_column c[MAX];
    const char *head[MAX];
    int nc = FIRST + n;
    for (int k = 0; k < nc; k++) {
        c[k] = k < FIRST ? first[k] : more[k - FIRST];
        head[k] = npr_runs_column_names[c[k]];
    }
    npr_doc_table(d, cls, head, nc);
    for (size_t i = 0; i < r->t.nrows; i++) {
        if (!pick(r, i))
            continue;
        const char *v[MAX];
        for (int k = 0; k < nc; k++)
            v[k] = fld(r, i, c[k]);
        npr_doc_row(d, NULL, v, nc);
    }
    npr_doc_table_end(d);
}

void section_problems(report *rp, const report_section *sec)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    npr_doc_h(d, 2, sec->id, sec->title);

    size_t failed = 0;
    for (size_t i = 0; i < r->t.nrows; i++)
        failed += failed_cell(r, i);
    if (failed) {
        npr_doc_text(d,
                     "%zu cell%s did not run to the end (status error, "
                     "crashed or timeout):",
                     failed, failed == 1 ? "" : "s");
        static const npr_runs_column more[] = {NPR_RUNS_COL_status,
                                               NPR_RUNS_COL_error};
        cell_table(d, r, "failed", failed_cell, more, 2);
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
        static const npr_runs_column more[] = {NPR_RUNS_COL_nan_pixels};
        cell_table(d, r, "nan", nan_cell, more, 1);
    }

    /* exact line variants against the double-precision edge set */
    size_t exact = 0, differ = 0;
    for (size_t i = 0; i < r->t.nrows; i++) {
        if (!is_ok(r, i) || !exact_line_variant(r, i))
            continue;
        double p = num(r, i, NPR_RUNS_COL_line_precision);
        double rc = num(r, i, NPR_RUNS_COL_line_recall);
        if (isnan(p) || isnan(rc))
            continue;
        exact++;
        differ += p < 1 || rc < 1;
    }
    if (exact) {
        npr_doc_text(
            d,
            "Exact line variants (lines_exact=1) whose "
            "silhouette edges differ from the double-precision "
            "reference (silhouette.exact) in some captured frame: %zu "
            "of %zu cells. With precision=float these are float/double "
            "disagreements.",
            differ, exact);
        if (differ) {
            static const char *const cols[] = {
                "cell",      "model",          "lines",
                "precision", "line_precision", "line_recall"};
            npr_doc_table(d, "disagree", cols, 6);
            for (size_t i = 0; i < r->t.nrows; i++) {
                if (!is_ok(r, i) || !exact_line_variant(r, i))
                    continue;
                double p = num(r, i, NPR_RUNS_COL_line_precision);
                double rc = num(r, i, NPR_RUNS_COL_line_recall);
                if (!(p < 1 || rc < 1))
                    continue;
                char prec[32];
                npr_spec_value(fld(r, i, NPR_RUNS_COL_spec), "precision", prec,
                               sizeof prec);
                const char *v[] = {fld(r, i, NPR_RUNS_COL_cell),
                                   fld(r, i, NPR_RUNS_COL_model),
                                   fld(r, i, NPR_RUNS_COL_lines),
                                   prec,
                                   fld(r, i, NPR_RUNS_COL_line_precision),
                                   fld(r, i, NPR_RUNS_COL_line_recall)};
                npr_doc_row(d, NULL, v, 6);
            }
            npr_doc_table_end(d);
        }
    }
    size_t line_cells = 0;
    for (size_t i = 0; i < r->t.nrows; i++)
        line_cells += strcmp(fld(r, i, NPR_RUNS_COL_lines), "none") != 0;
    if (line_cells && r->col[NPR_RUNS_COL_lines_exact] < 0)
        npr_doc_text(d, "This runs.csv predates its lines_exact column: "
                     "exact line variants are not checked against the "
                     "reference.");

    size_t warned = 0;
    for (size_t i = 0; i < r->t.nrows; i++)
        warned += warned_cell(r, i);
    if (warned) {
        npr_doc_text(d,
                     "%zu cell%s a warning to read the numbers with:", warned,
                     warned == 1 ? " carries" : "s carry");
        static const npr_runs_column more[] = {NPR_RUNS_COL_warning};
        cell_table(d, r, "warnings", warned_cell, more, 1);
    }
}
