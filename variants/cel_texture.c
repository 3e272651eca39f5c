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

static const npr_cel_impl impl = {npr_cel_texture_vs, npr_cel_texture_fs};

const npr_variant npr_variant_cel_texture = {
    NPR_CEL_VARIANT,
    .name = "cel.texture",
    .summary = "cartoon bands: per-vertex tone into a 1-D texture, nearest "
               "(2004)",
    .impl = &impl,
};
