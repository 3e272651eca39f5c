/*
 * The mesh cache's checks (harness/mesh_cache.h): a byte flipped anywhere
 * in an entry, header, path, positions, indices or the checksum itself, is
 * caught, said once on stderr and rebuilt from the file, after which the
 * entry is whole again; a run's frames after a corrupt entry are a clean
 * run's, byte for byte, with model_source `file`; and two processes
 * writing and reading one entry at once never read half of it.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <xxhash.h>

#include "cli_test.h"
#include "mesh_cache.h"
#include "model.h"
#include "runs_test.h"
#include "tmp_test.h"

typedef npr_mesh_cache_header header;

static char tmpdir[256];

/* A fresh, empty cache directory named name, as NPR_CACHE_DIR. */
static void use_cache(const char *name)
{
    char dir[512];
    snprintf(dir, sizeof dir, "%s/%s", tmpdir, name);
    assert_int_equal(mkdir(dir, 0777), 0);
    setenv("NPR_CACHE_DIR", dir, 1);
}

static unsigned char *read_all(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    *n = (size_t)ftell(f);
    rewind(f);
    unsigned char *b = malloc(*n + 1);
    assert_non_null(b);
    assert_int_equal(fread(b, 1, *n, f), *n);
    fclose(f);
    return b;
}

static void write_all(const char *path, const void *b, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(b, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

/* A copy of the model file at from, as dir/name, in tmpdir. */
static void copy_model(const char *from, const char *name, char *to,
                       size_t n)
{
    snprintf(to, n, "%s/%s", tmpdir, name);
    size_t size;
    unsigned char *b = read_all(from, &size);
    write_all(to, b, size);
    free(b);
}

/* The checksum an entry of n bytes should carry, by the rule in
 * mesh_cache.h: XXH3-64 of the entry with its checksum field zero. */
static void forge_checksum(unsigned char *entry, size_t n)
{
    uint64_t zero = 0, sum;
    size_t at = offsetof(header, checksum);
    memcpy(entry + at, &zero, sizeof zero);
    sum = XXH3_64bits(entry, n);
    memcpy(entry + at, &sum, sizeof sum);
}

/* stderr goes into a file between capture_start and capture_end (for the
 * children too), which returns what was written there (malloc'd). */
static int saved_stderr = -1;

static void capture_start(void)
{
    char path[512];
    snprintf(path, sizeof path, "%s/stderr.txt", tmpdir);
    fflush(stderr);
    saved_stderr = dup(2);
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    assert_true(saved_stderr >= 0 && fd >= 0);
    dup2(fd, 2);
    close(fd);
}

static char *capture_end(void)
{
    char path[512];
    fflush(stderr);
    dup2(saved_stderr, 2);
    close(saved_stderr);
    snprintf(path, sizeof path, "%s/stderr.txt", tmpdir);
    size_t n;
    char *text = (char *)read_all(path, &n);
    text[n] = '\0';
    return text;
}

/* How many lines of text hold what. */
static int lines_with(const char *text, const char *what)
{
    int count = 0;
    for (const char *line = text; *line;) {
        const char *end = strchr(line, '\n');
        size_t len = end ? (size_t)(end - line) : strlen(line);
        const char *hit = strstr(line, what);
        count += hit && hit < line + len;
        line += len + (end != NULL);
    }
    return count;
}

/* Loads path with stderr captured; its text goes to *said (malloc'd). */
static void load(const char *path, npr_mesh *m, char **said)
{
    char err[1024];
    capture_start();
    int rc = npr_model_load(path, m, err, sizeof err);
    *said = capture_end();
    if (rc != 0)
        fail_msg("%s", err);
}

static void assert_same_mesh(const npr_mesh *a, const npr_mesh *b)
{
    assert_int_equal(a->vertex_count, b->vertex_count);
    assert_int_equal(a->face_count, b->face_count);
    assert_memory_equal(a->positions, b->positions,
                        (size_t)a->vertex_count * 3 * sizeof(float));
    assert_memory_equal(a->indices, b->indices,
                        (size_t)a->face_count * 3 * sizeof(uint32_t));
    assert_memory_equal(&a->model_scale, &b->model_scale,
                        sizeof a->model_scale);
    assert_memory_equal(a->model_center, b->model_center,
                        sizeof a->model_center);
}

/* The entry as written by a clean load, and where its parts lie. */
typedef struct entry {
    char model[512], file[1024];
    unsigned char *bytes;
    size_t size, path_at, positions_at, indices_at;
    npr_mesh mesh; /* the clean load, from the file */
} entry;

static void entry_make(entry *e, const char *from, const char *name)
{
    copy_model(from, name, e->model, sizeof e->model);
    assert_int_equal(
        npr_mesh_cache_entry_path(e->model, e->file, sizeof e->file), 0);
    char *said;
    load(e->model, &e->mesh, &said);
    assert_string_equal(e->mesh.source, "file");
    assert_string_equal(said, "");
    free(said);
    e->bytes = read_all(e->file, &e->size);
    header h;
    memcpy(&h, e->bytes, sizeof h);
    assert_int_equal(h.version, NPR_MESH_CACHE_VERSION);
    e->path_at = sizeof h;
    e->positions_at = e->path_at + h.path_len;
    e->indices_at = e->positions_at + (size_t)h.vertex_count * 12;
    assert_int_equal(e->indices_at + (size_t)h.face_count * 12, e->size);
}

static void entry_free(entry *e)
{
    free(e->bytes);
    npr_mesh_free(&e->mesh);
}

/* Loads e's model once the entry on disk holds bad (n bytes): the mesh
 * comes from the file, equal to the clean load, with one message naming
 * the entry and the model when corrupt (none when not); the entry is then
 * the clean one again, and a second load reads it without a word. */
static void assert_rebuilt(const entry *e, const unsigned char *bad,
                           size_t n, int corrupt, const char *what)
{
    write_all(e->file, bad, n);
    npr_mesh m;
    char *said;
    load(e->model, &m, &said);
    if (strcmp(m.source, "file") != 0)
        fail_msg("%s: the load came from %s", what, m.source);
    assert_same_mesh(&m, &e->mesh);
    npr_mesh_free(&m);
    int lines = lines_with(said, "");
    if (lines != corrupt || lines_with(said, "corrupt") != corrupt ||
        lines_with(said, e->file) != corrupt ||
        lines_with(said, e->model) != corrupt ||
        lines_with(said, "rebuilt") != corrupt)
        fail_msg("%s: stderr said '%s'", what, said);
    free(said);

    size_t size;
    unsigned char *now = read_all(e->file, &size);
    assert_int_equal(size, e->size);
    assert_memory_equal(now, e->bytes, size);
    free(now);
    load(e->model, &m, &said);
    assert_string_equal(m.source, "cache");
    assert_string_equal(said, "");
    assert_same_mesh(&m, &e->mesh);
    npr_mesh_free(&m);
    free(said);
}

/* The clean entry with byte `at` XOR-ed with x. */
static void assert_flip_caught(const entry *e, size_t at, unsigned x,
                               const char *what)
{
    unsigned char *bad = malloc(e->size);
    assert_non_null(bad);
    memcpy(bad, e->bytes, e->size);
    bad[at] ^= (unsigned char)x;
    assert_rebuilt(e, bad, e->size, 1, what);
    free(bad);
}

static void a_flipped_byte_anywhere_is_caught_said_once_and_rebuilt(
    void **unused)
{
    use_cache("flips");
    entry e;
    entry_make(&e, "/usr/share/assimp/models/OFF/Wuson.off", "wuson.off");
    header h;
    memcpy(&h, e.bytes, sizeof h);

    /* Every header field, at its lowest byte (the double's lowest
     * mantissa bit: a change too small for any check but the checksum). */
    static const struct {
        const char *name;
        size_t at;
    } fields[] = {
        {"magic", offsetof(header, magic)},
        {"version", offsetof(header, version)},
        {"path_len", offsetof(header, path_len)},
        {"checksum", offsetof(header, checksum)},
        {"checksum's last byte", offsetof(header, checksum) + 7},
        {"vertex_count", offsetof(header, vertex_count)},
        {"face_count", offsetof(header, face_count)},
        {"size", offsetof(header, size)},
        {"mtime_sec", offsetof(header, mtime_sec)},
        {"mtime_nsec", offsetof(header, mtime_nsec)},
        {"inode", offsetof(header, inode)},
        {"weld_tolerance", offsetof(header, weld_tolerance)},
        {"model_scale", offsetof(header, model_scale)},
        {"model_center x", offsetof(header, model_center)},
        {"model_center y", offsetof(header, model_center) + 8},
        {"model_center z", offsetof(header, model_center) + 16},
    };
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++)
        assert_flip_caught(&e, fields[i].at, 0x01, fields[i].name);

    assert_flip_caught(&e, e.path_at, 0x01, "the path's first byte");
    assert_flip_caught(&e, e.positions_at - 1, 0x01, "the path's last byte");

    /* The first, a middle and the last of the positions, at the lowest
     * mantissa bit, which leaves them finite; of the indices, the same
     * three moved to a neighbouring vertex, still in range. */
    size_t last[2] = {(size_t)h.vertex_count * 3 - 1,
                      (size_t)h.face_count * 3 - 1};
    for (int k = 0; k < 3; k++) {
        size_t v = k * last[0] / 2, i = k * last[1] / 2;
        assert_flip_caught(&e, e.positions_at + 4 * v, 0x01, "a position");
        uint32_t index;
        while (memcpy(&index, e.bytes + e.indices_at + 4 * i, 4),
               (index ^ 1u) >= h.vertex_count)
            i = (i + 1) % (last[1] + 1);
        assert_flip_caught(&e, e.indices_at + 4 * i, 0x01, "an index");
    }
    entry_free(&e);
}

static void a_cut_long_or_invalid_entry_is_corrupt(void **unused)
{
    use_cache("cut");
    entry e;
    entry_make(&e, "/usr/share/assimp/models/OFF/Wuson.off", "wuson.off");
    header h;
    memcpy(&h, e.bytes, sizeof h);
    unsigned char *bad = malloc(e.size + 1);
    assert_non_null(bad);

    memcpy(bad, e.bytes, e.size);
    assert_rebuilt(&e, bad, 0, 1, "an empty entry");
    assert_rebuilt(&e, bad, sizeof h - 1, 1, "an entry cut in its header");
    assert_rebuilt(&e, bad, e.size - 1, 1, "an entry one byte short");
    bad[e.size] = 0;
    assert_rebuilt(&e, bad, e.size + 1, 1, "an entry one byte long");

    /* A checksum that matches does not make a bad mesh good. */
    uint32_t out_of_range = h.vertex_count;
    memcpy(bad + e.size - 4, &out_of_range, 4);
    forge_checksum(bad, e.size);
    assert_rebuilt(&e, bad, e.size, 1, "an index out of range");
    memcpy(bad, e.bytes, e.size);
    float nan = NAN;
    memcpy(bad + e.positions_at + 4, &nan, 4);
    forge_checksum(bad, e.size);
    assert_rebuilt(&e, bad, e.size, 1, "a NaN position");
    free(bad);
    entry_free(&e);
}

/* What the checksum is, as mesh_cache.h states it: an entry changed and
 * given the checksum it should then have is used as it is. And what is
 * stale is not corrupt: another version's entry, or one of version 1,
 * which carried no checksum, is rebuilt without a word. */
static void a_matching_checksum_is_trusted_and_other_versions_are_stale(
    void **unused)
{
    use_cache("versions");
    entry e;
    entry_make(&e, "/usr/share/assimp/models/OFF/Wuson.off", "wuson.off");
    unsigned char *changed = malloc(e.size);
    assert_non_null(changed);
    memcpy(changed, e.bytes, e.size);
    double scale = 42.0;
    memcpy(changed + offsetof(header, model_scale), &scale, sizeof scale);
    forge_checksum(changed, e.size);
    write_all(e.file, changed, e.size);
    npr_mesh m;
    char *said;
    load(e.model, &m, &said);
    assert_string_equal(m.source, "cache");
    assert_string_equal(said, "");
    assert_true(m.model_scale == 42.0);
    npr_mesh_free(&m);
    free(said);

    for (uint32_t version = 1; version <= NPR_MESH_CACHE_VERSION + 1;
         version += NPR_MESH_CACHE_VERSION) {
        memcpy(changed, e.bytes, e.size);
        memcpy(changed + offsetof(header, version), &version, 4);
        if (version != 1)
            forge_checksum(changed, e.size);
        assert_rebuilt(&e, changed, e.size, 0, "another version's entry");
    }
    free(changed);
    entry_free(&e);
}

/* Two processes that each write the entry and read it back, over and
 * over, at once: every read is a hit on a whole entry, and no load ever
 * finds one corrupt. */
static void two_processes_filling_one_cache_never_read_half_an_entry(
    void **unused)
{
    char model[512];
    copy_model(npr_model_find("bunny")->path, "bunny.obj", model,
               sizeof model);
    npr_mesh ref;
    char err[1024];
    setenv("NPR_CACHE_DIR", "off", 1);
    assert_int_equal(npr_model_load(model, &ref, err, sizeof err), 0);
    for (int round = 0; round < 4; round++) {
        char name[32];
        snprintf(name, sizeof name, "together-%d", round);
        use_cache(name);
        capture_start();
        pid_t pid[2];
        for (int k = 0; k < 2; k++) {
            pid[k] = fork();
            if (pid[k] != 0)
                continue;
            /* A child: its first load fills the cache, as a run does. */
            npr_mesh m;
            int bad = npr_model_load(model, &m, err, sizeof err) != 0;
            for (int i = 0; i < 20 && !bad; i++) {
                npr_mesh again = {0};
                char why[1024] = "";
                bad = npr_mesh_cache_store(model, &m) != 0 ||
                      npr_mesh_cache_load(model, &again, why,
                                          sizeof why) != 0 ||
                      again.vertex_count != ref.vertex_count ||
                      memcmp(again.positions, ref.positions,
                             (size_t)ref.vertex_count * 12) != 0 ||
                      memcmp(again.indices, ref.indices,
                             (size_t)ref.face_count * 12) != 0;
                if (why[0])
                    fprintf(stderr, "%s\n", why);
                npr_mesh_free(&again);
            }
            _exit(bad);
        }
        int status[2];
        for (int k = 0; k < 2; k++)
            assert_int_equal(waitpid(pid[k], &status[k], 0), pid[k]);
        char *said = capture_end();
        for (int k = 0; k < 2; k++)
            if (!WIFEXITED(status[k]) || WEXITSTATUS(status[k]) != 0 ||
                said[0])
                fail_msg("round %d: a process failed to write or read the "
                         "entry whole: '%s'", round, said);
        free(said);
        npr_mesh m;
        load(model, &m, &said);
        assert_string_equal(m.source, "cache");
        assert_string_equal(said, "");
        assert_same_mesh(&m, &ref);
        npr_mesh_free(&m);
        free(said);
    }
    npr_mesh_free(&ref);
}

/* A run of spec into tmpdir/name, with stderr captured into *said; its
 * only row's model_source and its first capture (malloc'd, *n bytes). */
static unsigned char *run_cell(const char *spec, const char *name,
                               char **said, char *source, size_t *n)
{
    char out[512], png[600];
    snprintf(out, sizeof out, "%s/%s", tmpdir, name);
    capture_start();
    int rc = CLI("run", "-b", spec, "--out", out);
    *said = capture_end();
    if (rc != NPR_EXIT_OK)
        fail_msg("%s exited %d: %s", spec, rc, *said);
    npr_table t;
    runs_test_read(out, &t);
    assert_int_equal(t.nrows, 1);
    assert_string_equal(runs_test_col(&t, 0, NPR_RUNS_COL_status), "ok");
    snprintf(source, 16, "%s", runs_test_col(&t, 0, NPR_RUNS_COL_model_source));
    npr_table_free(&t);
    snprintf(png, sizeof png, "%s/frames/cell-001/capture-0000.png", out);
    return read_all(png, n);
}

static void frames_after_a_corrupt_entry_are_a_clean_runs(void **unused)
{
    char model[512], file[1024], spec[800], source[16];
    copy_model(npr_model_find("bunny")->path, "run-bunny.obj", model,
               sizeof model);
    use_cache("run");
    assert_int_equal(npr_mesh_cache_entry_path(model, file, sizeof file), 0);
    snprintf(spec, sizeof spec,
             "model=%s:shade=gooch.vertex:lines=silhouette.perframe:"
             "frames=2:warmup=0:repeat=1:size=96x96:save=first",
             model);
    char *said;
    size_t n, n2;
    unsigned char *fresh = run_cell(spec, "fill", &said, source, &n);
    assert_string_equal(source, "file");
    free(said);
    unsigned char *clean = run_cell(spec, "clean", &said, source, &n2);
    assert_string_equal(source, "cache");
    assert_int_equal(lines_with(said, "corrupt"), 0);
    free(said);
    assert_int_equal(n2, n);
    assert_memory_equal(clean, fresh, n);

    /* Every 50th vertex moved by up to half its coordinate: a bunny that
     * looks different, as the last run, with the checksum forged to match,
     * shows. */
    size_t size;
    unsigned char *good = read_all(file, &size);
    header h;
    memcpy(&h, good, sizeof h);
    unsigned char *bad = malloc(size);
    assert_non_null(bad);
    memcpy(bad, good, size);
    for (uint32_t v = 0; v < h.vertex_count; v += 50)
        bad[sizeof h + h.path_len + 12 * v + 2] ^= 0x40;
    write_all(file, bad, size);
    unsigned char *after = run_cell(spec, "corrupt", &said, source, &n2);
    assert_string_equal(source, "file");
    if (lines_with(said, "corrupt") != 1 || lines_with(said, file) != 1)
        fail_msg("stderr said '%s'", said);
    free(said);
    assert_int_equal(n2, n);
    assert_memory_equal(after, clean, n);
    free(after);

    forge_checksum(bad, size);
    write_all(file, bad, size);
    after = run_cell(spec, "forged", &said, source, &n2);
    assert_string_equal(source, "cache");
    free(said);
    assert_true(n2 != n || memcmp(after, clean, n) != 0);
    free(after);
    free(bad);
    free(good);
    free(clean);
    free(fresh);
}

int main(void)
{
    if (tmp_test_make(tmpdir, sizeof tmpdir, "/tmp", "nprbench-test-cache"))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(
            a_flipped_byte_anywhere_is_caught_said_once_and_rebuilt),
        cmocka_unit_test(a_cut_long_or_invalid_entry_is_corrupt),
        cmocka_unit_test(
            a_matching_checksum_is_trusted_and_other_versions_are_stale),
        cmocka_unit_test(
            two_processes_filling_one_cache_never_read_half_an_entry),
        cmocka_unit_test(frames_after_a_corrupt_entry_are_a_clean_runs),
    };
    return tmp_test_done(tmpdir, cmocka_run_group_tests(tests, NULL, NULL));
}
