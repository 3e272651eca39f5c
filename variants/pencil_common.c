#include "pencil_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lit_glsl.h"
#include "pencil_anchor.h"
#include "rng.h"

const npr_param_def npr_pencil_params[] = {
    {"levels", NPR_PARAM_INT, "4", 1, NPR_PENCIL_MAX_LEVELS, NULL,
     "tone bands; band k of L holds t = (1+n.l)/2 in [k/L, (k+1)/L), band "
     "0 the darkest"},
    {"textures", NPR_PARAM_INT, "5", 1, 16, NULL,
     "stroke textures per band, each from its own seed (2004: 5)"},
    {"swap", NPR_PARAM_ENUM, "random", 0, 0, "none|random",
     "random: each frame each band takes a texture it did not use the "
     "frame before (2004); none: texture 0 always"},
    {"space", NPR_PARAM_ENUM, "screen", 0, 0, "screen|object|anchored",
     "texture coordinates: screen position (2004), tri-planar object "
     "position, or screen patterns moved with the model (Breslav 2007)"},
    {"texsize", NPR_PARAM_INT, "256", NPR_PENCIL_MIN_SIZE,
     NPR_PENCIL_MAX_SIZE, NULL, "texels a side of each stroke texture"},
    {"strokes", NPR_PARAM_INT, "96", 1, 4096, NULL,
     "strokes in the darkest band's texture (at least levels)"},
    {"jitter", NPR_PARAM_FLOAT, "0.3", 0, 1, NULL,
     "up-and-down wander of a stroke, fraction of its section's height"},
    {"width", NPR_PARAM_FLOAT, "2", 0.25, 16, NULL,
     "stroke width in texels"},
    {"tile", NPR_PARAM_FLOAT, "0", 0, 1000, NULL,
     "space=object: object-space units per texture tile (0: texels the "
     "size of pixels at the orbit's distance)"},
    {"show", NPR_PARAM_ENUM, "strokes", 0, 0, "strokes|level",
     "level: each band in a flat grey (k+0.5)/L instead of its strokes, to "
     "see the bands"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

/* The vertex stage of every kind: the tone (1+n.l)/2 per vertex, and the
 * object-space position and normal where the space needs them. */
static const char vs_body[] =
    NPR_LIT_VS_INPUTS
    "out float v_tone;\n"
    "#if SPACE == 1\n"
    "out vec3 v_pos;\n"
    "out vec3 v_nrm;\n"
    "#endif\n"
    "void main() {\n"
    "    v_tone = 0.5 * (1.0 + dot(a_normal, u_light));\n"
    "#if SPACE == 1\n"
    "    v_pos = a_position;\n"
    "    v_nrm = a_normal;\n"
    "#endif\n"
    "    gl_Position = u_mvp * vec4(a_position, 1.0);\n"
    "}\n";

/* paper(layer): the stroke texture's luminance here. Screen space reads
 * texels one to a pixel (texelFetch, no filtering: it is the 2004 look
 * and the cheapest read); the other spaces filter through the mip chain.
 * The band rule is cel.h's, in float as cel.pixel has it. */
static const char fs_body[] =
    "uniform sampler2DArray u_tex;\n"
    "uniform int u_levels;\n"
    "uniform int u_layer[MAX_LEVELS];\n"
    "uniform int u_bin_level;\n"
    "uniform vec4 u_anchor;\n"
    "uniform float u_inv_tile;\n"
    "in float v_tone;\n"
    "#if SPACE == 1\n"
    "in vec3 v_pos;\n"
    "in vec3 v_nrm;\n"
    "#endif\n"
    "out vec4 frag_color;\n"
    "float paper(int layer) {\n"
    "#if SPACE == 0\n"
    "    ivec2 p = ivec2(gl_FragCoord.xy) % TEXSIZE;\n"
    "    return texelFetch(u_tex, ivec3(p, layer), 0).r;\n"
    "#elif SPACE == 1\n"
    "    vec3 w = abs(v_nrm) + vec3(1e-6);\n"
    "    w = w * w;\n"
    "    w = w * w;\n"
    "    w /= w.x + w.y + w.z;\n"
    "    vec3 q = v_pos * u_inv_tile;\n"
    "    return w.x * texture(u_tex, vec3(q.yz, float(layer))).r\n"
    "         + w.y * texture(u_tex, vec3(q.zx, float(layer))).r\n"
    "         + w.z * texture(u_tex, vec3(q.xy, float(layer))).r;\n"
    "#else\n"
    "    vec2 d = gl_FragCoord.xy - u_anchor.zw;\n"
    "    vec2 u = vec2(u_anchor.x * d.x - u_anchor.y * d.y,\n"
    "                  u_anchor.x * d.y + u_anchor.y * d.x);\n"
    "    return texture(u_tex, vec3(u / float(TEXSIZE), float(layer))).r;\n"
    "#endif\n"
    "}\n"
    "void main() {\n"
    "#if KIND == 0\n"
    "    int k = u_bin_level;\n"
    "    float lum = paper(u_layer[k]);\n"
    "#else\n"
    "    float t = v_tone > 0.0 ? min(v_tone, 1.0) : 0.0;\n"
    "#if KIND == 1\n"
    "    int k = min(int(t * float(u_levels)), u_levels - 1);\n"
    "    float lum = paper(u_layer[k]);\n"
    "#else\n"
    "    float x = clamp(t * float(u_levels) - 0.5, 0.0,\n"
    "                    float(u_levels - 1));\n"
    "    int k = int(x);\n"
    "    int k1 = min(k + 1, u_levels - 1);\n"
    "    float lum = mix(paper(u_layer[k]), paper(u_layer[k1]),\n"
    "                    x - float(k));\n"
    "#endif\n"
    "#endif\n"
    "#if SHOW_LEVEL\n"
    "    lum = (float(k) + 0.5) / float(u_levels);\n"
    "#endif\n"
    "    frag_color = vec4(vec3(lum), 1.0);\n"
    "}\n";

static int param_i(const npr_pencil *p, const npr_scene *s, const char *n)
{
    return (int)npr_variant_param(p->variant, s->params, n)->i;
}

static double param_f(const npr_pencil *p, const npr_scene *s, const char *n)
{
    return npr_variant_param(p->variant, s->params, n)->f;
}

/* Uploads the 2004 textures (or the TAM) into one array, layer k * K + j
 * for band k's texture j. */
static int make_textures(npr_pencil *p, const npr_pencil_tex_params *tp,
                         char *err, size_t errlen)
{
    int K = p->textures, L = p->levels, size = tp->size;
    int mips = p->kind == NPR_PENCIL_KIND_TAM ? npr_tam_mip_count(size) : 1;
    size_t per_layer = 0;
    for (int m = 0; m < mips; m++)
        per_layer += (size_t)(size >> m) * (size_t)(size >> m);
    unsigned char *buf = malloc(per_layer * (size_t)L);
    unsigned char **out = malloc((size_t)L * (size_t)mips * sizeof *out);
    if (!buf || !out) {
        free(buf);
        free(out);
        snprintf(err, errlen, "%s: out of memory for %d textures of %d "
                 "texels a side", p->variant->name, K * L, size);
        return -1;
    }
    gl.GenTextures(1, &p->texture);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D_ARRAY, p->texture);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    /* Filtered spaces get a full mip chain: generated for the 2004
     * textures (they have no notion of one), the TAM's own otherwise. */
    int filtered = p->space != NPR_PENCIL_SCREEN;
    int chain = filtered && mips == 1 ? (int)floor(log2(size)) + 1 : mips;
    for (int m = 0; m < chain; m++) {
        int s = size >> m > 0 ? size >> m : 1;
        gl.TexImage3D(GL_TEXTURE_2D_ARRAY, m, GL_R8, s, s, K * L, 0, GL_RED,
                      GL_UNSIGNED_BYTE, NULL);
        p->texture_bytes += (size_t)s * (size_t)s * (size_t)(K * L);
    }
    int rc = 0;
    for (int j = 0; j < K && rc == 0; j++) {
        size_t off = 0;
        for (int k = 0; k < L; k++)
            for (int m = 0; m < mips; m++) {
                out[k * mips + m] = buf + off;
                off += (size_t)(size >> m) * (size_t)(size >> m);
            }
        if (p->kind == NPR_PENCIL_KIND_TAM) {
            rc = npr_tam_build(tp, j, out);
        } else {
            for (int k = 0; k < L; k++)
                npr_pencil_texture(tp, k, j, out[k]);
        }
        for (int k = 0; k < L && rc == 0; k++)
            for (int m = 0; m < mips; m++)
                gl.TexSubImage3D(GL_TEXTURE_2D_ARRAY, m, 0, 0, k * K + j,
                                 size >> m, size >> m, 1, GL_RED,
                                 GL_UNSIGNED_BYTE, out[k * mips + m]);
    }
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
    free(buf);
    free(out);
    if (rc != 0) {
        snprintf(err, errlen, "%s: out of memory building the tonal art "
                 "map", p->variant->name);
        return -1;
    }
    if (filtered && mips == 1)
        gl.GenerateMipmap(GL_TEXTURE_2D_ARRAY);
    gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, chain - 1);
    gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER,
                     filtered ? GL_LINEAR_MIPMAP_LINEAR : GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER,
                     filtered ? GL_LINEAR : GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
    gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
    return 0;
}

int npr_pencil_setup(npr_pencil_kind kind, const npr_scene *scene,
                     npr_pencil *p, char *err, size_t errlen)
{
    const npr_variant *v = scene->variant;
    memset(p, 0, sizeof *p);
    p->variant = v;
    p->kind = kind;
    p->levels = param_i(p, scene, "levels");
    p->textures = param_i(p, scene, "textures");
    p->swap = param_i(p, scene, "swap");
    p->space = param_i(p, scene, "space");
    p->show = param_i(p, scene, "show");
    p->texsize = param_i(p, scene, "texsize");
    p->seed = scene->seed;
    p->last_frame = -1;
    p->anchor_frame = -1;
    p->mesh = scene->mesh;
    p->gpu = scene->gpu;
    npr_pencil_tex_params tp = {
        .size = p->texsize,
        .levels = p->levels,
        .strokes = param_i(p, scene, "strokes"),
        .jitter = (float)param_f(p, scene, "jitter"),
        .width = (float)param_f(p, scene, "width"),
        .seed = scene->seed,
    };
    if (tp.strokes < p->levels) {
        snprintf(err, errlen, "%s: strokes=%d is fewer than levels=%d; "
                 "every band needs more strokes than the next lighter one",
                 v->name, tp.strokes, p->levels);
        return -1;
    }
    if (kind == NPR_PENCIL_KIND_TAM && (p->texsize & (p->texsize - 1))) {
        snprintf(err, errlen, "%s: texsize=%d is not a power of two, which "
                 "a tonal art map's mip chain needs", v->name, p->texsize);
        return -1;
    }
    /* A cap well under what llvmpipe or a GPU would take before failing
     * the allocation mid-setup: a whole mip chain of every layer. */
    double bytes = (double)p->texsize * p->texsize * 4.0 / 3.0 *
                   p->levels * p->textures;
    if (bytes > NPR_PENCIL_MAX_TEXTURE_BYTES) {
        snprintf(err, errlen, "%s: levels=%d x textures=%d textures of "
                 "texsize=%d would take %.1f GiB with mip levels, over the "
                 "%.0f GiB this harness allows; lower one of them",
                 v->name, p->levels, p->textures, p->texsize,
                 bytes / (1u << 30),
                 NPR_PENCIL_MAX_TEXTURE_BYTES / (1u << 30));
        return -1;
    }
    /* tile=0: a tile spans as many units as texsize pixels do at the
     * orbit's distance 3 (45 degree field of view). */
    double tile = param_f(p, scene, "tile");
    if (tile <= 0.0)
        tile = p->texsize * 2.0 * 3.0 * tan(22.5 * 3.14159265358979323846 / 180.0) /
               (scene->height > 0 ? scene->height : 1);
    p->tile = (float)tile;

    if (p->space == NPR_PENCIL_ANCHORED) {
        if (!p->mesh || !p->mesh->normals) {
            snprintf(err, errlen, "%s: space=anchored needs the mesh and "
                     "its normals", v->name);
            return -1;
        }
        uint32_t n = npr_anchor_sample_count(p->mesh->vertex_count);
        p->samples = malloc(((size_t)n + 1) * sizeof *p->samples);
        if (!p->samples) {
            snprintf(err, errlen, "%s: out of memory", v->name);
            return -1;
        }
        npr_anchor_samples(p->mesh->vertex_count, n, p->samples);
        p->sample_count = n;
    }

    char head[256];
    snprintf(head, sizeof head,
             "#define SPACE %d\n#define KIND %d\n#define SHOW_LEVEL %d\n"
             "#define TEXSIZE %d\n#define MAX_LEVELS %d\n",
             p->space, (int)kind, p->show, p->texsize, NPR_PENCIL_MAX_LEVELS);
    size_t vl = strlen(head) + sizeof vs_body, fl = strlen(head) + sizeof fs_body;
    char *vs = malloc(vl), *fs = malloc(fl);
    if (!vs || !fs) {
        free(vs);
        free(fs);
        snprintf(err, errlen, "%s: out of memory", v->name);
        npr_pencil_teardown(p);
        return -1;
    }
    snprintf(vs, vl, "%s%s", head, vs_body);
    snprintf(fs, fl, "%s%s", head, fs_body);
    int rc = npr_lit_program_create(&p->lit, v->name, vs, fs, err, errlen);
    free(vs);
    free(fs);
    if (rc != 0) {
        npr_pencil_teardown(p);
        return -1;
    }
    GLuint prog = p->lit.program;
    p->u_layer = gl.GetUniformLocation(prog, "u_layer");
    p->u_anchor = gl.GetUniformLocation(prog, "u_anchor");
    p->u_inv_tile = gl.GetUniformLocation(prog, "u_inv_tile");
    p->u_bin_level = gl.GetUniformLocation(prog, "u_bin_level");
    gl.Uniform1i(gl.GetUniformLocation(prog, "u_tex"), 0);
    gl.Uniform1i(gl.GetUniformLocation(prog, "u_levels"), p->levels);
    gl.Uniform1f(p->u_inv_tile, 1.0f / p->tile);
    if (make_textures(p, &tp, err, errlen) != 0) {
        npr_pencil_teardown(p);
        return -1;
    }
    return 0;
}

static uint64_t draw_of(unsigned seed, int band, int frame)
{
    return npr_hash64(npr_hash64(npr_hash64(seed) ^ (uint64_t)band) ^
                      (uint64_t)frame);
}

/* One step of band k's chain to frame f: one of the other textures. */
static int next_choice(const npr_pencil *p, int k, int f, int prev)
{
    int K = p->textures;
    if (K == 1 || p->swap == 0)
        return 0;
    if (f == 0)
        return (int)(draw_of(p->seed, k, 0) % (uint64_t)K);
    return (prev + 1 + (int)(draw_of(p->seed, k, f) % (uint64_t)(K - 1))) % K;
}

static void choose(npr_pencil *p, int frame)
{
    if (frame == p->last_frame)
        return;
    int from = frame == p->last_frame + 1 && p->last_frame >= 0 ? frame : 0;
    for (int f = from; f <= frame; f++)
        for (int k = 0; k < p->levels; k++)
            p->choice[k] = next_choice(p, k, f, p->choice[k]);
    p->last_frame = frame;
}

static void anchor(npr_pencil *p, const npr_frame *f)
{
    if (f->index == p->anchor_frame)
        return;
    if (p->anchor_frame < 0 || f->index < p->anchor_frame) {
        p->anchor_a[0] = 1.0, p->anchor_a[1] = 0.0;
        p->anchor_b[0] = 0.0, p->anchor_b[1] = 0.0;
    } else {
        const npr_anchor_view prev = {p->prev_mvp, p->prev_eye,
                                      p->prev_ortho, p->prev_width,
                                      p->prev_height};
        const npr_anchor_view cur = {(const float *)f->mvp, f->eye, f->ortho,
                                     f->width, f->height};
        double a[2], b[2];
        if (npr_anchor_fit(p->mesh, p->samples, p->sample_count, &prev,
                           &cur, a, b))
            npr_anchor_compose(p->anchor_a, p->anchor_b, a, b);
    }
    memcpy(p->prev_mvp, f->mvp, sizeof p->prev_mvp);
    memcpy(p->prev_eye, f->eye, sizeof p->prev_eye);
    p->prev_ortho = f->ortho;
    p->prev_width = f->width;
    p->prev_height = f->height;
    p->anchor_frame = f->index;
}

void npr_pencil_frame(npr_pencil *p, const npr_frame *f)
{
    choose(p, f->index);
    if (p->space == NPR_PENCIL_ANCHORED)
        anchor(p, f);
}

void npr_pencil_bind(const npr_pencil *p, const npr_frame *f)
{
    npr_lit_program_use(&p->lit, f);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D_ARRAY, p->texture);
    GLint layer[NPR_PENCIL_MAX_LEVELS];
    for (int k = 0; k < p->levels; k++)
        layer[k] = k * p->textures + p->choice[k];
    gl.Uniform1iv(p->u_layer, p->levels, layer);
    if (p->space == NPR_PENCIL_ANCHORED) {
        /* The shader maps the window position s to the pattern's
         * u = (s - b) / a. */
        double a2 = p->anchor_a[0] * p->anchor_a[0] +
                    p->anchor_a[1] * p->anchor_a[1];
        gl.Uniform4f(p->u_anchor, (float)(p->anchor_a[0] / a2),
                     (float)(-p->anchor_a[1] / a2), (float)p->anchor_b[0],
                     (float)p->anchor_b[1]);
    }
}

size_t npr_pencil_gpu_bytes(const void *p)
{
    return ((const npr_pencil *)p)->texture_bytes;
}

void npr_pencil_teardown(npr_pencil *p)
{
    if (p->texture && gl.DeleteTextures)
        gl.DeleteTextures(1, &p->texture);
    npr_lit_program_destroy(&p->lit);
    free(p->samples);
    p->samples = NULL;
    p->texture = 0;
}

int npr_pencil_create(const npr_scene *scene, void **state, char *err,
                      size_t errlen)
{
    const npr_variant *v = scene->variant;
    const npr_pencil_impl *impl = v->impl;
    npr_pencil *p = malloc(sizeof *p);
    if (!p) {
        snprintf(err, errlen, "%s: out of memory", v->name);
        return -1;
    }
    if (npr_pencil_setup(impl->kind, scene, p, err, errlen) != 0) {
        free(p);
        return -1;
    }
    *state = p;
    return 0;
}

void npr_pencil_cpu(void *state, const npr_frame *f)
{
    npr_pencil_frame(state, f);
}

void npr_pencil_draw(void *state, const npr_frame *f)
{
    npr_pencil *p = state;
    npr_pencil_bind(p, f);
    npr_gpu_mesh_draw(p->gpu);
}

void npr_pencil_destroy(void *state)
{
    npr_pencil_teardown(state);
    free(state);
}
