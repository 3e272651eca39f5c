/*
 * The family table (algorithms/family.h) against the registry, and the
 * placing of runs.csv rows by it (results/cell_family.h), GL-free.
 *
 * Proves: every registered variant is listed by exactly one family, of
 * its kind, and every listed name is a registered variant; names and
 * lists hold no duplicates; each family's base and reference are
 * registered variants of that family; a family is judged against a
 * reference or the target tone, never both (test aside), and its accuracy
 * fits: target tone by tone_err, a reference variant of shading by
 * rmse_ref, lines by 1 - line_f1; each variant's own `reference` and
 * `target_tone` (which the capture pass reads) are its family's; the 2004
 * rows each have a base, one of them the table's base, and the slider's
 * places are distinct shading families. And: a row is placed by its line
 * variants when it has any, else by its shading; several line variants
 * of one family are that family's, with its base; line variants of
 * several families make a composite named by them in the table's order,
 * judged by 1 - line_f1, whose base is its shade= without lines; a
 * variant no family lists places the row nowhere; each measure's error
 * comes from its column.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cell_family.h"
#include "family.h"
#include "spec.h"
#include "variant.h"

static npr_family_kind kind_of(npr_variant_kind k)
{
    return k == NPR_KIND_LINES ? NPR_FAMILY_LINES : NPR_FAMILY_SHADE;
}

static void every_variant_is_in_exactly_one_family_of_its_kind(void **state)
{
    (void)state;
    for (int v = 0; npr_variants[v]; v++) {
        const npr_variant *var = npr_variants[v];
        int listed = 0;
        for (const npr_family *f = npr_families; f->name; f++)
            for (const char *const *n = f->variants; *n; n++)
                if (strcmp(*n, var->name) == 0) {
                    listed++;
                    if (f->kind != kind_of(var->kind))
                        fail_msg("%s: a %s variant in family %s of the "
                                 "other kind", var->name,
                                 var->kind == NPR_KIND_LINES ? "line"
                                                             : "shading",
                                 f->name);
                }
        if (listed != 1)
            fail_msg("%s is listed by %d families, not 1 "
                     "(algorithms/family.c)", var->name, listed);
        assert_non_null(npr_family_of_variant(var->name));
    }
    for (const npr_family *f = npr_families; f->name; f++) {
        assert_ptr_equal(npr_family_find(f->name), f);
        assert_non_null(f->title);
        assert_non_null(f->variants[0]);
        for (const char *const *n = f->variants; *n; n++)
            if (!npr_variant_find(f->kind == NPR_FAMILY_LINES
                                      ? NPR_KIND_LINES
                                      : NPR_KIND_SHADE,
                                  *n))
                fail_msg("family %s lists %s, which is no registered "
                         "variant of its kind", f->name, *n);
        for (const npr_family *g = npr_families; g < f; g++)
            if (strcmp(g->name, f->name) == 0)
                fail_msg("family %s declared twice", f->name);
    }
    assert_null(npr_family_of_variant("none"));
    assert_null(npr_family_of_variant("gooch.unregistered"));
    assert_null(npr_family_find("no-such-family"));
}

/* Whether family f lists the variant called name. */
static int lists(const npr_family *f, const char *name)
{
    for (const char *const *n = f->variants; *n; n++)
        if (strcmp(*n, name) == 0)
            return 1;
    return 0;
}

static void bases_and_references_are_the_familys_own(void **state)
{
    (void)state;
    int judged = 0;
    for (const npr_family *f = npr_families; f->name; f++) {
        if (f->base && !lists(f, f->base))
            fail_msg("family %s: base %s is none of its variants", f->name,
                     f->base);
        if (f->reference && !lists(f, f->reference))
            fail_msg("family %s: reference %s is none of its variants",
                     f->name, f->reference);
        /* a family placed by a key (shade=glsl) is judged as the family
         * its cells name, and by nothing of its own */
        if (f->family_key) {
            assert_null(f->reference);
            assert_null(f->base);
            assert_false(f->target_tone);
        }
        if (f->hidden || f->family_key) {
            assert_int_equal(f->accuracy, NPR_ACCURACY_NONE);
            continue;
        }
        judged++;
        assert_non_null(f->base);
        if (!f->reference == !f->target_tone)
            fail_msg("family %s: %s", f->name,
                     f->reference ? "a reference and the target tone"
                                  : "no reference and no target tone");
        npr_accuracy want = f->kind == NPR_FAMILY_LINES ? NPR_ACCURACY_LINE_F1
                            : f->target_tone           ? NPR_ACCURACY_TONE_ERR
                                                       : NPR_ACCURACY_RMSE_REF;
        assert_int_equal(f->accuracy, want);
        if (f->target_tone)
            assert_int_equal(f->kind, NPR_FAMILY_SHADE);
        /* what the capture pass asks of a variant is its family's */
        for (const char *const *n = f->variants; *n; n++) {
            const npr_variant *v = npr_variant_find(
                f->kind == NPR_FAMILY_LINES ? NPR_KIND_LINES : NPR_KIND_SHADE,
                *n);
            const npr_variant *r = npr_variant_reference(v);
            if (!r != !f->reference ||
                (r && strcmp(r->name, f->reference) != 0) ||
                npr_variant_target_tone(v) != f->target_tone)
                fail_msg("%s: its reference or target tone is not its "
                         "family %s's", v->name, f->name);
        }
    }
    assert_true(judged >= 4); /* gooch, cel, pencil, silhouette */
}

static void the_2004_rows_have_bases_and_one_is_the_tables(void **state)
{
    (void)state;
    int rows = 0, bases = 0, slider[16] = {0};
    for (const npr_family *f = npr_families; f->name; f++) {
        const npr_family_2004 *y = &f->in_2004;
        if (y->technique) {
            rows++;
            assert_non_null(f->base);
            assert_true(y->fps > 0);
            bases += y->is_base;
        } else {
            assert_false(y->is_base);
        }
        if (y->slider) {
            assert_int_equal(f->kind, NPR_FAMILY_SHADE);
            assert_true(y->slider > 0 && y->slider < 16);
            assert_int_equal(slider[y->slider]++, 0);
        }
    }
    assert_int_equal(rows, 4);
    assert_int_equal(bases, 1);
}

static void rows_are_placed_by_their_lines_else_their_shading(void **state)
{
    (void)state;
    npr_cell_family f;
    const char *v;
    int as_lines;
    assert_int_equal(npr_cell_family_of("gooch.pixel", "none", &f), 1);
    assert_string_equal(f.name, "gooch");
    assert_false(f.lines);
    assert_false(f.composite);
    assert_int_equal(f.accuracy, NPR_ACCURACY_RMSE_REF);
    npr_cell_family_base(&f, "gooch.pixel", &v, &as_lines);
    assert_string_equal(v, "gooch.vertex");
    assert_false(as_lines);

    assert_int_equal(npr_cell_family_of("pencil.tam", "", &f), 1);
    assert_int_equal(f.accuracy, NPR_ACCURACY_TONE_ERR);

    /* a shading cell with lines is a line cell */
    assert_int_equal(npr_cell_family_of("gooch.vertex", "silhouette.tree",
                                        &f),
                     1);
    assert_string_equal(f.name, "silhouette");
    assert_true(f.lines);
    assert_int_equal(f.accuracy, NPR_ACCURACY_LINE_F1);
    npr_cell_family_base(&f, "gooch.vertex", &v, &as_lines);
    assert_string_equal(v, "silhouette.cached");
    assert_true(as_lines);

    /* several line variants of one family: that family's, with its base */
    assert_int_equal(npr_cell_family_of("none",
                                        "silhouette.tree+silhouette.image",
                                        &f),
                     1);
    assert_string_equal(f.name, "silhouette");
    assert_false(f.composite);
    npr_cell_family_base(&f, "none", &v, &as_lines);
    assert_string_equal(v, "silhouette.cached");

    /* nothing, or a variant no family lists */
    assert_int_equal(npr_cell_family_of("none", "none", &f), 0);
    assert_string_equal(f.name, "");
    npr_cell_family_base(&f, "none", &v, &as_lines);
    assert_null(v);
    assert_int_equal(npr_cell_family_of("none",
                                        "silhouette.tree+silhouette.future",
                                        &f),
                     0);
    assert_int_equal(npr_cell_family_of("gooch.future", "none", &f), 0);
}

/* shade=glsl is judged as the family its glsl_family= names: a runs.csv
 * row through its params column, a cell through its values. */
static void a_glsl_cell_is_judged_as_the_family_its_key_names(void **state)
{
    (void)state;
    npr_cell_family f;
    const char *v;
    int as_lines;
    assert_int_equal(npr_cell_family_of_row("glsl", "none",
                                            "vert=/a.vert:frag=/a.frag:"
                                            "glsl_family=gooch:u_k=1", &f),
                     1);
    assert_string_equal(f.name, "gooch");
    assert_int_equal(f.accuracy, NPR_ACCURACY_RMSE_REF);
    npr_cell_family_base(&f, "glsl", &v, &as_lines);
    assert_string_equal(v, "gooch.vertex");
    /* none, or no params: the family glsl, judged by nothing */
    assert_int_equal(npr_cell_family_of_row("glsl", "none",
                                            "glsl_family=none", &f),
                     1);
    assert_string_equal(f.name, "glsl");
    assert_int_equal(f.accuracy, NPR_ACCURACY_NONE);
    npr_cell_family_base(&f, "glsl", &v, &as_lines);
    assert_null(v);
    npr_cell_family_of("glsl", "none", &f);
    assert_string_equal(f.name, "glsl");
    /* a key names families, not the variant's own */
    assert_ptr_equal(npr_family_of_cell("glsl", "glsl_family=glsl"),
                     npr_family_find("glsl"));
    assert_ptr_equal(npr_family_of_cell("gooch.pixel", "glsl_family=cel"),
                     npr_family_find("gooch"));

    /* the harness's side: the reference and the target tone */
    static const char *const fam[] = {"cel", "pencil", "none"};
    for (int k = 0; k < 3; k++) {
        char spec[256], err[512];
        snprintf(spec, sizeof spec, "model=bunny:shade=glsl:vert=a:frag=b:"
                 "glsl_family=%s", fam[k]);
        npr_cell_list l = {0};
        assert_int_equal(npr_spec_expand(spec, NULL, "test", &l, err,
                                         sizeof err), 0);
        const npr_variant *g = l.cells[0].variant[NPR_KIND_SHADE];
        const npr_value *p = l.cells[0].params[NPR_KIND_SHADE];
        const npr_variant *ref = npr_variant_reference_at(g, p);
        assert_int_equal(npr_variant_target_tone_at(g, p), k == 1);
        if (k == 0)
            assert_string_equal(ref->name, "cel.pixel");
        else
            assert_null(ref);
        npr_cell_list_free(&l);
    }
}

/* The table has one lines family of research variants so far; the test
 * family (whose variants are shading ones, which results/ does not check)
 * stands in for a second in a lines= value. */
static void composites_are_their_own_family_with_the_shading_as_base(
    void **state)
{
    (void)state;
    npr_cell_family f, g;
    const char *v;
    int as_lines;
    assert_int_equal(
        npr_cell_family_of("gooch.vertex", "test.screen+silhouette.tree", &f),
        2);
    assert_int_equal(
        npr_cell_family_of("gooch.vertex", "silhouette.tree+test.screen", &g),
        2);
    /* the table's order, whatever lines= gives */
    assert_string_equal(f.name, "silhouette+test");
    assert_string_equal(g.name, f.name);
    assert_true(f.composite);
    assert_int_equal(f.accuracy, NPR_ACCURACY_LINE_F1);
    npr_cell_family_base(&f, "gooch.vertex", &v, &as_lines);
    assert_string_equal(v, "gooch.vertex");
    assert_false(as_lines);
    /* lines only: no cell without lines draws what its shading draws */
    npr_cell_family_of("none", "silhouette.tree+test.screen", &f);
    npr_cell_family_base(&f, "none", &v, &as_lines);
    assert_null(v);
}

static void each_measure_reads_its_column(void **state)
{
    (void)state;
    npr_runs_metrics m;
    memset(&m, 0, sizeof m);
    m.rmse_ref = 0.25;
    m.has_rmse_ref = 1;
    m.tone_err = 0.5;
    m.has_tone_err = 1;
    npr_cell_family f;
    double e;
    npr_cell_family_of("cel.pixel", "none", &f);
    assert_true(npr_cell_family_error(&f, &m, &e));
    assert_true(e == 0.25);
    npr_cell_family_of("pencil.bins", "none", &f);
    assert_true(npr_cell_family_error(&f, &m, &e));
    assert_true(e == 0.5);
    npr_cell_family_of("none", "silhouette.gpu", &f);
    assert_false(npr_cell_family_error(&f, &m, &e)); /* no line scores */
    m.line_precision = 0.9;
    m.line_recall = 0.6;
    m.has_line_precision = m.has_line_recall = 1;
    assert_true(npr_cell_family_error(&f, &m, &e));
    assert_true(fabs(e - (1.0 - 2.0 * 0.9 * 0.6 / 1.5)) < 1e-15);
    m.line_precision = m.line_recall = 0.0;
    assert_true(npr_cell_family_error(&f, &m, &e));
    assert_true(e == 1.0);
    npr_cell_family_of("test.screen", "none", &f);
    assert_false(npr_cell_family_error(&f, &m, &e)); /* judged by nothing */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_variant_is_in_exactly_one_family_of_its_kind),
        cmocka_unit_test(bases_and_references_are_the_familys_own),
        cmocka_unit_test(the_2004_rows_have_bases_and_one_is_the_tables),
        cmocka_unit_test(rows_are_placed_by_their_lines_else_their_shading),
        cmocka_unit_test(a_glsl_cell_is_judged_as_the_family_its_key_names),
        cmocka_unit_test(
            composites_are_their_own_family_with_the_shading_as_base),
        cmocka_unit_test(each_measure_reads_its_column),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
