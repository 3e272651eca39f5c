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

static const npr_cel_impl impl = {npr_normal_vs, npr_cel_pixel_fs};

const npr_variant npr_variant_cel_pixel = {
    NPR_CEL_VARIANT,
    .name = "cel.pixel",
    .summary = "cartoon bands chosen per fragment, renormalised normals",
    .impl = &impl,
};
