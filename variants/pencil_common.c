#include "pencil_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
    "in vec3 a_position;\n"
    "in vec3 a_normal;\n"
    "uniform mat4 u_mvp;\n"
    "uniform vec3 u_light;\n"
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

/* Sample points of the anchored fit: up to 1024 vertices, evenly spread
 * through the vertex order (which meshoptimizer keeps spatially coherent,
 * so they spread over the surface too). */
enum { ANCHOR_SAMPLES = 1024, ANCHOR_MIN_SAMPLES = 8 };

int npr_pencil_setup(const npr_variant *v, npr_pencil_kind kind,
                     const npr_scene *scene, npr_pencil *p, char *err,
                     size_t errlen)
{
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
        uint32_t n = p->mesh->vertex_count < ANCHOR_SAMPLES
                         ? p->mesh->vertex_count
                         : ANCHOR_SAMPLES;
        p->samples = malloc(((size_t)n + 1) * sizeof *p->samples);
        if (!p->samples) {
            snprintf(err, errlen, "%s: out of memory", v->name);
            return -1;
        }
        for (uint32_t i = 0; i < n; i++)
            p->samples[i] = (uint32_t)((uint64_t)i *
                                       p->mesh->vertex_count / n);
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
    static const char *const attribs[] = {"a_position", "a_normal", NULL};
    p->program = npr_gl_program(v->name, vs, fs, attribs, err, errlen);
    free(vs);
    free(fs);
    if (!p->program) {
        npr_pencil_teardown(p);
        return -1;
    }
    gl.UseProgram(p->program);
    p->u_mvp = gl.GetUniformLocation(p->program, "u_mvp");
    p->u_light = gl.GetUniformLocation(p->program, "u_light");
    p->u_layer = gl.GetUniformLocation(p->program, "u_layer");
    p->u_anchor = gl.GetUniformLocation(p->program, "u_anchor");
    p->u_inv_tile = gl.GetUniformLocation(p->program, "u_inv_tile");
    p->u_bin_level = gl.GetUniformLocation(p->program, "u_bin_level");
    gl.Uniform1i(gl.GetUniformLocation(p->program, "u_tex"), 0);
    gl.Uniform1i(gl.GetUniformLocation(p->program, "u_levels"), p->levels);
    gl.Uniform1f(p->u_inv_tile, 1.0f / p->tile);
    if (make_textures(p, &tp, err, errlen) != 0) {
        npr_pencil_teardown(p);
        return -1;
    }
    return 0;
}

static uint64_t mix64(uint64_t x)
{
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

static uint64_t draw_of(unsigned seed, int band, int frame)
{
    return mix64(mix64(mix64(seed) ^ (uint64_t)band) ^ (uint64_t)frame);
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

/* Window position of object point x under mvp, or 0 when it is behind
 * the eye or off the image. */
static int project(const float m[16], const float *x, int w, int h,
                   double out[2])
{
    double c[4];
    for (int r = 0; r < 4; r++)
        c[r] = (double)m[r] * x[0] + (double)m[4 + r] * x[1] +
               (double)m[8 + r] * x[2] + m[12 + r];
    if (!(c[3] > 0.0))
        return 0;
    double nx = c[0] / c[3], ny = c[1] / c[3];
    if (fabs(nx) > 1.0 || fabs(ny) > 1.0)
        return 0;
    out[0] = (0.5 * nx + 0.5) * w;
    out[1] = (0.5 * ny + 0.5) * h;
    return 1;
}

/* How squarely the surface at x faces the eye: the cosine of the angle
 * between its normal and the direction to the eye (> 0: front facing). */
static double facing(const float *x, const float *n, const float eye[3],
                     int ortho)
{
    double d = 0.0, len = 0.0;
    for (int a = 0; a < 3; a++) {
        double v = ortho ? eye[a] : (double)eye[a] - x[a];
        d += (double)n[a] * v;
        len += v * v;
    }
    return len > 0.0 ? d / sqrt(len) : 0.0;
}

/* The least-squares similarity w = a z + b over the samples seen, front
 * facing and on the image, in both the last frame and this one (complex
 * numbers as pairs: the closed form of the 2-D Procrustes fit). Each
 * sample is weighted by how squarely it faces the eye, which is about the
 * screen area its part of the surface covers: so the fit minimises the
 * sliding over pixels, which is what flicker averages over, and points
 * near the silhouette, which an orbit hardly moves on the screen, count
 * as little as the few pixels they cover. Returns 0 when fewer than
 * ANCHOR_MIN_SAMPLES are seen. */
static int fit(const npr_pencil *p, const npr_frame *f, double a[2],
               double b[2])
{
    const npr_mesh *m = p->mesh;
    double sw = 0.0, sz[2] = {0, 0}, sv[2] = {0, 0};
    double zz = 0.0, vz[2] = {0, 0};
    uint32_t n = 0;
    /* Sums about the first point seen keep the one pass well
     * conditioned. */
    double z0[2] = {0, 0}, v0[2] = {0, 0};
    for (uint32_t i = 0; i < p->sample_count; i++) {
        const float *x = m->positions + 3 * (size_t)p->samples[i];
        const float *nr = m->normals + 3 * (size_t)p->samples[i];
        double z[2], v[2];
        double c = facing(x, nr, f->eye, f->ortho);
        if (!(c > 0.0) || !(facing(x, nr, p->prev_eye, p->prev_ortho) > 0.0) ||
            !project(p->prev_mvp, x, p->prev_width, p->prev_height, z) ||
            !project((const float *)f->mvp, x, f->width, f->height, v))
            continue;
        if (n == 0) {
            z0[0] = z[0], z0[1] = z[1];
            v0[0] = v[0], v0[1] = v[1];
        }
        z[0] -= z0[0], z[1] -= z0[1];
        v[0] -= v0[0], v[1] -= v0[1];
        sw += c;
        sz[0] += c * z[0], sz[1] += c * z[1];
        sv[0] += c * v[0], sv[1] += c * v[1];
        zz += c * (z[0] * z[0] + z[1] * z[1]);
        /* v * conj(z) */
        vz[0] += c * (v[0] * z[0] + v[1] * z[1]);
        vz[1] += c * (v[1] * z[0] - v[0] * z[1]);
        n++;
    }
    if (n < ANCHOR_MIN_SAMPLES)
        return 0;
    double mz[2] = {sz[0] / sw, sz[1] / sw}, mv[2] = {sv[0] / sw, sv[1] / sw};
    double var = zz - sw * (mz[0] * mz[0] + mz[1] * mz[1]);
    double cov[2] = {vz[0] - sw * (mv[0] * mz[0] + mv[1] * mz[1]),
                     vz[1] - sw * (mv[1] * mz[0] - mv[0] * mz[1])};
    if (!(var > 0.0))
        return 0;
    a[0] = cov[0] / var;
    a[1] = cov[1] / var;
    /* b = mean(v) - a mean(z), back in window coordinates. */
    double cz[2] = {mz[0] + z0[0], mz[1] + z0[1]};
    double cv[2] = {mv[0] + v0[0], mv[1] + v0[1]};
    b[0] = cv[0] - (a[0] * cz[0] - a[1] * cz[1]);
    b[1] = cv[1] - (a[0] * cz[1] + a[1] * cz[0]);
    return 1;
}

static void anchor(npr_pencil *p, const npr_frame *f)
{
    if (f->index == p->anchor_frame)
        return;
    if (p->anchor_frame < 0 || f->index < p->anchor_frame) {
        p->anchor_a[0] = 1.0, p->anchor_a[1] = 0.0;
        p->anchor_b[0] = 0.0, p->anchor_b[1] = 0.0;
    } else {
        double a[2], b[2];
        if (fit(p, f, a, b)) {
            double A[2] = {p->anchor_a[0], p->anchor_a[1]};
            double B[2] = {p->anchor_b[0], p->anchor_b[1]};
            p->anchor_a[0] = a[0] * A[0] - a[1] * A[1];
            p->anchor_a[1] = a[0] * A[1] + a[1] * A[0];
            p->anchor_b[0] = a[0] * B[0] - a[1] * B[1] + b[0];
            p->anchor_b[1] = a[0] * B[1] + a[1] * B[0] + b[1];
        }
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
    gl.UseProgram(p->program);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D_ARRAY, p->texture);
    gl.UniformMatrix4fv(p->u_mvp, 1, GL_FALSE, (const GLfloat *)f->mvp);
    gl.Uniform3fv(p->u_light, 1, f->light);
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
    if (p->program && gl.DeleteProgram)
        gl.DeleteProgram(p->program);
    free(p->samples);
    p->samples = NULL;
    p->texture = p->program = 0;
}

int npr_pencil_create(const npr_variant *v, npr_pencil_kind kind,
                      const npr_scene *scene, void **state, char *err,
                      size_t errlen)
{
    npr_pencil *p = malloc(sizeof *p);
    if (!p) {
        snprintf(err, errlen, "%s: out of memory", v->name);
        return -1;
    }
    if (npr_pencil_setup(v, kind, scene, p, err, errlen) != 0) {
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
