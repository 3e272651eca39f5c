#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "family.h"
#include "variant.h"

#define X(id) extern const npr_variant npr_variant_##id;
#include "variant_list.h"
#undef X

static const npr_variant *const builtin[] = {
#define X(id) &npr_variant_##id,
#include "variant_list.h"
#undef X
    NULL,
};

/* The built-ins, until a variant is registered at run time: then a copy
 * of them with the registered ones after, which stays until exit. */
const npr_variant *const *npr_variants = builtin;
static const npr_variant **grown;

int npr_variant_register(const npr_variant *v, char *err, size_t errlen)
{
    size_t n = 0;
    while (npr_variants[n])
        n++;
    for (size_t i = 0; i < n; i++)
        if (strcmp(npr_variants[i]->name, v->name) == 0) {
            snprintf(err, errlen, "the variant name %s is taken (by %s)",
                     v->name, i + 1 < sizeof builtin / sizeof *builtin
                                  ? "a built-in variant"
                                  : "a plugin loaded before");
            return -1;
        }
    const npr_variant **all = realloc(grown, (n + 2) * sizeof *all);
    if (!all) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (!grown)
        memcpy(all, builtin, n * sizeof *all);
    all[n] = v;
    all[n + 1] = NULL;
    grown = all;
    npr_variants = all;
    return 0;
}

const npr_variant *npr_variant_find(npr_variant_kind kind, const char *name)
{
    for (int i = 0; npr_variants[i]; i++)
        if (npr_variants[i]->kind == kind &&
            strcmp(npr_variants[i]->name, name) == 0)
            return npr_variants[i];
    return NULL;
}

const npr_value *npr_variant_param(const npr_variant *v,
                                   const npr_value *params, const char *name)
{
    NPR_CHECK(v && params && name, "npr_variant_param(%s, %s)",
              v ? v->name : "NULL", name ? name : "NULL");
    int i = npr_param_find(v->params, name);
    NPR_CHECK(i >= 0, "variant %s reads parameter \"%s\", which its table "
              "does not declare", v->name, name);
    return &params[i];
}

const npr_value *npr_scene_param(const npr_scene *scene, const char *name)
{
    NPR_CHECK(scene, "npr_scene_param(NULL, %s)", name ? name : "NULL");
    return npr_variant_param(scene->variant, scene->params, name);
}

const void *npr_scene_item(const npr_scene *scene, npr_item_id id)
{
    NPR_CHECK(scene && (unsigned)id < NPR_ITEM_COUNT, "npr_scene_item(%d)",
              (int)id);
    NPR_CHECK(npr_derived_closure(scene->variant->needs) & (1u << id),
              "variant %s reads "
              "derived item %s, which its needs do not name",
              scene->variant->name, npr_derived_items[id]->name);
    return scene->item[id];
}

int npr_variant_shared_params(const npr_variant *from,
                              const npr_value *values, const npr_variant *to,
                              npr_value *out, char *err, size_t errlen)
{
    const npr_param_def *defs = to->params;
    char msg[512];
    int u = -1; /* from's UNIFORMS parameter, if any */
    for (int j = 0; from->params && from->params[j].name; j++)
        if (from->params[j].type == NPR_PARAM_UNIFORMS)
            u = j;
    for (int i = 0; defs && defs[i].name; i++) {
        int j = npr_param_find(from->params, defs[i].name);
        const char *text = j >= 0 ? values[j].text : defs[i].def;
        char key[NPR_VALUE_TEXT_MAX], ut[NPR_VALUE_TEXT_MAX];
        snprintf(key, sizeof key, NPR_UNIFORM_PREFIX "%s", defs[i].name);
        int by_uniform = j < 0 && u >= 0 &&
                         npr_param_uniform_get(&values[u], key, ut,
                                               sizeof ut) == 0;
        if (by_uniform)
            text = ut;
        if (npr_param_parse(&defs[i], text, &out[i], msg, sizeof msg) != 0) {
            if (by_uniform)
                snprintf(err, errlen, "reference %s: %s=%s also sets its "
                         "parameter %s, which it does not fit: %s", to->name,
                         key, ut, defs[i].name, msg);
            else
                snprintf(err, errlen, "reference %s: %s", to->name, msg);
            return -1;
        }
    }
    return 0;
}

const npr_family *npr_variant_family(const npr_variant *v,
                                     const npr_value *params)
{
    const npr_family *f = npr_family_of_variant(v->name);
    if (!f || !f->family_key || !params)
        return f;
    const npr_family *named = npr_family_named_by_key(
        npr_variant_param(v, params, f->family_key)->text);
    return named ? named : f;
}

const npr_variant *npr_variant_reference_at(const npr_variant *v,
                                            const npr_value *params)
{
    const npr_family *f = npr_variant_family(v, params);
    return f && f->reference ? npr_variant_find(v->kind, f->reference) : NULL;
}

int npr_variant_target_tone_at(const npr_variant *v, const npr_value *params)
{
    const npr_family *f = npr_variant_family(v, params);
    return f && f->target_tone;
}

const npr_variant *npr_variant_reference(const npr_variant *v)
{
    return npr_variant_reference_at(v, NULL);
}

int npr_variant_target_tone(const npr_variant *v)
{
    return npr_variant_target_tone_at(v, NULL);
}
