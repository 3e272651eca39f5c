/*
 * Specs, sweeps and suites (harness/spec.h): a spec decodes into one cell
 * with the given values over the defaults; sweeps make the product of their
 * values in a fixed order; a variant key applies only to the cells whose
 * variant declares it; a cell's spec text reproduces the cell; every bad
 * input is an error whose message names the key or value and what is
 * allowed, and leaves the cell list as it was. Suite files: comments,
 * blank lines, ':'-line defaults (in order, over the caller's base),
 * file:LINE in messages, and hostile files (missing, empty, a 1 MB line,
 * NUL or non-UTF-8 bytes) that must fail cleanly.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "labels.h"
#include "family.h"
#include "spec.h"
#include "spec_test.h"

/* ---- helpers ---------------------------------------------------------- */


/* The gooch.* parameters after cool and warm, at their defaults. */
#define GOOCH_REST \
    ":formula=simple:kd=#ffffff:b=0.4:y=0.4:alpha=0.2:beta=0.6"

static char tmp_dir[64];
static char tmp_files[32][128];
static int ntmp_files;

static int make_tmp_dir(void **state)
{
    snprintf(tmp_dir, sizeof tmp_dir, "/tmp/npr_test_spec.XXXXXX");
    return mkdtemp(tmp_dir) ? 0 : -1;
}

static int remove_tmp_dir(void **state)
{
    for (int i = 0; i < ntmp_files; i++)
        unlink(tmp_files[i]);
    ntmp_files = 0;
    return rmdir(tmp_dir);
}

/* Writes len bytes of text to a new file in the temp dir; returns its path
 * (valid until the group ends). */
static const char *write_suite(const char *name, const char *text,
                               size_t len)
{
    assert_true(ntmp_files < 32);
    char *path = tmp_files[ntmp_files++];
    snprintf(path, sizeof tmp_files[0], "%s/%s", tmp_dir, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
    return path;
}

static const char *write_suite_text(const char *name, const char *text)
{
    return write_suite(name, text, strlen(text));
}

/* The cell's variant parameter by name. */
static const npr_value *param(const npr_cell *c, npr_variant_kind kind,
                              const char *name)
{
    assert_non_null(c->variant[kind]);
    int i = npr_param_find(c->variant[kind]->params, name);
    assert_true(i >= 0);
    return &c->params[kind][i];
}

/* Expands spec into a fresh list and asserts it gives ncells cells. */
static void expand_ok(const char *spec, const char *defaults,
                      npr_cell_list *l, size_t ncells)
{
    char err[1024] = "";
    memset(l, 0, sizeof *l);
    if (npr_spec_expand(spec, defaults, "t", l, err, sizeof err) != 0)
        fail_msg("spec \"%s\" failed: %s", spec, err);
    assert_int_equal(l->count, ncells);
}

/* Loads path into a fresh list and asserts it gives ncells cells. */
static void load_ok(const char *path, const char *base, npr_cell_list *l,
                    size_t ncells)
{
    char err[1024] = "";
    memset(l, 0, sizeof *l);
    if (npr_suite_load(path, base, l, err, sizeof err) != 0)
        fail_msg("suite %s failed: %s", path, err);
    assert_int_equal(l->count, ncells);
}

/* Asserts loading path fails with a message holding every string of the
 * NULL-terminated list, and appends nothing to a list holding one cell. */
static void load_fails(const char *path, ...)
{
    npr_cell_list l = {0};
    char err[2048] = "";
    assert_int_equal(
        npr_spec_expand("model=sphere", NULL, "keep", &l, err, sizeof err), 0);
    if (npr_suite_load(path, NULL, &l, err, sizeof err) != -1)
        fail_msg("suite %s was accepted", path);
    va_list ap;
    va_start(ap, path);
    for (const char *s; (s = va_arg(ap, const char *)) != NULL;)
        assert_contains(err, s);
    va_end(ap);
    assert_int_equal(l.count, 1);
    assert_string_equal(l.cells[0].origin, "keep");
    npr_cell_list_free(&l);
}

static const npr_variant *gooch(void)
{
    const npr_variant *v = npr_variant_find(NPR_KIND_SHADE, "gooch.vertex");
    assert_non_null(v);
    return v;
}

/* ---- specs ------------------------------------------------------------ */

static void plain_spec_gives_one_cell_with_its_values_over_defaults(
    void **state)
{
    npr_cell_list l;
    expand_ok("model=sphere:size=512x512:frames=10:backend=osmesa:"
              "shade=gooch.vertex:cool=#3045B5",
              NULL, &l, 1);
    const npr_cell *c = &l.cells[0];
    assert_string_equal(c->origin, "t");

    assert_string_equal(c->key[NPR_KEY_MODEL].text, "sphere");
    assert_int_equal(c->key[NPR_KEY_SIZE].i, 512);
    assert_int_equal(c->key[NPR_KEY_SIZE].j, 512);
    assert_string_equal(c->key[NPR_KEY_SIZE].text, "512x512");
    assert_int_equal(c->key[NPR_KEY_FRAMES].i, 10);
    /* egl|egl-device|egl-surfaceless|osmesa */
    assert_int_equal(c->key[NPR_KEY_BACKEND].i, 3);
    assert_string_equal(c->key[NPR_KEY_BACKEND].text, "osmesa");

    /* everything not given keeps its default */
    assert_int_equal(c->key[NPR_KEY_WARMUP].i, 30);
    assert_int_equal(c->key[NPR_KEY_REPEAT].i, 3);
    assert_int_equal(c->key[NPR_KEY_SAMPLES].i, 0);
    assert_int_equal(c->key[NPR_KEY_SEED].i, 1);
    assert_string_equal(c->key[NPR_KEY_CAMERA].text, "orbit");
    assert_int_equal(c->key[NPR_KEY_CAMERA].i, 0);
    assert_true(c->key[NPR_KEY_SPEED].f == 1.0);
    assert_string_equal(c->key[NPR_KEY_LIGHT].text, "camera");
    assert_string_equal(c->key[NPR_KEY_SYNC].text, "finish");
    assert_string_equal(c->key[NPR_KEY_OPT].text, "cache");
    assert_string_equal(c->key[NPR_KEY_LINES].text, "none");
    assert_null(c->variant[NPR_KIND_LINES]);

    assert_ptr_equal(c->variant[NPR_KIND_SHADE], gooch());
    const npr_value *cool = param(c, NPR_KIND_SHADE, "cool");
    assert_string_equal(cool->text, "#3045b5"); /* canonical: lower case */
    assert_true(cool->rgb[0] == 0x30 / 255.0f);
    assert_true(cool->rgb[1] == 0x45 / 255.0f);
    assert_true(cool->rgb[2] == 0xb5 / 255.0f);
    const npr_value *warm = param(c, NPR_KIND_SHADE, "warm");
    assert_string_equal(warm->text, "#f2c84b");
    assert_true(warm->rgb[0] == 0xf2 / 255.0f);
    assert_true(warm->rgb[1] == 0xc8 / 255.0f);
    assert_true(warm->rgb[2] == 0x4b / 255.0f);
    npr_cell_list_free(&l);
}

static void empty_spec_is_one_cell_of_defaults(void **state)
{
    npr_cell_list l;
    expand_ok("", NULL, &l, 1);
    const npr_cell *c = &l.cells[0];
    assert_string_equal(c->key[NPR_KEY_MODEL].text, "bunny");
    assert_int_equal(c->key[NPR_KEY_SIZE].i, 512);
    assert_int_equal(c->key[NPR_KEY_SIZE].j, 512);
    assert_int_equal(c->key[NPR_KEY_FRAMES].i, 300);
    assert_int_equal(c->key[NPR_KEY_BACKEND].i, 0);
    assert_string_equal(c->key[NPR_KEY_BACKEND].text, "egl");
    assert_null(c->variant[NPR_KIND_SHADE]);
    assert_null(c->variant[NPR_KIND_LINES]);
    npr_cell_list_free(&l);
}

static void size_puts_width_in_i_and_height_in_j(void **state)
{
    npr_cell_list l;
    expand_ok("size=640x480", NULL, &l, 1);
    assert_int_equal(l.cells[0].key[NPR_KEY_SIZE].i, 640);
    assert_int_equal(l.cells[0].key[NPR_KEY_SIZE].j, 480);
    npr_cell_list_free(&l);
}

/* line_ref= names a line variant every part is scored against, is
 * refused when it names none, and does not combine with ref=analytic. */
static void line_ref_names_a_line_variant(void **state)
{
    (void)state;
    npr_cell_list l;
    expand_ok("model=sphere:lines=suggestive.cpu:line_ref=family,"
              "silhouette.exact",
              NULL, &l, 2);
    assert_string_equal(l.cells[0].key[NPR_KEY_LINE_REF].text, "family");
    assert_string_equal(l.cells[1].key[NPR_KEY_LINE_REF].text,
                        "silhouette.exact");
    npr_cell_list_free(&l);
    expand_fails("model=sphere:lines=suggestive.cpu:line_ref=gooch.pixel",
                 NULL, "line_ref=gooch.pixel: no such lines= variant", NULL);
    expand_fails("model=sphere:lines=suggestive.cpu:ref=analytic:"
                 "line_ref=silhouette.exact",
                 NULL, "with ref=analytic", "not both", NULL);
}

/* ref=analytic needs a model with a closed form; the refusal names the
 * model and lists those that have one. */
static void ref_analytic_is_refused_on_models_without_a_closed_form(
    void **state)
{
    (void)state;
    npr_cell_list l;
    expand_ok("model=torus-24k,heightfield,sphere:lines=silhouette.cached:"
              "ref=analytic",
              NULL, &l, 3);
    assert_int_equal(l.cells[0].opts.ref, NPR_REF_ANALYTIC);
    npr_cell_list_free(&l);
    expand_fails("model=bunny:lines=silhouette.cached:ref=analytic", NULL,
                 "ref=analytic: model bunny has no closed form",
                 "these have one: sphere", "torus-24k", "heightfield", NULL);
}

static void every_harness_key_decodes_into_the_typed_opts(void **state)
{
    npr_cell_list l;
    expand_ok("model=cube:shade=none:lines=silhouette.cached:faces=off:"
              "backend=osmesa:size=640x480:samples=4:frames=7:warmup=2:"
              "repeat=auto:target=2.5:repeat_max=12:camera=tour:"
              "projection=ortho:near=0.5:far=9:speed=-2.5:light=object:"
              "seed=4000000000:sync=fence:opt=none:lod=0.5:duration=1.5:"
              "captures=3:capture_stride=4:save=all:ref=on:cell_timeout=60:"
              "split=2:line_tol_px=3",
              NULL, &l, 1);
    const npr_cell_opts *o = &l.cells[0].opts;
    assert_int_equal(o->faces, NPR_FACES_OFF);
    assert_int_equal(o->backend, NPR_BACKEND_OSMESA);
    assert_int_equal(o->width, 640);
    assert_int_equal(o->height, 480);
    assert_int_equal(o->samples, 4);
    assert_int_equal(o->frames, 7);
    assert_int_equal(o->warmup, 2);
    assert_int_equal(o->repeat, NPR_REPEAT_AUTO);
    assert_true(o->target == 2.5 / 100.0);
    assert_int_equal(o->repeat_max, 12);
    assert_int_equal(npr_cell_max_reps(&l.cells[0]), 12);
    assert_int_equal(o->camera, NPR_CAMERA_TOUR);
    assert_int_equal(o->projection, NPR_PROJECTION_ORTHO);
    assert_true(o->near == 0.5);
    assert_true(o->far == 9.0);
    assert_true(o->speed == -2.5);
    assert_int_equal(o->light, NPR_LIGHT_OBJECT);
    assert_true(o->seed == 4000000000u);
    assert_int_equal(o->sync, NPR_SYNC_FENCE);
    assert_int_equal(o->opt, NPR_OPT_NONE);
    assert_true(o->lod == 0.5);
    assert_true(o->duration == 1.5);
    assert_int_equal(o->captures, 3);
    assert_int_equal(o->capture_stride, 4);
    assert_int_equal(o->save, NPR_SAVE_ALL);
    assert_int_equal(o->ref, NPR_REF_ON);
    assert_true(o->cell_timeout == 60.0);
    assert_int_equal(o->split, 2);
    assert_int_equal(o->line_tol_px, 3);
    npr_cell_list_free(&l);

    expand_ok("repeat=5", NULL, &l, 1);
    assert_int_equal(l.cells[0].opts.repeat, 5);
    assert_int_equal(l.cells[0].opts.line_tol_px, 1); /* its default */
    assert_int_equal(l.cells[0].opts.ref, NPR_REF_OFF);
    assert_int_equal(npr_cell_max_reps(&l.cells[0]), 5);
    npr_cell_list_free(&l);
}

static void white_space_around_keys_and_values_is_trimmed(void **state)
{
    npr_cell_list l;
    expand_ok("  frames = 10 , 20 : repeat= 2 ::", NULL, &l, 2);
    assert_int_equal(l.cells[0].key[NPR_KEY_FRAMES].i, 10);
    assert_int_equal(l.cells[1].key[NPR_KEY_FRAMES].i, 20);
    assert_int_equal(l.cells[1].key[NPR_KEY_REPEAT].i, 2);
    npr_cell_list_free(&l);
}

static void numbers_get_canonical_text(void **state)
{
    npr_cell_list l;
    expand_ok("frames=+010:size=0640x0480:speed=0.50", NULL, &l, 1);
    assert_int_equal(l.cells[0].key[NPR_KEY_FRAMES].i, 10);
    assert_string_equal(l.cells[0].key[NPR_KEY_FRAMES].text, "10");
    assert_string_equal(l.cells[0].key[NPR_KEY_SIZE].text, "640x480");
    assert_string_equal(l.cells[0].key[NPR_KEY_SPEED].text, "0.5");
    npr_cell_list_free(&l);
}

static void sweep_over_two_keys_makes_their_product(void **state)
{
    npr_cell_list l;
    expand_ok("size=256x256,512x512:frames=10,20", NULL, &l, 4);
    /* the first key varies slowest */
    const long want[4][2] = {{256, 10}, {256, 20}, {512, 10}, {512, 20}};
    for (int i = 0; i < 4; i++) {
        assert_int_equal(l.cells[i].key[NPR_KEY_SIZE].i, want[i][0]);
        assert_int_equal(l.cells[i].key[NPR_KEY_SIZE].j, want[i][0]);
        assert_int_equal(l.cells[i].key[NPR_KEY_FRAMES].i, want[i][1]);
        assert_string_equal(l.cells[i].origin, "t");
    }
    npr_cell_list_free(&l);
}

static void sweep_of_three_keys_makes_every_combination_once(void **state)
{
    npr_cell_list l;
    expand_ok("frames=1,2,3:repeat=1,2:camera=orbit,static", NULL, &l, 12);
    int seen[4][3][5] = {{{0}}};
    for (size_t i = 0; i < l.count; i++)
        seen[l.cells[i].key[NPR_KEY_FRAMES].i]
            [l.cells[i].key[NPR_KEY_REPEAT].i]
            [l.cells[i].key[NPR_KEY_CAMERA].i]++;
    for (int f = 1; f <= 3; f++)
        for (int r = 1; r <= 2; r++) {
            assert_int_equal(seen[f][r][0], 1); /* orbit */
            assert_int_equal(seen[f][r][3], 1); /* static */
        }
    /* the last key varies fastest */
    assert_string_equal(l.cells[0].key[NPR_KEY_CAMERA].text, "orbit");
    assert_string_equal(l.cells[1].key[NPR_KEY_CAMERA].text, "static");
    assert_int_equal(l.cells[11].key[NPR_KEY_FRAMES].i, 3);
    npr_cell_list_free(&l);
}

static void variant_key_applies_only_to_cells_whose_variant_declares_it(
    void **state)
{
    npr_cell_list l;
    expand_ok("shade=none,gooch.vertex:cool=#ffffff", NULL, &l, 2);
    char buf[512];

    const npr_cell *none = &l.cells[0];
    assert_null(none->variant[NPR_KIND_SHADE]);
    assert_string_equal(none->key[NPR_KEY_SHADE].text, "none");
    npr_cell_params_text(none, buf, sizeof buf);
    assert_string_equal(buf, "");

    const npr_cell *g = &l.cells[1];
    assert_ptr_equal(g->variant[NPR_KIND_SHADE], gooch());
    assert_string_equal(g->key[NPR_KEY_SHADE].text, "gooch.vertex");
    const npr_value *cool = param(g, NPR_KIND_SHADE, "cool");
    assert_string_equal(cool->text, "#ffffff");
    for (int k = 0; k < 3; k++)
        assert_true(cool->rgb[k] == 1.0f);
    npr_cell_params_text(g, buf, sizeof buf);
    assert_string_equal(buf, "cool=#ffffff:warm=#f2c84b" GOOCH_REST);
    npr_cell_list_free(&l);
}

static void variant_key_sweep_multiplies_only_its_variants_cells(
    void **state)
{
    npr_cell_list l;
    expand_ok("shade=none,gooch.vertex:cool=#000000,#ffffff", NULL, &l, 3);
    char buf[512];
    assert_null(l.cells[0].variant[NPR_KIND_SHADE]);
    npr_cell_params_text(&l.cells[1], buf, sizeof buf);
    assert_string_equal(buf, "cool=#000000:warm=#f2c84b" GOOCH_REST);
    npr_cell_params_text(&l.cells[2], buf, sizeof buf);
    assert_string_equal(buf, "cool=#ffffff:warm=#f2c84b" GOOCH_REST);
    npr_cell_list_free(&l);
}

static void cell_spec_text_expands_back_to_the_same_cell(void **state)
{
    npr_cell_list l, again;
    expand_ok("model=sphere:shade=gooch.vertex:cool=#FFFFFF:size=640x480:"
              "speed=0.50:seed=7:backend=osmesa:camera=tour",
              NULL, &l, 1);
    char spec[4096], spec2[4096], params[512], params2[512];
    npr_cell_spec_text(&l.cells[0], spec, sizeof spec);
    assert_string_equal(
        spec, "model=sphere:shade=gooch.vertex:lines=none:faces=on:"
              "backend=osmesa:size=640x480:samples=0:frames=300:warmup=30:"
              "repeat=3:target=3:repeat_max=30:ratio_base=auto:"
              "camera=tour:projection=perspective:near=0:far=0:speed=0.5:"
              "light=camera:light_azimuth=-75:light_elevation=30:seed=7:"
              "sync=finish:"
              "opt=cache:lod=1:duration=0:captures=32:capture_stride=1:"
              "save=first:ref=off:cell_timeout=120:split=8:cool=#ffffff:"
              "warm=#f2c84b" GOOCH_REST);
    npr_cell_params_text(&l.cells[0], params, sizeof params);
    assert_string_equal(params, "cool=#ffffff:warm=#f2c84b" GOOCH_REST);

    expand_ok(spec, NULL, &again, 1);
    npr_cell_spec_text(&again.cells[0], spec2, sizeof spec2);
    assert_string_equal(spec2, spec);
    npr_cell_params_text(&again.cells[0], params2, sizeof params2);
    assert_string_equal(params2, params);
    const npr_cell *a = &l.cells[0], *b = &again.cells[0];
    assert_ptr_equal(b->variant[NPR_KIND_SHADE], a->variant[NPR_KIND_SHADE]);
    assert_int_equal(b->key[NPR_KEY_SIZE].i, 640);
    assert_int_equal(b->key[NPR_KEY_SIZE].j, 480);
    assert_int_equal(b->key[NPR_KEY_CAMERA].i, a->key[NPR_KEY_CAMERA].i);
    assert_true(b->key[NPR_KEY_SPEED].f == 0.5);
    assert_memory_equal(param(b, NPR_KIND_SHADE, "cool")->rgb,
                        param(a, NPR_KIND_SHADE, "cool")->rgb,
                        sizeof(float[3]));
    npr_cell_list_free(&l);
    npr_cell_list_free(&again);
}

static void cell_spec_text_of_a_plain_cell_has_no_params(void **state)
{
    npr_cell_list l;
    expand_ok("", NULL, &l, 1);
    char spec[4096];
    npr_cell_spec_text(&l.cells[0], spec, sizeof spec);
    assert_string_equal(
        spec, "model=bunny:shade=none:lines=none:faces=on:backend=egl:"
              "size=512x512:samples=0:frames=300:warmup=30:repeat=3:"
              "target=3:repeat_max=30:ratio_base=auto:camera=orbit:"
              "projection=perspective:near=0:far=0:speed=1:light=camera:"
              "light_azimuth=-75:light_elevation=30:seed=1:sync=finish:"
              "opt=cache:lod=1:"
              "duration=0:captures=32:capture_stride=1:save=first:ref=off:"
              "cell_timeout=120:split=8");
    npr_cell_list_free(&l);
}

static void defaults_lie_under_the_spec(void **state)
{
    npr_cell_list l;
    expand_ok("frames=10", "frames=20:repeat=5", &l, 1);
    assert_int_equal(l.cells[0].key[NPR_KEY_FRAMES].i, 10);
    assert_int_equal(l.cells[0].key[NPR_KEY_REPEAT].i, 5);
    npr_cell_list_free(&l);
    expand_ok("frames=10", "", &l, 1);
    assert_int_equal(l.cells[0].key[NPR_KEY_REPEAT].i, 3);
    npr_cell_list_free(&l);
}

static void expansion_appends_to_a_list(void **state)
{
    npr_cell_list l;
    char err[256];
    expand_ok("frames=1", NULL, &l, 1);
    assert_int_equal(
        npr_spec_expand("frames=2,3", NULL, "u", &l, err, sizeof err), 0);
    assert_int_equal(l.count, 3);
    assert_int_equal(l.cells[0].key[NPR_KEY_FRAMES].i, 1);
    assert_string_equal(l.cells[0].origin, "t");
    assert_int_equal(l.cells[2].key[NPR_KEY_FRAMES].i, 3);
    assert_string_equal(l.cells[2].origin, "u");
    npr_cell_list_free(&l);
    assert_null(l.cells);
    assert_int_equal(l.count, 0);
}

/* ---- several line variants in a cell ---------------------------------- */

/* The image variant's parameters after width and color, at their
 * defaults. */
#define IMAGE_REST ":depth_threshold=0.02:normal_threshold=60"

/* Slot s's parameter by name. */
static const npr_value *slot_param(const npr_cell *c, int s, const char *name)
{
    assert_true(s < npr_cell_slot_count(c));
    assert_non_null(c->variant[s]);
    int i = npr_param_find(c->variant[s]->params, name);
    assert_true(i >= 0);
    return &c->params[s][i];
}

static const npr_variant *line_variant(const char *name)
{
    const npr_variant *v = npr_variant_find(NPR_KIND_LINES, name);
    assert_non_null(v);
    return v;
}

static void lines_joined_by_plus_give_one_cell_drawing_them_in_order(
    void **state)
{
    npr_cell_list l;
    expand_ok("lines=silhouette.image + silhouette.tree", NULL, &l, 1);
    const npr_cell *c = &l.cells[0];
    assert_int_equal(c->line_count, 2);
    assert_int_equal(npr_cell_slot_count(c), 3);
    assert_null(c->variant[0]);
    assert_ptr_equal(c->variant[1], line_variant("silhouette.image"));
    assert_ptr_equal(c->variant[NPR_KIND_LINES], c->variant[1]);
    assert_ptr_equal(c->variant[2], line_variant("silhouette.tree"));
    assert_null(c->variant[3]);
    assert_int_equal(npr_cell_slot_of(c, line_variant("silhouette.tree")),
                     2);
    assert_int_equal(npr_cell_slot_of(c, line_variant("silhouette.gpu")),
                     -1);
    assert_string_equal(c->key[NPR_KEY_LINES].text,
                        "silhouette.image+silhouette.tree");
    npr_cell_list_free(&l);

    /* a cell of one line variant, or none, keeps today's slots */
    expand_ok("shade=gooch.vertex:lines=silhouette.tree", NULL, &l, 1);
    assert_int_equal(l.cells[0].line_count, 1);
    assert_ptr_equal(l.cells[0].variant[NPR_KIND_SHADE], gooch());
    assert_ptr_equal(l.cells[0].variant[NPR_KIND_LINES],
                     line_variant("silhouette.tree"));
    npr_cell_list_free(&l);
    expand_ok("shade=gooch.vertex", NULL, &l, 1);
    assert_int_equal(l.cells[0].line_count, 0);
    assert_int_equal(npr_cell_slot_count(&l.cells[0]), 1);
    assert_null(l.cells[0].variant[NPR_KIND_LINES]);
    npr_cell_list_free(&l);
}

static void a_comma_still_sweeps_between_composite_line_values(void **state)
{
    npr_cell_list l;
    expand_ok("lines=silhouette.tree,silhouette.tree+silhouette.image", NULL,
              &l, 2);
    assert_int_equal(l.cells[0].line_count, 1);
    assert_string_equal(l.cells[0].key[NPR_KEY_LINES].text,
                        "silhouette.tree");
    assert_int_equal(l.cells[1].line_count, 2);
    assert_string_equal(l.cells[1].key[NPR_KEY_LINES].text,
                        "silhouette.tree+silhouette.image");
    npr_cell_list_free(&l);

    /* four line variants are the most, and they may be any four */
    expand_ok("lines=silhouette.gpu+silhouette.tree+silhouette.image+"
              "silhouette.cached",
              NULL, &l, 1);
    assert_int_equal(l.cells[0].line_count, NPR_MAX_LINE_VARIANTS);
    assert_ptr_equal(l.cells[0].variant[4], line_variant("silhouette.cached"));
    npr_cell_list_free(&l);
}

static void plain_key_sets_every_line_variant_that_declares_it(void **state)
{
    npr_cell_list l;
    expand_ok("lines=silhouette.tree+silhouette.image:width=4:crease=30",
              NULL, &l, 1);
    const npr_cell *c = &l.cells[0];
    assert_string_equal(slot_param(c, 1, "width")->text, "4");
    assert_string_equal(slot_param(c, 2, "width")->text, "4");
    /* only the tree declares crease */
    assert_string_equal(slot_param(c, 1, "crease")->text, "30");
    npr_cell_list_free(&l);
}

static void qualified_key_sets_only_the_variant_it_names(void **state)
{
    npr_cell_list l;
    expand_ok("lines=silhouette.tree+silhouette.image:"
              "silhouette.tree.width=3",
              NULL, &l, 1);
    assert_string_equal(slot_param(&l.cells[0], 1, "width")->text, "3");
    assert_string_equal(slot_param(&l.cells[0], 2, "width")->text, "2");
    npr_cell_list_free(&l);

    /* over a plain key, whichever comes first */
    const char *specs[] = {
        "lines=silhouette.tree+silhouette.image:width=4:"
        "silhouette.image.width=1",
        "lines=silhouette.tree+silhouette.image:silhouette.image.width=1:"
        "width=4"};
    for (int i = 0; i < 2; i++) {
        expand_ok(specs[i], NULL, &l, 1);
        assert_string_equal(slot_param(&l.cells[0], 1, "width")->text, "4");
        assert_string_equal(slot_param(&l.cells[0], 2, "width")->text, "1");
        npr_cell_list_free(&l);
    }

    /* a shading variant's parameter too; the spec's plain key still
     * wins over a qualified default */
    expand_ok("shade=gooch.vertex:lines=silhouette.tree:cool=#000000",
              "gooch.vertex.cool=#ffffff:silhouette.tree.width=5", &l, 1);
    assert_string_equal(slot_param(&l.cells[0], 0, "cool")->text,
                        "#000000");
    assert_string_equal(slot_param(&l.cells[0], 1, "width")->text, "5");
    npr_cell_list_free(&l);
}

static void qualified_key_sweeps_only_the_cells_of_its_variant(void **state)
{
    npr_cell_list l;
    expand_ok("lines=silhouette.tree,silhouette.tree+silhouette.image:"
              "silhouette.image.width=1,3",
              NULL, &l, 3);
    assert_int_equal(l.cells[0].line_count, 1);
    assert_string_equal(slot_param(&l.cells[1], 2, "width")->text, "1");
    assert_string_equal(slot_param(&l.cells[2], 2, "width")->text, "3");
    assert_string_equal(slot_param(&l.cells[2], 1, "width")->text, "2");
    npr_cell_list_free(&l);
}

static void suite_defaults_may_set_qualified_keys(void **state)
{
    const char *path = write_suite_text(
        "qualified_defaults.suite",
        ":silhouette.image.width=5:width=3\n"
        "lines=silhouette.tree+silhouette.image\n"
        "lines=silhouette.tree\n"
        "lines=silhouette.image:silhouette.image.width=7\n");
    npr_cell_list l;
    load_ok(path, NULL, &l, 3);
    assert_string_equal(slot_param(&l.cells[0], 1, "width")->text, "3");
    assert_string_equal(slot_param(&l.cells[0], 2, "width")->text, "5");
    assert_string_equal(slot_param(&l.cells[1], 1, "width")->text, "3");
    assert_string_equal(slot_param(&l.cells[2], 1, "width")->text, "7");
    npr_cell_list_free(&l);

    load_fails(write_suite_text("qualified_bad_default.suite",
                                ":silhouette.nope.width=5\nlines=none\n"),
               "qualified_bad_default.suite:1", "silhouette.nope.width",
               "no variant named silhouette.nope", "'width'", NULL);
    load_fails(write_suite_text("qualified_bad_param.suite",
                                ":silhouette.tree.cool=#ffffff\n"
                                "lines=none\n"),
               "qualified_bad_param.suite:1", "silhouette.tree.cool",
               "silhouette.tree", "'cool'", NULL);
}

static void bad_composite_lines_are_errors_naming_the_variant(void **state)
{
    expand_fails("lines=silhouette.tree+silhouette.tree", NULL,
                 "lines=silhouette.tree+silhouette.tree",
                 "names silhouette.tree twice", NULL);
    expand_fails("lines=silhouette.tree+silhouette.image+silhouette.tree",
                 NULL, "names silhouette.tree twice", NULL);
    expand_fails("lines=silhouette.gpu+silhouette.tree+silhouette.image+"
                 "silhouette.cached+silhouette.perframe",
                 NULL, "more than 4 line variants", NULL);
    expand_fails("lines=silhouette.tree+nope", NULL,
                 "lines=silhouette.tree+nope",
                 "no such lines variant 'nope'", "allowed: none", NULL);
    expand_fails("lines=silhouette.tree+none", NULL, "none stands alone",
                 NULL);
    expand_fails("lines=silhouette.tree+", NULL, "a name is empty", NULL);
    expand_fails("lines=+silhouette.tree", NULL, "a name is empty", NULL);
    /* a bad value anywhere in the sweep */
    expand_fails("lines=silhouette.gpu,silhouette.tree+silhouette.tree",
                 NULL, "names silhouette.tree twice", NULL);
}

static void bad_qualified_keys_are_errors_naming_variant_and_parameter(
    void **state)
{
    /* a variant the line does not draw */
    expand_fails("lines=silhouette.tree:silhouette.image.width=3", NULL,
                 "unknown key 'silhouette.image.width'", "'width'",
                 "of silhouette.image, which is not a variant of this line",
                 "silhouette.tree takes width", NULL);
    expand_fails("lines=silhouette.tree:nope.width=3", NULL,
                 "'nope.width'", "of nope, which is not a variant", NULL);
    /* a parameter the variant lacks, though another one has it */
    expand_fails("lines=silhouette.tree+silhouette.image:"
                 "silhouette.tree.depth_threshold=0.1",
                 NULL, "silhouette.tree has no parameter 'depth_threshold'",
                 "silhouette.image takes width, color, depth_threshold",
                 NULL);
    /* a good key with a bad value names its variant */
    expand_fails("lines=silhouette.tree+silhouette.image:"
                 "silhouette.image.width=1000",
                 NULL, "width", "silhouette.image", NULL);
}

/* Qualified keys are told from plain ones by their dot, and line
 * variants are joined by '+': so no parameter nor harness key may hold a
 * dot, and no variant's name a '+' or a ':'. */
static void names_leave_the_dot_and_the_plus_to_the_grammar(void **state)
{
    for (int i = 0; npr_variants[i]; i++) {
        const npr_variant *v = npr_variants[i];
        assert_null(strpbrk(v->name, "+:,= "));
        for (int j = 0; v->params && v->params[j].name; j++)
            assert_null(strpbrk(v->params[j].name, ".+:,= "));
    }
    for (int k = 0; k < NPR_KEY_COUNT; k++)
        assert_null(strchr(npr_harness_params[k].name, '.'));
}

static void one_line_cells_keep_their_params_and_spec_text(void **state)
{
    npr_cell_list l;
    char buf[4096];
    expand_ok("shade=gooch.vertex:cool=#ffffff:lines=silhouette.tree:"
              "width=3",
              NULL, &l, 1);
    npr_cell_params_text(&l.cells[0], buf, sizeof buf);
    assert_string_equal(buf, "cool=#ffffff:warm=#f2c84b" GOOCH_REST
                             ":width=3:color=#000000:crease=60:threads=2");
    npr_cell_spec_text(&l.cells[0], buf, sizeof buf);
    assert_string_equal(
        buf, "model=bunny:shade=gooch.vertex:lines=silhouette.tree:faces=on:"
             "backend=egl:size=512x512:samples=0:frames=300:warmup=30:"
             "repeat=3:target=3:repeat_max=30:ratio_base=auto:camera=orbit:"
             "projection=perspective:near=0:far=0:speed=1:light=camera:"
             "light_azimuth=-75:light_elevation=30:seed=1:sync=finish:"
             "opt=cache:lod=1:duration=0:captures=32:capture_stride=1:"
             "save=first:ref=off:cell_timeout=120:split=8:cool=#ffffff:"
             "warm=#f2c84b" GOOCH_REST
             ":width=3:color=#000000:crease=60:threads=2");
    npr_cell_list_free(&l);

    /* a qualified key sets a one-line cell as a plain one would */
    expand_ok("lines=silhouette.image:silhouette.image.width=3", NULL, &l, 1);
    npr_cell_params_text(&l.cells[0], buf, sizeof buf);
    assert_string_equal(buf, "width=3:color=#000000" IMAGE_REST);
    npr_cell_list_free(&l);
}

static void composite_cell_params_name_each_values_variant(void **state)
{
    npr_cell_list l;
    char buf[4096];
    expand_ok("shade=gooch.vertex:lines=silhouette.tree+silhouette.image:"
              "silhouette.image.width=3:cool=#ffffff",
              NULL, &l, 1);
    npr_cell_params_text(&l.cells[0], buf, sizeof buf);
    assert_string_equal(
        buf, "gooch.vertex.cool=#ffffff:gooch.vertex.warm=#f2c84b:"
             "gooch.vertex.formula=simple:gooch.vertex.kd=#ffffff:"
             "gooch.vertex.b=0.4:gooch.vertex.y=0.4:gooch.vertex.alpha=0.2:"
             "gooch.vertex.beta=0.6:silhouette.tree.width=2:"
             "silhouette.tree.color=#000000:silhouette.tree.crease=60:"
             "silhouette.tree.threads=2:silhouette.image.width=3:silhouette.image.color=#000000:"
             "silhouette.image.depth_threshold=0.02:"
             "silhouette.image.normal_threshold=60");
    char key[256];
    npr_cell_param_key(&l.cells[0], 2, "width", key, sizeof key);
    assert_string_equal(key, "silhouette.image.width");
    npr_cell_list_free(&l);
}

/* parse(spec_text(c)) is c, for cells whose line variants share every
 * stroke parameter's name and a shading that shares one with them. */
static void composite_cell_spec_text_expands_back_to_the_same_cell(
    void **state)
{
    static const char *const specs[] = {
        "shade=gooch.vertex:lines=silhouette.tree+silhouette.image:"
        "silhouette.image.width=3:silhouette.tree.color=#ff0000:"
        "cool=#ffffff:crease=45",
        "shade=pencil.shader:lines=silhouette.cached+silhouette.gpu:"
        "width=5:silhouette.gpu.width=1:pencil.shader.width=4",
        "faces=off:lines=silhouette.gpu+silhouette.tree+silhouette.image+"
        "silhouette.cached:silhouette.cached.width=7",
    };
    for (size_t t = 0; t < sizeof specs / sizeof *specs; t++) {
        npr_cell_list l, again;
        char spec[8192], spec2[8192];
        expand_ok(specs[t], NULL, &l, 1);
        npr_cell_spec_text(&l.cells[0], spec, sizeof spec);
        expand_ok(spec, NULL, &again, 1);
        npr_cell_spec_text(&again.cells[0], spec2, sizeof spec2);
        assert_string_equal(spec2, spec);
        const npr_cell *a = &l.cells[0], *b = &again.cells[0];
        assert_int_equal(b->line_count, a->line_count);
        for (int s = 0; s < npr_cell_slot_count(a); s++) {
            assert_ptr_equal(b->variant[s], a->variant[s]);
            for (int i = 0; a->variant[s] && a->variant[s]->params &&
                            a->variant[s]->params[i].name;
                 i++)
                assert_string_equal(b->params[s][i].text,
                                    a->params[s][i].text);
        }
        npr_cell_list_free(&l);
        npr_cell_list_free(&again);
    }
    /* the values as given, each in its own variant */
    npr_cell_list l;
    expand_ok(specs[1], NULL, &l, 1);
    assert_string_equal(slot_param(&l.cells[0], 0, "width")->text, "4");
    assert_string_equal(slot_param(&l.cells[0], 1, "width")->text, "5");
    assert_string_equal(slot_param(&l.cells[0], 2, "width")->text, "1");
    npr_cell_list_free(&l);
}

/* Labels join shading and lines with " / ", so that the '+' of lines=
 * reads as one cell's line variants. */
static void labels_tell_the_shading_join_from_the_plus_of_lines(
    void **state)
{
    npr_cell_list l;
    expand_ok("shade=gooch.vertex:lines=silhouette.tree+silhouette.image:"
              "silhouette.image.width=1,3",
              NULL, &l, 2);
    char specs[2][8192];
    const char *sp[2] = {specs[0], specs[1]};
    for (int i = 0; i < 2; i++)
        npr_cell_spec_text(&l.cells[i], specs[i], sizeof specs[i]);
    char lab[2][NPR_LABEL_LEN];
    npr_label_cells(sp, 2, 0, lab);
    assert_string_equal(lab[0], "gooch.vertex / silhouette.tree+"
                                "silhouette.image silhouette.image.width=1");
    assert_string_equal(lab[1], "gooch.vertex / silhouette.tree+"
                                "silhouette.image silhouette.image.width=3");
    npr_cell_list_free(&l);

    char out[NPR_LABEL_LEN];
    npr_label_variants("gooch.vertex", "silhouette.tree", "on", out,
                       sizeof out);
    assert_string_equal(out, "gooch.vertex / silhouette.tree");
    npr_label_variants("none", "silhouette.tree+silhouette.gpu", "off", out,
                       sizeof out);
    assert_string_equal(out, "silhouette.tree+silhouette.gpu faces=off");
    npr_label_variants("cel.texture", "none", "on", out, sizeof out);
    assert_string_equal(out, "cel.texture");
}

/* ---- bad specs -------------------------------------------------------- */

static void unknown_key_is_an_error_naming_it(void **state)
{
    expand_fails("colour=red", NULL, "unknown key 'colour'",
                 "not a harness key", "the line names none", NULL);
    expand_fails("cool=#ffffff", NULL, "unknown key 'cool'",
                 "the line names none", NULL);
}

static void unknown_variant_error_lists_allowed_variants(void **state)
{
    expand_fails("shade=nope", NULL, "shade=nope", "no such shade variant",
                 "allowed: none, gooch.vertex", NULL);
    expand_fails("shade=none,nope", NULL, "shade=nope", NULL);
    expand_fails("lines=nope", NULL, "lines=nope", "no such lines variant",
                 "allowed: none", NULL);
}

static void out_of_range_integers_are_errors_naming_the_range(void **state)
{
    expand_fails("frames=0", NULL, "frames=0",
                 "frames must be an integer in 1..10000000", NULL);
    expand_fails("frames=-1", NULL, "frames=-1", "an integer in 1..10000000",
                 NULL);
    expand_fails("repeat=100000", NULL, "repeat=100000",
                 "repeat must be an integer in 1..1000", NULL);
    expand_fails("samples=65", NULL, "samples=65", "0..64", NULL);
    expand_fails("seed=4294967296", NULL, "seed=4294967296", NULL);
    expand_fails("frames=10,0", NULL, "frames=0", NULL);
}

static void non_numbers_are_errors_naming_the_type(void **state)
{
    expand_fails("frames=ten", NULL, "frames=ten", "an integer", NULL);
    expand_fails("frames=1.5", NULL, "frames=1.5", "an integer", NULL);
    expand_fails("frames=99999999999999999999", NULL, "an integer", NULL);
    expand_fails("speed=fast", NULL, "speed=fast", "a number in -360..360",
                 NULL);
    expand_fails("speed=nan", NULL, "speed=nan", NULL);
    expand_fails("speed=1000", NULL, "speed=1000", "-360..360", NULL);
}

static void bad_sizes_are_errors_naming_the_bounds(void **state)
{
    const char *allowed = "size must be WxH with each side in 1..16384";
    expand_fails("size=0x0", NULL, "size=0x0", allowed, NULL);
    expand_fails("size=100000x100000", NULL, "size=100000x100000", allowed,
                 NULL);
    expand_fails("size=abc", NULL, "size=abc", allowed, NULL);
    expand_fails("size=512", NULL, "size=512", allowed, NULL);
    expand_fails("size=512x", NULL, "size=512x", allowed, NULL);
    expand_fails("size=x512", NULL, "size=x512", allowed, NULL);
    expand_fails("size=512x512x2", NULL, allowed, NULL);
}

static void bad_enum_value_lists_the_choices(void **state)
{
    expand_fails("backend=vulkan", NULL, "backend=vulkan",
                 "one of egl|egl-device|egl-surfaceless|osmesa", NULL);
    expand_fails("camera=spin", NULL, "camera=spin",
                 "one of orbit|dolly|elevate|static|tour", NULL);
    expand_fails("backend=EGL", NULL, "backend=EGL", NULL);
}

static void empty_values_are_errors_naming_the_key(void **state)
{
    expand_fails("frames=10,", NULL, "frames= has an empty value in its sweep",
                 NULL);
    expand_fails("frames=,10", NULL, "frames=", "in its sweep", NULL);
    expand_fails("frames=10,,20", NULL, "in its sweep", NULL);
    expand_fails("frames=", NULL, "frames= has an empty value", NULL);
    expand_fails("model=sphere:frames= ", NULL, "frames= has an empty value",
                 NULL);
}

static void pair_without_equals_is_an_error(void **state)
{
    expand_fails("model=sphere:frames", NULL, "'frames' is not key=value",
                 NULL);
    expand_fails("=5", NULL, "'=5' has no key", NULL);
}

static void key_given_twice_in_one_spec_is_an_error(void **state)
{
    expand_fails("frames=10:model=sphere:frames=20", NULL,
                 "key 'frames' is given twice", NULL);
    /* also when the defaults set it too */
    expand_fails("frames=10:frames=20", "frames=5",
                 "key 'frames' is given twice", NULL);
}

static void faces_off_needs_lines_and_no_shading(void **state)
{
    expand_fails("faces=off", NULL, "faces=off draws lines and no shading",
                 "shade=none, lines=none", NULL);
    expand_fails("faces=off:shade=gooch.vertex:lines=silhouette.cached", NULL,
                 "needs lines= and shade=none",
                 "shade=gooch.vertex, lines=silhouette.cached", NULL);
    npr_cell_list l;
    expand_ok("faces=off:lines=silhouette.cached:projection=ortho", NULL, &l,
              1);
    assert_int_equal(l.cells[0].key[NPR_KEY_FACES].i, 1);
    assert_int_equal(l.cells[0].key[NPR_KEY_PROJECTION].i, 1);
    npr_cell_list_free(&l);
}

/* Every suite the project ships loads, and the lines suite runs every
 * silhouette variant on the three sets, along both paths, the contours
 * suite every suggestive-contour variant, and the pencil suite every
 * pencil variant on its whole sweep. */
static void shipped_suites_load(void **state)
{
    DIR *d = opendir(NPR_SOURCE_DIR "/harness/suites");
    assert_non_null(d);
    int suites = 0;
    for (struct dirent *de; (de = readdir(d));) {
        size_t n = strlen(de->d_name);
        if (n < 7 || strcmp(de->d_name + n - 6, ".suite") != 0)
            continue;
        char path[1024], err[1024] = "";
        snprintf(path, sizeof path, "%s/harness/suites/%s", NPR_SOURCE_DIR,
                 de->d_name);
        npr_cell_list l = {0};
        if (npr_suite_load(path, NULL, &l, err, sizeof err) != 0)
            fail_msg("%s", err);
        assert_true(l.count > 0);
        /* each line family's suite runs every variant of it */
        static const struct {
            const char *suite, *family;
            int cells;
        } covers[] = {
            /* 22 models of standard, analytic and scaling, 2 paths */
            {"lines.suite", "silhouette", 44},
            /* 7 models with a closed form or none, 2 paths */
            {"contours.suite", "suggestive", 14},
        };
        for (size_t k = 0; k < sizeof covers / sizeof *covers; k++) {
            if (strcmp(de->d_name, covers[k].suite) != 0)
                continue;
            const npr_family *f = npr_family_find(covers[k].family);
            assert_non_null(f);
            for (int i = 0; f->variants[i]; i++) {
                const npr_variant *v =
                    npr_variant_find(NPR_KIND_LINES, f->variants[i]);
                int cells = 0;
                for (size_t c = 0; c < l.count; c++)
                    for (int j = NPR_KIND_LINES; j < NPR_CELL_SLOTS; j++)
                        cells += l.cells[c].variant[j] == v;
                if (cells < covers[k].cells)
                    fail_msg("%s: %s in %d cells", covers[k].suite, v->name,
                             cells);
            }
        }
        if (strcmp(de->d_name, "pencil.suite") == 0) {
            /* the shower door (ref=off): 2 models x 2 paths x 2 texture
             * counts x 2 swaps x 3 spaces, for each pencil variant; the
             * tone sweep (ref=on), on 2 models: 7 levels, 4 stroke counts
             * (not for pencil.tam, which takes none), 3 texture sizes, 2
             * more spaces, 1 texture */
            static const char *const pencils[] = {"pencil.bins",
                                                  "pencil.shader",
                                                  "pencil.tam"};
            static const int tone_cells[] = {34, 34, 26};
            for (int i = 0; i < 3; i++) {
                int door = 0, tone = 0;
                for (size_t c = 0; c < l.count; c++) {
                    const npr_cell *cell = &l.cells[c];
                    const npr_variant *v = cell->variant[NPR_KIND_SHADE];
                    if (!v || strcmp(v->name, pencils[i]) != 0 ||
                        cell->key[NPR_KEY_CAPTURES].i <= 0)
                        continue;
                    door += !cell->opts.ref;
                    tone += cell->opts.ref;
                }
                if (door != 48 || tone != tone_cells[i])
                    fail_msg("pencil.suite: %s in %d captured cells without "
                             "ref=on and %d with it", pencils[i], door, tone);
            }
        }
        npr_cell_list_free(&l);
        suites++;
    }
    closedir(d);
    assert_true(suites >= 4);
}

static void non_variant_key_error_lists_the_variants_parameters(
    void **state)
{
    expand_fails("shade=gooch.vertex:levels=4", NULL, "unknown key 'levels'",
                 "gooch.vertex takes cool, warm", NULL);
}

static void bad_colour_is_an_error_naming_the_variant(void **state)
{
    expand_fails("shade=gooch.vertex:cool=#12345", NULL, "cool=#12345",
                 "cool must be #rrggbb", "gooch.vertex", NULL);
    expand_fails("shade=gooch.vertex:cool=#12345g", NULL, "cool=#12345g",
                 "#rrggbb", NULL);
    expand_fails("shade=gooch.vertex:warm=3045b5", NULL, "warm=3045b5",
                 "#rrggbb", NULL);
    expand_fails("shade=gooch.vertex:cool=#1234567", NULL, "#rrggbb", NULL);
}

static void value_longer_than_the_text_limit_is_an_error(void **state)
{
    char spec[NPR_VALUE_TEXT_MAX + 64];
    int n = snprintf(spec, sizeof spec, "model=");
    memset(spec + n, 'a', NPR_VALUE_TEXT_MAX);
    spec[n + NPR_VALUE_TEXT_MAX] = '\0';
    expand_fails(spec, NULL, "model", "longer than 255 characters", NULL);

    n = snprintf(spec, sizeof spec, "shade=gooch.vertex:cool=#");
    memset(spec + n, 'f', NPR_VALUE_TEXT_MAX);
    spec[n + NPR_VALUE_TEXT_MAX] = '\0';
    expand_fails(spec, NULL, "cool", "longer than 255 characters", NULL);
}

static void longest_allowed_value_is_accepted(void **state)
{
    char spec[NPR_VALUE_TEXT_MAX + 64];
    int n = snprintf(spec, sizeof spec, "model=");
    memset(spec + n, 'a', NPR_VALUE_TEXT_MAX - 1);
    spec[n + NPR_VALUE_TEXT_MAX - 1] = '\0';
    npr_cell_list l;
    expand_ok(spec, NULL, &l, 1);
    assert_int_equal(strlen(l.cells[0].key[NPR_KEY_MODEL].text),
                     NPR_VALUE_TEXT_MAX - 1);
    npr_cell_list_free(&l);
}

static void error_in_a_later_cell_leaves_the_list_unchanged(void **state)
{
    /* the none cell expands before the gooch cell's bad colour is seen */
    expand_fails("shade=none,gooch.vertex:cool=#12", NULL, "cool=#12", NULL);
    /* and the harness keys are checked before any cell */
    expand_fails("frames=1,2,3:repeat=1,0", NULL, "repeat=0", NULL);
}

static void too_many_cells_is_an_error(void **state)
{
    /* 200 x 200 = 40000 > NPR_MAX_CELLS */
    char spec[4096];
    size_t n = 0;
    n += (size_t)snprintf(spec + n, sizeof spec - n, "frames=");
    for (int i = 1; i <= 200; i++)
        n += (size_t)snprintf(spec + n, sizeof spec - n, "%s%d",
                              i > 1 ? "," : "", i);
    n += (size_t)snprintf(spec + n, sizeof spec - n, ":warmup=");
    for (int i = 1; i <= 200; i++)
        n += (size_t)snprintf(spec + n, sizeof spec - n, "%s%d",
                              i > 1 ? "," : "", i);
    assert_true(n < sizeof spec);
    expand_fails(spec, NULL, "more than 20000 cells", NULL);
}

/* ---- suites ----------------------------------------------------------- */

static void suite_comments_are_cut_but_a_colour_hash_is_not(void **state)
{
    const char *path = write_suite_text(
        "comments.suite", "# a comment line\n"
                          "   # an indented comment\n"
                          "shade=gooch.vertex:cool=#ffffff # trailing\n"
                          "shade=gooch.vertex:cool=#3045b5\t# after a tab\n"
                          "shade=gooch.vertex:warm=#000000\n");
    npr_cell_list l;
    load_ok(path, NULL, &l, 3);
    char origin[300];
    assert_string_equal(param(&l.cells[0], NPR_KIND_SHADE, "cool")->text,
                        "#ffffff");
    snprintf(origin, sizeof origin, "%s:3", path);
    assert_string_equal(l.cells[0].origin, origin);
    assert_string_equal(param(&l.cells[1], NPR_KIND_SHADE, "cool")->text,
                        "#3045b5");
    assert_string_equal(param(&l.cells[2], NPR_KIND_SHADE, "warm")->text,
                        "#000000");
    snprintf(origin, sizeof origin, "%s:5", path);
    assert_string_equal(l.cells[2].origin, origin);
    npr_cell_list_free(&l);
}

static void suite_blank_lines_are_skipped(void **state)
{
    const char *path = write_suite_text(
        "blank.suite", "\n   \n\t\r\nmodel=sphere\r\n\n\nframes=5,6\n\n");
    npr_cell_list l;
    load_ok(path, NULL, &l, 3);
    char origin[300];
    snprintf(origin, sizeof origin, "%s:4", path);
    assert_string_equal(l.cells[0].origin, origin);
    assert_string_equal(l.cells[0].key[NPR_KEY_MODEL].text, "sphere");
    snprintf(origin, sizeof origin, "%s:7", path);
    assert_string_equal(l.cells[1].origin, origin);
    assert_string_equal(l.cells[2].origin, origin);
    assert_int_equal(l.cells[2].key[NPR_KEY_FRAMES].i, 6);
    npr_cell_list_free(&l);
}

static void suite_defaults_apply_to_later_lines_and_accumulate(void **state)
{
    const char *path = write_suite_text(
        "defaults.suite", "frames=11\n"              /* 1: before any ':' */
                          ":frames=22:repeat=5\n"    /* 2 */
                          "model=sphere\n"           /* 3 */
                          " :frames=33:warmup=7\n"   /* 4: override, add */
                          "model=sphere\n"           /* 5 */
                          "frames=44:repeat=2\n");   /* 6: own values win */
    npr_cell_list l;
    load_ok(path, NULL, &l, 4);
    const long want[4][3] = {
        /* frames, repeat, warmup */
        {11, 3, 30},
        {22, 5, 30},
        {33, 5, 7},
        {44, 2, 7},
    };
    for (int i = 0; i < 4; i++) {
        assert_int_equal(l.cells[i].key[NPR_KEY_FRAMES].i, want[i][0]);
        assert_int_equal(l.cells[i].key[NPR_KEY_REPEAT].i, want[i][1]);
        assert_int_equal(l.cells[i].key[NPR_KEY_WARMUP].i, want[i][2]);
    }
    assert_string_equal(l.cells[0].key[NPR_KEY_MODEL].text, "bunny");
    npr_cell_list_free(&l);
}

static void suite_defaults_may_set_variant_keys(void **state)
{
    const char *path = write_suite_text(
        "variant_defaults.suite", ":shade=gooch.vertex:cool=#ffffff\n"
                                  "model=sphere\n"
                                  "cool=#000000\n");
    npr_cell_list l;
    load_ok(path, NULL, &l, 2);
    assert_string_equal(param(&l.cells[0], NPR_KIND_SHADE, "cool")->text,
                        "#ffffff");
    assert_string_equal(param(&l.cells[1], NPR_KIND_SHADE, "cool")->text,
                        "#000000");
    npr_cell_list_free(&l);
}

static void suite_variant_default_skips_lines_whose_variants_lack_it(
    void **state)
{
    const char *path = write_suite_text(
        "skip_default.suite", ":cool=#ffffff\n"
                              "model=sphere:shade=none\n"
                              "model=sphere:shade=gooch.vertex\n");
    npr_cell_list l;
    load_ok(path, NULL, &l, 2);
    assert_null(l.cells[0].variant[NPR_KIND_SHADE]);
    assert_string_equal(param(&l.cells[1], NPR_KIND_SHADE, "cool")->text,
                        "#ffffff");
    npr_cell_list_free(&l);
}

static void suite_default_key_no_variant_declares_is_an_error(void **state)
{
    const char *path = write_suite_text("typo_default.suite",
                                        ":frmaes=10\nmodel=sphere\n");
    char where[300];
    snprintf(where, sizeof where, "%s:1: unknown key 'frmaes'", path);
    load_fails(path, where, NULL);
}

static void suite_base_applies_and_a_lines_backend_wins(void **state)
{
    const char *path = write_suite_text(
        "base.suite", "model=sphere\n"
                      "model=sphere:backend=egl-device\n"
                      ":backend=egl-surfaceless\n"
                      "model=sphere\n");
    npr_cell_list l;
    load_ok(path, "backend=osmesa", &l, 3);
    assert_string_equal(l.cells[0].key[NPR_KEY_BACKEND].text, "osmesa");
    assert_int_equal(l.cells[0].key[NPR_KEY_BACKEND].i, 3);
    assert_string_equal(l.cells[1].key[NPR_KEY_BACKEND].text, "egl-device");
    assert_int_equal(l.cells[1].key[NPR_KEY_BACKEND].i, 1);
    /* the suite's own defaults lie over the base */
    assert_string_equal(l.cells[2].key[NPR_KEY_BACKEND].text,
                        "egl-surfaceless");
    npr_cell_list_free(&l);
}

static void suite_bad_line_error_names_file_and_line(void **state)
{
    const char *path = write_suite_text("bad.suite", "model=sphere\n"
                                                     "\n"
                                                     "# comment\n"
                                                     "frames=0\n");
    char where[300];
    snprintf(where, sizeof where, "%s:4: frames=0", path);
    load_fails(path, where, "an integer in 1..10000000", NULL);
}

static void suite_bad_default_line_error_names_its_line(void **state)
{
    const char *path = write_suite_text("bad_default.suite", "model=sphere\n"
                                                             ":frames=0\n"
                                                             "model=sphere\n");
    char where[300];
    snprintf(where, sizeof where, "%s:2: frames=0", path);
    load_fails(path, where, NULL);

    path = write_suite_text("twice_default.suite",
                            ":frames=1:frames=2\nmodel=sphere\n");
    snprintf(where, sizeof where, "%s:1: key 'frames' is given twice", path);
    load_fails(path, where, NULL);
}

static void missing_suite_is_an_error_naming_the_path(void **state)
{
    char path[256];
    snprintf(path, sizeof path, "%s/no-such.suite", tmp_dir);
    load_fails(path, path, "No such file", NULL);
}

static void suite_of_only_comments_holds_no_spec(void **state)
{
    const char *path = write_suite_text(
        "empty.suite", "# nothing here\n\n   # nor here\n:frames=10\n");
    load_fails(path, path, "holds no spec", NULL);
    path = write_suite("zero.suite", "", 0);
    load_fails(path, "holds no spec", NULL);
}

static void suite_line_of_a_megabyte_is_an_error(void **state)
{
    size_t n = (size_t)1 << 20;
    char *text = malloc(n + 8);
    assert_non_null(text);
    memcpy(text, "model=", 6);
    memset(text + 6, 'a', n);
    memcpy(text + 6 + n, "\n", 2);
    const char *path = write_suite("long.suite", text, n + 7);
    free(text);
    char where[300];
    snprintf(where, sizeof where, "%s:1", path);
    load_fails(path, where, "longer than", NULL);
}

static void suite_with_a_nul_byte_is_an_error(void **state)
{
    static const char text[] = "model=sphere\nmodel=sph\0ere\n";
    const char *path = write_suite("nul.suite", text, sizeof text - 1);
    char where[300];
    snprintf(where, sizeof where, "%s:2", path);
    load_fails(path, where, "NUL byte", NULL);
}

static void suite_with_non_utf8_bytes_is_an_error(void **state)
{
    const char *path =
        write_suite_text("latin1.suite", "model=sphere\n\xff\xfe=1\n");
    char where[300];
    snprintf(where, sizeof where, "%s:2", path);
    load_fails(path, where, "unknown key", NULL);

    path = write_suite_text("badenum.suite", "backend=egl\xc3\x28\n");
    load_fails(path, "one of egl|egl-device|egl-surfaceless|osmesa", NULL);
}

static void suite_text_in_memory_parses_without_a_final_newline(void **state)
{
    /* Not NUL-terminated where n ends: "XX" must not be read. */
    static const char text[] = "# c\n:frames=7\nmodel=sphere,cube  # two\nXX";
    npr_cell_list l = {0};
    char err[1024] = "";
    if (npr_suite_parse(text, sizeof text - 3, "mem", NULL, &l, err,
                        sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(l.count, 2);
    assert_string_equal(l.cells[1].origin, "mem:3");
    assert_string_equal(l.cells[1].key[NPR_KEY_MODEL].text, "cube");
    assert_int_equal(l.cells[0].key[NPR_KEY_FRAMES].i, 7);
    npr_cell_list_free(&l);

    assert_int_equal(npr_suite_parse(text, sizeof text - 1, "mem", NULL, &l,
                                     err, sizeof err),
                     -1);
    assert_contains(err, "mem:4");
    assert_int_equal(l.count, 0);
    npr_cell_list_free(&l);
}

/* npr_spec_with replaces a token where it stands (not a longer key that
 * starts alike), appends a missing one, and says when it does not fit. */
static void spec_with_substitutes_or_appends_a_token(void **state)
{
    (void)state;
    char out[64];
    assert_int_equal(npr_spec_with("a=1:repeat=3:repeat_max=30", "repeat", "1",
                                   out, sizeof out), 0);
    assert_string_equal(out, "a=1:repeat=1:repeat_max=30");
    assert_int_equal(npr_spec_with("a=1", "captures", "0", out, sizeof out),
                     0);
    assert_string_equal(out, "a=1:captures=0");
    assert_int_equal(npr_spec_with("", "a", "1", out, sizeof out), 0);
    assert_string_equal(out, "a=1");
    assert_int_equal(npr_spec_with("a=1:b=2", "b", "2222222", out, 10), -1);
}

/* repeat=auto decodes to NPR_REPEAT_AUTO, and a cell can then run up to
 * repeat_max= repetitions; other words are refused, naming what is
 * allowed. */
static void repeat_auto_is_a_word_of_repeat(void **state)
{
    (void)state;
    npr_cell_list l;
    expand_ok("repeat=auto:repeat_max=12:target=2.5", NULL, &l, 1);
    assert_int_equal(l.cells[0].key[NPR_KEY_REPEAT].i, NPR_REPEAT_AUTO);
    assert_string_equal(l.cells[0].key[NPR_KEY_REPEAT].text, "auto");
    assert_int_equal(npr_cell_max_reps(&l.cells[0]), 12);
    assert_true(l.cells[0].key[NPR_KEY_TARGET].f == 2.5);
    npr_cell_list_free(&l);
    expand_ok("repeat=7", NULL, &l, 1);
    assert_int_equal(npr_cell_max_reps(&l.cells[0]), 7);
    npr_cell_list_free(&l);
    char err[512];
    npr_cell_list bad = {0};
    assert_int_equal(npr_spec_expand("repeat=often", NULL, "t", &bad, err,
                                     sizeof err),
                     -1);
    assert_contains(err, "1..1000, or auto");
    assert_int_equal(npr_spec_expand("repeat=0", NULL, "t", &bad, err,
                                     sizeof err),
                     -1);
    npr_cell_list_free(&bad);
}

/* ratio_base= names a variant of either kind, or auto; anything else is
 * refused before a cell runs. */
static void ratio_base_must_name_a_variant(void **state)
{
    (void)state;
    npr_cell_list l;
    expand_ok("shade=gooch.pixel:ratio_base=gooch.vertex", NULL, &l, 1);
    npr_cell_list_free(&l);
    expand_ok("lines=silhouette.tree:ratio_base=silhouette.exact", NULL, &l,
              1);
    npr_cell_list_free(&l);
    char err[512];
    npr_cell_list bad = {0};
    assert_int_equal(npr_spec_expand("shade=cel.pixel:ratio_base=cel.txture",
                                     NULL, "t", &bad, err, sizeof err),
                     -1);
    assert_contains(err, "ratio_base=cel.txture");
    npr_cell_list_free(&bad);
}

/* npr_spec_without leaves out only its key's token (not a longer key that
 * starts alike) and fits a buffer of strlen + 1; npr_spec_value finds a
 * value, or "" for a key the spec lacks. */
static void spec_tokens_are_found_and_left_out_by_key(void **state)
{
    (void)state;
    const char *spec = "a=1:saved=2:save=x:b=";
    char out[32], v[16];
    size_t n = strlen(spec) + 1;
    npr_spec_without(spec, "save", out, n);
    assert_string_equal(out, "a=1:saved=2:b=");
    npr_spec_without(spec, "b", out, n);
    assert_string_equal(out, "a=1:saved=2:save=x");
    npr_spec_without(spec, "zzz", out, n);
    assert_string_equal(out, spec);
    npr_spec_without(spec, "a", out, n);
    assert_string_equal(out, "saved=2:save=x:b=");
    npr_spec_value(spec, "save", v, sizeof v);
    assert_string_equal(v, "x");
    npr_spec_value(spec, "b", v, sizeof v);
    assert_string_equal(v, "");
    npr_spec_value(spec, "sav", v, sizeof v);
    assert_string_equal(v, "");
}

/* The key table's two expansions (npr_harness_params for parsing,
 * npr_spec_keys for results/) are the same keys in npr_key's order, and
 * every key's attributes hang together: an implied value exactly where a
 * key is late, one that parses as the key's type, and NPR_ATTR_WRITTEN
 * only on late keys. */
static void key_table_attributes_agree_with_its_keys(void **state)
{
    (void)state;
    int k = 0;
    for (; npr_harness_params[k].name; k++) {
        const npr_param_def *d = &npr_harness_params[k];
        const npr_spec_key *a = &npr_spec_keys[k];
        assert_non_null(a->name);
        assert_string_equal(a->name, d->name);
        assert_ptr_equal(npr_spec_key_find(d->name), a);
        int late = (a->attrs & NPR_ATTR_LATE) != 0;
        assert_int_equal(a->implied != NULL, late);
        if (a->attrs & NPR_ATTR_WRITTEN)
            assert_true(late);
        assert_true(a->tol >= 0);
        if (!late)
            assert_true(a->tol == 0);
        npr_value v;
        char err[256];
        if (late && npr_param_parse(d, a->implied, &v, err, sizeof err))
            fail_msg("%s's implied value: %s", d->name, err);
    }
    assert_int_equal(k, NPR_KEY_COUNT);
    assert_null(npr_spec_keys[k].name);
    assert_null(npr_spec_key_find("width")); /* a variant's key */
    assert_null(npr_spec_key_find("set"));
}

/* What compare matches cells by and labels leave out, read from the
 * table: the untimed keys go, every other token stays. */
static void spec_without_attrs_leaves_out_the_keys_that_have_them(
    void **state)
{
    (void)state;
    const char *spec = "model=cube:save=none:target=5:width=2:"
                       "cell_timeout=9:ratio_base=auto:repeat_max=7:seed=3";
    char out[256];
    npr_spec_without_attrs(spec, NPR_ATTR_UNTIMED, out, sizeof out);
    assert_string_equal(out, "model=cube:width=2:seed=3");
    npr_spec_without_attrs(spec, NPR_ATTR_HIDDEN, out, sizeof out);
    assert_string_equal(out, "model=cube:target=5:width=2:ratio_base=auto:"
                             "repeat_max=7:seed=3");
    npr_spec_without_attrs(spec, 0, out, sizeof out);
    assert_string_equal(out, spec);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(spec_tokens_are_found_and_left_out_by_key),
        cmocka_unit_test(key_table_attributes_agree_with_its_keys),
        cmocka_unit_test(
            spec_without_attrs_leaves_out_the_keys_that_have_them),
        cmocka_unit_test(
            plain_spec_gives_one_cell_with_its_values_over_defaults),
        cmocka_unit_test(empty_spec_is_one_cell_of_defaults),
        cmocka_unit_test(size_puts_width_in_i_and_height_in_j),
        cmocka_unit_test(every_harness_key_decodes_into_the_typed_opts),
        cmocka_unit_test(
            ref_analytic_is_refused_on_models_without_a_closed_form),
        cmocka_unit_test(line_ref_names_a_line_variant),
        cmocka_unit_test(white_space_around_keys_and_values_is_trimmed),
        cmocka_unit_test(numbers_get_canonical_text),
        cmocka_unit_test(sweep_over_two_keys_makes_their_product),
        cmocka_unit_test(sweep_of_three_keys_makes_every_combination_once),
        cmocka_unit_test(
            variant_key_applies_only_to_cells_whose_variant_declares_it),
        cmocka_unit_test(
            variant_key_sweep_multiplies_only_its_variants_cells),
        cmocka_unit_test(cell_spec_text_expands_back_to_the_same_cell),
        cmocka_unit_test(cell_spec_text_of_a_plain_cell_has_no_params),
        cmocka_unit_test(defaults_lie_under_the_spec),
        cmocka_unit_test(expansion_appends_to_a_list),

        cmocka_unit_test(
            lines_joined_by_plus_give_one_cell_drawing_them_in_order),
        cmocka_unit_test(
            a_comma_still_sweeps_between_composite_line_values),
        cmocka_unit_test(
            plain_key_sets_every_line_variant_that_declares_it),
        cmocka_unit_test(qualified_key_sets_only_the_variant_it_names),
        cmocka_unit_test(
            qualified_key_sweeps_only_the_cells_of_its_variant),
        cmocka_unit_test(suite_defaults_may_set_qualified_keys),
        cmocka_unit_test(
            bad_composite_lines_are_errors_naming_the_variant),
        cmocka_unit_test(
            bad_qualified_keys_are_errors_naming_variant_and_parameter),
        cmocka_unit_test(names_leave_the_dot_and_the_plus_to_the_grammar),
        cmocka_unit_test(one_line_cells_keep_their_params_and_spec_text),
        cmocka_unit_test(composite_cell_params_name_each_values_variant),
        cmocka_unit_test(
            composite_cell_spec_text_expands_back_to_the_same_cell),
        cmocka_unit_test(
            labels_tell_the_shading_join_from_the_plus_of_lines),

        cmocka_unit_test(unknown_key_is_an_error_naming_it),
        cmocka_unit_test(unknown_variant_error_lists_allowed_variants),
        cmocka_unit_test(out_of_range_integers_are_errors_naming_the_range),
        cmocka_unit_test(non_numbers_are_errors_naming_the_type),
        cmocka_unit_test(bad_sizes_are_errors_naming_the_bounds),
        cmocka_unit_test(bad_enum_value_lists_the_choices),
        cmocka_unit_test(empty_values_are_errors_naming_the_key),
        cmocka_unit_test(pair_without_equals_is_an_error),
        cmocka_unit_test(key_given_twice_in_one_spec_is_an_error),
        cmocka_unit_test(faces_off_needs_lines_and_no_shading),
        cmocka_unit_test(shipped_suites_load),
        cmocka_unit_test(
            non_variant_key_error_lists_the_variants_parameters),
        cmocka_unit_test(bad_colour_is_an_error_naming_the_variant),
        cmocka_unit_test(value_longer_than_the_text_limit_is_an_error),
        cmocka_unit_test(longest_allowed_value_is_accepted),
        cmocka_unit_test(error_in_a_later_cell_leaves_the_list_unchanged),
        cmocka_unit_test(too_many_cells_is_an_error),

        cmocka_unit_test(suite_comments_are_cut_but_a_colour_hash_is_not),
        cmocka_unit_test(suite_blank_lines_are_skipped),
        cmocka_unit_test(
            suite_defaults_apply_to_later_lines_and_accumulate),
        cmocka_unit_test(suite_defaults_may_set_variant_keys),
        cmocka_unit_test(suite_base_applies_and_a_lines_backend_wins),
        cmocka_unit_test(suite_bad_line_error_names_file_and_line),
        cmocka_unit_test(suite_bad_default_line_error_names_its_line),
        cmocka_unit_test(missing_suite_is_an_error_naming_the_path),
        cmocka_unit_test(suite_of_only_comments_holds_no_spec),
        cmocka_unit_test(
            suite_variant_default_skips_lines_whose_variants_lack_it),
        cmocka_unit_test(suite_default_key_no_variant_declares_is_an_error),
        cmocka_unit_test(suite_line_of_a_megabyte_is_an_error),
        cmocka_unit_test(suite_with_a_nul_byte_is_an_error),
        cmocka_unit_test(spec_with_substitutes_or_appends_a_token),
        cmocka_unit_test(repeat_auto_is_a_word_of_repeat),
        cmocka_unit_test(ratio_base_must_name_a_variant),
        cmocka_unit_test(suite_with_non_utf8_bytes_is_an_error),
        cmocka_unit_test(suite_text_in_memory_parses_without_a_final_newline),
    };
    return cmocka_run_group_tests(tests, make_tmp_dir, remove_tmp_dir);
}
