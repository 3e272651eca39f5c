/*
 * silhouette.tree: an exact accelerated search (Sander, Gu, Gortler, Hoppe
 * and Snyder 2000, "Silhouette clipping", section 4; algorithms/
 * silhouette_tree.h): a hierarchy of anchored normal cones over the edges
 * skips every group whose faces all face the same way, and each edge it
 * cannot skip is decided by the reference test itself, so its edge set is
 * silhouette.exact's. Borders and creases are found once.
 */
#include <stdio.h>

#include "silhouette_common.h"
#include "silhouette_tree.h"

static void tree_free(void *p) { npr_sil_tree_destroy(p); }

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    npr_sil_state *s;
    if (npr_sil_setup(scene, 1, &s, err, errlen) != 0)
        return -1;
    s->algo = npr_sil_tree_create(&s->sm);
    s->algo_free = tree_free;
    if (!s->algo) {
        snprintf(err, errlen, "%s: out of memory for the tree",
                 s->variant->name);
        npr_sil_teardown(s);
        return -1;
    }
    *state = s;
    return 0;
}

static void cpu(void *state, const npr_frame *f)
{
    npr_sil_state *s = state;
    npr_sil_view v;
    npr_sil_view_set(&v, f->eye, f->ortho);
    uint32_t tested = 0, ne = s->adj->edge_count;
    s->found_count = npr_sil_tree_find(s->algo, &v, s->found, &tested);
    s->tested = ne ? (double)tested / ne : 0.0;
    s->dirty = 1;
}

const npr_variant npr_variant_silhouette_tree = {
    .name = "silhouette.tree",
    NPR_SIL_CPU_VARIANT,
    .summary = "exact silhouettes through a hierarchy of anchored normal "
               "cones that skips groups of edges",
    .cite = "Sander et al. 2000, SIGGRAPH (silhouette clipping, sec. 4)",
    .params = npr_sil_params,
    .needs = NPR_SIL_NEEDS | NPR_NEED_CREASES,
    .exact = 1,
    .setup = setup,
    .cpu = cpu,
};
