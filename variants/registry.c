#include <string.h>

#include "check.h"
#include "variant.h"

#define X(id) extern const npr_variant npr_variant_##id;
#include "variant_list.h"
#undef X

const npr_variant *const npr_variants[] = {
#define X(id) &npr_variant_##id,
#include "variant_list.h"
#undef X
    NULL,
};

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
