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

static const npr_gooch_impl impl = {npr_normal_vs, npr_gooch_pixel_fs};

const npr_variant npr_variant_gooch_pixel = {
    NPR_GOOCH_VARIANT,
    .name = "gooch.pixel",
    .summary = "cool-to-warm per fragment, renormalised normals",
    .impl = &impl,
};
