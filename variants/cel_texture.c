/*
 * cel.texture: the 2004 program's cartoon shading, after Lake et al.,
 * "Stylized Rendering Techniques for Scalable Real-Time 3D Animation",
 * NPAR 2000 (algorithms/cel.h): the tone t = (1+n.l)/2 per vertex,
 * Gouraud-interpolated, indexes a 1-D texture of `levels` texels with
 * nearest filtering. Band edges stay hard, but they follow the
 * interpolated tone, so on a coarse mesh they wander from the true
 * iso-lines of n.l; its reference, cel.pixel at 4x4 supersampling, shows by
 * how much.
 */
#include "cel.h"
#include "cel_common.h"

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    return npr_cel_setup(npr_cel_texture_vs, npr_cel_texture_fs,
                         scene, state, err, errlen);
}

const npr_variant npr_variant_cel_texture = {
    .name = "cel.texture",
    .kind = NPR_KIND_SHADE,
    .summary = "cartoon bands: per-vertex tone into a 1-D texture, nearest "
               "(2004)",
    .cite = "Lake et al. 2000, NPAR",
    .params = npr_cel_params,
    .needs = NPR_NEED_NORMALS | NPR_NEED_GPU_MESH,
    .setup = setup,
    .draw = npr_cel_draw,
    .gpu_bytes = npr_cel_gpu_bytes,
    .texture_bytes = npr_cel_gpu_bytes, /* all of it is the tone ramp */
    .teardown = npr_cel_teardown,
    .reference = "cel.pixel",
};
