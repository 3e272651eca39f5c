/*
 * gooch.vertex: the 2004 program's cool-to-warm shading, per vertex and
 * Gouraud-interpolated (Gooch et al. 1998; algorithms/gooch.h).
 */
#include "gooch.h"
#include "gooch_common.h"

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    return npr_gooch_setup(npr_gooch_vertex_vs, npr_gooch_vertex_fs,
                           scene, state, err, errlen);
}

const npr_variant npr_variant_gooch_vertex = {
    .name = "gooch.vertex",
    .kind = NPR_KIND_SHADE,
    .summary = "cool-to-warm per vertex, Gouraud-interpolated (2004)",
    .cite = "Gooch et al. 1998, SIGGRAPH",
    .params = npr_gooch_params,
    .needs = NPR_NEED_NORMALS | NPR_NEED_GPU_MESH,
    .setup = setup,
    .draw = npr_gooch_draw,
    .teardown = npr_gooch_teardown,
    .reference = "gooch.pixel",
};
