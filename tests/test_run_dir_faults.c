/*
 * Damaged run directories, as they come back from shards on other
 * machines: every file a reader refuses is refused with a message that
 * names the file and the line, both from the readers (results/run_dir.h)
 * and from the commands that read them (compare, report, merge).
 *
 * Proves: a bad number in reps.csv's line 3, a truncated env.json, a
 * shards.csv line with a field missing, runs.csv with a stray quote in a
 * field or a quote opened and never closed (which no longer passes for a
 * torn last line and drops every row after it), and more repetitions of a
 * cell than a run makes (NPR_RUN_REPS_MAX, which is repeat='s and
 * repeat_max='s largest) are each refused naming the file and the line;
 * env.json's check (npr_json_check) takes what npr_env_write writes and
 * refuses every truncation of it and deep nesting; a torn last line of
 * frames.csv is left out and the frames before it read.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli_test.h"
#include "env.h"
#include "json.h"
#include "run_dir.h"
#include "spec.h"
#include "runs_test.h"
#include "tmp_test.h"

static char root[256];

static int make_root(void **state)
{
    (void)state;
    return tmp_test_make(root, sizeof root, NPR_TEST_TMP, "run-dir-faults");
}

static void path_in(char *out, size_t n, const char *dir, const char *name)
{
    snprintf(out, n, "%s/%s", dir, name);
}

static void put(const char *dir, const char *name, const char *text)
{
    char p[512];
    path_in(p, sizeof p, dir, name);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* dir/name's text (malloc'd). */
static char *get(const char *dir, const char *name)
{
    char p[512];
    path_in(p, sizeof p, dir, name);
    char *s = npr_file_slurp(p);
    assert_non_null(s);
    return s;
}

/* A whole run of three cells in root/name, as `nprbench run` writes one
 * (the fields that the readers use): runs.csv, reps.csv with four
 * repetitions a cell, frames.csv, env.json, shards.csv. Its path into
 * dir. */
static void make_run(char *dir, size_t n, const char *name)
{
    snprintf(dir, n, "%s/%s", root, name);
    mkdir(dir, 0777);
    static const char *const shades[] = {"gooch.vertex", "cel.texture",
                                         "none"};
    FILE *f = runs_test_create(dir);
    for (int c = 0; c < 3; c++) {
        const char *v[NPR_RUNS_COLUMN_COUNT];
        char cell[8], spec[128];
        runs_test_row(v, "sphere", shades[c], "none", "256", "256");
        snprintf(cell, sizeof cell, "%d", c + 1);
        snprintf(spec, sizeof spec, "model=sphere:shade=%s:size=256x256",
                 shades[c]);
        v[NPR_RUNS_COL_cell] = cell;
        v[NPR_RUNS_COL_spec] = spec;
        v[NPR_RUNS_COL_status] = "ok";
        v[NPR_RUNS_COL_fps] = "400";
        v[NPR_RUNS_COL_ft_median_ms] = "2.5";
        assert_int_equal(npr_csv_write_row(f, v, NPR_RUNS_COLUMN_COUNT), 0);
    }
    assert_int_equal(fclose(f), 0);
    char reps[2048] = "cell,repetition,round,start_s,frames,median_ms,fps\n";
    char frames[4096] = "cell,repetition,frame,ms\n";
    for (int c = 1; c <= 3; c++)
        for (int r = 1; r <= 4; r++) {
            size_t a = strlen(reps), b = strlen(frames);
            snprintf(reps + a, sizeof reps - a, "%d,%d,%d,0.1,2,2.%d,400\n",
                     c, r, r, r);
            snprintf(frames + b, sizeof frames - b, "%d,%d,0,2.%d\n%d,%d,1,"
                     "2.%d\n", c, r, r, c, r, r + 1);
        }
    put(dir, "reps.csv", reps);
    put(dir, "frames.csv", frames);
    put(dir, "shards.csv", "shard,dir,hostname,gl_renderer,start_time\n"
                           "1/3,../a,vm,llvmpipe,2024-05-01T12:34:56Z\n"
                           "2/3,../b,vm,llvmpipe,2024-05-01T12:35:56Z\n"
                           "3/3,../c,vm,llvmpipe,2024-05-01T12:36:56Z\n");
    char p[512];
    path_in(p, sizeof p, dir, "env.json");
    npr_env_info info = {.backend = "egl-surfaceless",
                         .gl_vendor = "Mesa",
                         .gl_renderer = "llvmpipe (LLVM 15.0.6, 256 bits)",
                         .cells_total = 3,
                         .suite_digest = "0123456789abcdef",
                         .schedule = "rounds",
                         .schedule_seed = 1};
    assert_int_equal(npr_env_write(p, &info), 0);
}

/* dir/name with its line `line` (from 1) replaced by text. */
static void replace_line(const char *dir, const char *name, int line,
                         const char *text)
{
    char *s = get(dir, name), *p = s;
    for (int k = 1; k < line; k++) {
        p = strchr(p, '\n');
        assert_non_null(p);
        p++;
    }
    char *end = strchr(p, '\n');
    assert_non_null(end);
    char out[65536];
    snprintf(out, sizeof out, "%.*s%s%s", (int)(p - s), s, text, end);
    free(s);
    put(dir, name, out);
}

/* Runs `nprbench ARGS` in this process with its stderr into err. */
#define CLI_ERR(err, n, ...)                                                 \
    (capture_begin(), capture_end(CLI(__VA_ARGS__), err, n))

static int saved_err = -1;

static void capture_begin(void)
{
    char p[512];
    path_in(p, sizeof p, root, "stderr.txt");
    fflush(stderr);
    saved_err = dup(2);
    int fd = open(p, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    assert_true(saved_err >= 0 && fd >= 0);
    dup2(fd, 2);
    close(fd);
}

static int capture_end(int rc, char *err, size_t n)
{
    fflush(stderr);
    dup2(saved_err, 2);
    close(saved_err);
    char *s = get(root, "stderr.txt");
    snprintf(err, n, "%s", s);
    fputs(s, stderr); /* still in the test's log */
    free(s);
    return rc;
}

/* err holds "DIR/NAME: line LINE: what". */
static void assert_names(const char *err, const char *dir, const char *name,
                         int line, const char *what)
{
    char want[1024];
    snprintf(want, sizeof want, "%s/%s: line %d: %s", dir, name, line, what);
    if (!strstr(err, want))
        fail_msg("no '%s' in: %s", want, err);
}

static void a_bad_number_in_reps_csv_line_3_is_named(void **state)
{
    (void)state;
    char dir[512], err[8192], out[600];
    make_run(dir, sizeof dir, "bad-reps");
    replace_line(dir, "reps.csv", 3, "1,2,2,0.1,2,2.2.2,400");
    npr_run_dir d;
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(npr_run_dir_read_reps(&d, err, sizeof err), -1);
    assert_names(err, dir, "reps.csv", 3,
                 "median_ms '2.2.2' is not a number >= 0");
    npr_run_dir_close(&d);
    /* merge refuses the shard before it writes anything */
    path_in(out, sizeof out, root, "bad-reps-merged");
    assert_int_equal(CLI_ERR(err, sizeof err, "merge", dir, "--out", out),
                     2);
    assert_names(err, dir, "reps.csv", 3, "median_ms '2.2.2'");
    struct stat st;
    assert_int_not_equal(stat(out, &st), 0);
    /* a cell that is not a count, on the last line, with its newline */
    make_run(dir, sizeof dir, "bad-reps-cell");
    replace_line(dir, "reps.csv", 13, "x3,4,4,0.1,2,2.4,400");
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(npr_run_dir_read_reps(&d, err, sizeof err), -1);
    assert_names(err, dir, "reps.csv", 13, "cell 'x3' is not a count");
    npr_run_dir_close(&d);
}

static void a_truncated_env_json_is_refused_naming_the_line(void **state)
{
    (void)state;
    char dir[512], err[8192];
    make_run(dir, sizeof dir, "cut-env");
    /* cut inside line 5's value: "gl_vendor": "Me */
    char *s = get(dir, "env.json"), *p = s;
    for (int k = 1; k < 5; k++)
        p = strchr(p, '\n') + 1;
    assert_non_null(strstr(p, "\"gl_vendor\": \"Mesa"));
    p = strstr(p, ": \"") + 5;
    *p = '\0';
    put(dir, "env.json", s);
    free(s);
    npr_run_dir d;
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), -1);
    assert_names(err, dir, "env.json", 5, "the file ends inside a string");
    /* compare refuses the run with the same words, and exits 2 */
    char good[512], out[600];
    make_run(good, sizeof good, "good");
    path_in(out, sizeof out, root, "compare.csv");
    assert_int_equal(
        CLI_ERR(err, sizeof err, "compare", good, dir, "--out", out), 2);
    assert_names(err, dir, "env.json", 5, "the file ends inside a string");

    /* cut between two keys: the object is not closed */
    make_run(dir, sizeof dir, "cut-env-2");
    s = get(dir, "env.json");
    p = strstr(s, "\"cpu_count\"");
    assert_non_null(p);
    *p = '\0';
    long lines = 1;
    for (const char *q = s; *q; q++)
        lines += *q == '\n';
    put(dir, "env.json", s);
    free(s);
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), -1);
    assert_names(err, dir, "env.json", (int)lines,
                 "the file ends inside an object");
}

static void a_shards_csv_line_with_a_field_missing_is_named(void **state)
{
    (void)state;
    char dir[512], err[8192];
    make_run(dir, sizeof dir, "bad-shards");
    replace_line(dir, "shards.csv", 3, "2/3,../b,vm,2024-05-01T12:35:56Z");
    npr_run_dir d;
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(npr_run_dir_read_shards(&d, err, sizeof err), -1);
    assert_names(err, dir, "shards.csv", 3,
                 "4 fields, but the header has 5");
    npr_run_dir_close(&d);
    /* report, the one command that reads it, says so and goes on */
    char out[600];
    path_in(out, sizeof out, root, "bad-shards-report");
    assert_int_equal(
        CLI_ERR(err, sizeof err, "report", dir, "--out", out), 0);
    assert_names(err, dir, "shards.csv", 3, "4 fields");
    assert_non_null(strstr(err, "the shards' frames are not looked for"));
}

static void a_stray_quote_in_runs_csv_is_named_not_taken_for_a_tear(
    void **state)
{
    (void)state;
    char dir[512], good[512], err[8192], out[600];
    make_run(good, sizeof good, "good-2");
    path_in(out, sizeof out, root, "compare-2.csv");
    /* a quote in the middle of a field of line 3 (cell 2) */
    make_run(dir, sizeof dir, "stray-quote");
    char *s = get(dir, "runs.csv"), *p = strstr(s, "cel.texture");
    assert_non_null(p);
    p[3] = '"';
    put(dir, "runs.csv", s);
    free(s);
    assert_int_equal(
        CLI_ERR(err, sizeof err, "compare", good, dir, "--out", out), 2);
    assert_names(err, dir, "runs.csv", 3,
                 "a quote inside a field that does not start with one");
    /* a quote that opens line 3's spec and is never closed: it would take
     * lines 3 and 4 as one field, and was once left out as a torn last
     * line with them */
    make_run(dir, sizeof dir, "open-quote");
    s = get(dir, "runs.csv");
    p = strstr(s, "model=sphere:shade=cel.texture");
    assert_non_null(p);
    memmove(p + 1, p, strlen(p) + 1);
    *p = '"';
    put(dir, "runs.csv", s);
    free(s);
    npr_run_dir d;
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), -1);
    assert_names(err, dir, "runs.csv", 3,
                 "a quoted field is not closed before the end of the file");
    assert_int_equal(
        CLI_ERR(err, sizeof err, "compare", good, dir, "--out", out), 2);
    assert_names(err, dir, "runs.csv", 3, "a quoted field is not closed");
    assert_null(strstr(err, "cut short"));
    /* a cell that is not a count: compare needs the numbers */
    make_run(dir, sizeof dir, "bad-cell");
    s = get(dir, "runs.csv");
    p = strstr(s, "\n3,");
    assert_non_null(p);
    p[1] = 'x';
    put(dir, "runs.csv", s);
    free(s);
    assert_int_equal(
        CLI_ERR(err, sizeof err, "compare", good, dir, "--out", out), 2);
    assert_names(err, dir, "runs.csv", 4, "cell 'x' is not a count");
}

static int count_frame(void *ctx, const npr_run_frame *fr)
{
    (void)fr;
    ++*(int *)ctx;
    return 0;
}

/* NPR_RUN_REPS_MAX is the most repetitions a spec can ask for. */
static void more_repetitions_than_a_run_makes_are_refused(void **state)
{
    (void)state;
    npr_cell_list l = {0};
    char err[8192], dir[512];
    char spec[64];
    snprintf(spec, sizeof spec, "model=sphere:repeat=%d", NPR_RUN_REPS_MAX);
    assert_int_equal(npr_spec_expand(spec, NULL, "t", &l, err, sizeof err),
                     0);
    snprintf(spec, sizeof spec, "model=sphere:repeat=auto:repeat_max=%d",
             NPR_RUN_REPS_MAX);
    assert_int_equal(npr_spec_expand(spec, NULL, "t", &l, err, sizeof err),
                     0);
    assert_int_equal(l.count, 2);
    assert_int_equal(npr_cell_max_reps(&l.cells[0]), NPR_RUN_REPS_MAX);
    assert_int_equal(npr_cell_max_reps(&l.cells[1]), NPR_RUN_REPS_MAX);
    snprintf(spec, sizeof spec, "model=sphere:repeat=%d",
             NPR_RUN_REPS_MAX + 1);
    assert_int_equal(npr_spec_expand(spec, NULL, "t", &l, err, sizeof err),
                     -1);
    snprintf(spec, sizeof spec, "model=sphere:repeat=auto:repeat_max=%d",
             NPR_RUN_REPS_MAX + 1);
    assert_int_equal(npr_spec_expand(spec, NULL, "t", &l, err, sizeof err),
                     -1);
    npr_cell_list_free(&l);

    /* reps.csv: cell 1's 1001st repetition, named by its line */
    make_run(dir, sizeof dir, "many-reps");
    size_t cap = 64 * (NPR_RUN_REPS_MAX + 2), n = 0;
    char *text = malloc(cap);
    assert_non_null(text);
    n += (size_t)snprintf(text, cap, "cell,repetition,round,start_s,"
                          "frames,median_ms,fps\n");
    for (int r = 1; r <= NPR_RUN_REPS_MAX + 1; r++)
        n += (size_t)snprintf(text + n, cap - n, "%d,%d,%d,0.1,2,2.5,400\n",
                              1 + (r == 2), r, r);
    put(dir, "reps.csv", text);
    npr_run_dir d;
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(npr_run_dir_read_reps(&d, err, sizeof err), 0);
    npr_run_dir_close(&d); /* 1000 of cell 1 and one of cell 2: read */
    n += (size_t)snprintf(text + n, cap - n, "1,1002,1002,0.1,2,2.5,400\n");
    put(dir, "reps.csv", text);
    free(text);
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(npr_run_dir_read_reps(&d, err, sizeof err), -1);
    assert_names(err, dir, "reps.csv", NPR_RUN_REPS_MAX + 3,
                 "cell 1's repetition 1001: no run makes more than 1000");
    npr_run_dir_close(&d);

    /* frames.csv: a repetition past the largest */
    replace_line(dir, "frames.csv", 4, "1,1001,0,2.5");
    int frames = 0;
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(
        npr_run_dir_frames(&d, count_frame, &frames, err, sizeof err), -1);
    assert_int_equal(frames, 2);
    assert_names(err, dir, "frames.csv", 4,
                 "repetition '1001' is not a count up to repeat='s "
                 "largest, 1000");
    npr_run_dir_close(&d);
}

static void a_torn_last_line_of_frames_csv_is_left_out(void **state)
{
    (void)state;
    char dir[512], err[8192];
    make_run(dir, sizeof dir, "torn-frames");
    char *s = get(dir, "frames.csv");
    s[strlen(s) - 3] = '\0'; /* "3,4,1,2.5\n" cut to "3,4,1,2" */
    put(dir, "frames.csv", s);
    free(s);
    npr_run_dir d;
    int frames = 0;
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(
        npr_run_dir_frames(&d, count_frame, &frames, err, sizeof err), 0);
    assert_int_equal(frames, 3 * 4 * 2 - 1);
    npr_run_dir_close(&d);
    /* the same line cut short in the middle is an error */
    replace_line(dir, "frames.csv", 3, "1,1,1");
    frames = 0;
    assert_int_equal(npr_run_dir_open(dir, &d, err, sizeof err), 0);
    assert_int_equal(
        npr_run_dir_frames(&d, count_frame, &frames, err, sizeof err), -1);
    assert_names(err, dir, "frames.csv", 3, "3 fields, but the header has 4");
    assert_int_equal(frames, 1);
    npr_run_dir_close(&d);
}

static void json_check_takes_env_json_and_refuses_its_truncations(
    void **state)
{
    (void)state;
    char dir[512];
    make_run(dir, sizeof dir, "env");
    char *s = get(dir, "env.json");
    size_t len = strlen(s);
    long line;
    const char *why;
    assert_int_equal(npr_json_check(s, len, &line, &why), 0);
    /* every cut before the closing brace, each refused on a line it has */
    size_t close = (size_t)(strrchr(s, '}') - s);
    for (size_t k = 0; k <= close; k++) {
        long lines = 1;
        for (size_t q = 0; q < k; q++)
            lines += s[q] == '\n';
        if (npr_json_check(s, k, &line, &why) == 0)
            fail_msg("the first %zu bytes of env.json passed", k);
        assert_non_null(why);
        assert_true(line >= 1 && line <= lines);
    }
    free(s);

    static const struct {
        const char *text;
        long line;
        const char *why;
    } bad[] = {
        {"{\n\"a\": tru}", 2, "a word that is not true, false or null"},
        {"{\"a\": \"\\x\"}", 1, "an unknown escape in a string"},
        {"{\"a\": \"\\u12\"}", 1, "a \\u escape without 4 hex digits"},
        {"{\"a\": 01}", 1, "no ',' or '}' after a value"},
        {"{\"a\": -}", 1, "a number without digits"},
        {"{\"a\": 1.}", 1, "a number without digits after its point"},
        {"{\"a\": \"caf\xc3\"}", 1, "a string that is not UTF-8"},
        {"{\"a\": \"\xed\xa0\x80\"}", 1, "a string that is not UTF-8"},
        {"{\"a\": \"x\ny\"}", 1, "a string not closed on its line"},
        {"{a: 1}", 1, "a key that is not a string"},
        {"{\"a\" 1}", 1, "no ':' after a key"},
        {"{\"a\": [1, 2}", 1, "no ',' or ']' after a value"},
        {"{}\n{}", 2, "more after the end of the value"},
        {"", 1, "the file ends where a value should be"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
        assert_int_equal(npr_json_check(bad[k].text, strlen(bad[k].text),
                                        &line, &why),
                         -1);
        assert_string_equal(why, bad[k].why);
        assert_int_equal(line, bad[k].line);
    }
    /* a NUL inside a string is a control character, not its end */
    assert_int_equal(npr_json_check("{\"a\": \"x\0y\"}", 12, &line, &why),
                     -1);
    assert_string_equal(why, "a control character in a string");
    /* nesting: refused past NPR_JSON_DEPTH_MAX, not recursed into */
    char deep[4 * NPR_JSON_DEPTH_MAX + 8];
    size_t n = 0;
    for (int k = 0; k < NPR_JSON_DEPTH_MAX; k++)
        deep[n++] = '[';
    for (int k = 0; k < NPR_JSON_DEPTH_MAX; k++)
        deep[n++] = ']';
    assert_int_equal(npr_json_check(deep, n, &line, &why), 0);
    memmove(deep + 1, deep, n++);
    deep[0] = '[';
    deep[n++] = ']';
    assert_int_equal(npr_json_check(deep, n, &line, &why), -1);
    assert_string_equal(why, "arrays or objects nested too deep");
    const char *ok = "{\"a\": [\"b\", {\"c\": null}], \"d\": -1.5e+3, "
                     "\"e\": true, \"f\": \"\\u00e9\\n\"}";
    assert_int_equal(npr_json_check(ok, strlen(ok), &line, &why), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_bad_number_in_reps_csv_line_3_is_named),
        cmocka_unit_test(a_truncated_env_json_is_refused_naming_the_line),
        cmocka_unit_test(a_shards_csv_line_with_a_field_missing_is_named),
        cmocka_unit_test(
            a_stray_quote_in_runs_csv_is_named_not_taken_for_a_tear),
        cmocka_unit_test(more_repetitions_than_a_run_makes_are_refused),
        cmocka_unit_test(a_torn_last_line_of_frames_csv_is_left_out),
        cmocka_unit_test(
            json_check_takes_env_json_and_refuses_its_truncations),
    };
    int failed = cmocka_run_group_tests(tests, make_root, NULL);
    return tmp_test_done(root, failed);
}
