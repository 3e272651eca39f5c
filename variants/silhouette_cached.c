/*
 * silhouette.cached: the 2004 program. Borders and creases are found once
 * (the harness's crease set); each frame tests every edge for the
 * silhouette by brute force (Markosian et al. 1997's definition,
 * algorithms/silhouette.h), in single precision.
 *
 * The search itself, one plane evaluation per face and one comparison of
 * two face codes per edge, is algorithms/silhouette_codes.h.
 *
 * precision=double tests every edge with npr_sil_test_d instead, as
 * silhouette.exact does. It cannot reuse the face codes: the double test
 * measures from the edge's own v0, and a plane through the face's first
 * vertex rounds differently where the eye grazes the face, which is the
 * only place the two precisions differ.
 */
#include <stdio.h>

#include "silhouette_codes.h"
#include "silhouette_common.h"

static void codes_free(void *p)
{
    npr_sil_codes_free(p);
}

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    npr_sil_state *s;
    if (npr_sil_setup(scene, 1, &s, err, errlen) != 0)
        return -1;
    s->algo = npr_sil_codes_create(&s->sm);
    s->algo_free = codes_free;
    if (!s->algo) {
        snprintf(err, errlen, "%s: out of memory", s->variant->name);
        npr_sil_teardown(s);
        return -1;
    }
    s->tested = 1.0; /* the loop looks at every edge */
    *state = s;
    return 0;
}

static void cpu(void *state, const npr_frame *f)
{
    npr_sil_state *s = state;
    if (s->precision == NPR_SIL_DOUBLE) {
        npr_sil_view v;
        npr_sil_view_set(&v, f->eye, f->ortho);
        s->found_count = npr_sil_exact(&s->sm, &v, s->found);
        s->dirty = 1;
        return;
    }
    s->found_count =
        npr_sil_codes_find(s->algo, f->eye, f->ortho, s->found);
    s->dirty = 1;
}

const npr_variant npr_variant_silhouette_cached = {
    .name = "silhouette.cached",
    NPR_SIL_CPU_VARIANT,
    .summary = "borders and creases once, silhouettes by brute force over "
               "all edges each frame (2004)",
    .cite = "Markosian et al. 1997, SIGGRAPH (the silhouette test)",
    .params = npr_sil_precision_params,
    .needs = NPR_SIL_NEEDS | NPR_NEED_CREASES,
    .exact = 1,
    .setup = setup,
    .cpu = cpu,
};
