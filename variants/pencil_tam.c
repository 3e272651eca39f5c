/*
 * pencil.tam: Praun, Hoppe, Webb and Finkelstein, "Real-Time Hatching",
 * SIGGRAPH 2001: a tonal art map, whose bands' stroke sets are nested
 * (each darker tone holds every stroke of the lighter ones) and whose mip
 * levels are nested too with strokes of constant width in texels
 * (algorithms/pencil_tex.h), sampled per fragment and blended between the
 * two tones nearest the interpolated tone, so tone changes fade strokes in
 * and out instead of switching textures at band edges. Band k's texture
 * stands for the tone (k+0.5)/L. The paper packs 6 tones into two RGBA
 * textures and blends with weights per vertex; here the tones are layers
 * of one texture array and the blend is per fragment. Swap and spaces:
 * pencil_common.h.
 */
#include "pencil_common.h"

static const npr_pencil_impl impl = {NPR_PENCIL_KIND_TAM};

const npr_variant npr_variant_pencil_tam = {
    NPR_PENCIL_ONE_DRAW_VARIANT,
    .name = "pencil.tam",
    .summary = "tonal art map: nested strokes, mip-mapped, the two nearest "
               "tones blended per fragment",
    .cite = "Praun et al. 2001, SIGGRAPH",
    .impl = &impl,
};
