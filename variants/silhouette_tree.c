/*
 * silhouette.tree: an exact accelerated search (Sander, Gu, Gortler, Hoppe
 * and Snyder 2000, "Silhouette clipping", section 4; algorithms/
 * silhouette_tree.h): a hierarchy of anchored normal cones over the edges
 * skips every group whose faces all face the same way, and each edge it
 * cannot skip is decided by the reference test itself, so its edge set is
 * silhouette.exact's. Borders and creases are found once. With
 * threads=2 the frame's thread and the tree's own search its subtrees.
 */
#include <stdio.h>

#include "silhouette_common.h"
#include "silhouette_tree.h"

/* threads=: the search's threads (algorithms/silhouette_tree.h): the
 * calling one alone, or it and the tree's own. The edge list is the same
 * either way. */
static const npr_param_def tree_params[] = {
    NPR_SIL_COMMON_PARAMS,
    {"threads", NPR_PARAM_INT, "2", 1, 2, NULL,
     "threads of the search: 1, or 2 (the frame's thread and the tree's "
     "own, each taking subtrees); the same edges in the same order"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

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
    npr_sil_tree_set_threads(
        s->algo,
        (int)npr_variant_param(s->variant, scene->params, "threads")->i);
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
    .params = tree_params,
    /* builds before threads= searched on the frame's thread alone */
    .late = "threads=1",
    .needs = NPR_SIL_NEEDS | NPR_NEED_CREASES,
    .exact = 1,
    .setup = setup,
    .cpu = cpu,
};
