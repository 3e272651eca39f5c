/*
 * cel.pixel: cartoon shading with the band chosen per fragment from the
 * interpolated, renormalised normal (Lake et al., NPAR 2000, evaluated per
 * fragment; algorithms/cel.h), the same band rule and palette texture as
 * cel.texture.
 *
 * It is the family's reference at 4x4 supersampling, for the reason
 * gooch.pixel is gooch's: the same GL and rasterisation as the cell it is
 * compared with, so the error measured is the shading's, not coverage.
 */
#include "cel.h"
#include "cel_common.h"
#include "surface.h"

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    return npr_cel_setup(npr_normal_vs, npr_cel_pixel_fs,
                         scene, state, err, errlen);
}

const npr_variant npr_variant_cel_pixel = {
    .name = "cel.pixel",
    .kind = NPR_KIND_SHADE,
    .summary = "cartoon bands chosen per fragment, renormalised normals",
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
