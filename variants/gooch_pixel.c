/*
 * gooch.pixel: cool-to-warm shading per fragment, from interpolated and
 * renormalised normals (Gooch et al. 1998; algorithms/gooch.h).
 *
 * It is the family's reference, rendered at 4x4 supersampling on the same
 * GL and box-filtered: that evaluates the model at 16 samples a pixel along
 * exactly the path and rasterisation of the cell it is compared with. A
 * double-precision CPU evaluation would differ from any GL image by the
 * rasteriser's coverage rules too, which is not the error being measured.
 */
#include "gooch.h"
#include "gooch_common.h"
#include "surface.h"

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    return npr_gooch_setup(npr_normal_vs, npr_gooch_pixel_fs,
                           scene, state, err, errlen);
}

const npr_variant npr_variant_gooch_pixel = {
    .name = "gooch.pixel",
    .kind = NPR_KIND_SHADE,
    .summary = "cool-to-warm per fragment, renormalised normals",
    .cite = "Gooch et al. 1998, SIGGRAPH",
    .params = npr_gooch_params,
    .needs = NPR_NEED_NORMALS | NPR_NEED_GPU_MESH,
    .setup = setup,
    .draw = npr_gooch_draw,
    .teardown = npr_gooch_teardown,
    .reference = "gooch.pixel",
};
