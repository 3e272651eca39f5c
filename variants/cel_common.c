#include "cel_common.h"

#include <stdio.h>
#include <stdlib.h>

#include "cel.h"
#include "gl.h"
#include "lit_program.h"

const npr_param_def npr_cel_params[] = {
    {"levels", NPR_PARAM_INT, "4", 1, NPR_CEL_MAX_LEVELS, NULL,
     "bands of tone; band k of L holds t = (1+n.l)/2 in [k/L, (k+1)/L)"},
    {"colors", NPR_PARAM_COLOR_LIST, "none", 0, 0, NULL,
     "one colour per band, band 0 (facing away from the light) first, "
     "joined by + "
     "(colors=#402010+#c08040); none: the ramp from shadow to base"},
    {"base", NPR_PARAM_COLOR, "#e07a30", 0, 0, NULL,
     "colors=none: the lit end of the ramp; band k of L is "
     "mix(shadow, base, (k+0.5)/L)"},
    {"shadow", NPR_PARAM_COLOR, "#4e2b11", 0, 0, NULL,
     "colors=none: the unlit end of the ramp (default: base at 35%)"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

typedef struct state {
    const npr_gpu_mesh *gpu;
    npr_lit_program lit;
    GLuint texture;
    int levels;
} state;

int npr_cel_params_palette(const npr_variant *v, const npr_value *params,
                           float out[][3], char *err, size_t errlen)
{
    int levels = (int)npr_variant_param(v, params, "levels")->i;
    const npr_value *colors = npr_variant_param(v, params, "colors");
    if (colors->i == 0) {
        npr_cel_palette(npr_variant_param(v, params, "shadow")->rgb,
                        npr_variant_param(v, params, "base")->rgb, levels,
                        out);
        return levels;
    }
    if (colors->i != levels) {
        snprintf(err, errlen, "%s: colors= lists %ld colours but levels=%d; "
                 "give one colour per level, or colors=none for the ramp "
                 "from shadow to base", v->name, colors->i, levels);
        return -1;
    }
    return npr_param_color_list(colors, out, NPR_CEL_MAX_LEVELS);
}

static unsigned char to_byte(float c)
{
    c = c < 0.0f ? 0.0f : c > 1.0f ? 1.0f : c;
    return (unsigned char)(c * 255.0f + 0.5f);
}

int npr_cel_setup(const npr_scene *scene, void **out, char *err,
                  size_t errlen)
{
    const npr_variant *v = scene->variant;
    const npr_cel_impl *impl = v->impl;
    float palette[NPR_CEL_MAX_LEVELS][3];
    unsigned char texels[NPR_CEL_MAX_LEVELS * 4];
    int levels = npr_cel_params_palette(v, scene->params, palette, err,
                                        errlen);
    if (levels < 0)
        return -1;
    for (int k = 0; k < levels; k++) {
        for (int c = 0; c < 3; c++)
            texels[4 * k + c] = to_byte(palette[k][c]);
        texels[4 * k + 3] = 255;
    }

    state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    s->gpu = scene->gpu;
    s->levels = levels;
    if (npr_lit_program_create(&s->lit, v->name, impl->vs, impl->fs, err,
                               errlen) != 0) {
        free(s);
        return -1;
    }
    GLuint prog = s->lit.program;
    gl.Uniform1i(gl.GetUniformLocation(prog, "u_ramp"), 0);
    gl.Uniform1i(gl.GetUniformLocation(prog, "u_levels"), levels);

    gl.GenTextures(1, &s->texture);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_1D, s->texture);
    gl.TexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAX_LEVEL, 0);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage1D(GL_TEXTURE_1D, 0, GL_RGBA8, levels, 0, GL_RGBA,
                  GL_UNSIGNED_BYTE, texels);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
    *out = s;
    return 0;
}

void npr_cel_draw(void *p, const npr_frame *f)
{
    state *s = p;
    npr_lit_program_use(&s->lit, f);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_1D, s->texture);
    npr_gpu_mesh_draw(s->gpu);
}

size_t npr_cel_gpu_bytes(const void *p)
{
    const state *s = p;
    return (size_t)s->levels * 4;
}

void npr_cel_teardown(void *p)
{
    state *s = p;
    if (gl.DeleteTextures)
        gl.DeleteTextures(1, &s->texture);
    npr_lit_program_destroy(&s->lit);
    free(s);
}
