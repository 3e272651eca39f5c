/*
 * Speed ratios to the base cell (results/ratios.c) on run directories
 * written here: runs.csv rows and reps.csv repetitions with known frame
 * times.
 *
 * Proves: with the machine's speed drifting across rounds, pairing by
 * round gives a narrower interval than the same repetitions unpaired; a
 * cell 30% slower than its base in every round gets a ratio near 1/1.3
 * with an interval that excludes 1, and cells alike get one that
 * includes it (within noise); too few rounds or repetitions give the
 * ratio without an interval and a note of how many are needed; the base
 * is the family's 2004 variant of the same model and size by default
 * (lines: the same shade= and faces= too; a composite of line variants of
 * several families: its shade= without lines), ratio_base= names another,
 * the spec
 * sharing most tokens wins a tie, a cell of the base variant is its own
 * base with ratio exactly 1, and a run without the base says so; cells of
 * different shards are never paired; a run without reps.csv gives the
 * fps ratio without an interval; npr_ratios_compute gives one entry per
 * runs.csv row in row order, and ratios.csv holds them; the cpu ratio
 * (reps.csv's cpu_ms) is paired or unpaired as the fps ratio is, leaves
 * out repetitions without cpu_ms, tells apart cells whose frame times do
 * not differ, and is absent where reps.csv has no cpu_ms.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "csv.h"
#include "ratios.h"
#include "runs_csv.h"
#include "table.h"
#include "runs_test.h"
#include "tmp_test.h"

static char tmp[256];

/* The group setup: the directory that this file's tests write in. */
static int make_tmp(void **state)
{
    (void)state;
    return tmp_test_make(tmp, sizeof tmp, NPR_TEST_TMP, "ratios");
}

typedef struct fcell {
    long cell;
    const char *model, *shade, *lines, *faces;
    const char *size;   /* "512x512" */
    const char *extra;  /* appended to the spec, or "" */
    const char *fps;    /* runs.csv's fps */
    const char *status; /* NULL: ok */
} fcell;

static void make_dir(char *dir, size_t n, const char *name)
{
    snprintf(dir, n, "%s/%s", tmp, name);
    mkdir(dir, 0777);
}

static void write_runs(const char *dir, const fcell *c, size_t n)
{
    FILE *f = runs_test_create(dir);
    for (size_t k = 0; k < n; k++) {
        const char *v[NPR_RUNS_COLUMN_COUNT];
        char cell[16], spec[600], w[16], h[16];
        snprintf(cell, sizeof cell, "%ld", c[k].cell);
        snprintf(w, sizeof w, "%.*s", (int)strcspn(c[k].size, "x"),
                 c[k].size);
        snprintf(h, sizeof h, "%s", strchr(c[k].size, 'x') + 1);
        snprintf(spec, sizeof spec,
                 "model=%s:shade=%s:lines=%s:faces=%s:backend=egl:size=%s:"
                 "samples=0:frames=40%s",
                 c[k].model, c[k].shade, c[k].lines, c[k].faces, c[k].size,
                 c[k].extra);
        runs_test_row(v, c[k].model, c[k].shade, c[k].lines, w, h);
        v[NPR_RUNS_COL_cell] = cell;
        v[NPR_RUNS_COL_samples] = "0";
        v[NPR_RUNS_COL_fps] = c[k].fps;
        v[NPR_RUNS_COL_spec] = spec;
        v[NPR_RUNS_COL_status] = c[k].status ? c[k].status : "ok";
        assert_int_equal(npr_csv_write_row(f, v, NPR_RUNS_COLUMN_COUNT), 0);
    }
    fclose(f);
}

/* reps.csv, with a shard column when shard is set. */
static FILE *reps_open(const char *dir, int shard)
{
    char path[600];
    snprintf(path, sizeof path, "%s/reps.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "cell,repetition,round,start_s,frames,median_ms,fps%s\n",
            shard ? ",shard" : "");
    return f;
}

/* One repetition; round 0 writes the field empty (--sequential), shard 0
 * leaves the column out. */
static void rep(FILE *f, long cell, int r, int round, double ms, int shard)
{
    char rs[16] = "", ss[16] = "";
    if (round)
        snprintf(rs, sizeof rs, "%d", round);
    if (shard)
        snprintf(ss, sizeof ss, ",%d", shard);
    fprintf(f, "%ld,%d,%s,%d,40,%.9g,%.9g%s\n", cell, r, rs, r, ms,
            1000.0 / ms, ss);
}

static npr_ratio_run *open_run(const char *dir)
{
    npr_ratio_run *run;
    char err[600];
    if (npr_ratio_run_read(dir, &run, err, sizeof err) != 0)
        fail_msg("%s", err);
    return run;
}

static void note_has(const npr_ratio *r, const char *what)
{
    if (!strstr(r->note, what))
        fail_msg("cell %ld's note \"%s\" lacks \"%s\"", r->cell, r->note,
                 what);
}

/* Two bunny cells: gooch.vertex (1, the base) and gooch.pixel (2). */
static const fcell pair_cells[] = {
    {1, "bunny", "gooch.vertex", "none", "on", "512x512", "", "100", NULL},
    {2, "bunny", "gooch.pixel", "none", "on", "512x512", "", "90", NULL},
};

/* The machine's speed in round r of 8: 40% slower by the last round. */
static double drift(int r)
{
    return 1.0 + 0.4 * (r - 1) / 7.0;
}

/* A few percent of noise that differs between the two cells of a round. */
static double wobble(int r)
{
    static const double w[] = {1.01, 0.99, 1.02, 0.985, 1.0, 1.015, 0.995,
                               1.005};
    return w[(r - 1) % 8];
}

/* 8 rounds of the two cells: the base at 10 ms, cell 2 `slower` times
 * that, both with the drift; round numbers unless sequential. */
static void write_pair(const char *dir, double slower, int sequential)
{
    write_runs(dir, pair_cells, 2);
    FILE *f = reps_open(dir, 0);
    for (int r = 1; r <= 8; r++) {
        int round = sequential ? 0 : r;
        rep(f, 1, r, round, 10.0 * drift(r), 0);
        rep(f, 2, r, round, 10.0 * slower * drift(r) * wobble(r), 0);
    }
    fclose(f);
}

static void pairing_by_round_narrows_the_interval(void **state)
{
    (void)state;
    char paired[400], unpaired[400];
    make_dir(paired, sizeof paired, "drift-rounds");
    make_dir(unpaired, sizeof unpaired, "drift-sequential");
    write_pair(paired, 1.1, 0);
    write_pair(unpaired, 1.1, 1);
    npr_ratio_run *a = open_run(paired), *b = open_run(unpaired);
    npr_ratio rp, ru;
    assert_int_equal(npr_ratio_of(a, 2, &rp), 0);
    assert_int_equal(npr_ratio_of(b, 2, &ru), 0);
    assert_int_equal(rp.base_cell, 1);
    assert_int_equal(rp.pairing, NPR_PAIRING_ROUNDS);
    assert_int_equal(rp.n, 8);
    assert_int_equal(ru.pairing, NPR_PAIRING_UNPAIRED);
    note_has(&ru, "unpaired: a --sequential run");
    assert_true(rp.has_ci && ru.has_ci);
    /* the drift of 40% is far wider than the 1.1 between the cells: only
     * pairing sees through it */
    assert_true(rp.hi / rp.lo < ru.hi / ru.lo);
    assert_true(rp.hi < 1.0);
    assert_true(npr_ratio_within_noise(&ru));
    assert_true(fabs(rp.ratio - 1 / 1.1) < 0.01);
    npr_ratio_run_free(a);
    npr_ratio_run_free(b);
}

static void a_cell_30_percent_slower_excludes_1(void **state)
{
    (void)state;
    char dir[400];
    make_dir(dir, sizeof dir, "slower");
    write_pair(dir, 1.3, 0);
    npr_ratio_run *run = open_run(dir);
    npr_ratio r;
    assert_int_equal(npr_ratio_of(run, 2, &r), 0);
    assert_true(r.has_ratio && r.has_ci);
    assert_true(fabs(r.ratio - 0.77) < 0.01);
    assert_true(r.lo <= r.ratio && r.ratio <= r.hi);
    assert_true(r.hi < 1.0);
    assert_false(npr_ratio_within_noise(&r));
    assert_true(r.p < 0.05);
    assert_string_equal(r.note, "");
    /* the base's own ratio: exactly 1 */
    npr_ratio b;
    assert_int_equal(npr_ratio_of(run, 1, &b), 0);
    assert_int_equal(b.base_cell, 1);
    assert_true(b.has_ratio && b.ratio == 1.0);
    assert_false(b.has_ci);
    npr_ratio_run_free(run);
}

static void cells_alike_are_within_noise(void **state)
{
    (void)state;
    char dir[400];
    make_dir(dir, sizeof dir, "alike");
    write_pair(dir, 1.0, 0);
    npr_ratio_run *run = open_run(dir);
    npr_ratio r;
    assert_int_equal(npr_ratio_between(run, 2, 1, &r), 0);
    assert_int_equal(r.pairing, NPR_PAIRING_ROUNDS);
    assert_true(r.has_ci);
    assert_true(r.lo < 1.0 && r.hi > 1.0);
    assert_true(npr_ratio_within_noise(&r));
    npr_ratio_run_free(run);
}

static void too_few_repetitions_give_no_interval(void **state)
{
    (void)state;
    char dir[400], seq[400];
    make_dir(dir, sizeof dir, "few-rounds");
    write_runs(dir, pair_cells, 2);
    FILE *f = reps_open(dir, 0);
    for (int r = 1; r <= 5; r++) {
        rep(f, 1, r, r, 10.0 * drift(r), 0);
        rep(f, 2, r, r, 13.0 * drift(r), 0);
    }
    fclose(f);
    npr_ratio_run *run = open_run(dir);
    npr_ratio q;
    assert_int_equal(npr_ratio_of(run, 2, &q), 0);
    assert_int_equal(q.pairing, NPR_PAIRING_ROUNDS);
    assert_int_equal(q.n, 5);
    assert_true(q.has_ratio);
    assert_true(fabs(q.ratio - 1 / 1.3) < 1e-9);
    assert_false(q.has_ci);
    assert_true(isnan(q.lo) && isnan(q.hi));
    assert_false(npr_ratio_within_noise(&q));
    note_has(&q, "5 rounds in common; a 95% interval needs 6");
    npr_ratio_run_free(run);

    /* unpaired: 3 repetitions a side (3 against 5 would have one) */
    make_dir(seq, sizeof seq, "few-reps");
    write_runs(seq, pair_cells, 2);
    f = reps_open(seq, 0);
    for (int r = 1; r <= 3; r++)
        rep(f, 1, r, 0, 10.0 * wobble(r), 0);
    for (int r = 1; r <= 3; r++)
        rep(f, 2, r, 0, 13.0 * wobble(r + 3), 0);
    fclose(f);
    run = open_run(seq);
    assert_int_equal(npr_ratio_of(run, 2, &q), 0);
    assert_int_equal(q.pairing, NPR_PAIRING_UNPAIRED);
    assert_int_equal(q.n, 3);
    assert_true(q.has_ratio);
    assert_false(q.has_ci);
    note_has(&q, "3 and 3 repetitions; a 95% interval needs 4 a side");
    npr_ratio_run_free(run);
}

static void the_base_is_chosen_by_the_rules(void **state)
{
    (void)state;
    static const fcell cells[] = {
        {1, "bunny", "gooch.vertex", "none", "on", "512x512", ":light=camera",
         "200", NULL},
        {2, "bunny", "gooch.pixel", "none", "on", "512x512", ":light=fixed",
         "150", NULL},
        {3, "bunny", "gooch.vertex", "none", "on", "512x512", ":light=fixed",
         "190", NULL},
        /* ratio_base=gooch.pixel: against cell 2 */
        {4, "bunny", "gooch.vertex", "none", "on", "512x512",
         ":ratio_base=gooch.pixel:light=fixed", "195", NULL},
        /* another size: no gooch.vertex of its own */
        {5, "bunny", "gooch.pixel", "none", "on", "256x256", "", "400", NULL},
        /* cel: against cel.texture; cel's own base= colour is no
         * ratio_base= */
        {6, "bunny", "cel.texture", "none", "on", "512x512",
         ":base=#e07a30", "180", NULL},
        {7, "bunny", "cel.pixel", "none", "on", "512x512", ":base=#e07a30",
         "170", NULL},
        /* lines: silhouette.cached with the same shade= and faces= */
        {8, "bunny", "none", "silhouette.cached", "on", "512x512", "", "300",
         NULL},
        {9, "bunny", "none", "silhouette.cached", "off", "512x512", "", "320",
         NULL},
        {10, "bunny", "none", "silhouette.perframe", "off", "512x512", "",
         "250", NULL},
        /* a shading cell of silhouette.cached's model is not a line base */
        {11, "bunny", "gooch.vertex", "silhouette.perframe", "on", "512x512",
         "", "120", NULL},
        /* a family without a 2004 variant */
        {12, "bunny", "test.clear", "none", "on", "512x512", "", "900", NULL},
        /* a base that failed is no base */
        {13, "sphere", "gooch.vertex", "none", "on", "512x512", "", "",
         "crashed"},
        {14, "sphere", "gooch.pixel", "none", "on", "512x512", "", "500",
         NULL},
        /* lines over shading, ratio_base= naming the shading: against the
         * cell of that shading without lines (cell 3, which shares
         * light=fixed), what the lines cost */
        {15, "bunny", "gooch.vertex", "silhouette.tree+silhouette.cached",
         "on", "512x512", ":ratio_base=gooch.vertex:light=fixed", "150",
         NULL},
    };
    char dir[400];
    make_dir(dir, sizeof dir, "bases");
    write_runs(dir, cells, sizeof cells / sizeof *cells);
    npr_ratio_run *run = open_run(dir);
    assert_false(npr_ratio_run_has_reps(run));
    char v[64];
    /* cell 2 light=fixed: cell 3 shares more of its spec than cell 1 */
    assert_int_equal(npr_ratio_base_of(run, 2, v, sizeof v), 3);
    assert_string_equal(v, "gooch.vertex");
    assert_int_equal(npr_ratio_base_of(run, 1, v, sizeof v), 1);
    assert_int_equal(npr_ratio_base_of(run, 3, v, sizeof v), 3);
    assert_int_equal(npr_ratio_base_of(run, 4, v, sizeof v), 2);
    assert_string_equal(v, "gooch.pixel");
    assert_int_equal(npr_ratio_base_of(run, 5, v, sizeof v), 0);
    assert_int_equal(npr_ratio_base_of(run, 7, v, sizeof v), 6);
    assert_string_equal(v, "cel.texture");
    assert_int_equal(npr_ratio_base_of(run, 10, v, sizeof v), 9);
    assert_string_equal(v, "silhouette.cached");
    assert_int_equal(npr_ratio_base_of(run, 11, v, sizeof v), 0);
    assert_int_equal(npr_ratio_base_of(run, 12, v, sizeof v), 0);
    assert_string_equal(v, "");
    assert_int_equal(npr_ratio_base_of(run, 14, v, sizeof v), 0);
    assert_int_equal(npr_ratio_base_of(run, 15, v, sizeof v), 3);
    assert_string_equal(v, "gooch.vertex");

    npr_ratio r;
    assert_int_equal(npr_ratio_of(run, 5, &r), 0);
    assert_false(r.has_ratio);
    note_has(&r, "no base: no ok gooch.vertex cell");
    assert_int_equal(npr_ratio_of(run, 12, &r), 0);
    assert_false(r.has_ratio);
    note_has(&r, "no 2004 variant");
    assert_int_equal(npr_ratio_of(run, 13, &r), 0);
    assert_false(r.has_ratio);
    note_has(&r, "crashed");
    /* without reps.csv: runs.csv's fps over the base's, no interval */
    assert_int_equal(npr_ratio_of(run, 4, &r), 0);
    assert_true(r.has_ratio);
    assert_true(fabs(r.ratio - 195.0 / 150.0) < 1e-12);
    assert_false(r.has_ci);
    assert_int_equal(r.pairing, NPR_PAIRING_NONE);
    note_has(&r, "no reps.csv");
    npr_ratio_run_free(run);
}

/* A composite's families: silhouette and, standing in for a second lines
 * family (results/ does not check kinds), the test family. */
static void a_composite_is_timed_against_its_shading_alone(void **state)
{
    (void)state;
    static const fcell cells[] = {
        {1, "bunny", "gooch.vertex", "none", "on", "512x512", "", "200", NULL},
        {2, "bunny", "gooch.vertex", "silhouette.cached", "on", "512x512", "",
         "150", NULL},
        {3, "bunny", "gooch.vertex", "silhouette.tree+test.screen", "on",
         "512x512", "", "120", NULL},
        /* lines only: no cell without lines draws its shading */
        {4, "bunny", "none", "silhouette.tree+test.screen", "off", "512x512",
         "", "300", NULL},
        /* two line variants of one family: that family's base */
        {5, "bunny", "gooch.vertex", "silhouette.tree+silhouette.image", "on",
         "512x512", "", "130", NULL},
    };
    char dir[400];
    make_dir(dir, sizeof dir, "composite");
    write_runs(dir, cells, sizeof cells / sizeof *cells);
    npr_ratio_run *run = open_run(dir);
    char v[64];
    assert_int_equal(npr_ratio_base_of(run, 3, v, sizeof v), 1);
    assert_string_equal(v, "gooch.vertex");
    assert_int_equal(npr_ratio_base_of(run, 4, v, sizeof v), 0);
    assert_string_equal(v, "");
    assert_int_equal(npr_ratio_base_of(run, 5, v, sizeof v), 2);
    assert_string_equal(v, "silhouette.cached");
    npr_ratio r;
    assert_int_equal(npr_ratio_of(run, 3, &r), 0);
    assert_true(fabs(r.ratio - 120.0 / 200.0) < 1e-12);
    npr_ratio_run_free(run);
}

static void shards_are_never_paired(void **state)
{
    (void)state;
    char dir[400];
    make_dir(dir, sizeof dir, "shards");
    static const fcell cells[] = {
        {1, "bunny", "gooch.vertex", "none", "on", "512x512", "", "100", NULL},
        {2, "bunny", "gooch.pixel", "none", "on", "512x512", "", "90", NULL},
        {3, "bunny", "gooch.pixel", "none", "on", "512x512", ":light=fixed",
         "90", NULL},
    };
    write_runs(dir, cells, 3);
    FILE *f = reps_open(dir, 1);
    for (int r = 1; r <= 8; r++) {
        rep(f, 1, r, r, 10.0 * drift(r), 1);
        rep(f, 3, r, r, 11.0 * drift(r) * wobble(r), 1);
    }
    for (int r = 1; r <= 8; r++)
        rep(f, 2, r, r, 11.0 * drift(r) * wobble(r), 2);
    fclose(f);
    npr_ratio_run *run = open_run(dir);
    npr_ratio a, b;
    assert_int_equal(npr_ratio_of(run, 2, &a), 0);
    assert_int_equal(npr_ratio_of(run, 3, &b), 0);
    assert_int_equal(a.pairing, NPR_PAIRING_UNPAIRED);
    note_has(&a, "shards 2 and 1");
    assert_int_equal(b.pairing, NPR_PAIRING_ROUNDS);
    npr_ratio_run_free(run);
}

static void every_row_gets_a_ratio_and_ratios_csv_holds_them(void **state)
{
    (void)state;
    char dir[400];
    make_dir(dir, sizeof dir, "all");
    /* rows out of cell order, as an interleaved run may write them */
    static const fcell cells[] = {
        {2, "bunny", "gooch.pixel", "none", "on", "512x512", "", "90", NULL},
        {3, "bunny", "test.clear", "none", "on", "512x512", "", "900", NULL},
        {1, "bunny", "gooch.vertex", "none", "on", "512x512", "", "100", NULL},
    };
    write_runs(dir, cells, 3);
    FILE *f = reps_open(dir, 0);
    for (int r = 1; r <= 8; r++) {
        rep(f, 1, r, r, 10.0 * drift(r), 0);
        rep(f, 2, r, r, 10.0 * drift(r) * wobble(r), 0);
        rep(f, 3, r, r, 1.0 * drift(r), 0);
    }
    fclose(f);
    npr_ratio *r;
    size_t n;
    char err[600];
    if (npr_ratios_compute(dir, &r, &n, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(n, 3);
    assert_int_equal(r[0].cell, 2);
    assert_int_equal(r[1].cell, 3);
    assert_int_equal(r[2].cell, 1);
    assert_int_equal(r[0].base_cell, 1);
    assert_true(npr_ratio_within_noise(&r[0]));
    assert_false(r[1].has_ratio);
    assert_true(r[2].ratio == 1.0);
    if (npr_ratios_write(dir, r, n, err, sizeof err) != 0)
        fail_msg("%s", err);

    char path[600];
    snprintf(path, sizeof path, "%s/ratios.csv", dir);
    npr_table t;
    assert_int_equal(npr_table_read(path, &t, err, sizeof err), 0);
    static const char *const cols[] = {
        "cell",  "base_cell",   "base_variant", "pairing",      "n",
        "ratio", "ratio_ci_lo", "ratio_ci_hi",  "within_noise", "note",
        "cpu_n", "cpu_ratio",   "cpu_ratio_ci_lo", "cpu_ratio_ci_hi"};
    assert_int_equal(t.ncols, 14);
    for (int c = 0; c < 14; c++)
        assert_string_equal(t.header[c], cols[c]);
    assert_int_equal(t.nrows, 3);
    char want[64];
    assert_string_equal(t.rows[0][0], "2");
    assert_string_equal(t.rows[0][1], "1");
    assert_string_equal(t.rows[0][2], "gooch.vertex");
    assert_string_equal(t.rows[0][3], "rounds");
    assert_string_equal(t.rows[0][4], "8");
    snprintf(want, sizeof want, "%.4f", r[0].ratio);
    assert_string_equal(t.rows[0][5], want);
    snprintf(want, sizeof want, "%.4f", r[0].lo);
    assert_string_equal(t.rows[0][6], want);
    snprintf(want, sizeof want, "%.4f", r[0].hi);
    assert_string_equal(t.rows[0][7], want);
    assert_string_equal(t.rows[0][8], "1");
    /* no base: the ratio's fields empty, the note says why */
    assert_string_equal(t.rows[1][1], "");
    assert_string_equal(t.rows[1][5], "");
    assert_string_equal(t.rows[1][8], "");
    assert_string_equal(t.rows[1][9], r[1].note);
    assert_string_equal(t.rows[2][5], "1.0000");
    /* a reps.csv without cpu_ms: no cpu ratio, its fields empty */
    assert_false(r[0].has_cpu);
    assert_string_equal(t.rows[0][10], "");
    assert_string_equal(t.rows[0][11], "");
    npr_table_free(&t);
    free(r);
}

/* reps.csv with the cpu_ms column, as nprbench writes it. */
static FILE *reps_cpu_open(const char *dir)
{
    char path[600];
    snprintf(path, sizeof path, "%s/reps.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "cell,repetition,round,start_s,frames,median_ms,fps,cpu_ms\n");
    return f;
}

/* One repetition with its cpu_ms; cpu <= 0 writes the field empty. */
static void rep_cpu(FILE *f, long cell, int r, int round, double ms,
                    double cpu)
{
    char rs[16] = "", cs[32] = "";
    if (round)
        snprintf(rs, sizeof rs, "%d", round);
    if (cpu > 0)
        snprintf(cs, sizeof cs, "%.9g", cpu);
    fprintf(f, "%ld,%d,%s,%d,40,%.9g,%.9g,%s\n", cell, r, rs, r, ms,
            1000.0 / ms, cs);
}

/* Two line cells: silhouette.cached (1, the base) and silhouette.tree
 * (2), whose frame times are alike (the frame is mostly drawing) but
 * whose CPU stage is 3 times faster; the machine drifts by 40%. */
static const fcell line_cells[] = {
    {1, "bumpy", "none", "silhouette.cached", "off", "512x512", "", "100",
     NULL},
    {2, "bumpy", "none", "silhouette.tree", "off", "512x512", "", "100",
     NULL},
};

static void write_cpu_pair(const char *dir, int sequential, int gap)
{
    write_runs(dir, line_cells, 2);
    FILE *f = reps_cpu_open(dir);
    for (int r = 1; r <= 8; r++) {
        int round = sequential ? 0 : r;
        rep_cpu(f, 1, r, round, 10.0 * drift(r) * wobble(r),
                1.5 * drift(r));
        /* gap: round 3's tree repetition has no cpu_ms */
        rep_cpu(f, 2, r, round, 10.0 * drift(r) * wobble(9 - r),
                gap && r == 3 ? 0.0 : 0.5 * drift(r) * wobble(r));
    }
    fclose(f);
}

static void the_cpu_ratio_is_paired_as_the_fps_ratio_is(void **state)
{
    (void)state;
    char dir[400], seq[400], gap[400];
    make_dir(dir, sizeof dir, "cpu-rounds");
    make_dir(seq, sizeof seq, "cpu-sequential");
    make_dir(gap, sizeof gap, "cpu-gap");
    write_cpu_pair(dir, 0, 0);
    write_cpu_pair(seq, 1, 0);
    write_cpu_pair(gap, 0, 1);
    npr_ratio_run *a = open_run(dir), *b = open_run(seq), *c = open_run(gap);
    npr_ratio rp, ru, rg, base;
    assert_int_equal(npr_ratio_of(a, 2, &rp), 0);
    assert_int_equal(npr_ratio_of(b, 2, &ru), 0);
    assert_int_equal(npr_ratio_of(c, 2, &rg), 0);
    assert_int_equal(rp.base_cell, 1);
    /* the frame times tell nothing apart; the CPU stage does */
    assert_true(npr_ratio_within_noise(&rp));
    assert_true(rp.has_cpu && rp.has_cpu_ci);
    assert_int_equal(rp.cpu_n, 8);
    assert_true(fabs(rp.cpu_ratio - 3.0) < 0.05);
    assert_true(rp.cpu_lo <= rp.cpu_ratio && rp.cpu_ratio <= rp.cpu_hi);
    assert_true(rp.cpu_lo > 2.8 && rp.cpu_hi < 3.2);
    /* unpaired, the 40% drift is in the interval: wider, still above 1 */
    assert_int_equal(ru.pairing, NPR_PAIRING_UNPAIRED);
    assert_true(ru.has_cpu && ru.has_cpu_ci);
    assert_int_equal(ru.cpu_n, 8);
    assert_true(ru.cpu_hi / ru.cpu_lo > rp.cpu_hi / rp.cpu_lo);
    assert_true(ru.cpu_lo > 1.0);
    /* a round whose repetition has no cpu_ms is left out of the cpu
     * ratio only */
    assert_int_equal(rg.n, 8);
    assert_int_equal(rg.cpu_n, 7);
    assert_true(rg.has_cpu_ci);
    assert_true(fabs(rg.cpu_ratio - 3.0) < 0.05);
    /* the base's own: exactly 1, no interval */
    assert_int_equal(npr_ratio_of(a, 1, &base), 0);
    assert_true(base.has_cpu && base.cpu_ratio == 1.0);
    assert_false(base.has_cpu_ci);
    char fig[64];
    npr_ratio_cpu_text(&rp, fig, sizeof fig);
    char want[64];
    snprintf(want, sizeof want, "%.2f [%.2f, %.2f]", rp.cpu_ratio,
             rp.cpu_lo, rp.cpu_hi);
    assert_string_equal(fig, want);
    npr_ratio_run_free(a);
    npr_ratio_run_free(b);
    npr_ratio_run_free(c);
}

static void too_few_cpu_values_give_no_cpu_interval(void **state)
{
    (void)state;
    char dir[400];
    make_dir(dir, sizeof dir, "cpu-few");
    write_runs(dir, line_cells, 2);
    FILE *f = reps_cpu_open(dir);
    for (int r = 1; r <= 8; r++) {
        /* the tree's cpu_ms in 5 rounds only: the fps ratio has its
         * interval, the cpu ratio has none */
        rep_cpu(f, 1, r, r, 10.0 * drift(r), 1.5 * drift(r));
        rep_cpu(f, 2, r, r, 12.0 * drift(r), r <= 5 ? 0.5 * drift(r) : 0.0);
    }
    fclose(f);
    npr_ratio_run *run = open_run(dir);
    npr_ratio q;
    assert_int_equal(npr_ratio_of(run, 2, &q), 0);
    assert_true(q.has_ci);
    assert_int_equal(q.cpu_n, 5);
    assert_true(q.has_cpu);
    assert_false(q.has_cpu_ci);
    assert_true(fabs(q.cpu_ratio - 3.0) < 1e-9);
    assert_true(isnan(q.cpu_lo) && isnan(q.cpu_hi));
    char fig[64];
    npr_ratio_cpu_text(&q, fig, sizeof fig);
    assert_string_equal(fig, "3.00");
    npr_ratio_run_free(run);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pairing_by_round_narrows_the_interval),
        cmocka_unit_test(a_cell_30_percent_slower_excludes_1),
        cmocka_unit_test(cells_alike_are_within_noise),
        cmocka_unit_test(too_few_repetitions_give_no_interval),
        cmocka_unit_test(the_base_is_chosen_by_the_rules),
        cmocka_unit_test(a_composite_is_timed_against_its_shading_alone),
        cmocka_unit_test(shards_are_never_paired),
        cmocka_unit_test(every_row_gets_a_ratio_and_ratios_csv_holds_them),
        cmocka_unit_test(the_cpu_ratio_is_paired_as_the_fps_ratio_is),
        cmocka_unit_test(too_few_cpu_values_give_no_cpu_interval),
    };
    return cmocka_run_group_tests(tests, make_tmp, NULL);
}
