#include "capture.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fs.h"
#include "gl.h"
#include "image.h"
#include "mesh.h"
#include "sil_score.h"
#include "stability.h"
#include "tone_repro.h"

/* The harness's own surface pass: object-space position (mode 0, into a
 * float target), the plain diffuse tone max(n.l, 0) per vertex (mode 1)
 * or the target tone (1 + n.l) / 2 per fragment (mode 2, into the float
 * target; a normal that interpolates to zero gives n.l = 0). */
static const char surface_vs[] =
    "in vec3 a_position;\n"
    "in vec3 a_normal;\n"
    "uniform mat4 u_mvp;\n"
    "uniform vec3 u_light;\n"
    "out vec3 v_position;\n"
    "out vec3 v_normal;\n"
    "out float v_tone;\n"
    "void main() {\n"
    "    v_position = a_position;\n"
    "    v_normal = a_normal;\n"
    "    v_tone = max(dot(a_normal, u_light), 0.0);\n"
    "    gl_Position = u_mvp * vec4(a_position, 1.0);\n"
    "}\n";

static const char surface_fs[] =
    "in vec3 v_position;\n"
    "in vec3 v_normal;\n"
    "in float v_tone;\n"
    "uniform int u_mode;\n"
    "uniform vec3 u_light;\n"
    "out vec4 frag_color;\n"
    "void main() {\n"
    "    float len = length(v_normal);\n"
    "    vec3 n = len > 0.0 ? v_normal / len : vec3(0.0);\n"
    "    float t = 0.5 * (1.0 + dot(n, u_light));\n"
    "    frag_color = u_mode == 0 ? vec4(v_position, 1.0)\n"
    "               : u_mode == 1 ? vec4(vec3(v_tone), 1.0)\n"
    "                             : vec4(vec3(t), 1.0);\n"
    "}\n";

/* One capture's buffers. */
typedef struct frame_buffers {
    unsigned char *rgba, *tone;
    unsigned char *line; /* line cells: 1 where the lines drew */
    float *depth, *position;
    float view_proj[16];
} frame_buffers;

static int alloc_frame(frame_buffers *b, size_t pixels)
{
    b->rgba = malloc(pixels * 4);
    b->tone = malloc(pixels * 4);
    b->depth = malloc(pixels * sizeof(float));
    b->position = malloc(pixels * 4 * sizeof(float));
    b->line = malloc(pixels);
    return b->rgba && b->tone && b->depth && b->position && b->line ? 0 : -1;
}

static void free_frame(frame_buffers *b)
{
    free(b->rgba);
    free(b->tone);
    free(b->depth);
    free(b->position);
    free(b->line);
}

int npr_surface_pass_open(npr_surface_pass *p, int w, int h, char *err,
                          size_t errlen)
{
    static const char *const attribs[] = {"a_position", "a_normal", NULL};
    memset(p, 0, sizeof *p);
    p->prog = npr_gl_program("capture pass", surface_vs, surface_fs, attribs,
                             err, errlen);
    if (!p->prog)
        return -1;
    if (npr_target_create_format(&p->target, w, h, 0, GL_RGBA32F, err,
                                 errlen) != 0) {
        gl.DeleteProgram(p->prog);
        p->prog = 0;
        return -1;
    }
    p->u_mvp = gl.GetUniformLocation(p->prog, "u_mvp");
    p->u_light = gl.GetUniformLocation(p->prog, "u_light");
    p->u_mode = gl.GetUniformLocation(p->prog, "u_mode");
    return 0;
}

void npr_surface_pass_run(npr_surface_pass *p, npr_cell_ctx *x,
                          const npr_frame *f, float *position, float *depth,
                          unsigned char *tone)
{
    gl.UseProgram(p->prog);
    gl.UniformMatrix4fv(p->u_mvp, 1, GL_FALSE, (const GLfloat *)f->mvp);
    gl.Uniform3fv(p->u_light, 1, f->light);
    npr_target_bind(&p->target);
    gl.ClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    npr_cell_apply_state(x);
    gl.Uniform1i(p->u_mode, 0);
    npr_gpu_mesh_draw(npr_cell_gpu_mesh(x));
    npr_target_read_rgba_float(&p->target, position);
    npr_target_read_depth(&p->target, depth);
    if (!tone)
        return;
    gl.ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.UseProgram(p->prog);
    gl.Uniform1i(p->u_mode, 1);
    npr_gpu_mesh_draw(npr_cell_gpu_mesh(x));
    npr_target_read_rgba(&p->target, tone); /* converted to bytes */
}

void npr_surface_pass_tone(npr_surface_pass *p, npr_cell_ctx *x,
                           const npr_frame *f, float *rgba, float *tone)
{
    gl.UseProgram(p->prog);
    gl.UniformMatrix4fv(p->u_mvp, 1, GL_FALSE, (const GLfloat *)f->mvp);
    gl.Uniform3fv(p->u_light, 1, f->light);
    gl.Uniform1i(p->u_mode, 2);
    npr_target_bind(&p->target);
    gl.ClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    npr_cell_apply_state(x);
    npr_gpu_mesh_draw(npr_cell_gpu_mesh(x));
    npr_target_read_rgba_float(&p->target, rgba);
    size_t n = (size_t)npr_cell_width(x) * (size_t)npr_cell_height(x);
    for (size_t i = 0; i < n; i++)
        tone[i] = rgba[4 * i];
}

void npr_surface_pass_close(npr_surface_pass *p)
{
    if (!p->prog)
        return;
    npr_target_destroy(&p->target);
    gl.DeleteProgram(p->prog);
    memset(p, 0, sizeof *p);
}

static npr_capture as_capture(const frame_buffers *b, int w, int h,
                              const unsigned char *image, int lines)
{
    npr_capture c = {.width = w, .height = h, .rgba = image,
                     .depth = b->depth, .position = b->position,
                     .line = lines ? b->line : NULL};
    memcpy(c.view_proj, b->view_proj, sizeof c.view_proj);
    return c;
}

/* Values for the parameters of `to`: those of `from` where the two share
 * a name, else to's defaults. Returns 0, or -1 with a message. */
static int shared_params(const npr_variant *from, const npr_value *values,
                         const npr_variant *to, npr_value *out, char *err,
                         size_t errlen)
{
    const npr_param_def *defs = to->params;
    char msg[512];
    for (int i = 0; defs && defs[i].name; i++) {
        int j = npr_param_find(from->params, defs[i].name);
        const char *text = j >= 0 ? values[j].text : defs[i].def;
        if (npr_param_parse(&defs[i], text, &out[i], msg, sizeof msg) != 0) {
            snprintf(err, errlen, "reference %s: %s", to->name, msg);
            return -1;
        }
    }
    return 0;
}

/* The reference of the cell's shading variant, set up on a 4x4 larger
 * target. */
typedef struct reference {
    const npr_variant *variant;
    void *state;
    npr_target target;
    npr_value params[NPR_MAX_PARAMS];
    unsigned char *big, *small;
    double rmse, psnr, maxerr, fail_pct;
    int frames;
} reference;

enum { SUPERSAMPLE = 4 };

static int reference_open(reference *ref, npr_cell_ctx *x, char *err,
                          size_t errlen)
{
    const npr_cell *c = npr_cell_of(x);
    const npr_variant *v = c->variant[NPR_KIND_SHADE];
    memset(ref, 0, sizeof *ref);
    if (!v || !v->reference || c->variant[NPR_KIND_LINES])
        return 0; /* no reference for this cell: the columns stay empty */
    ref->variant = npr_variant_find(NPR_KIND_SHADE, v->reference);
    if (!ref->variant) {
        snprintf(err, errlen, "%s names reference %s, which is not "
                 "registered", v->name, v->reference);
        return -1;
    }
    if (shared_params(v, c->params[NPR_KIND_SHADE], ref->variant,
                      ref->params, err, errlen) != 0)
        return -1;
    int w = npr_cell_width(x), h = npr_cell_height(x);
    if (npr_target_create(&ref->target, SUPERSAMPLE * w, SUPERSAMPLE * h, 0,
                          err, errlen) != 0)
        return -1;
    npr_scene scene = {
        .variant = ref->variant,
        .mesh = NULL, /* references draw the GPU mesh only */
        .gpu = npr_cell_gpu_mesh(x),
        .params = ref->params,
        .width = SUPERSAMPLE * w,
        .height = SUPERSAMPLE * h,
        .seed = c->opts.seed,
    };
    if (ref->variant->setup(&scene, &ref->state, err, errlen) != 0) {
        npr_target_destroy(&ref->target);
        return -1;
    }
    ref->big = malloc((size_t)w * h * SUPERSAMPLE * SUPERSAMPLE * 4);
    ref->small = malloc((size_t)w * h * 4);
    if (!ref->big || !ref->small) {
        snprintf(err, errlen, "out of memory for the reference");
        return -1;
    }
    return 0;
}

/* Renders the reference of `frame`, box-filters it 4x4 down and compares
 * it with the variant's image. */
static void reference_frame(reference *ref, npr_cell_ctx *x, int frame,
                            const unsigned char *image)
{
    int w = npr_cell_width(x), h = npr_cell_height(x);
    npr_frame f;
    npr_cell_frame_info(x, frame, &f);
    npr_target_bind(&ref->target);
    gl.ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    npr_cell_apply_state(x);
    ref->variant->draw(ref->state, &f);
    npr_target_read_rgba(&ref->target, ref->big);
    int bw = SUPERSAMPLE * w;
    for (int y = 0; y < h; y++)
        for (int xx = 0; xx < w; xx++)
            for (int k = 0; k < 4; k++) {
                unsigned sum = 0;
                for (int dy = 0; dy < SUPERSAMPLE; dy++)
                    for (int dx = 0; dx < SUPERSAMPLE; dx++)
                        sum += ref->big[((size_t)(SUPERSAMPLE * y + dy) * bw +
                                         SUPERSAMPLE * xx + dx) * 4 + k];
                ref->small[((size_t)y * w + xx) * 4 + k] =
                    (unsigned char)((sum + SUPERSAMPLE * SUPERSAMPLE / 2) /
                                    (SUPERSAMPLE * SUPERSAMPLE));
            }
    npr_image_diff d;
    if (npr_image_compare(image, ref->small, w, h, 0.1, &d) != 0)
        return;
    ref->rmse += d.rms_error;
    ref->psnr += d.psnr;
    ref->maxerr += d.max_error;
    ref->fail_pct += 100.0 * (double)d.fail_count / ((double)w * h);
    ref->frames++;
}

static void reference_close(reference *ref)
{
    if (ref->state)
        ref->variant->teardown(ref->state);
    npr_target_destroy(&ref->target);
    free(ref->big);
    free(ref->small);
}

/* Scoring a cell whose family's reference is the target tone (pencil):
 * each capture's luminance against the target tone through
 * results/tone_repro.h, with the one filter width of every cell. */
typedef struct tone_score {
    int on;
    float *lum, *tone, *rgba;
    unsigned char *mask;
    double err, err_abs, slope, intercept, rank;
    int frames, ranked;
} tone_score;

static int tone_open(tone_score *ts, npr_cell_ctx *x, char *err,
                     size_t errlen)
{
    const npr_cell *c = npr_cell_of(x);
    const npr_variant *v = c->variant[NPR_KIND_SHADE];
    memset(ts, 0, sizeof *ts);
    if (!v || !v->target_tone || c->variant[NPR_KIND_LINES])
        return 0; /* no target tone: the columns stay empty */
    size_t n = (size_t)npr_cell_width(x) * (size_t)npr_cell_height(x);
    ts->on = 1;
    ts->lum = malloc(n * sizeof *ts->lum);
    ts->tone = malloc(n * sizeof *ts->tone);
    ts->rgba = malloc(4 * n * sizeof *ts->rgba);
    ts->mask = malloc(n);
    if (!ts->lum || !ts->tone || !ts->rgba || !ts->mask) {
        snprintf(err, errlen, "out of memory for the tone score");
        return -1;
    }
    return 0;
}

/* After the surface pass of frame f drew b's position: the target tone,
 * and the variant's image b->rgba scored against it. */
static void tone_frame(tone_score *ts, npr_surface_pass *pass,
                       npr_cell_ctx *x, const npr_frame *f,
                       const frame_buffers *b)
{
    int w = npr_cell_width(x), h = npr_cell_height(x);
    size_t n = (size_t)w * (size_t)h;
    npr_surface_pass_tone(pass, x, f, ts->rgba, ts->tone);
    for (size_t i = 0; i < n; i++) {
        ts->lum[i] = (float)npr_luminance(b->rgba + 4 * i);
        ts->mask[i] = b->position[4 * i + 3] == 1.0f;
    }
    npr_tone_score sc;
    if (npr_tone_score_image(ts->lum, ts->tone, ts->mask, w, h,
                             NPR_TONE_SIGMA_PX, &sc) != 0)
        return; /* no surface in view, or no memory: not scored */
    ts->err += sc.err;
    ts->err_abs += sc.err_abs;
    ts->slope += sc.slope;
    ts->intercept += sc.intercept;
    ts->frames++;
    if (sc.has_rank) {
        ts->rank += sc.rank;
        ts->ranked++;
    }
}

static void tone_finish(const tone_score *ts, npr_cell_result *res)
{
    if (ts->frames == 0)
        return;
    res->has_tone = 1;
    res->tone_err = ts->err / ts->frames;
    res->tone_err_abs = ts->err_abs / ts->frames;
    res->tone_slope = ts->slope / ts->frames;
    res->tone_intercept = ts->intercept / ts->frames;
    res->has_tone_rank = ts->ranked > 0;
    if (ts->ranked > 0)
        res->tone_rank = ts->rank / ts->ranked;
}

static void tone_close(tone_score *ts)
{
    free(ts->lum);
    free(ts->tone);
    free(ts->rgba);
    free(ts->mask);
}

/* Renders captures 0..n-1 (path frames i * stride) into a float target
 * and counts the pixels with a non-finite channel. Returns 0, or -1 when
 * the target or the memory cannot be had (the column then stays empty). */
static int count_nan_pixels(npr_cell_ctx *x, int n, int stride, long *out)
{
    int w = npr_cell_width(x), h = npr_cell_height(x);
    npr_target t;
    char err[256];
    if (npr_target_create_format(&t, w, h, 0, GL_RGBA32F, err,
                                 sizeof err) != 0)
        return -1;
    float *px = malloc((size_t)w * (size_t)h * 4 * sizeof *px);
    if (!px) {
        npr_target_destroy(&t);
        return -1;
    }
    long bad = 0;
    for (int i = 0; i < n; i++) {
        npr_cell_frame_into(x, i * stride, &t);
        npr_target_read_rgba_float(&t, px);
        for (size_t p = 0; p < (size_t)w * (size_t)h; p++)
            bad += !isfinite(px[4 * p]) || !isfinite(px[4 * p + 1]) ||
                   !isfinite(px[4 * p + 2]) || !isfinite(px[4 * p + 3]);
    }
    free(px);
    npr_target_destroy(&t);
    *out = bad;
    return 0;
}

/* Scoring a line cell: line_precision and line_recall against the
 * variant's reference (silhouette.exact, which is its own), set up on the
 * cell's scene and run through the variant interface like any variant:
 * on its edge set (its report after its cpu stage for the frame) for
 * variants that report theirs, and on its line pixels with a 1-pixel
 * tolerance for those that do not (results/README.md, line_precision),
 * and each frame's line mask, for line_pop.
 * (edges_tested is measured on the timed frames, harness/runner.c.) */
typedef struct line_score {
    const npr_variant *variant;
    int edges;               /* 1: scored on edge sets, 0: on pixels */
    const npr_variant *ref;  /* the reference, on the cell's scene */
    void *ref_state;
    npr_value ref_params[NPR_MAX_PARAMS];
    uint32_t *creases;
    uint32_t crease_count;
    unsigned char *rgba, *ref_mask;
    double precision, recall;
    int frames;
} line_score;

static int line_score_open(line_score *ls, npr_cell_ctx *x, char *err,
                           size_t errlen)
{
    const npr_cell *c = npr_cell_of(x);
    memset(ls, 0, sizeof *ls);
    ls->variant = c->variant[NPR_KIND_LINES];
    if (!ls->variant)
        return 0;
    int w = npr_cell_width(x), h = npr_cell_height(x);
    const npr_mesh *m = npr_cell_mesh(x);
    const npr_adjacency *a = npr_cell_adjacency(x);
    const float *fn = npr_cell_face_normals(x);
    if (!a || !fn) {
        snprintf(err, errlen, "line scoring: no adjacency was built");
        return -1;
    }
    ls->rgba = malloc((size_t)w * h * 4);
    if (!ls->rgba) {
        snprintf(err, errlen, "out of memory for line scoring");
        return -1;
    }
    npr_line_report r = {.tested = -1.0};
    if (ls->variant->report)
        ls->variant->report(npr_cell_state(x, NPR_KIND_LINES), &r);
    if (!ls->variant->reference)
        return 0;
    /* The reference, with the variant's shared parameters, on the full
     * model: its edge set scores a variant that reports one, its line
     * mask one that does not, or one that draws a simplified mesh (whose
     * silhouettes are other edges). */
    ls->edges = r.silhouettes != NULL && !npr_cell_simplifies(x);
    ls->ref = npr_variant_find(NPR_KIND_LINES, ls->variant->reference);
    if (!ls->ref) {
        snprintf(err, errlen, "%s names reference %s, which is not "
                 "registered", ls->variant->name, ls->variant->reference);
        return -1;
    }
    if (shared_params(ls->variant, c->params[NPR_KIND_LINES], ls->ref,
                      ls->ref_params, err, errlen) != 0)
        return -1;
    if (ls->ref->needs & NPR_NEED_CREASES) {
        double deg = npr_variant_param(ls->ref, ls->ref_params,
                                       ls->ref->crease_param)->f;
        if (npr_creases_build(m, a, fn, deg, &ls->creases,
                              &ls->crease_count) != 0) {
            snprintf(err, errlen, "out of memory for the reference's "
                     "creases");
            return -1;
        }
    }
    ls->ref_mask = ls->edges ? NULL : malloc((size_t)w * h);
    if (!ls->edges && !ls->ref_mask) {
        snprintf(err, errlen, "out of memory for line scoring");
        return -1;
    }
    npr_scene scene = {
        .variant = ls->ref,
        .mesh = m,
        .gpu = npr_cell_gpu_mesh(x),
        .face_normals = fn,
        .adjacency = a,
        .creases = ls->creases,
        .crease_count = ls->crease_count,
        .params = ls->ref_params,
        .width = w,
        .height = h,
        .seed = c->opts.seed,
    };
    if (ls->ref->setup(&scene, &ls->ref_state, err, errlen) != 0)
        return -1;
    npr_line_report t = {.tested = -1.0};
    if (ls->edges && ls->ref->report)
        ls->ref->report(ls->ref_state, &t);
    if (ls->edges && !t.silhouettes) {
        snprintf(err, errlen, "%s reports edges, but its reference %s "
                 "does not", ls->variant->name, ls->ref->name);
        return -1;
    }
    return 0;
}

/* Draws one line variant's lines alone, hidden as in the cell (by the mesh
 * drawn, or for the reference by the full model), over a transparent
 * clear, and marks the pixels they cover. */
static void line_mask(npr_cell_ctx *x, const npr_variant *v, void *state,
                      npr_surface_mode hide, const npr_frame *f,
                      unsigned char *rgba, unsigned char *mask)
{
    npr_cell_bind_target(x);
    gl.ClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    gl.ClearDepth(1.0);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    npr_cell_draw_surface(x, f, hide);
    v->draw(state, f);
    npr_cell_read_rgba(x, rgba);
    size_t n = (size_t)npr_cell_width(x) * npr_cell_height(x);
    for (size_t i = 0; i < n; i++)
        mask[i] = rgba[4 * i + 3] >= 128;
}

/* After the cell drew frame f: its line mask, and its scores. */
static void line_score_frame(line_score *ls, npr_cell_ctx *x,
                             const npr_frame *f, unsigned char *mask)
{
    void *state = npr_cell_state(x, NPR_KIND_LINES); /* the frame's level */
    npr_line_report r = {.tested = -1.0};
    if (ls->variant->report)
        ls->variant->report(state, &r);
    line_mask(x, ls->variant, state, NPR_SURFACE_DEPTH, f, ls->rgba, mask);
    if (!ls->ref_state)
        return;
    if (ls->ref->cpu)
        ls->ref->cpu(ls->ref_state, f);
    double precision, recall;
    if (ls->edges) {
        /* The reference's edges come in increasing order, as
         * npr_sil_score needs them (silhouette.exact's: edge order). */
        npr_line_report t = {.tested = -1.0};
        ls->ref->report(ls->ref_state, &t);
        npr_sil_score(r.silhouettes, r.count, t.silhouettes, t.count,
                      &precision, &recall);
    } else {
        line_mask(x, ls->ref, ls->ref_state, NPR_SURFACE_FULL_DEPTH, f,
                  ls->rgba, ls->ref_mask);
        int w = npr_cell_width(x), h = npr_cell_height(x);
        precision = npr_mask_near_fraction(mask, ls->ref_mask, w, h,
                                           NPR_LINE_TOL_PX);
        recall = npr_mask_near_fraction(ls->ref_mask, mask, w, h,
                                        NPR_LINE_TOL_PX);
    }
    ls->precision += precision;
    ls->recall += recall;
    ls->frames++;
}

static void line_score_close(line_score *ls)
{
    if (ls->ref_state)
        ls->ref->teardown(ls->ref_state);
    free(ls->creases);
    free(ls->rgba);
    free(ls->ref_mask);
}

static void save_frame(const char *dir, int i, const frame_buffers *b, int w,
                       int h, int all)
{
    char path[4400], err[512];
    snprintf(path, sizeof path, "%s/capture-%04d.png", dir, i);
    npr_image_write_png(path, b->rgba, w, h, 1, err, sizeof err);
    if (!all)
        return;
    snprintf(path, sizeof path, "%s/depth-%04d.exr", dir, i);
    npr_image_write_exr(path, b->depth, w, h, 1, 1, err, sizeof err);
    snprintf(path, sizeof path, "%s/position-%04d.exr", dir, i);
    npr_image_write_exr(path, b->position, w, h, 4, 1, err, sizeof err);
}

int npr_cell_capture(npr_cell_ctx *x, const char *save_dir,
                     npr_cell_result *res)
{
    const npr_cell *c = npr_cell_of(x);
    int n = c->opts.captures;
    int stride = c->opts.capture_stride;
    npr_save save = c->opts.save;
    int w = npr_cell_width(x), h = npr_cell_height(x);
    size_t pixels = (size_t)w * h;
    char err[1024] = "";
    if (n <= 0)
        return 0;

    npr_surface_pass pass;
    frame_buffers fb[2];
    memset(fb, 0, sizeof fb);
    reference ref;
    memset(&ref, 0, sizeof ref);
    line_score ls;
    memset(&ls, 0, sizeof ls);
    tone_score ts;
    memset(&ts, 0, sizeof ts);
    int rc = -1;
    int have_pass = npr_surface_pass_open(&pass, w, h, err, sizeof err) == 0;
    if (!have_pass || alloc_frame(&fb[0], pixels) != 0 ||
        alloc_frame(&fb[1], pixels) != 0 ||
        (c->opts.ref && reference_open(&ref, x, err, sizeof err) != 0) ||
        (c->opts.ref && tone_open(&ts, x, err, sizeof err) != 0) ||
        line_score_open(&ls, x, err, sizeof err) != 0) {
        snprintf(res->error, sizeof res->error, "capture pass: %s",
                 err[0] ? err : "out of memory");
        goto done;
    }
    if (save_dir && save_dir[0])
        npr_mkdir_p(save_dir);
    npr_stability_sum look = {0}, tone = {0};
    int level = -1;
    res->lod_switches = 0;

    for (int i = 0; i < n; i++) {
        frame_buffers *b = &fb[i & 1], *a = &fb[(i + 1) & 1];
        int frame = i * stride;
        npr_frame f;
        npr_cell_frame_info(x, frame, &f);
        memcpy(b->view_proj, f.mvp, sizeof b->view_proj);

        /* The variant's image, as in the timed frames. */
        npr_cell_frame(x, frame);
        npr_cell_read_rgba(x, b->rgba);
        res->lod_switches += i > 0 && npr_cell_level(x) != level;
        level = npr_cell_level(x);
        if (ref.variant)
            reference_frame(&ref, x, frame, b->rgba);
        if (ls.variant)
            line_score_frame(&ls, x, &f, b->line);

        /* The harness's surface: position and depth, then the tone. */
        npr_surface_pass_run(&pass, x, &f, b->position, b->depth, b->tone);
        if (ts.on)
            tone_frame(&ts, &pass, x, &f, b);

        if (save_dir && save_dir[0] && (i == 0 || save != NPR_SAVE_FIRST))
            save_frame(save_dir, i, b, w, h, save == NPR_SAVE_ALL);
        if (i == 0)
            continue;
        int lines = ls.variant != NULL;
        npr_capture ca = as_capture(a, w, h, a->rgba, lines);
        npr_capture cb = as_capture(b, w, h, b->rgba, lines);
        npr_pair_errors e;
        if (npr_stability_pair(&ca, &cb, NPR_CAPTURE_DEPTH_TOLERANCE, &e) == 0)
            npr_stability_add(&look, &e);
        ca.rgba = a->tone;
        cb.rgba = b->tone;
        ca.line = cb.line = NULL;
        if (npr_stability_pair(&ca, &cb, NPR_CAPTURE_DEPTH_TOLERANCE, &e) == 0)
            npr_stability_add(&tone, &e);
    }
    /* The captured frames again into a float target, where a NaN or an
     * infinity the variant's shaders compute survives (an 8-bit target
     * turns it into some colour): nan_pixels. After the pass above, so
     * that stateful variants replay it undisturbed. */
    if (n > 0 && count_nan_pixels(x, n, stride, &res->nan_pixels) == 0)
        res->has_nan = 1;
    GLenum glerr = gl.GetError();
    if (glerr != GL_NO_ERROR) {
        snprintf(res->error, sizeof res->error, "GL error 0x%x in the "
                 "capture pass", glerr);
        goto done;
    }
    res->captures = n;
    if (n >= 2) {
        npr_stability st, st_tone;
        npr_stability_finish(&look, &st);
        npr_stability_finish(&tone, &st_tone);
        res->has_stability = 1;
        res->flicker = st.flicker;
        res->static_diff = st.static_diff;
        res->shower_door = st.shower_door;
        res->flicker_tone = st_tone.flicker;
        res->has_line_pop = st.line_pop >= 0;
        res->line_pop = st.line_pop;
    }
    if (ls.frames > 0) {
        res->has_line = 1;
        res->line_pixels = !ls.edges;
        res->line_precision = ls.precision / ls.frames;
        res->line_recall = ls.recall / ls.frames;
        res->line_f1 = npr_line_f1(res->line_precision, res->line_recall);
        res->line_tol_px = ls.edges ? NAN : NPR_LINE_TOL_PX;
    }
    if (ref.frames > 0) {
        res->has_ref = 1;
        res->rmse_ref = ref.rmse / ref.frames;
        res->psnr_ref = ref.psnr / ref.frames;
        res->maxerr_ref = ref.maxerr / ref.frames;
        res->fail_pct_ref = ref.fail_pct / ref.frames;
    }
    tone_finish(&ts, res);
    npr_cell_note_bytes(x, res);
    rc = 0;
done:
    reference_close(&ref);
    tone_close(&ts);
    line_score_close(&ls);
    free_frame(&fb[0]);
    free_frame(&fb[1]);
    if (have_pass)
        npr_surface_pass_close(&pass);
    return rc;
}
