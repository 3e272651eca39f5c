/*
 * Derived model data is built on demand: only what a cell's variants
 * declare, at most once per model per run, recorded in `built` and
 * `prep_ms`; level of detail and model sets work through the runner.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model.h"
#include "runner.h"
#include "spec.h"

/* A line variant for the tests: asks for creases at `crease` degrees and
 * records what setup was handed. */
static const npr_param_def probe_params[] = {
    {"crease", NPR_PARAM_FLOAT, "30", 0, 180, NULL, "threshold"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

static npr_scene seen;
static int dummy_state;

static int probe_setup(const npr_scene *scene, void **state, char *err,
                       size_t errlen)
{
    seen = *scene;
    *state = &dummy_state;
    return 0;
}

static void probe_draw(void *state, const npr_frame *frame) {}
static void probe_teardown(void *state) {}

static const npr_variant probe = {
    .name = "test.probe",
    .kind = NPR_KIND_LINES,
    .summary = "records its scene",
    .cite = "none",
    .params = probe_params,
    .needs = NPR_NEED_CREASES,
    .setup = probe_setup,
    .draw = probe_draw,
    .teardown = probe_teardown,
};

static npr_runner *runner;

static int group_setup(void **state)
{
    runner = npr_runner_create();
    return runner ? 0 : -1;
}

static int group_teardown(void **state)
{
    npr_runner_destroy(runner);
    return 0;
}

/* One cell from spec, optionally with the probe as its line variant at a
 * crease threshold. */
static void make_cell(npr_cell *out, const char *spec, const char *crease)
{
    npr_cell_list l = {0};
    char err[1024];
    if (npr_spec_expand(spec, NULL, "test", &l, err, sizeof err) != 0)
        fail_msg("%s: %s", spec, err);
    assert_int_equal(l.count, 1);
    *out = l.cells[0];
    npr_cell_list_free(&l);
    if (crease) {
        out->variant[NPR_KIND_LINES] = &probe;
        assert_int_equal(npr_param_parse(&probe_params[0], crease,
                                         &out->params[NPR_KIND_LINES][0], err,
                                         sizeof err),
                         0);
    }
}

static void open_close(const npr_cell *c, npr_cell_result *res)
{
    memset(res, 0, sizeof *res);
    memset(&seen, 0, sizeof seen);
    npr_cell_ctx *x = npr_cell_open(runner, c, res);
    if (!x)
        fail_msg("cell failed: %s", res->error);
    npr_cell_close(x);
}

static void gooch_without_lines_builds_no_adjacency(void **state)
{
    npr_cell c;
    npr_cell_result res;
    make_cell(&c, "model=icosphere-3:shade=gooch.vertex:size=32x32", NULL);
    open_close(&c, &res);
    assert_string_equal(res.built, "cache_order,normals");
    assert_null(strstr(res.built, "adjacency"));
    assert_null(strstr(res.built, "creases"));
}

static void creases_are_built_once_per_model_and_threshold(void **state)
{
    npr_cell c;
    npr_cell_result res;
    make_cell(&c, "model=cube:size=32x32:captures=0", "30");
    open_close(&c, &res);
    assert_string_equal(res.built,
                        "cache_order,face_normals,adjacency,creases(30)");
    assert_non_null(seen.adjacency);
    assert_non_null(seen.face_normals);
    assert_null(seen.gpu); /* not asked for */
    assert_int_equal(seen.adjacency->edge_count, 18);
    assert_int_equal(seen.crease_count, 12);

    /* The same model and threshold again: nothing is built. */
    open_close(&c, &res);
    assert_string_equal(res.built, "");
    assert_true(res.prep_ms == 0.0);
    assert_int_equal(seen.crease_count, 12);

    /* Another threshold: only its crease set is new. 100 degrees is more
     * than the cube's 90, so there is none. */
    make_cell(&c, "model=cube:size=32x32:captures=0", "100");
    open_close(&c, &res);
    assert_string_equal(res.built, "creases(100)");
    assert_int_equal(seen.crease_count, 0);

    /* Adding shading later builds just the vertex normals. */
    make_cell(&c, "model=cube:shade=gooch.vertex:size=32x32:captures=0",
              "30");
    open_close(&c, &res);
    assert_string_equal(res.built, "normals");
    assert_int_equal(seen.crease_count, 12);
}

static void lod_halves_the_faces_and_records_its_error(void **state)
{
    npr_cell full, half;
    npr_cell_result a, b;
    make_cell(&full, "model=sphere-16:shade=gooch.vertex:size=32x32", NULL);
    make_cell(&half, "model=sphere-16:shade=gooch.vertex:size=32x32:lod=0.5",
              NULL);
    open_close(&full, &a);
    open_close(&half, &b);
    assert_int_equal(a.faces, 2 * 32 * 15);
    assert_true(b.faces <= a.faces / 2 + a.faces / 20);
    assert_true(b.faces >= a.faces / 2 - a.faces / 10);
    assert_non_null(strstr(b.built, "lod"));
    assert_true(b.lod_error > 0.0 && b.lod_error < 0.1);
    assert_true(a.lod_error == 0.0);
    assert_int_equal(b.stats.border_edges, 0); /* still closed */
    assert_true(b.stats.closed);
}

static void a_bad_model_fails_its_cell_only(void **state)
{
    npr_cell bad, good;
    npr_cell_result res;
    make_cell(&bad, "model=nan:shade=gooch.vertex:size=32x32", NULL);
    memset(&res, 0, sizeof res);
    assert_null(npr_cell_open(runner, &bad, &res));
    assert_non_null(strstr(res.error, "NaN or infinite"));
    assert_false(res.loaded);
    make_cell(&good, "model=cube:shade=gooch.vertex:size=32x32", NULL);
    open_close(&good, &res);
    assert_true(res.loaded);
    assert_int_equal(res.faces, 12);
}

static void set_sweeps_the_models_of_the_set(void **state)
{
    npr_cell_list l = {0};
    char err[1024];
    assert_int_equal(npr_spec_expand("set=analytic,extremes:frames=2", NULL,
                                     "t", &l, err, sizeof err),
                     0);
    assert_int_equal(l.count, 11 + 8);
    assert_string_equal(l.cells[0].set, "analytic");
    assert_string_equal(l.cells[0].key[NPR_KEY_MODEL].text, "sphere");
    assert_string_equal(l.cells[11].set, "extremes");
    assert_string_equal(l.cells[11].key[NPR_KEY_MODEL].text, "slivers");
    npr_cell_list_free(&l);

    assert_int_equal(npr_spec_expand("set=nope", NULL, "t", &l, err,
                                     sizeof err),
                     -1);
    assert_non_null(strstr(err, "set=nope: no such model set"));
    assert_non_null(strstr(err, "standard"));
    assert_int_equal(npr_spec_expand("set=analytic:model=bunny", NULL, "t", &l,
                                     err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "not both"));
    /* A model= default gives way to a line's set=. */
    assert_int_equal(npr_spec_expand("set=extremes", "model=bunny", "t", &l,
                                     err, sizeof err),
                     0);
    assert_int_equal(l.count, 8);
    npr_cell_list_free(&l);
}

/* Copies a file byte for byte. */
static void copy_file(const char *from, const char *to)
{
    FILE *in = fopen(from, "rb"), *out = fopen(to, "wb");
    assert_non_null(in);
    assert_non_null(out);
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        assert_int_equal(fwrite(buf, 1, n, out), n);
    fclose(in);
    assert_int_equal(fclose(out), 0);
}

static void load_or_fail(const char *path, npr_mesh *m)
{
    char err[1024];
    if (npr_model_load(path, m, err, sizeof err) != 0)
        fail_msg("%s", err);
}

static void mesh_cache_serves_an_unchanged_file_and_rereads_a_changed_one(
    void **state)
{
    char dir[] = "/tmp/nprbench-test-cache-XXXXXX", model[128], cmd[160];
    assert_non_null(mkdtemp(dir));
    snprintf(model, sizeof model, "%s/wuson.off", dir);
    copy_file("/usr/share/assimp/models/OFF/Wuson.off", model);
    const char *env = getenv("NPR_CACHE_DIR");
    char saved[512] = "";
    snprintf(saved, sizeof saved, "%s", env ? env : "");
    setenv("NPR_CACHE_DIR", dir, 1);

    npr_mesh a, b, c;
    load_or_fail(model, &a);
    assert_string_equal(a.source, "file");
    load_or_fail(model, &b);
    assert_string_equal(b.source, "cache");
    assert_int_equal(b.vertex_count, a.vertex_count);
    assert_int_equal(b.face_count, a.face_count);
    assert_memory_equal(b.positions, a.positions,
                        (size_t)a.vertex_count * 3 * sizeof(float));
    assert_memory_equal(b.indices, a.indices,
                        (size_t)a.face_count * 3 * sizeof(uint32_t));
    assert_true(b.model_scale == a.model_scale);

    /* A new modification time makes the entry stale. */
    struct timespec times[2] = {{1000000000, 0}, {1000000000, 0}};
    assert_int_equal(utimensat(AT_FDCWD, model, times, 0), 0);
    load_or_fail(model, &c);
    assert_string_equal(c.source, "file");
    npr_mesh_free(&c);

    setenv("NPR_CACHE_DIR", "off", 1);
    load_or_fail(model, &c);
    assert_string_equal(c.source, "file");
    if (env)
        setenv("NPR_CACHE_DIR", saved, 1);
    else
        unsetenv("NPR_CACHE_DIR");

    npr_mesh_free(&a);
    npr_mesh_free(&b);
    npr_mesh_free(&c);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gooch_without_lines_builds_no_adjacency),
        cmocka_unit_test(creases_are_built_once_per_model_and_threshold),
        cmocka_unit_test(lod_halves_the_faces_and_records_its_error),
        cmocka_unit_test(a_bad_model_fails_its_cell_only),
        cmocka_unit_test(set_sweeps_the_models_of_the_set),
        cmocka_unit_test(
            mesh_cache_serves_an_unchanged_file_and_rereads_a_changed_one),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
