/*
 * The registry's contract (variants/registry.c, variants/variant.h), GL-free.
 *
 * Proves, for every registered variant: its table fits the NPR_MAX_PARAMS
 * values a cell keeps per kind (harness/spec.h); its name is unique (per
 * registry, whatever the kind) and it has a summary, setup, draw and
 * teardown (its family, reference and target tone: tests/test_family.c);
 * a parametrised derived item it needs names a FLOAT
 * parameter of its own table; parameter names are unique within the table and none is
 * also a harness key; every default parses with npr_param_parse;
 * npr_variant_param and npr_scene_param return the entry of each declared
 * name. And for variants/variant_list.h: the registry holds each listed
 * variant once, in the list's order, and nothing else; `exact` is set on
 * line variants only; each variant's name is its list id with the dot
 * (gooch.vertex: gooch_vertex) and its file is variants/<id>.c (the
 * test.* ones share variants/test_variants.c); every variant whose setup
 * is a family's shared one (npr_gooch_setup, npr_cel_setup,
 * npr_pencil_create), which reads the variant's constants from its impl,
 * has an impl.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cel_common.h"
#include "gooch_common.h"
#include "params.h"
#include "pencil_common.h"
#include "spec.h"
#include "variant.h"

#define X(id) extern const npr_variant npr_variant_##id;
#include "variant_list.h"
#undef X

typedef struct listed {
    const npr_variant *v;
    const char *id;
} listed;

static const listed list[] = {
#define X(id) {&npr_variant_##id, #id},
#include "variant_list.h"
#undef X
};
#define LISTED (int)(sizeof list / sizeof list[0])

static int variant_count(void)
{
    int n = 0;
    while (npr_variants[n])
        n++;
    return n;
}

static void registry_is_not_empty(void **state)
{
    (void)state;
    /* 14 NPR variants and the test ones: a truncated list would pass the
     * other tests vacuously. */
    assert_true(variant_count() >= 14);
    assert_non_null(npr_variant_find(NPR_KIND_SHADE, "gooch.vertex"));
    assert_non_null(npr_variant_find(NPR_KIND_LINES, "silhouette.exact"));
}

static void every_table_fits_max_params(void **state)
{
    (void)state;
    for (int v = 0; npr_variants[v]; v++) {
        const npr_variant *var = npr_variants[v];
        int n = npr_param_count(var->params);
        if (n > NPR_MAX_PARAMS)
            fail_msg("%s declares %d parameters, NPR_MAX_PARAMS is %d",
                     var->name, n, (int)NPR_MAX_PARAMS);
    }
}

static void names_are_unique_and_hooks_present(void **state)
{
    (void)state;
    for (int v = 0; npr_variants[v]; v++) {
        const npr_variant *var = npr_variants[v];
        assert_non_null(var->name);
        if (!var->summary || !var->setup || !var->draw || !var->teardown)
            fail_msg("%s lacks a summary, setup, draw or teardown",
                     var->name);
        if (var->kind != NPR_KIND_SHADE && var->kind != NPR_KIND_LINES)
            fail_msg("%s has kind %d", var->name, (int)var->kind);
        for (int w = 0; w < v; w++)
            if (strcmp(npr_variants[w]->name, var->name) == 0)
                fail_msg("variant name %s registered twice", var->name);
        /* npr_variant_find gives this very entry back. */
        assert_ptr_equal(npr_variant_find(var->kind, var->name), var);
    }
}

/* A parametrised derived item (creases) takes its parameter from the
 * asking variant's FLOAT parameter of the name the item gives. */
static void item_params_name_float_parameters(void **state)
{
    (void)state;
    int with_param = 0;
    for (int v = 0; npr_variants[v]; v++) {
        const npr_variant *var = npr_variants[v];
        for (int id = 0; id < NPR_ITEM_COUNT; id++) {
            const npr_derived_item *it = npr_derived_items[id];
            if (!(var->needs & (1u << id)) || !it->param)
                continue;
            with_param++;
            int i = npr_param_find(var->params, it->param);
            if (i < 0)
                fail_msg("%s needs %s, but declares no parameter %s",
                         var->name, it->name, it->param);
            if (var->params[i].type != NPR_PARAM_FLOAT)
                fail_msg("%s: parameter %s (for %s) is not FLOAT", var->name,
                         it->param, it->name);
        }
    }
    assert_true(with_param >= 4); /* the silhouette searches' creases */
}

static void parameter_names_are_unique_and_not_harness_keys(void **state)
{
    (void)state;
    for (int v = 0; npr_variants[v]; v++) {
        const npr_variant *var = npr_variants[v];
        for (int i = 0; var->params && var->params[i].name; i++) {
            const char *name = var->params[i].name;
            for (int j = 0; j < i; j++)
                if (strcmp(var->params[j].name, name) == 0)
                    fail_msg("%s declares %s twice", var->name, name);
            if (npr_param_find(npr_harness_params, name) >= 0)
                fail_msg("%s declares %s, which is a harness key", var->name,
                         name);
        }
    }
}

static void every_default_parses(void **state)
{
    (void)state;
    int checked = 0;
    for (int v = 0; npr_variants[v]; v++) {
        const npr_variant *var = npr_variants[v];
        for (int i = 0; var->params && var->params[i].name; i++) {
            const npr_param_def *d = &var->params[i];
            char err[512] = "";
            npr_value out;
            if (!d->def)
                fail_msg("%s: %s has no default", var->name, d->name);
            if (npr_param_parse(d, d->def, &out, err, sizeof err) != 0)
                fail_msg("%s: default %s=%s does not parse: %s", var->name,
                         d->name, d->def, err);
            checked++;
        }
    }
    assert_true(checked > 0);
}

static void variant_param_returns_each_declared_entry(void **state)
{
    (void)state;
    int checked = 0;
    for (int v = 0; npr_variants[v]; v++) {
        const npr_variant *var = npr_variants[v];
        npr_value values[NPR_MAX_PARAMS];
        memset(values, 0, sizeof values);
        int n = npr_param_count(var->params);
        assert_true(n <= NPR_MAX_PARAMS);
        /* Each value tagged with its index, so that a wrong entry shows. */
        for (int i = 0; i < n; i++)
            snprintf(values[i].text, sizeof values[i].text, "entry %d", i);
        for (int i = 0; i < n; i++) {
            const npr_value *got =
                npr_variant_param(var, values, var->params[i].name);
            if (got != &values[i])
                fail_msg("%s: npr_variant_param(%s) gave entry %d, not %d",
                         var->name, var->params[i].name, (int)(got - values),
                         i);
            char want[32];
            snprintf(want, sizeof want, "entry %d", i);
            assert_string_equal(got->text, want);
            checked++;
        }
    }
    assert_true(checked > 0);
}

static void registry_is_the_list_in_order(void **state)
{
    (void)state;
    assert_int_equal(variant_count(), LISTED);
    for (int i = 0; i < LISTED; i++) {
        if (npr_variants[i] != list[i].v)
            fail_msg("registry entry %d is %s, variant_list.h says %s", i,
                     npr_variants[i]->name, list[i].id);
        for (int j = 0; j < i; j++)
            if (list[j].v == list[i].v)
                fail_msg("%s listed twice", list[i].id);
    }
}

static void exact_only_on_line_variants(void **state)
{
    (void)state;
    int exact = 0;
    for (int v = 0; npr_variants[v]; v++) {
        const npr_variant *var = npr_variants[v];
        if (var->exact != 0 && var->exact != 1)
            fail_msg("%s: exact is %d, not 0 or 1", var->name, var->exact);
        if (var->exact && var->kind != NPR_KIND_LINES)
            fail_msg("%s is exact but not a line variant", var->name);
        exact += var->exact;
    }
    /* perframe, cached, tree, exact */
    assert_true(exact >= 4);
}

static void names_match_ids_and_files(void **state)
{
    (void)state;
    for (int i = 0; i < LISTED; i++) {
        char id[128], path[1024];
        snprintf(id, sizeof id, "%s", list[i].v->name);
        for (char *c = id; *c; c++)
            if (*c == '.')
                *c = '_';
        if (strcmp(id, list[i].id) != 0)
            fail_msg("variant %s is listed as %s", list[i].v->name,
                     list[i].id);
        int test = strncmp(list[i].id, "test_", 5) == 0;
        snprintf(path, sizeof path, "%s/variants/%s.c", NPR_SOURCE_DIR,
                 test ? "test_variants" : list[i].id);
        if (access(path, R_OK) != 0)
            fail_msg("%s: no file %s", list[i].v->name, path);
    }
}

static void scene_param_is_variant_param(void **state)
{
    (void)state;
    const npr_variant *var = npr_variant_find(NPR_KIND_SHADE, "gooch.vertex");
    assert_non_null(var);
    npr_value values[NPR_MAX_PARAMS];
    memset(values, 0, sizeof values);
    npr_scene scene = {.variant = var, .params = values};
    for (int i = 0; var->params[i].name; i++)
        assert_ptr_equal(npr_scene_param(&scene, var->params[i].name),
                         npr_variant_param(var, values, var->params[i].name));
}

static void shared_setups_have_an_impl(void **state)
{
    (void)state;
    typedef int (*setup_fn)(const npr_scene *, void **, char *, size_t);
    static const setup_fn shared[] = {npr_gooch_setup, npr_cel_setup,
                                      npr_pencil_create};
    int checked = 0;
    for (int v = 0; npr_variants[v]; v++) {
        const npr_variant *var = npr_variants[v];
        for (size_t k = 0; k < sizeof shared / sizeof shared[0]; k++) {
            if (var->setup != shared[k])
                continue;
            if (!var->impl)
                fail_msg("%s's setup is a family's shared setup, which "
                         "reads its impl, and its impl is NULL", var->name);
            checked++;
        }
    }
    /* gooch.vertex, gooch.pixel, cel.texture, cel.pixel, pencil.shader,
     * pencil.tam: fewer means the shared setups went unrecognised. */
    assert_true(checked >= 6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(registry_is_not_empty),
        cmocka_unit_test(every_table_fits_max_params),
        cmocka_unit_test(names_are_unique_and_hooks_present),
        cmocka_unit_test(item_params_name_float_parameters),
        cmocka_unit_test(parameter_names_are_unique_and_not_harness_keys),
        cmocka_unit_test(every_default_parses),
        cmocka_unit_test(variant_param_returns_each_declared_entry),
        cmocka_unit_test(registry_is_the_list_in_order),
        cmocka_unit_test(exact_only_on_line_variants),
        cmocka_unit_test(names_match_ids_and_files),
        cmocka_unit_test(scene_param_is_variant_param),
        cmocka_unit_test(shared_setups_have_an_impl),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
