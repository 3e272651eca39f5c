#include "family.h"

#include <stddef.h>
#include <stdio.h>
#include <string.h>

const char *const npr_accuracy_names[] = {
#define NPR_ACCURACY_NAME(id, name, axis) name,
    NPR_ACCURACIES(NPR_ACCURACY_NAME)
#undef NPR_ACCURACY_NAME
};

const char *const npr_accuracy_axes[] = {
#define NPR_ACCURACY_AXIS(id, name, axis) axis,
    NPR_ACCURACIES(NPR_ACCURACY_AXIS)
#undef NPR_ACCURACY_AXIS
};

/* Each family's variants, in `nprbench list`'s order. */
static const char *const silhouette_variants[] = {
    "silhouette.perframe", "silhouette.cached", "silhouette.randomized",
    "silhouette.tree",     "silhouette.exact",  "silhouette.gpu",
    "silhouette.image",    NULL};
static const char *const suggestive_variants[] = {
    "suggestive.cpu",   "suggestive.exact",    "suggestive.gpu",
    "suggestive.image", "suggestive.coherent", NULL};
static const char *const ridges_variants[] = {
    "ridges.cached", "ridges.perframe", "ridges.gpu", "ridges.exact", NULL};
static const char *const apparent_variants[] = {
    "apparent.cpu", "apparent.gpu", "apparent.exact", NULL};
static const char *const gooch_variants[] = {"gooch.vertex", "gooch.pixel",
                                             NULL};
static const char *const cel_variants[] = {"cel.texture", "cel.pixel", NULL};
static const char *const pencil_variants[] = {"pencil.bins", "pencil.shader",
                                              "pencil.tam", NULL};
/* variants/glsl.c: the user's own shader files. */
static const char *const glsl_variants[] = {"glsl", NULL};
/* variants/test_variants.c, and test_pencil_2004.c */
static const char *const test_variants[] = {
    "test.screen", "test.surface", "test.random", "test.nan",
    "test.crash",  "test.triangle", "test.busy",  "test.spin",
    "test.pencil_2004", NULL};
static const char *const test_line_variants[] = {"test.segments", NULL};
/* variants/suggestive_truth.c, ridges_truth.c, apparent_truth.c: what
 * ref=analytic scores against. */
static const char *const analytic_variants[] = {
    "suggestive.truth", "ridges.truth", "apparent.truth", NULL};

/* The 2004 table's order; its rows' figures are the write-up's. A family
 * added later goes before the test ones. */
const npr_family npr_families[] = {
    {.name = "silhouette",
     .title = "silhouettes",
     .kind = NPR_FAMILY_LINES,
     .variants = silhouette_variants,
     .base = "silhouette.cached",
     .reference = "silhouette.exact",
     .accuracy = NPR_ACCURACY_LINE_F1,
     .in_2004 = {"silhouettes only (faces=off)", 112, "faces=off", 0, 0}},
    {.name = "gooch",
     .title = "cool-to-warm",
     .kind = NPR_FAMILY_SHADE,
     .variants = gooch_variants,
     .base = "gooch.vertex",
     .reference = "gooch.pixel",
     .accuracy = NPR_ACCURACY_RMSE_REF,
     .in_2004 = {"cool-to-warm (Gooch)", 88, NULL, 1, 2}},
    {.name = "cel",
     .title = "cel",
     .kind = NPR_FAMILY_SHADE,
     .variants = cel_variants,
     .base = "cel.texture",
     .reference = "cel.pixel",
     .accuracy = NPR_ACCURACY_RMSE_REF,
     .in_2004 = {"cartoon, 4 levels", 80, "levels=4", 0, 3}},
    {.name = "pencil",
     .title = "pencil",
     .kind = NPR_FAMILY_SHADE,
     .variants = pencil_variants,
     .base = "pencil.bins",
     .target_tone = 1,
     .accuracy = NPR_ACCURACY_TONE_ERR,
     .in_2004 = {"pencil, 5 textures", 24, "textures=5", 0, 1}},
    {.name = "suggestive",
     .title = "suggestive contours",
     .kind = NPR_FAMILY_LINES,
     .variants = suggestive_variants,
     .base = "suggestive.cpu",
     .reference = "suggestive.exact",
     .accuracy = NPR_ACCURACY_LINE_F1,
     .truth = "suggestive.truth"},
    {.name = "ridges",
     .title = "ridges and valleys",
     .kind = NPR_FAMILY_LINES,
     .variants = ridges_variants,
     .base = "ridges.perframe",
     .reference = "ridges.exact",
     .accuracy = NPR_ACCURACY_LINE_F1,
     .truth = "ridges.truth"},
    {.name = "apparent",
     .title = "apparent ridges",
     .kind = NPR_FAMILY_LINES,
     .variants = apparent_variants,
     .base = "apparent.cpu",
     .reference = "apparent.exact",
     .accuracy = NPR_ACCURACY_LINE_F1,
     .truth = "apparent.truth"},
    {.name = "glsl",
     .title = "the user's own shaders",
     .kind = NPR_FAMILY_SHADE,
     .variants = glsl_variants,
     .family_key = "glsl_family"},
    {.name = "test",
     .title = "the harness's own tests",
     .kind = NPR_FAMILY_SHADE,
     .variants = test_variants,
     .hidden = 1},
    {.name = "test_lines",
     .title = "the harness's own line tests",
     .kind = NPR_FAMILY_LINES,
     .variants = test_line_variants,
     .reference = "test.segments",
     .hidden = 1},
    {.name = "analytic",
     .title = "closed-form truths of line families",
     .kind = NPR_FAMILY_LINES,
     .variants = analytic_variants,
     .reference = "suggestive.truth",
     .hidden = 1},
    {0},
};

const npr_family *npr_family_find(const char *name)
{
    for (const npr_family *f = npr_families; name && f->name; f++)
        if (strcmp(f->name, name) == 0)
            return f;
    return NULL;
}

/* Variants that joined a family at run time (npr_family_join). */
static struct {
    const char *variant;
    const npr_family *family;
} joined[NPR_FAMILY_JOINED_MAX];
static int njoined;

const npr_family *npr_family_of_variant(const char *variant)
{
    for (const npr_family *f = npr_families; variant && f->name; f++)
        for (const char *const *v = f->variants; *v; v++)
            if (strcmp(*v, variant) == 0)
                return f;
    for (int i = 0; variant && i < njoined; i++)
        if (strcmp(joined[i].variant, variant) == 0)
            return joined[i].family;
    return NULL;
}

int npr_family_join(const char *variant, const char *family)
{
    const npr_family *f = npr_family_find(family);
    if (!f || npr_family_of_variant(variant) ||
        njoined == NPR_FAMILY_JOINED_MAX)
        return -1;
    joined[njoined].variant = variant;
    joined[njoined++].family = f;
    return 0;
}

const npr_family *npr_family_named_by_key(const char *value)
{
    const npr_family *f = npr_family_find(value);
    return f && !f->family_key ? f : NULL;
}

const npr_family *npr_family_of_cell(const char *variant, const char *params)
{
    const npr_family *f = npr_family_of_variant(variant);
    if (!f || !f->family_key || !params)
        return f;
    /* KEY=VALUE, or VARIANT.KEY=VALUE in a cell of several line variants
     * (spec.h, npr_cell_params_text) */
    size_t klen = strlen(f->family_key), vlen = strlen(variant);
    for (const char *p = params; *p;) {
        size_t len = strcspn(p, ":");
        const char *k = p;
        if (strncmp(k, variant, vlen) == 0 && k[vlen] == '.')
            k += vlen + 1;
        if (strncmp(k, f->family_key, klen) == 0 && k[klen] == '=') {
            char value[64];
            const char *v = k + klen + 1;
            snprintf(value, sizeof value, "%.*s", (int)(p + len - v), v);
            const npr_family *named = npr_family_named_by_key(value);
            return named ? named : f;
        }
        p += len + (p[len] == ':');
    }
    return f;
}
