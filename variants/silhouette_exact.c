/*
 * silhouette.exact: the line family's reference. Every edge is tested by
 * brute force in double precision (npr_sil_exact); borders and creases
 * are found once. The capture pass sets it up beside every line variant
 * (its own reference included) and scores that variant against its edge
 * set (object-space variants) or its line pixels (silhouette.gpu,
 * silhouette.image).
 */
#include "silhouette_common.h"

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    npr_sil_state *s;
    if (npr_sil_setup(scene, 1, &s, err, errlen) != 0)
        return -1;
    s->tested = 1.0; /* brute force: every edge */
    *state = s;
    return 0;
}

static void cpu(void *state, const npr_frame *f)
{
    npr_sil_state *s = state;
    npr_sil_view v;
    npr_sil_view_set(&v, f->eye, f->ortho);
    s->found_count = npr_sil_exact(&s->sm, &v, s->found);
    s->dirty = 1;
}

const npr_variant npr_variant_silhouette_exact = {
    .name = "silhouette.exact",
    NPR_SIL_CPU_VARIANT,
    .summary = "brute force in double precision: the line family's "
               "reference",
    .cite = "Markosian et al. 1997, SIGGRAPH (the silhouette test)",
    .params = npr_sil_params,
    .needs = NPR_SIL_NEEDS | NPR_NEED_CREASES,
    .exact = 1,
    .setup = setup,
    .cpu = cpu,
};
