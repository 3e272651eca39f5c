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
#include <stdio.h>
#include <stdlib.h>

#include "pencil_common.h"

extern const npr_variant npr_variant_pencil_shader;

static const npr_param_def params[] = {
    NPR_PENCIL_PARAMS,
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    npr_pencil *p = malloc(sizeof *p);
    if (!p) {
        snprintf(err, errlen, "pencil.shader: out of memory");
        return -1;
    }
    if (npr_pencil_setup(&npr_variant_pencil_shader, NPR_PENCIL_KIND_SHADER,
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

const npr_variant npr_variant_pencil_shader = {
    .name = "pencil.shader",
    .kind = NPR_KIND_SHADE,
    .summary = "pencil strokes, band per fragment from a texture array, "
               "one draw",
    .cite = "the 2004 program's pencil shading, moved to the GPU",
    .params = params,
    .needs = NPR_NEED_NORMALS | NPR_NEED_GPU_MESH,
    .setup = setup,
    .cpu = cpu,
    .draw = draw,
    .gpu_bytes = gpu_bytes,
    .teardown = teardown,
};
