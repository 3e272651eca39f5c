/*
 * RFC 4180 CSV: what npr_csv_write_row writes, npr_csv_read_row reads back
 * byte for byte (commas, quotes, CR, LF and empty fields included); the
 * writer quotes exactly the fields that need it; CRLF files read like LF
 * files; an unterminated quoted field is an error; end of file is 0.
 * The run-directory reader built on it (run_dir.h) skips blank lines,
 * streams frames.csv with each frame's cell, repetition and time, names
 * the row of a bad field, and tells a missing frames.csv from an empty one.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#include "csv.h"
#include "run_dir.h"
#include "runs_metrics.h"

/* A tmpfile() holding exactly text, rewound. */
static FILE *file_with(const char *text)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, strlen(text), f), strlen(text));
    rewind(f);
    return f;
}

/* The whole content of f, from its start, into buf. */
static void slurp(FILE *f, char *buf, size_t n)
{
    rewind(f);
    size_t got = fread(buf, 1, n - 1, f);
    buf[got] = '\0';
    rewind(f);
}

/* Reads one row and asserts it is exactly the n fields of want. */
static void assert_row(FILE *f, const char *const *want, int n)
{
    char **got = NULL;
    assert_int_equal(npr_csv_read_row(f, &got), n);
    assert_non_null(got);
    for (int i = 0; i < n; i++)
        assert_string_equal(got[i], want[i]);
    npr_csv_free_row(got, n);
}

static void rows_with_commas_quotes_newlines_and_empties_round_trip(
    void **state)
{
    const char *const row1[] = {"plain", "a,b", "say \"hi\"", "two\nlines",
                                "", "cr\r\nlf", "\"", ",", ""};
    const char *const row2[] = {"", "", ""};
    const char *const row3[] = {"last"};
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(npr_csv_write_row(f, row1, 9), 0);
    assert_int_equal(npr_csv_write_row(f, row2, 3), 0);
    assert_int_equal(npr_csv_write_row(f, row3, 1), 0);
    rewind(f);
    assert_row(f, row1, 9);
    assert_row(f, row2, 3);
    assert_row(f, row3, 1);
    char **fields = (char **)1;
    assert_int_equal(npr_csv_read_row(f, &fields), 0);
    assert_null(fields);
    fclose(f);
}

static void writer_quotes_only_fields_that_need_it(void **state)
{
    const char *const row[] = {"x", "a,b", "q\"q", "", NULL, "n\nl"};
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(npr_csv_write_row(f, row, 6), 0);
    char buf[256];
    slurp(f, buf, sizeof buf);
    /* a NULL field is written as empty */
    assert_string_equal(buf, "x,\"a,b\",\"q\"\"q\",,,\"n\nl\"\n");
    fclose(f);
}

static void crlf_line_ends_read_like_lf(void **state)
{
    FILE *f = file_with("id,name,fps\r\n1,\"gooch, vertex\",59.9\r\n"
                        "2,,60\r\n");
    const char *const header[] = {"id", "name", "fps"};
    const char *const r1[] = {"1", "gooch, vertex", "59.9"};
    const char *const r2[] = {"2", "", "60"};
    assert_row(f, header, 3);
    assert_row(f, r1, 3);
    assert_row(f, r2, 3);
    char **fields;
    assert_int_equal(npr_csv_read_row(f, &fields), 0);
    fclose(f);
}

static void last_row_without_newline_is_read_then_eof(void **state)
{
    FILE *f = file_with("a,b\nc,\"d\"");
    const char *const r1[] = {"a", "b"};
    const char *const r2[] = {"c", "d"};
    assert_row(f, r1, 2);
    assert_row(f, r2, 2);
    char **fields;
    assert_int_equal(npr_csv_read_row(f, &fields), 0);
    assert_int_equal(npr_csv_read_row(f, &fields), 0);
    fclose(f);
}

static void empty_file_is_eof(void **state)
{
    FILE *f = file_with("");
    char **fields = (char **)1;
    assert_int_equal(npr_csv_read_row(f, &fields), 0);
    assert_null(fields);
    fclose(f);
}

static void unterminated_quoted_field_is_an_error(void **state)
{
    FILE *f = file_with("ok,\"never closed\nstill, inside");
    char **fields = (char **)1;
    assert_int_equal(npr_csv_read_row(f, &fields), -1);
    assert_null(fields);
    fclose(f);
}

/* runs.csv's metric columns format as the table says, leave unmeasured
 * ones empty, and parse back to the same text. */
/* A fresh run directory under the working directory holding runs.csv and,
 * when frames is not NULL, frames.csv with that text. */
static void run_dir_with(char *dir, size_t n, const char *name,
                         const char *runs, const char *frames)
{
    snprintf(dir, n, "run_dir_%s", name);
    mkdir(dir, 0777);
    char p[256];
    snprintf(p, sizeof p, "%s/runs.csv", dir);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs(runs, f);
    fclose(f);
    snprintf(p, sizeof p, "%s/frames.csv", dir);
    remove(p);
    if (frames) {
        f = fopen(p, "w");
        assert_non_null(f);
        fputs(frames, f);
        fclose(f);
    }
}

typedef struct frames_seen {
    long cell[8];
    int rep[8];
    double ms[8];
    int n;
} frames_seen;

static int see_frame(void *ctx, const npr_run_frame *fr)
{
    frames_seen *s = ctx;
    if (s->n == 8)
        return 7;
    s->cell[s->n] = fr->cell;
    s->rep[s->n] = fr->rep;
    s->ms[s->n++] = fr->ms;
    return 0;
}

static void run_dir_reads_rows_and_streams_frames(void **state)
{
    (void)state;
    char dir[128], err[512];
    run_dir_with(dir, sizeof dir, "good",
                 "cell,spec,status\n2,model=sphere,ok\n\n7,model=cube,"
                 "error\n",
                 "cell,repetition,frame,ms\n2,0,0,1.5\n\n7,3,1,20\n");
    npr_run_dir d;
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(d.t.nrows, 2); /* the blank line is skipped */
    assert_int_equal(npr_run_dir_cell(&d, 1), 7);
    assert_string_equal(npr_run_dir_get(&d, 1, NPR_RUNS_COL_spec),
                        "model=cube");
    assert_string_equal(npr_run_dir_get(&d, 0, NPR_RUNS_COL_fps), "");
    assert_null(d.env);
    frames_seen s = {0};
    assert_int_equal(npr_run_dir_frames(&d, see_frame, &s, err, sizeof err),
                     0);
    assert_int_equal(s.n, 2);
    assert_int_equal(s.cell[0], 2);
    assert_int_equal(s.rep[1], 3);
    assert_true(s.ms[0] == 1.5 && s.ms[1] == 20.0);
    assert_int_equal(npr_run_dir_read_reps(&d, err, sizeof err), 0);
    assert_false(d.has_reps);
    npr_run_dir_close(&d);

    run_dir_with(dir, sizeof dir, "bad", "cell,spec,status\nx,a,ok\n",
                 "cell,repetition,frame,ms\n1,0,0,1\n1,0,1,-2\n");
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(npr_run_dir_cell(&d, 0), -1);
    s.n = 0;
    assert_int_equal(npr_run_dir_frames(&d, see_frame, &s, err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "frames.csv: line 3: ms '-2' is not a "
                                "positive number"));
    assert_int_equal(s.n, 1);
    npr_run_dir_close(&d);

    run_dir_with(dir, sizeof dir, "none", "cell\n1\n", NULL);
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(npr_run_dir_frames(&d, see_frame, &s, err, sizeof err),
                     1);
    npr_run_dir_close(&d);
    assert_int_equal(npr_run_dir_open("run_dir_absent", &d, err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "run_dir_absent/runs.csv"));
}

static void metrics_format_and_parse_back(void **state)
{
    (void)state;
    npr_runs_metrics m, back;
    memset(&m, 0, sizeof m);
    m.fps = 123.4567, m.has_fps = 1;
    m.ft_median_ms = 8.14579, m.has_ft_median_ms = 1;
    m.gpu_bytes = 123456789, m.has_gpu_bytes = 1;
    m.psnr_ref = 41.25, m.has_psnr_ref = 1;
    m.nan_pixels = 3, m.has_nan_pixels = 1;
    char text[NPR_RUNS_COLUMN_COUNT][NPR_RUNS_METRIC_TEXT];
    const char *v[NPR_RUNS_COLUMN_COUNT] = {0};
    npr_runs_metrics_format(&m, text, v);
    assert_string_equal(v[NPR_RUNS_COL_fps], "123.457");
    assert_string_equal(v[NPR_RUNS_COL_ft_median_ms], "8.1458");
    assert_string_equal(v[NPR_RUNS_COL_gpu_bytes], "123456789");
    assert_string_equal(v[NPR_RUNS_COL_psnr_ref], "41.250");
    assert_string_equal(v[NPR_RUNS_COL_nan_pixels], "3");
    assert_null(v[NPR_RUNS_COL_flicker]);
    assert_null(v[NPR_RUNS_COL_cpu_ms]);
    npr_runs_column bad = NPR_RUNS_COLUMN_COUNT;
    assert_int_equal(npr_runs_metrics_parse(v, &back, &bad), 0);
    assert_true(back.has_fps && !back.has_flicker && !back.has_cpu_ms);
    assert_true(back.has_gpu_bytes && back.gpu_bytes == 123456789);
    assert_int_equal(back.nan_pixels, 3);
    char text2[NPR_RUNS_COLUMN_COUNT][NPR_RUNS_METRIC_TEXT];
    const char *v2[NPR_RUNS_COLUMN_COUNT] = {0};
    npr_runs_metrics_format(&back, text2, v2);
    for (int c = 0; c < NPR_RUNS_COLUMN_COUNT; c++) {
        if (!v[c])
            assert_null(v2[c]);
        else
            assert_string_equal(v[c], v2[c]);
    }
    v[NPR_RUNS_COL_gpu_bytes] = "12x";
    assert_int_equal(npr_runs_metrics_parse(v, &back, &bad), -1);
    assert_int_equal(bad, NPR_RUNS_COL_gpu_bytes);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(
            rows_with_commas_quotes_newlines_and_empties_round_trip),
        cmocka_unit_test(writer_quotes_only_fields_that_need_it),
        cmocka_unit_test(crlf_line_ends_read_like_lf),
        cmocka_unit_test(last_row_without_newline_is_read_then_eof),
        cmocka_unit_test(empty_file_is_eof),
        cmocka_unit_test(unterminated_quoted_field_is_an_error),
        cmocka_unit_test(metrics_format_and_parse_back),
        cmocka_unit_test(run_dir_reads_rows_and_streams_frames),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
