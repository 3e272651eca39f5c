/*
 * libFuzzer target: a run directory read back, as compare, report, merge
 * and ab read the ones that come back from shards on other machines.
 *
 * The input is the directory's files one after another: first runs.csv,
 * then each of reps.csv, frames.csv, env.json and shards.csv after a line
 * "--- NAME" of its own. A file is the bytes up to "\n--- NAME\n", so it
 * may end without a newline (a torn last line); a file the input does not
 * name is not there. rundir_pack.sh packs a real run directory this way.
 *
 * The files are written into one directory per process under /tmp, then
 * read by what the commands call: the run-directory reader (runs.csv,
 * env.json, shards.csv, reps.csv, each row's metrics, frames.csv
 * streamed, env.json's command line), the speed ratios report takes
 * (npr_ratios_compute), compare of the run against itself (its table to
 * /dev/null, compare.csv into the directory), merge of it as the one
 * shard given (--partial, into a directory that already exists, so that
 * merge stops after reading everything and before writing the merged run
 * and its report), and last run --resume's reading, which rewrites the
 * files with what it keeps.
 *
 * Every input a reader refuses must get a message naming the file and the
 * line ("DIR/reps.csv: line 3: ..."): one that does not abort()s, so that
 * the fuzzer reports it as a crash.
 */
#define _GNU_SOURCE /* memmem */

#include <ctype.h>
#include <dirent.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "compare.h"
#include "compare_int.h"
#include "json.h"
#include "merge.h"
#include "ratios.h"
#include "resume.h"
#include "run_dir.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { NFILES = 5 };
static const char *const files[NFILES] = {"runs.csv", "reps.csv",
                                          "frames.csv", "env.json",
                                          "shards.csv"};

static char dir[64], path[NFILES][128], compare_csv[128], merged[128];

/* The directory and whatever the readers left in it. */
static void cleanup(void)
{
    DIR *d = opendir(dir);
    for (struct dirent *e; d && (e = readdir(d));) {
        char p[256];
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        if (e->d_name[0] != '.')
            unlink(p);
    }
    if (d)
        closedir(d);
    rmdir(merged);
    rmdir(dir);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    snprintf(dir, sizeof dir, "/tmp/fuzz_rundir-XXXXXX");
    if (!mkdtemp(dir)) {
        perror(dir);
        exit(1);
    }
    for (int k = 0; k < NFILES; k++)
        snprintf(path[k], sizeof path[k], "%s/%s", dir, files[k]);
    snprintf(compare_csv, sizeof compare_csv, "%s/compare.csv", dir);
    snprintf(merged, sizeof merged, "%s/merged", dir);
    mkdir(merged, 0777);
    atexit(cleanup);
    /* compare's table: nothing libFuzzer or the sanitizers print */
    if (!freopen("/dev/null", "w", stdout))
        exit(1);
    return 0;
}

/* The file named at p (after "\n--- "), ending in '\n': its index, or -1. */
static int file_named(const uint8_t *p, const uint8_t *end)
{
    for (int k = 0; k < NFILES; k++) {
        size_t n = strlen(files[k]);
        if ((size_t)(end - p) > n && memcmp(p, files[k], n) == 0 &&
            p[n] == '\n')
            return k;
    }
    return -1;
}

/* Writes the input's files into dir; removes the ones it does not name. */
static void write_files(const uint8_t *data, size_t size)
{
    const uint8_t *at[NFILES] = {data}, *end = data + size;
    size_t len[NFILES] = {size};
    int cur = 0, there[NFILES] = {1};
    for (const uint8_t *p = data; p < end;) {
        const uint8_t *s = memmem(p, (size_t)(end - p), "\n--- ", 5);
        int k = s ? file_named(s + 5, end) : -1;
        if (!s)
            break;
        p = s + 1;
        if (k < 0)
            continue;
        len[cur] = (size_t)(s - at[cur]);
        cur = k;
        there[k] = 1;
        at[k] = s + 5 + strlen(files[k]) + 1;
        len[k] = (size_t)(end - at[k]);
        p = at[k];
    }
    for (int k = 0; k < NFILES; k++) {
        unlink(path[k]);
        FILE *f = there[k] ? fopen(path[k], "wb") : NULL;
        if (f) {
            fwrite(at[k], 1, len[k], f);
            fclose(f);
        }
    }
}

/* A reader's refusal: its message must name one of the files and a line. */
static void refused(const char *err)
{
    for (int k = 0; k < NFILES; k++) {
        char at[160];
        int n = snprintf(at, sizeof at, "%s: line ", path[k]);
        const char *p = strstr(err, at);
        if (p && isdigit((unsigned char)p[n]))
            return;
    }
    fprintf(stderr, "fuzz_rundir: a refusal that names no file and line: "
            "%s\n", err);
    abort();
}

static int count_frame(void *ctx, const npr_run_frame *fr)
{
    (void)fr;
    ++*(size_t *)ctx;
    return 0;
}

/* What ab, report and the tests read through the run-directory reader. */
static void read_run_dir(void)
{
    static const char *const env_keys[] = {
        "git_revision", "suite_digest", "cells_total", "shard",
        "command_line", "environment", "LP_NUM_THREADS", "hostname"};
    char err[4600], v[256];
    npr_run_dir d;
    if (npr_run_dir_open(dir, &d, err, sizeof err) != 0) {
        refused(err);
        return;
    }
    if (npr_run_dir_read_shards(&d, err, sizeof err) != 0)
        refused(err);
    if (npr_run_dir_read_reps(&d, err, sizeof err) != 0)
        refused(err);
    for (size_t i = 0; i < d.t.nrows; i++) {
        npr_runs_metrics m;
        npr_run_dir_metrics(&d, i, &m);
        (void)npr_run_dir_cell(&d, i);
    }
    size_t frames = 0;
    if (npr_run_dir_frames(&d, count_frame, &frames, err, sizeof err) < 0)
        refused(err);
    for (size_t k = 0; k < sizeof env_keys / sizeof *env_keys; k++)
        npr_json_flat_value(d.env, env_keys[k], v, sizeof v);
    char **argv; /* what run --resume takes the run's command line from */
    int argc = npr_json_strings(d.env, "command_line", &argv);
    for (int i = 0; i < argc; i++)
        free(argv[i]);
    free(argv);
    npr_run_dir_close(&d);
}

/* run --resume's reading, for the suite's cells 1..cells_total (env.json;
 * 1..64 at most, as the harness gives the numbers and not the files). */
static void resume(void)
{
    char err[4600];
    npr_run_dir d;
    if (npr_run_dir_open(dir, &d, err, sizeof err) != 0)
        return; /* refused above */
    char v[64];
    npr_json_flat_value(d.env, "cells_total", v, sizeof v);
    npr_run_dir_close(&d);
    long n = strtol(v, NULL, 10);
    n = n < 1 ? 1 : n > 64 ? 64 : n;
    npr_resumed_cell *cells;
    if (npr_resume_load(dir, NULL, (size_t)n, &cells, err, sizeof err) == 0)
        npr_resume_free(cells, (size_t)n);
    else
        refused(err);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    write_files(data, size);
    read_run_dir();

    char err[4600];
    npr_ratio *r;
    size_t n;
    if (npr_ratios_compute(dir, &r, &n, err, sizeof err) == 0)
        free(r);
    else
        refused(err);
    /* compare's own reading, whose refusals its command prints */
    run cr;
    if (compare_run_load(&cr, dir, err) == 0)
        compare_run_free(&cr);
    else
        refused(err);

    char *cmp[] = {dir, dir, "--normalize", "--out", compare_csv};
    npr_compare_main(5, cmp);
    char *mrg[] = {dir, "--partial", "--out", merged};
    npr_merge_main(4, mrg);
    resume();
    return 0;
}
