#include <string.h>

#include "check.h"
#include "variant.h"

extern const npr_variant npr_variant_gooch_vertex;
extern const npr_variant npr_variant_gooch_pixel;
extern const npr_variant npr_variant_cel_texture;
extern const npr_variant npr_variant_cel_pixel;
extern const npr_variant npr_variant_pencil_bins;
extern const npr_variant npr_variant_pencil_shader;
extern const npr_variant npr_variant_pencil_tam;
extern const npr_variant npr_variant_silhouette_perframe;
extern const npr_variant npr_variant_silhouette_cached;
extern const npr_variant npr_variant_silhouette_exact;
extern const npr_variant npr_variant_silhouette_randomized;
extern const npr_variant npr_variant_silhouette_tree;
extern const npr_variant npr_variant_silhouette_gpu;
extern const npr_variant npr_variant_silhouette_image;
extern const npr_variant npr_variant_test_screen;
extern const npr_variant npr_variant_test_surface;
extern const npr_variant npr_variant_test_random;
extern const npr_variant npr_variant_test_nan;
extern const npr_variant npr_variant_test_crash;
extern const npr_variant npr_variant_test_triangle;
extern const npr_variant npr_variant_test_busy;
extern const npr_variant npr_variant_test_spin;

const npr_variant *const npr_variants[] = {
    &npr_variant_gooch_vertex,
    &npr_variant_gooch_pixel,
    &npr_variant_cel_texture,
    &npr_variant_cel_pixel,
    &npr_variant_pencil_bins,
    &npr_variant_pencil_shader,
    &npr_variant_pencil_tam,
    &npr_variant_silhouette_perframe,
    &npr_variant_silhouette_cached,
    &npr_variant_silhouette_randomized,
    &npr_variant_silhouette_tree,
    &npr_variant_silhouette_exact,
    &npr_variant_silhouette_gpu,
    &npr_variant_silhouette_image,
    /* For the harness's own tests (variants/test_variants.c). */
    &npr_variant_test_screen,
    &npr_variant_test_surface,
    &npr_variant_test_random,
    &npr_variant_test_nan,
    &npr_variant_test_crash,
    &npr_variant_test_triangle,
    &npr_variant_test_busy,
    &npr_variant_test_spin,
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
