/*
 * `nprbench report` (results/report.c) on run directories written here
 * with known numbers.
 *
 * Proves: the 2004 table's ratios are this run's fps over its
 * gooch.vertex cell's, beside 112/88/80/24 over 88, without intervals
 * and saying so when the run has no reps.csv; with reps.csv the 2004
 * table and the trade-off tables show the ratios to the base cell that
 * results/ratios.c computes from the repetitions, with their intervals,
 * "within noise" where one includes 1 and why one is missing, the
 * trade-off plots draw them on a log axis with error bars, and the run's
 * ratios.csv is written; the cost-against-
 * triangles exponent of ms = 0.01 faces^0.5 comes out 0.500 with r2 1; a
 * cell both slower and less accurate than another of its model is off the
 * front; NaN pixels, failed cells and warnings are listed; the table of
 * all cells holds every row with runs.csv's fields; without gnuplot on
 * PATH the tables are all written and the page says the plots were
 * skipped, with gnuplot the SVG and PNG of every plot exist; a directory
 * without runs.csv is refused with exit status 2.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "csv.h"
#include "ratios.h"
#include "report.h"
#include "runs_csv.h"
#include "table.h"
#include "runs_test.h"
#include "tmp_test.h"

static char tmp[256];

/* The group setup: the directory that this file's tests write in. */
static int make_tmp(void **state)
{
    (void)state;
    return tmp_test_make(tmp, sizeof tmp, NPR_TEST_TMP, "report");
}

typedef struct cell_row {
    const char *model, *shade, *lines, *fps, *ft_median_ms, *faces;
    const char *rmse_ref, *tone_err, *nan_pixels, *status, *error, *warning;
    const char *extra_spec; /* appended to the spec */
} cell_row;

static const cell_row rows[] = {
    /* the 2004 table on the bunny: base 200 fps */
    {"bunny", "gooch.vertex", "none", "200", "5", "69451", "0.02", "", "0",
     "ok", "", "", ""},
    {"bunny", "none", "silhouette.cached", "254", "3.9", "69451", "", "", "0",
     "ok", "", "", ":faces=off"},
    {"bunny", "cel.texture", "none", "100", "10", "69451", "0.03", "", "0",
     "ok", "", "", ":levels=4"},
    {"bunny", "pencil.bins", "none", "50", "20", "69451", "", "0.14", "0",
     "ok", "", "", ":textures=5"},
    /* the front: gooch.pixel is slower and less accurate than vertex */
    {"bunny", "gooch.pixel", "none", "150", "6.6", "69451", "0.04", "", "5",
     "ok", "", "a warning to read", ""},
    /* cost against triangles: ms = 0.01 faces^0.5 */
    {"s1", "cel.pixel", "none", "3162.28", "0.316228", "1000", "", "", "0",
     "ok", "", "", ""},
    {"s2", "cel.pixel", "none", "1000", "1", "10000", "", "", "0", "ok", "",
     "", ""},
    {"s3", "cel.pixel", "none", "316.228", "3.16228", "100000", "", "", "0",
     "ok", "", "", ""},
    {"bunny", "test.crash", "none", "", "", "69451", "", "", "", "crashed",
     "signal 11 (Segmentation fault)", "", ""},
    /* pencil, judged by tone_err: 1.5x the 2004 variant, more accurate */
    {"bunny", "pencil.shader", "none", "75", "13.3", "69451", "", "0.12", "0",
     "ok", "", "", ":textures=5"},
    {"bunny", "pencil.shader", "none", "70", "14.3", "69451", "", "0.11", "0",
     "ok", "", "", ":textures=5:levels=8"},
    {"bunny", "pencil.shader", "none", "80", "12.5", "69451", "", "0.13", "0",
     "ok", "", "", ":textures=5:levels=2"},
    {"bunny", "pencil.shader", "none", "78", "12.8", "69451", "", "0.125",
     "0", "ok", "", "", ":textures=1"},
};
#define NROWS (sizeof rows / sizeof *rows)

static void write_run(const char *dir)
{
    mkdir(dir, 0777);
    FILE *f = runs_test_create(dir);
    for (size_t k = 0; k < NROWS; k++) {
        const cell_row *c = &rows[k];
        const char *v[NPR_RUNS_COLUMN_COUNT];
        runs_test_row(v, c->model, c->shade, c->lines, "512", "512");
        char cell[16], spec[512];
        snprintf(cell, sizeof cell, "%zu", k + 1);
        snprintf(spec, sizeof spec, "model=%s:shade=%s:lines=%s:size=512x512"
                 ":light=camera%s", c->model, c->shade, c->lines,
                 c->extra_spec);
        v[NPR_RUNS_COL_cell] = cell;
        v[NPR_RUNS_COL_fps] = c->fps;
        v[NPR_RUNS_COL_ft_median_ms] = c->ft_median_ms;
        v[NPR_RUNS_COL_faces] = c->faces;
        v[NPR_RUNS_COL_rmse_ref] = c->rmse_ref;
        v[NPR_RUNS_COL_tone_err] = c->tone_err;
        v[NPR_RUNS_COL_nan_pixels] = c->nan_pixels;
        v[NPR_RUNS_COL_status] = c->status;
        v[NPR_RUNS_COL_error] = c->error;
        v[NPR_RUNS_COL_warning] = c->warning;
        v[NPR_RUNS_COL_spec] = spec;
        assert_int_equal(npr_csv_write_row(f, v, NPR_RUNS_COLUMN_COUNT), 0);
    }
    fclose(f);
    /* frames.csv: cells 1 and 2, two repetitions of three frames */
    char path[512];
    snprintf(path, sizeof path, "%s/frames.csv", dir);
    f = fopen(path, "w");
    assert_non_null(f);
    fputs("cell,repetition,frame,ms\n", f);
    for (int c = 1; c <= 2; c++)
        for (int r = 1; r <= 2; r++)
            for (int k = 0; k < 3; k++)
                fprintf(f, "%d,%d,%d,%g\n", c, r, k, 4.0 + c + 0.1 * k);
    fclose(f);
}

/* The machine's speed in round r: 30% slower by round 8. */
static double drift(int r)
{
    return 1.0 + 0.3 * (r - 1) / 7.0;
}

/* Noise that differs between the cells of a round. */
static double wobble(int r, int cell)
{
    static const double w[] = {1.01, 0.99, 1.02, 0.985, 1.0, 1.015, 0.995,
                               1.005};
    return w[(r + 3 * cell) % 8];
}

/* reps.csv for the 2004 cells: 8 rounds at runs.csv's median frame time
 * with the drift, but cell 5 as fast as cell 1, and cell 4 in 4 rounds. */
static void write_reps(const char *dir)
{
    char path[512];
    snprintf(path, sizeof path, "%s/reps.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("cell,repetition,round,start_s,frames,median_ms,fps\n", f);
    static const double ms[] = {5, 3.9, 10, 20, 5};
    for (int r = 1; r <= 8; r++)
        for (int c = 1; c <= 5; c++) {
            if (c == 4 && r > 4)
                continue;
            double m = ms[c - 1] * drift(r) * (c == 1 ? 1.0 : wobble(r, c));
            fprintf(f, "%d,%d,%d,%d,40,%.9g,%.9g\n", c, r, r, 5 * r + c, m,
                    1000.0 / m);
        }
    fclose(f);
}

static char *report_file(const char *dir, const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/report/%s", dir, name);
    char *s = npr_file_slurp(path);
    assert_non_null(s);
    return s;
}

static int exists(const char *dir, const char *name)
{
    char path[512];
    struct stat st;
    snprintf(path, sizeof path, "%s/report/%s", dir, name);
    return stat(path, &st) == 0 && st.st_size > 0;
}

static void contains(const char *text, const char *what)
{
    if (!strstr(text, what))
        fail_msg("the report lacks: %s", what);
}

/* The run (with reps.csv where asked) written in tmp/name, whose path goes
 * to dir (n bytes), and reported; its summary.md, for the caller to free. */
static char *report_run(char *dir, size_t n, const char *name, int reps)
{
    snprintf(dir, n, "%s/%s", tmp, name);
    write_run(dir);
    if (reps)
        write_reps(dir);
    assert_int_equal(npr_report_write(dir, NULL, stderr), 0);
    return report_file(dir, "summary.md");
}

static void report_holds_the_2004_table_as_ratios(void **state)
{
    (void)state;
    char dir[300];
    char *md = report_run(dir, sizeof dir, "seed", 0);
    /* technique, 2004 fps, 2004 ratio, cell, variant, method, fps, ratio */
    /* ..., ratio, note: no reps.csv, so no interval */
    contains(md, "| silhouettes only (faces=off) | 112 | 1.27 | 2 | "
                 "silhouette.cached faces=off | 2004 | 254 | 1.27 | no "
                 "reps.csv: runs.csv's fps ratio, no interval |");
    contains(md, "| cool-to-warm (Gooch) | 88 | 1.00 | 1 | gooch.vertex | "
                 "2004 | 200 | 1.00 | the base cell |");
    contains(md, "|  |  |  | 5 | gooch.pixel | later | 150 | 0.75 | no "
                 "reps.csv");
    contains(md, "| cartoon, 4 levels | 80 | 0.91 | 3 | cel.texture | 2004 "
                 "| 100 | 0.50 | no reps.csv");
    contains(md, "| pencil, 5 textures | 24 | 0.27 | 4 | pencil.bins | 2004 "
                 "| 50 | 0.25 | no reps.csv");
    contains(md, "This run has no reps.csv");
    free(md);
}

/* The ratio of cell to base as results/ratios.c computes it for dir,
 * formatted as the report's tables show it. */
static npr_ratio ratio_of(const char *dir, long cell, long base, char *fig,
                          size_t n)
{
    npr_ratio_run *run;
    char err[600];
    if (npr_ratio_run_read(dir, &run, err, sizeof err) != 0)
        fail_msg("%s", err);
    npr_ratio q;
    assert_int_equal(npr_ratio_between(run, cell, base, &q), 0);
    npr_ratio_run_free(run);
    assert_true(q.has_ratio);
    if (q.has_ci)
        snprintf(fig, n, "%.2f [%.2f, %.2f]", q.ratio, q.lo, q.hi);
    else
        snprintf(fig, n, "%.2f", q.ratio);
    return q;
}

static void report_shows_ratios_with_intervals(void **state)
{
    (void)state;
    char dir[300];
    char *md = report_run(dir, sizeof dir, "reps", 1);
    char fig[96], want[512];
    /* cell 5 runs as fast as the base in reps.csv, whatever runs.csv's
     * fps say: its interval holds 1 */
    npr_ratio q = ratio_of(dir, 5, 1, fig, sizeof fig);
    assert_true(q.has_ci && npr_ratio_within_noise(&q));
    snprintf(want, sizeof want, "|  |  |  | 5 | gooch.pixel | later | 150 | "
             "%s | within noise |", fig);
    contains(md, want);
    snprintf(want, sizeof want, "| 5 | bunny | gooch.pixel | 150 | %s | 1 "
             "gooch.vertex | within noise |  | 0.04 |  |", fig);
    contains(md, want);
    /* cel.texture: half the base's speed, an interval without 1 */
    q = ratio_of(dir, 3, 1, fig, sizeof fig);
    assert_true(q.has_ci && !npr_ratio_within_noise(&q));
    snprintf(want, sizeof want, "| cartoon, 4 levels | 80 | 0.91 | 3 | "
             "cel.texture | 2004 | 100 | %s |  |", fig);
    contains(md, want);
    /* pencil.bins: 4 rounds, no interval, and why */
    q = ratio_of(dir, 4, 1, fig, sizeof fig);
    assert_false(q.has_ci);
    snprintf(want, sizeof want, "| 4 | pencil.bins | 2004 | 50 | %s | 4 "
             "rounds in common; a 95%% interval needs 6 |", fig);
    contains(md, want);
    assert_null(strstr(md, "no reps.csv"));
    contains(md, "exact distribution of Wilcoxon's signed-rank statistic");
    free(md);

    /* the trade-off plot: ratios on a log axis with their intervals,
     * points labelled by variant */
    char *gp = report_file(dir, "plots/tradeoff-gooch.gp");
    contains(gp, "set logscale y\n");
    contains(gp, "using 1:2:3:4 with yerrorbars");
    q = ratio_of(dir, 5, 1, fig, sizeof fig);
    snprintf(want, sizeof want, "0.04 %.9g %.9g %.9g\n", q.ratio, q.lo,
             q.hi);
    contains(gp, want);
    snprintf(want, sizeof want, "set label 'pixel' at first 0.04, first "
             "%.9g", q.ratio);
    contains(gp, want);
    free(gp);
    /* pencil's: tone_err, against its 2004 variant */
    gp = report_file(dir, "plots/tradeoff-pencil.gp");
    contains(gp, "error: tone_err (against the target tone)");
    q = ratio_of(dir, 10, 4, fig, sizeof fig);
    snprintf(want, sizeof want, "0.12 %.9g", q.ratio);
    contains(gp, want);
    /* textures=5, which most pencil cells' labels show, is left off
     * their plot labels; what sets each apart stays */
    snprintf(want, sizeof want, "set label 'shader' at first 0.12, first "
             "%.9g", q.ratio);
    contains(gp, want);
    contains(gp, "set label 'shader levels=8' at first 0.11,");
    contains(gp, "set label 'shader textures=1' at first 0.125,");
    assert_null(strstr(gp, "textures=5"));
    free(gp);

    /* ratios.csv, in the run directory */
    char path[512], err[600];
    snprintf(path, sizeof path, "%s/ratios.csv", dir);
    npr_table t;
    assert_int_equal(npr_table_read(path, &t, err, sizeof err), 0);
    assert_int_equal(t.nrows, NROWS);
    int noise = npr_table_col(&t, "within_noise");
    int pairing = npr_table_col(&t, "pairing");
    assert_string_equal(t.rows[4][noise], "1");
    assert_string_equal(t.rows[4][pairing], "rounds");
    npr_table_free(&t);
}

static void report_fits_cost_against_triangles(void **state)
{
    (void)state;
    char dir[300];
    char *md = report_run(dir, sizeof dir, "scaling", 0);
    /* group, cells, x from, x to, b, r2, b (cpu_ms), r2 (cpu_ms) */
    contains(md, "| cel.pixel | 3 | 1000 | 100000 | 0.500 | 1.000 |  |  |");
    free(md);
}

static void report_marks_the_front_and_lists_problems(void **state)
{
    (void)state;
    char dir[300];
    char *md = report_run(dir, sizeof dir, "front", 0);
    /* cell, model, variant, fps, ratio, base, note, cpu ratio, error,
     * front (no cpu_ms in this reps.csv: no cpu ratio) */
    contains(md, "| 1 | bunny | gooch.vertex | 200 | 1.00 | 1 gooch.vertex "
                 "| the base cell |  | 0.02 | yes |");
    contains(md, "| 5 | bunny | gooch.pixel | 150 | 0.75 | 1 gooch.vertex "
                 "| no reps.csv: runs.csv's fps ratio, no interval |  | "
                 "0.04 |  |");
    contains(md, "NaN or infinite pixels (nan_pixels, must be 0): 5, in 1 "
                 "of the 12 cells that counted them.");
    contains(md, "| 5 | bunny | gooch.pixel | none | 5 |");
    contains(md, "| 9 | bunny | test.crash | none | crashed | signal 11 "
                 "(Segmentation fault) |");
    contains(md, "| 5 | bunny | gooch.pixel | none | a warning to read |");
    free(md);
}

static void report_table_holds_every_cell(void **state)
{
    (void)state;
    char dir[300];
    free(report_run(dir, sizeof dir, "cells", 0));
    char *html = report_file(dir, "index.html");
    contains(html, "<table class=\"cells\">");
    for (size_t k = 0; k < NROWS; k++) {
        char tr[600];
        snprintf(tr, sizeof tr, "<tr data-cell=\"%zu\"><td>%zu</td><td>%s"
                 "</td><td>%s</td><td>%s</td><td>512</td><td>512</td><td>%s"
                 "</td>", k + 1, k + 1, rows[k].model, rows[k].shade,
                 rows[k].lines, rows[k].fps);
        contains(html, tr);
    }
    free(html);
}

static void report_without_gnuplot_keeps_its_tables(void **state)
{
    (void)state;
    char dir[300];
    snprintf(dir, sizeof dir, "%s/nognuplot", tmp);
    write_run(dir);
    char *path = strdup(getenv("PATH") ? getenv("PATH") : "");
    setenv("PATH", "/nonexistent", 1);
    int rc = npr_report_write(dir, NULL, stderr);
    setenv("PATH", path, 1);
    free(path);
    assert_int_equal(rc, 0);
    char *md = report_file(dir, "summary.md");
    contains(md, "gnuplot was not found on PATH, so the plots were skipped");
    contains(md, "| cel.pixel | 3 | 1000 | 100000 | 0.500 | 1.000 |");
    free(md);
    assert_true(exists(dir, "plots/scaling-triangles.gp"));
    assert_false(exists(dir, "plots/scaling-triangles.svg"));

    /* with gnuplot (harness/setup.sh installs it): every plot drawn */
    assert_int_equal(npr_report_write(dir, NULL, stderr), 0);
    static const char *const plots[] = {"tradeoff-gooch", "tradeoff-cel",
                                        "scaling-triangles", "frametimes-1"};
    for (size_t k = 0; k < sizeof plots / sizeof *plots; k++) {
        char name[128];
        snprintf(name, sizeof name, "plots/%s.svg", plots[k]);
        if (!exists(dir, name))
            fail_msg("%s/report/%s was not drawn", dir, name);
        snprintf(name, sizeof name, "plots/%s.png", plots[k]);
        if (!exists(dir, name))
            fail_msg("%s/report/%s was not drawn", dir, name);
    }
    md = report_file(dir, "summary.md");
    assert_null(strstr(md, "gnuplot was not found"));
    contains(md, "![log-log, fitted power laws as lines]"
                 "(plots/scaling-triangles.svg)");
    free(md);
}

static void report_refuses_a_directory_without_runs(void **state)
{
    (void)state;
    char dir[300];
    snprintf(dir, sizeof dir, "%s/empty", tmp);
    mkdir(dir, 0777);
    char *argv[] = {dir};
    assert_int_equal(npr_report_main(1, argv), 2);
    char *none[] = {NULL};
    assert_int_equal(npr_report_main(0, none), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(report_holds_the_2004_table_as_ratios),
        cmocka_unit_test(report_shows_ratios_with_intervals),
        cmocka_unit_test(report_fits_cost_against_triangles),
        cmocka_unit_test(report_marks_the_front_and_lists_problems),
        cmocka_unit_test(report_table_holds_every_cell),
        cmocka_unit_test(report_without_gnuplot_keeps_its_tables),
        cmocka_unit_test(report_refuses_a_directory_without_runs),
    };
    return cmocka_run_group_tests(tests, make_tmp, NULL);
}
