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
#include <stdio.h>
#include <stdlib.h>

#include "pencil_common.h"

extern const npr_variant npr_variant_pencil_tam;

static const npr_param_def params[] = {
    NPR_PENCIL_PARAMS,
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    npr_pencil *p = malloc(sizeof *p);
    if (!p) {
        snprintf(err, errlen, "pencil.tam: out of memory");
        return -1;
    }
    if (npr_pencil_setup(&npr_variant_pencil_tam, NPR_PENCIL_KIND_TAM,
                         scene, p, err, errlen) != 0) {
        free(p);
        return -1;
    }
    *state = p;
    return 0;
}

static void cpu(void *state, const npr_frame *f)
{
    npr_pencil_frame(state, f);
}

static void draw(void *state, const npr_frame *f)
{
    npr_pencil *p = state;
    npr_pencil_bind(p, f);
    npr_gpu_mesh_draw(p->gpu);
}

static size_t gpu_bytes(const void *state)
{
    return npr_pencil_gpu_bytes(state);
}

static void teardown(void *state)
{
    npr_pencil_teardown(state);
    free(state);
}

const npr_variant npr_variant_pencil_tam = {
    .name = "pencil.tam",
    .kind = NPR_KIND_SHADE,
    .summary = "tonal art map: nested strokes, mip-mapped, the two nearest "
               "tones blended per fragment",
    .cite = "Praun et al. 2001, SIGGRAPH",
    .params = params,
    .needs = NPR_NEED_NORMALS | NPR_NEED_GPU_MESH,
    .setup = setup,
    .cpu = cpu,
    .draw = draw,
    .gpu_bytes = gpu_bytes,
    .teardown = teardown,
};
