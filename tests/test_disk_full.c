/*
 * A full disk while nprbench writes (issue #29). `ulimit -f` makes one:
 * with SIGXFSZ ignored, a write past the limit fails with EFBIG ("File
 * too large"), as a full disk's writes fail with ENOSPC. The limit is per
 * file, so each case picks a limit and a run whose first file to outgrow
 * it is the one under test. (An LD_PRELOAD shim failing write(2) would
 * not do: glibc's stdio writes through its internal __write, which no
 * preloaded write() wraps, and ASan's runtime refuses a preload before
 * it.)
 *
 * Each case: exit 3, a message naming the file and the error, every line
 * of every CSV whole, no temporary file left, and report and compare
 * reading the rows that were written.
 */
#define _GNU_SOURCE /* memmem */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <dirent.h>
#include <ftw.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "atomic_file.h"
#include "csv.h"
#include "exit_codes.h"
#include "table.h"
#include "tmp_test.h"

static char tmpdir[256];

static int file_has(const char *path, const char *s)
{
    char *text = npr_file_slurp(path);
    int has = text && strstr(text, s) != NULL;
    free(text);
    return has;
}

/* The exit status of the shell command made from fmt. */
static int sh(const char *fmt, ...)
{
    char cmd[16384];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    assert_true(n > 0 && (size_t)n < sizeof cmd);
    int st = system(cmd);
    assert_true(WIFEXITED(st));
    return WEXITSTATUS(st);
}

/* `nprbench ARGS` with files limited to kib KiB, its stderr into log. */
static int limited(int kib, const char *log, const char *args)
{
    return sh("bash -c \"trap '' XFSZ; ulimit -f %d; exec '%s' %s\" "
              ">/dev/null 2>'%s'", kib, NPR_BINARY, args, log);
}

/* Data rows of the CSV at path, each asserted to have the header's
 * fields; the file must end with a newline. */
static int whole_rows(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    if (fseek(f, -1, SEEK_END) == 0 && fgetc(f) != '\n')
        fail_msg("%s does not end with a newline", path);
    rewind(f);
    char **row;
    int ncols = npr_csv_read_row(f, &row), rows = 0;
    assert_true(ncols > 0);
    npr_csv_free_row(row, ncols);
    for (int n; (n = npr_csv_read_row(f, &row)) != 0; rows++) {
        if (n != ncols)
            fail_msg("%s: row %d has %d fields, the header %d", path,
                     rows + 1, n, ncols);
        npr_csv_free_row(row, n);
    }
    fclose(f);
    return rows;
}

static void every_csv_is_whole(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    for (struct dirent *e; (e = readdir(d));) {
        size_t n = strlen(e->d_name);
        if (n > 4 && strcmp(e->d_name + n - 4, ".csv") == 0) {
            char path[4400];
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            whole_rows(path);
        }
    }
    closedir(d);
}

static int is_tmp(const char *path, const struct stat *st, int type,
                  struct FTW *at)
{
    (void)st, (void)type;
    return strstr(path + at->base, ".tmp.") != NULL;
}

static void no_temporary_file_under(const char *dir)
{
    if (nftw(dir, is_tmp, 16, FTW_PHYS) != 0)
        fail_msg("a *.tmp.* file is left under %s", dir);
}

/* report and compare, with no limit, read the rows runs.csv has: one row
 * each in ratios.csv and compare.csv. */
static void report_and_compare_read_the_rows(const char *dir)
{
    char path[4400], cmp[4400];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    int rows = whole_rows(path);
    assert_int_equal(sh("'%s' report '%s' >/dev/null 2>&1", NPR_BINARY, dir),
                     NPR_EXIT_OK);
    snprintf(path, sizeof path, "%s/ratios.csv", dir);
    assert_int_equal(whole_rows(path), rows);
    snprintf(cmp, sizeof cmp, "%s.compare.csv", dir);
    assert_int_equal(sh("'%s' compare '%s' '%s' --out '%s' >/dev/null 2>&1",
                        NPR_BINARY, dir, dir, cmp),
                     NPR_EXIT_OK);
    assert_int_equal(whole_rows(cmp), rows);
}

/* Runs spec (and opts) into dir with files limited to kib KiB: it must
 * fail on `full`, the first file to outgrow that, and leave what it wrote
 * whole and readable. */
static void run_fills_up(const char *dir, int kib, const char *spec,
                         const char *opts, const char *full)
{
    char log[600], args[4096], want[1200];
    snprintf(log, sizeof log, "%s.stderr", dir);
    snprintf(args, sizeof args, "run -b '%s' %s --out '%s'", spec, opts,
             dir);
    assert_int_equal(limited(kib, log, args), NPR_EXIT_OUTPUT);
    snprintf(want, sizeof want, "nprbench: writing %s/%s failed: %s", dir,
             full, strerror(EFBIG));
    if (!file_has(log, want))
        fail_msg("%s does not say \"%s\"", log, want);
    every_csv_is_whole(dir);
    no_temporary_file_under(dir);
    report_and_compare_read_the_rows(dir);
}

/* env.json outgrows 2 KiB first, before runs.csv's second row: its
 * command line holds the seed 1 written with 1400 leading zeros, which no
 * other file does. It is then not there at all, rather than cut short. */
static void a_full_disk_at_env_json_leaves_none(void **unused)
{
    (void)unused;
    char dir[512], seed[1500] = "--interleave-seed ";
    snprintf(dir, sizeof dir, "%s/env", tmpdir);
    size_t n = strlen(seed);
    memset(seed + n, '0', 1400);
    snprintf(seed + n + 1400, sizeof seed - n - 1400, "1");
    run_fills_up(dir, 2, "model=sphere,torus:shade=gooch.vertex:frames=5:"
                 "warmup=0:repeat=2:captures=0", seed, "env.json");
    char path[600];
    snprintf(path, sizeof path, "%s/env.json", dir);
    assert_int_equal(access(path, F_OK), -1);
}

/* Three rows of about 1 KiB do not fit in 3 KiB. */
static void a_full_disk_mid_runs_csv(void **unused)
{
    (void)unused;
    char dir[512];
    snprintf(dir, sizeof dir, "%s/runs", tmpdir);
    run_fills_up(dir, 3, "model=sphere,torus,cube:shade=gooch.vertex:"
                 "frames=5:warmup=0:repeat=2:captures=0", "", "runs.csv");
}

/* 2 x 80 frames a cell are about 2.5 KiB: the second cell's do not fit
 * in 4 KiB, while runs.csv's two rows do. */
static void a_full_disk_mid_frames_csv(void **unused)
{
    (void)unused;
    char dir[512];
    snprintf(dir, sizeof dir, "%s/frames", tmpdir);
    run_fills_up(dir, 4, "model=sphere,torus:shade=gooch.vertex:frames=80:"
                 "warmup=0:repeat=2:captures=0", "", "frames.csv");
    char path[600];
    snprintf(path, sizeof path, "%s/frames.csv", dir);
    assert_true(whole_rows(path) >= 160); /* the first cell's, whole */
}

/* Whether the file at path ends as a whole image of its kind does: a PNG
 * with its IEND chunk, an SVG with its closing tag. */
static int image_is_whole(const char *path)
{
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D',
                                           0xae, 0x42, 0x60, 0x82};
    unsigned char tail[12];
    FILE *f = fopen(path, "rb");
    int whole = f && fseek(f, -12, SEEK_END) == 0 &&
                fread(tail, 1, 12, f) == 12;
    if (f)
        fclose(f);
    size_t n = strlen(path);
    if (n > 4 && strcmp(path + n - 4, ".png") == 0)
        return whole && memcmp(tail, iend, 12) == 0;
    return whole && memmem(tail, 12, "</svg>", 6) != NULL;
}

static int whole_images(const char *path, const struct stat *st, int type,
                        struct FTW *at)
{
    (void)st, (void)at;
    size_t n = strlen(path);
    int image = n > 4 && (strcmp(path + n - 4, ".png") == 0 ||
                          strcmp(path + n - 4, ".svg") == 0);
    if (type == FTW_F && image && !image_is_whole(path)) {
        fprintf(stderr, "%s is cut short\n", path);
        return 1;
    }
    return 0;
}

/* A run with a plot and two contact sheets, written whole; its report
 * is then written again under a limit. */
static void make_good_run(char *dir, size_t n, const char *name)
{
    snprintf(dir, n, "%s/%s", tmpdir, name);
    assert_int_equal(sh("'%s' run -b 'model=sphere,torus:shade=gooch.vertex:"
                        "frames=5:warmup=0:repeat=2:captures=1' --out '%s' "
                        ">/dev/null 2>&1", NPR_BINARY, dir),
                     NPR_EXIT_OK);
}

/* index.html (some 4 KiB) does not fit in 3 KiB: the report fails, and
 * the page the run wrote before stays, whole. */
static void a_full_disk_in_the_report_keeps_the_old_page(void **unused)
{
    (void)unused;
    char dir[512], page[600], log[600], args[1200], want[1200];
    make_good_run(dir, sizeof dir, "report-page");
    snprintf(page, sizeof page, "%s/report/index.html", dir);
    char *before = npr_file_slurp(page);
    assert_non_null(before);
    snprintf(log, sizeof log, "%s.stderr", dir);
    snprintf(args, sizeof args, "report '%s'", dir);
    assert_int_equal(limited(3, log, args), NPR_EXIT_OUTPUT);
    snprintf(want, sizeof want, "nprbench report: cannot write %s: %s", page,
             strerror(EFBIG));
    if (!file_has(log, want))
        fail_msg("%s does not say \"%s\"", log, want);
    char *after = npr_file_slurp(page);
    assert_non_null(after);
    assert_string_equal(after, before);
    free(before);
    free(after);
    no_temporary_file_under(dir);
    assert_int_equal(nftw(dir, whole_images, 16, FTW_PHYS), 0);
}

/* The report again into a fresh out under a limit of kib KiB: it is
 * written, though something in it is not, and says so. */
static void report_again(const char *dir, const char *out, int kib)
{
    char log[700], args[1400];
    snprintf(log, sizeof log, "%s.stderr", out);
    snprintf(args, sizeof args, "report '%s' --out '%s'", dir, out);
    assert_int_equal(limited(kib, log, args), NPR_EXIT_OK);
    no_temporary_file_under(out);
    assert_int_equal(nftw(out, whole_images, 16, FTW_PHYS), 0);
}

static int exists_in(const char *out, const char *name)
{
    char path[800];
    snprintf(path, sizeof path, "%s/%s", out, name);
    return access(path, F_OK) == 0;
}

/* The report's log, and the page when on_page, say that out/name could
 * not be written for a full disk. */
static void says_it_is_full(const char *out, const char *name, int on_page)
{
    char path[800], log[700], want[1400];
    snprintf(log, sizeof log, "%s.stderr", out);
    snprintf(want, sizeof want, "cannot write %s/%s: %s", out, name,
             strerror(EFBIG));
    if (!file_has(log, want))
        fail_msg("%s does not say \"%s\"", log, want);
    snprintf(path, sizeof path, "%s/index.html", out);
    if (on_page && !file_has(path, want))
        fail_msg("%s does not say \"%s\"", path, want);
}

/* In 8 KiB the page fits but the plot's SVG (12 KiB or more) does not,
 * nor the contact sheets; in 20 KiB only the sphere's sheet (some 21 KiB)
 * surely does not. What does not fit is not there in part, and the page
 * says why; what fits is whole. */
static void a_full_disk_in_the_report_leaves_no_part_of_an_image(void **unused)
{
    (void)unused;
    char dir[512], out[600];
    make_good_run(dir, sizeof dir, "report-images");
    snprintf(out, sizeof out, "%s/in-8k", dir);
    report_again(dir, out, 8);
    assert_false(exists_in(out, "plots/frametimes-1.svg"));
    assert_false(exists_in(out, "plots/frametimes-1.png")); /* with it */
    says_it_is_full(out, "plots/frametimes-1.svg", 1);
    assert_false(exists_in(out, "sheets/model-sphere-1.png"));
    says_it_is_full(out, "sheets/model-sphere-1.png", 1);
    assert_false(exists_in(out, "sheets/model-torus-1.png"));

    snprintf(out, sizeof out, "%s/in-20k", dir);
    report_again(dir, out, 20);
    /* the SVG's size goes with the frame times' spread (its log axis) */
    if (!exists_in(out, "plots/frametimes-1.svg"))
        says_it_is_full(out, "plots/frametimes-1.svg", 1);
    assert_false(exists_in(out, "sheets/model-sphere-1.png"));
    says_it_is_full(out, "sheets/model-sphere-1.png", 1);
    assert_true(exists_in(out, "sheets/model-torus-1.png")); /* 13 KiB */
}

/* ---- npr_atomic itself ------------------------------------------------- */

static void write_text(const char *path, const char *s)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(s, f);
    assert_int_equal(fclose(f), 0);
}

static void a_whole_file_replaces_the_old_one(void **unused)
{
    (void)unused;
    char path[512];
    snprintf(path, sizeof path, "%s/whole.txt", tmpdir);
    write_text(path, "old\n");
    npr_atomic a;
    assert_int_equal(npr_atomic_open(&a, path), 0);
    fputs("new\n", a.f);
    char *mid = npr_file_slurp(path); /* not yet: the old one is there */
    assert_string_equal(mid, "old\n");
    free(mid);
    assert_int_equal(npr_atomic_close(&a), 0);
    char *text = npr_file_slurp(path);
    assert_string_equal(text, "new\n");
    free(text);
    no_temporary_file_under(tmpdir);

    assert_int_equal(npr_atomic_open(&a, path), 0);
    fputs("given up\n", a.f);
    errno = EINTR;
    npr_atomic_discard(&a);
    assert_int_equal(errno, EINTR);
    text = npr_file_slurp(path);
    assert_string_equal(text, "new\n");
    free(text);
    no_temporary_file_under(tmpdir);
}

/* In a child limited to 1 KiB files: 4 KiB written, then a call that sets
 * errno to something else, then the close, which must fail with EFBIG
 * (the write's error, not ENOENT) and leave the old file. */
static void a_failed_write_keeps_the_old_file_and_its_error(void **unused)
{
    (void)unused;
    char path[512];
    snprintf(path, sizeof path, "%s/limited.txt", tmpdir);
    write_text(path, "old\n");
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        signal(SIGXFSZ, SIG_IGN);
        struct rlimit rl = {1024, 1024};
        npr_atomic a;
        if (setrlimit(RLIMIT_FSIZE, &rl) != 0 ||
            npr_atomic_open(&a, path) != 0)
            _exit(90);
        for (int i = 0; i < 4096; i++)
            fputc('x', a.f);
        struct stat st;
        stat("/nonexistent", &st);
        _exit(npr_atomic_close(&a) == -1 ? errno : 91);
    }
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), EFBIG);
    char *text = npr_file_slurp(path);
    assert_string_equal(text, "old\n");
    free(text);
    no_temporary_file_under(tmpdir);
}

int main(void)
{
    if (tmp_test_make(tmpdir, sizeof tmpdir, NPR_TEST_TMP, "disk_full") != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_whole_file_replaces_the_old_one),
        cmocka_unit_test(a_failed_write_keeps_the_old_file_and_its_error),
        cmocka_unit_test(a_full_disk_at_env_json_leaves_none),
        cmocka_unit_test(a_full_disk_mid_runs_csv),
        cmocka_unit_test(a_full_disk_mid_frames_csv),
        cmocka_unit_test(a_full_disk_in_the_report_keeps_the_old_page),
        cmocka_unit_test(a_full_disk_in_the_report_leaves_no_part_of_an_image),
    };
    return tmp_test_done(tmpdir, cmocka_run_group_tests(tests, NULL, NULL));
}
