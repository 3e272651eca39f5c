/*
 * A scorer for the harness's own tests (tests/test_extension.c): for a
 * cell whose variant asks for the derived item test_centre_distance, the
 * mean of that item over the vertices of the full model, as one row of
 * its own tidy file, test_centre.csv, so that real runs' runs.csv never
 * carries it. It shows that a scorer is one file and one line of
 * harness/scorer_list.h.
 */
#include <stdlib.h>

#include "scorer.h"

static int applies(const npr_cell *c)
{
    if (c->opts.captures <= 0)
        return 0;
    for (int k = 0; k < NPR_CELL_SLOTS; k++)
        if (c->variant[k] &&
            (c->variant[k]->needs & NPR_NEED(test_centre_distance)))
            return 1;
    return 0;
}

static void test_finish(void *state, npr_cell_ctx *x, int captures,
                        npr_cell_result *res)
{
    (void)state, (void)captures;
    const float *d = npr_cell_item(x, NPR_ITEM_test_centre_distance, 0, res);
    if (!d)
        return;
    const npr_mesh *m = npr_cell_mesh(x);
    double sum = 0.0;
    for (uint32_t v = 0; v < m->vertex_count; v++)
        sum += d[v];
    npr_tidy_add(res, &npr_scorer_test_centre, "%u,%.6f", m->vertex_count,
                 m->vertex_count ? sum / m->vertex_count : 0.0);
    npr_cell_item_release(x, NPR_ITEM_test_centre_distance, 0);
}

const npr_scorer npr_scorer_test_centre = {
    .name = "test_centre",
    .tidy_file = "test_centre.csv",
    .tidy_header = "vertices,mean_centre_distance",
    .applies = applies,
    .finish = test_finish,
};
