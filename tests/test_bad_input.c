/*
 * The bad-input corpus (issue 9), run through the real binary: every case
 * is generated here into a temp directory and gets a message naming the
 * input and the problem, the right exit status and no death by signal.
 * Model files run as one suite, each bad line followed by a good
 * model=cube line: the bad rows say error, every good row is ok and no
 * row is lost. A model file without read permission fails its row with
 * "Permission denied"; as root (CI), whom modes do not stop, that case
 * runs as nobody (65534), so it is tested there too. It runs nprbench's
 * command line in a forked child (npr_cli_main) rather than the binary,
 * so that it needs nothing on the build tree's path: nobody cannot search
 * a clone under a 0700 home directory, root's usually. Suite, spec and
 * command-line cases exit 2 (3 for an output directory that cannot be
 * made) and write nothing.
 */
/* setgroups(), to drop root's supplementary groups with its uid. */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <grp.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "runs_csv.h"
#include "runs_test.h"
#include "tmp_test.h"

static char tmpdir[256];

#define TINY "frames=2:warmup=0:repeat=1:size=32x32:captures=0"

static void path_in(char *out, size_t n, const char *name)
{
    snprintf(out, n, "%s/%s", tmpdir, name);
}

static void write_bytes(const char *path, const void *p, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(p, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

/* nobody and nogroup (Debian's uid and gid 65534). */
enum { NOBODY = 65534 };

/* Exit statuses of run_child's child when it cannot set the case up
 * (nprbench itself exits 0 to 3). */
enum { CHILD_NO_DROP = 121, CHILD_CAN_READ = 122, CHILD_NO_BINARY = 123 };

/* How run_child runs nprbench: the binary, or its command line in the
 * forked child itself (npr_cli_main, as `main` calls it), which needs no
 * path to the binary and no library beside it. */
typedef enum { BY_EXEC, IN_PROCESS } run_how;

/* Runs nprbench with argv (NULL-terminated, argv[0] included), stderr
 * into err_path; fails on a death by signal or after 120 s. Returns the
 * exit status. With `as_nobody`, the child first drops to nobody (groups,
 * gid, then uid, checked irreversible), and with `unreadable`, checks that
 * it cannot open that file, before it runs nprbench. */
static int run_child(const char *const *argv, const char *err_path,
                     int as_nobody, const char *unreadable, run_how how)
{
    fflush(NULL); /* cmocka's lines are not the child's to write again */
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int fd = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        int null = open("/dev/null", O_WRONLY);
        if (fd < 0 || null < 0)
            _exit(127);
        if (as_nobody) {
            if (setgroups(0, NULL) != 0 || setgid(NOBODY) != 0 ||
                setuid(NOBODY) != 0 || geteuid() != NOBODY ||
                getegid() != NOBODY || setuid(0) == 0)
                _exit(CHILD_NO_DROP);
            /* The mesh cache of the tests' environment belongs to root. */
            setenv("NPR_CACHE_DIR", "off", 1);
        }
        if (unreadable) {
            int probe = open(unreadable, O_RDONLY);
            if (probe >= 0 || errno != EACCES)
                _exit(CHILD_CAN_READ);
        }
        if (how == BY_EXEC && access(NPR_BINARY, X_OK) != 0)
            _exit(CHILD_NO_BINARY);
        dup2(null, 1);
        dup2(fd, 2);
        if (how == IN_PROCESS) {
            /* cmocka's handlers, which would go on with the tests in a
             * crashed child of nprbench's, are not nprbench's own */
            static const int caught[] = {SIGFPE, SIGILL, SIGSEGV, SIGBUS,
                                         SIGSYS};
            for (size_t k = 0; k < sizeof caught / sizeof *caught; k++)
                signal(caught[k], SIG_DFL);
            int argc = 0;
            while (argv[argc])
                argc++;
            /* npr_cli_main takes argv as main() does; it never writes to
             * it. Its status is nprbench's, 0 to 3. */
            int rc = npr_cli_main(argc, (char **)argv);
            fflush(NULL);
            _exit(rc);
        }
        execv(NPR_BINARY, (char *const *)argv);
        _exit(127);
    }
    struct timespec tick = {0, 20 * 1000 * 1000};
    int st = 0;
    for (int i = 0; i < 6000; i++) {
        pid_t w = waitpid(pid, &st, WNOHANG);
        if (w == pid)
            break;
        assert_int_equal(w, 0);
        nanosleep(&tick, NULL);
    }
    if (waitpid(pid, &st, WNOHANG) == 0) {
        kill(pid, SIGKILL);
        waitpid(pid, &st, 0);
        fail_msg("%s: still running after 120 s", argv[2]);
    }
    if (WIFSIGNALED(st))
        fail_msg("nprbench died of signal %d", WTERMSIG(st));
    assert_true(WIFEXITED(st));
    int rc = WEXITSTATUS(st);
    if (rc == CHILD_NO_DROP)
        fail_msg("could not drop to uid and gid %d for good", NOBODY);
    if (rc == CHILD_CAN_READ)
        fail_msg("%s can be opened: the unreadable case would test nothing",
                 unreadable);
    if (rc == CHILD_NO_BINARY)
        fail_msg("%s cannot run %s", as_nobody ? "nobody" : "this user",
                 NPR_BINARY);
    assert_int_not_equal(WEXITSTATUS(st), 127);
    return WEXITSTATUS(st);
}

static int run_binary(const char *const *argv, const char *err_path)
{
    return run_child(argv, err_path, 0, NULL, BY_EXEC);
}

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return buf;
}

static void assert_contains(const char *what, const char *text,
                            const char *needle)
{
    if (!strstr(text, needle))
        fail_msg("%s: '%s' does not say '%s'", what, text, needle);
}

/* ---- model files ---------------------------------------------------- */

#define PLY_HEAD(format, nv, nf)                                             \
    "ply\nformat " format " 1.0\nelement vertex " nv "\n"                   \
    "property float x\nproperty float y\nproperty float z\n"                \
    "element face " nf "\nproperty list uchar int vertex_indices\n"        \
    "end_header\n"
#define TET_V "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
#define TET_F "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
#define TET_OBJ                                                              \
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"                                  \
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
#define TRI_V "v 0 0 0\nv 1 0 0\nv 0 1 0\n"

static void make_garbage(const char *path)
{
    unsigned char b[4096];
    uint32_t x = 12345;
    for (size_t i = 0; i < sizeof b; i++) {
        x = x * 1664525u + 1013904223u;
        b[i] = (unsigned char)(x >> 24);
    }
    b[0] = 0x8f; /* no "ply" magic by chance */
    write_bytes(path, b, sizeof b);
}

static void make_binary_ply_cut(const char *path)
{
    static const char head[] = PLY_HEAD("binary_little_endian", "4", "4");
    char b[sizeof head + 20];
    memcpy(b, head, sizeof head - 1);
    memset(b + sizeof head - 1, 0, 20); /* 5 of the 12 floats, no faces */
    write_bytes(path, b, sizeof head - 1 + 20);
}

static void make_stl_overclaim(const char *path)
{
    unsigned char b[80 + 4 + 50] = {0};
    uint32_t count = 1000000; /* one triangle follows */
    memcpy(b + 80, &count, 4);
    write_bytes(path, b, sizeof b);
}

static void make_polygon_1000(const char *path)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    for (int i = 0; i < 1000; i++)
        fprintf(f, "v %.6f %.6f 0\n", cos(i * 6.283185307179586 / 1000),
                sin(i * 6.283185307179586 / 1000));
    fputc('f', f);
    for (int i = 1; i <= 1000; i++)
        fprintf(f, " %d", i);
    fputc('\n', f);
    assert_int_equal(fclose(f), 0);
}

static void make_huge_claim(const char *path)
{
    char b[200];
    int n = snprintf(b, sizeof b, "%s", PLY_HEAD("ascii", "2000000000",
                                                 "1"));
    memset(b + n, '\n', sizeof b - (size_t)n);
    memcpy(b + n, "0 0 0\n", 6);
    write_bytes(path, b, sizeof b);
}

static void make_directory(const char *path)
{
    assert_int_equal(mkdir(path, 0777), 0);
}

typedef struct model_case {
    const char *file;
    const char *text;            /* the file's content, or NULL: make */
    void (*make)(const char *path);
    const char *problem;         /* in the row's error; NULL: it loads */
} model_case;

static const model_case model_cases[] = {
    {"empty.obj", "", NULL, "too small"},
    {"cut-in-vertex.obj", "v 0 0 0\nv 1 0 0\nv 0 1", NULL, "no faces"},
    {"cut-in-face.obj", TRI_V "f 1 2", NULL, "is a LINE"},
    {"cut-in-header.ply", "ply\nformat ascii 1.0\nelement vertex 4\nprope",
     NULL, "header is cut short"},
    /* Found by fuzz_mesh: no line is exactly end_header. */
    {"end-header-glued.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"
     "end_headerfloat x\n0\n", NULL, "header is cut short"},
    {"cut-after-header.ply", PLY_HEAD("ascii", "4", "4"), NULL,
     "declares 8 elements, one a line, but only 0"},
    {"cut-in-vertices.ply", PLY_HEAD("ascii", "4", "4") "0 0 0\n1 0 0\n0 1",
     NULL, "but only 3 lines"},
    {"cut-in-faces.ply", PLY_HEAD("ascii", "4", "4") TET_V "3 0 2 1\n3 0 1",
     NULL, "but only 6 lines"},
    {"cut-binary.ply", NULL, make_binary_ply_cut, "out of range"},
    {"overclaim.stl", NULL, make_stl_overclaim, "STL"},
    {"garbage.obj", NULL, make_garbage, "mNumMeshes is 0"},
    {"garbage.ply", NULL, make_garbage, "magic number"},
    {"obj-named.ply", TET_OBJ, NULL, "magic number"},
    {"ply-named.stl", PLY_HEAD("ascii", "4", "4") TET_V TET_F, NULL, "STL"},
    {"index-past-end.obj", TRI_V "f 1 2 7\n", NULL, "index out of range"},
    {"index-zero.obj", TRI_V "f 0 1 2\n", NULL, "Invalid face index"},
    {"index-negative.obj", TRI_V "f -100 1 2\n", NULL, "index out of range"},
    {"face-of-1.obj", TRI_V "f 1\n", NULL, "is a POINT"},
    {"face-of-2.obj", TRI_V "f 1 2\n", NULL, "is a LINE"},
    {"polygon-1000.obj", NULL, make_polygon_1000, NULL},
    {"no-faces.obj", TRI_V, NULL, "no faces"},
    {"points.ply",
     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
     "property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
     NULL, "no faces"},
    {"nan.obj",
     "v 0 0 0\nv nan 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n"
     "f 2 3 4\n", NULL, "NaN or infinite"},
    {"inf.obj",
     "v 0 0 0\nv 1 0 0\nv 0 inf 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n"
     "f 2 3 4\n", NULL, "NaN or infinite"},
    {"huge-claim.ply", NULL, make_huge_claim,
     "declares 2000000001 elements"},
    {"a-directory.obj", NULL, make_directory, "not a regular file"},
};
enum { MODEL_CASES = sizeof model_cases / sizeof model_cases[0] };

static void bad_model_files_fail_their_rows_and_every_other_row_runs(
    void **unused)
{
    char paths[MODEL_CASES][512], suite[512], out[512], err[512];
    const char *problem[MODEL_CASES];
    int n = 0;
    for (; n < MODEL_CASES; n++) {
        const model_case *m = &model_cases[n];
        path_in(paths[n], sizeof paths[n], m->file);
        if (m->make)
            m->make(paths[n]);
        else
            write_bytes(paths[n], m->text, strlen(m->text));
        problem[n] = m->problem;
    }
    path_in(suite, sizeof suite, "models.suite");
    path_in(out, sizeof out, "models");
    path_in(err, sizeof err, "models.err");
    FILE *f = fopen(suite, "w");
    assert_non_null(f);
    fprintf(f, ":shade=gooch.vertex:" TINY "\n");
    for (int i = 0; i < n; i++)
        fprintf(f, "model=%s\nmodel=cube\n", paths[i]);
    assert_int_equal(fclose(f), 0);

    const char *argv[] = {"nprbench", "run", suite, "--out", out, NULL};
    assert_int_equal(run_binary(argv, err), NPR_EXIT_CELLS);
    npr_table t;
    runs_test_read(out, &t);
    assert_int_equal(t.nrows, 2 * n);
    for (int i = 0; i < n; i++) {
        const char *status = runs_test_col(&t, 2 * i, NPR_RUNS_COL_status);
        const char *error = runs_test_col(&t, 2 * i, NPR_RUNS_COL_error);
        print_message("%-22s %s %s\n", strrchr(paths[i], '/') + 1, status,
                      error[0] ? error
                               : runs_test_col(&t, 2 * i, NPR_RUNS_COL_faces));
        assert_string_equal(runs_test_col(&t, 2 * i, NPR_RUNS_COL_model),
                            paths[i]);
        if (problem[i]) {
            assert_string_equal(status, "error");
            assert_contains(paths[i], error, paths[i]);
            assert_contains(paths[i], error, problem[i]);
        } else {
            /* The 1,000-gon loads: assimp fans it into 998 triangles. */
            assert_string_equal(status, "ok");
            assert_string_equal(runs_test_col(&t, 2 * i, NPR_RUNS_COL_faces),
                                "998");
        }
        assert_string_equal(runs_test_col(&t, 2 * i + 1, NPR_RUNS_COL_status),
                            "ok");
        assert_string_equal(runs_test_col(&t, 2 * i + 1, NPR_RUNS_COL_model),
                            "cube");
    }
    npr_table_free(&t);
}

/* A mode-000 model file, then a good line, run in process in a child
 * (run_child's IN_PROCESS) for any user. As root the child is nobody: the
 * case directory is nobody's (the run is written there) and the temp
 * directory searchable by others, so that only the file's own mode
 * refuses it; the child checks that it cannot open the file before it
 * runs nprbench. */
static void unreadable_model_file_fails_its_row_as_any_user(void **unused)
{
    const int root = geteuid() == 0;
    char dir[512], file[600], suite[600], out[600], err[600];
    path_in(dir, sizeof dir, "unreadable");
    assert_int_equal(mkdir(dir, 0755), 0);
    if (root) {
        assert_int_equal(chmod(tmpdir, 0711), 0); /* mkdtemp's is 0700 */
        assert_int_equal(chown(dir, NOBODY, NOBODY), 0);
    }
    snprintf(file, sizeof file, "%s/no-permission.obj", dir);
    snprintf(suite, sizeof suite, "%s/unreadable.suite", dir);
    snprintf(out, sizeof out, "%s/run", dir);
    snprintf(err, sizeof err, "%s/run.err", dir);
    write_bytes(file, TET_OBJ, sizeof TET_OBJ - 1);
    assert_int_equal(chmod(file, 0), 0);
    FILE *f = fopen(suite, "w");
    assert_non_null(f);
    fprintf(f, ":shade=gooch.vertex:" TINY "\nmodel=%s\nmodel=cube\n", file);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(chmod(suite, 0644), 0);

    const char *argv[] = {"nprbench", "run", suite, "--out", out, NULL};
    assert_int_equal(run_child(argv, err, root, file, IN_PROCESS),
                     NPR_EXIT_CELLS);
    npr_table t;
    runs_test_read(out, &t);
    assert_int_equal(t.nrows, 2);
    const char *error = runs_test_col(&t, 0, NPR_RUNS_COL_error);
    print_message("%s (as %s): %s\n", strrchr(file, '/') + 1,
                  root ? "nobody" : "this user", error);
    assert_string_equal(runs_test_col(&t, 0, NPR_RUNS_COL_model), file);
    assert_string_equal(runs_test_col(&t, 0, NPR_RUNS_COL_status), "error");
    assert_contains(file, error, file);
    assert_contains(file, error, "Permission denied");
    assert_string_equal(runs_test_col(&t, 1, NPR_RUNS_COL_status), "ok");
    assert_string_equal(runs_test_col(&t, 1, NPR_RUNS_COL_model), "cube");
    npr_table_free(&t);
}

/* ---- suites, specs and the command line ----------------------------- */

typedef enum { IN_SUITE, IN_SPEC, IN_ARGS } where;

typedef struct usage_case {
    const char *name;
    where where;
    const char *text;      /* suite text, spec, or one argument */
    int exit;
    const char *problem;
} usage_case;

static const usage_case usage_cases[] = {
    {"unknown-key", IN_SUITE, "model=cube:shade=gooch.vertex:bogus=1\n",
     NPR_EXIT_USAGE, "unknown key 'bogus'"},
    {"unknown-variant", IN_SUITE, "model=cube:shade=gooch.nosuch\n",
     NPR_EXIT_USAGE, "no such shade variant"},
    {"out-of-range", IN_SUITE, "model=cube:shade=cel.pixel:levels=9999\n",
     NPR_EXIT_USAGE, "levels must be an integer in 1..256"},
    {"size-0x0", IN_SUITE, "model=cube:shade=gooch.vertex:size=0x0\n",
     NPR_EXIT_USAGE, "size=0x0: size must be WxH"},
    {"size-huge", IN_SUITE,
     "model=cube:shade=gooch.vertex:size=100000x100000\n", NPR_EXIT_USAGE,
     "each side in 1..16384"},
    {"frames-negative", IN_SUITE, "model=cube:shade=gooch.vertex:frames=-1\n",
     NPR_EXIT_USAGE, "frames=-1: frames must be an integer"},
    {"empty-sweep-value", IN_SUITE,
     "model=cube:shade=gooch.vertex,,cel.pixel\n", NPR_EXIT_USAGE,
     "shade= has an empty value in its sweep"},
    {"megabyte-line", IN_SUITE, NULL, NPR_EXIT_USAGE, "longer than 65536"},
    {"non-utf8-value", IN_SUITE, "model=cube:shade=gooch\xff\xfe.vertex\n",
     NPR_EXIT_USAGE, "no such shade variant"},
    {"non-utf8-key", IN_SUITE, "model=cube:shade=gooch.vertex:\xff\xfe=1\n",
     NPR_EXIT_USAGE, "unknown key '\xff\xfe'"},
    {"missing-suite", IN_SUITE, NULL, NPR_EXIT_USAGE,
     "No such file or directory"},
    {"spec-unknown-key", IN_SPEC, "model=cube:nosuchkey=1", NPR_EXIT_USAGE,
     "unknown key 'nosuchkey'"},
    {"unknown-flag", IN_ARGS, "--frobnicate", NPR_EXIT_USAGE,
     "unknown option --frobnicate"},
    {"bench-no-argument", IN_ARGS, "-b", NPR_EXIT_USAGE,
     "-b needs an argument"},
    {"out-no-argument", IN_ARGS, "--out", NPR_EXIT_USAGE,
     "--out needs an argument"},
    {"out-under-a-file", IN_ARGS, NULL, NPR_EXIT_OUTPUT, "Not a directory"},
};

static void bad_suites_specs_and_command_lines_exit_and_say_why(
    void **unused)
{
    for (size_t i = 0; i < sizeof usage_cases / sizeof usage_cases[0]; i++) {
        const usage_case *u = &usage_cases[i];
        char input[512], out[512], err[512], name[64];
        snprintf(name, sizeof name, "%s.suite", u->name);
        path_in(input, sizeof input, name);
        snprintf(name, sizeof name, "%s.out", u->name);
        path_in(out, sizeof out, name);
        snprintf(name, sizeof name, "%s.err", u->name);
        path_in(err, sizeof err, name);
        const char *spec = "model=cube:shade=gooch.vertex:" TINY;
        const char *argv[8] = {"nprbench", "run"};
        int argc = 2;
        const char *named = input; /* what the message must name */
        if (u->where == IN_SUITE) {
            if (strcmp(u->name, "megabyte-line") == 0) {
                size_t n = (size_t)1 << 20;
                char *text = malloc(n + 40);
                assert_non_null(text);
                int h = snprintf(text, 40, "model=cube:seed=");
                memset(text + h, '1', n);
                text[h + n] = '\n';
                write_bytes(input, text, (size_t)h + n + 1);
                free(text);
            } else if (u->text) {
                write_bytes(input, u->text, strlen(u->text));
            }
            argv[argc++] = input;
        } else if (u->where == IN_SPEC) {
            argv[argc++] = "-b";
            argv[argc++] = u->text;
            named = "-b #1";
        } else if (u->text) {
            argv[argc++] = "-b";
            argv[argc++] = spec;
            argv[argc++] = u->text;
            named = u->text;
        } else { /* --out under a regular file */
            char file[512];
            path_in(file, sizeof file, "plain-file");
            write_bytes(file, "x", 1);
            snprintf(out, sizeof out, "%s/sub", file);
            argv[argc++] = "-b";
            argv[argc++] = spec;
            named = out;
        }
        if (!(u->where == IN_ARGS && u->text)) {
            argv[argc++] = "--out";
            argv[argc++] = out;
        }
        argv[argc] = NULL;
        int rc = run_binary(argv, err);
        const char *msg = read_text(err);
        print_message("%-18s exit %d: %.*s\n", u->name, rc,
                      (int)strcspn(msg, "\n"), msg);
        assert_int_equal(rc, u->exit);
        assert_contains(u->name, msg, named);
        assert_contains(u->name, msg, u->problem);
        struct stat st;
        if (u->exit == NPR_EXIT_USAGE)
            assert_int_not_equal(stat(out, &st), 0); /* nothing written */
    }
}

int main(void)
{
    if (tmp_test_make(tmpdir, sizeof tmpdir, "/tmp", "nprbench-test-bad"))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(
            bad_model_files_fail_their_rows_and_every_other_row_runs),
        cmocka_unit_test(unreadable_model_file_fails_its_row_as_any_user),
        cmocka_unit_test(bad_suites_specs_and_command_lines_exit_and_say_why),
    };
    return tmp_test_done(tmpdir, cmocka_run_group_tests(tests, NULL, NULL));
}
