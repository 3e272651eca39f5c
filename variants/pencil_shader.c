/*
 * pencil.shader: the 2004 pencil look with the band chosen per fragment on
 * the GPU: the tone (1+n.l)/2 per vertex, interpolated, quantised into
 * `levels` bands by cel.h's rule, and every band's textures in one texture
 * array, so one draw call replaces pencil.bins' CPU binning and splitting.
 * Both interpolate the tone linearly across a face, so they choose the
 * same band wherever the GPU's float rounding does not decide it
 * (tests/test_pencil.c holds them to 99.5% of the pixels). Textures:
 * algorithms/pencil_tex.h; swap and spaces: pencil_common.h.
 */
#include "pencil_common.h"

static const npr_pencil_impl impl = {NPR_PENCIL_KIND_SHADER};

const npr_variant npr_variant_pencil_shader = {
    NPR_PENCIL_ONE_DRAW_VARIANT,
    .name = "pencil.shader",
    .summary = "pencil strokes, band per fragment from a texture array, "
               "one draw",
    .cite = "the 2004 program's pencil shading, moved to the GPU",
    .impl = &impl,
};
