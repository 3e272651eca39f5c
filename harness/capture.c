#include "capture.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "gl.h"
#include "image.h"
#include "stability.h"

/* The harness's own surface pass: object-space position (mode 0, into a
 * float target) or the plain diffuse tone max(n.l, 0) (mode 1). */
static const char surface_vs[] =
    "in vec3 a_position;\n"
    "in vec3 a_normal;\n"
    "uniform mat4 u_mvp;\n"
    "uniform vec3 u_light;\n"
    "out vec3 v_position;\n"
    "out float v_tone;\n"
    "void main() {\n"
    "    v_position = a_position;\n"
    "    v_tone = max(dot(a_normal, u_light), 0.0);\n"
    "    gl_Position = u_mvp * vec4(a_position, 1.0);\n"
    "}\n";

static const char surface_fs[] =
    "in vec3 v_position;\n"
    "in float v_tone;\n"
    "uniform int u_mode;\n"
    "out vec4 frag_color;\n"
    "void main() {\n"
    "    frag_color = u_mode == 0 ? vec4(v_position, 1.0)\n"
    "                             : vec4(vec3(v_tone), 1.0);\n"
    "}\n";

/* One capture's buffers. */
typedef struct frame_buffers {
    unsigned char *rgba, *tone;
    float *depth, *position;
    float view_proj[16];
} frame_buffers;

static int alloc_frame(frame_buffers *b, size_t pixels)
{
    b->rgba = malloc(pixels * 4);
    b->tone = malloc(pixels * 4);
    b->depth = malloc(pixels * sizeof(float));
    b->position = malloc(pixels * 4 * sizeof(float));
    return b->rgba && b->tone && b->depth && b->position ? 0 : -1;
}

static void free_frame(frame_buffers *b)
{
    free(b->rgba);
    free(b->tone);
    free(b->depth);
    free(b->position);
}

static npr_capture as_capture(const frame_buffers *b, int w, int h,
                              const unsigned char *image)
{
    npr_capture c = {.width = w, .height = h, .rgba = image,
                     .depth = b->depth, .position = b->position,
                     .line = NULL};
    memcpy(c.view_proj, b->view_proj, sizeof c.view_proj);
    return c;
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
    const npr_param_def *defs = ref->variant->params;
    char msg[512];
    for (int i = 0; defs && defs[i].name; i++) {
        int j = npr_param_find(v->params, defs[i].name);
        const char *text = j >= 0 ? c->params[NPR_KIND_SHADE][j].text
                                  : defs[i].def;
        if (npr_param_parse(&defs[i], text, &ref->params[i], msg,
                            sizeof msg) != 0) {
            snprintf(err, errlen, "reference %s: %s", ref->variant->name, msg);
            return -1;
        }
    }
    int w = npr_cell_width(x), h = npr_cell_height(x);
    if (npr_target_create(&ref->target, SUPERSAMPLE * w, SUPERSAMPLE * h, 0,
                          err, errlen) != 0)
        return -1;
    npr_scene scene = {
        .mesh = NULL, /* references draw the GPU mesh only */
        .gpu = npr_cell_gpu_mesh(x),
        .params = ref->params,
        .width = SUPERSAMPLE * w,
        .height = SUPERSAMPLE * h,
        .seed = (unsigned)c->key[NPR_KEY_SEED].i,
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

static void make_dirs(const char *dir)
{
    char tmp[4400];
    snprintf(tmp, sizeof tmp, "%s", dir);
    for (char *p = tmp + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            mkdir(tmp, 0777);
            *p = '/';
        }
    mkdir(tmp, 0777);
}

int npr_cell_capture(npr_cell_ctx *x, const char *save_dir,
                     npr_cell_result *res)
{
    const npr_cell *c = npr_cell_of(x);
    int n = (int)c->key[NPR_KEY_CAPTURES].i;
    int stride = (int)c->key[NPR_KEY_CAPTURE_STRIDE].i;
    int w = npr_cell_width(x), h = npr_cell_height(x);
    size_t pixels = (size_t)w * h;
    char err[1024] = "";
    if (n <= 0)
        return 0;

    static const char *const attribs[] = {"a_position", "a_normal", NULL};
    GLuint prog = npr_gl_program("capture pass", surface_vs, surface_fs,
                                 attribs, err, sizeof err);
    npr_target pos_target;
    frame_buffers fb[2];
    memset(fb, 0, sizeof fb);
    reference ref;
    memset(&ref, 0, sizeof ref);
    if (!prog) {
        snprintf(res->error, sizeof res->error, "%s", err);
        return -1;
    }
    int rc = -1;
    int have_target = npr_target_create_format(&pos_target, w, h, 0,
                                               GL_RGBA32F, err,
                                               sizeof err) == 0;
    if (!have_target || alloc_frame(&fb[0], pixels) != 0 ||
        alloc_frame(&fb[1], pixels) != 0 ||
        (c->key[NPR_KEY_REF].i && reference_open(&ref, x, err,
                                                  sizeof err) != 0)) {
        snprintf(res->error, sizeof res->error, "capture pass: %s",
                 err[0] ? err : "out of memory");
        goto done;
    }
    if (save_dir && save_dir[0])
        make_dirs(save_dir);
    GLint u_mvp = gl.GetUniformLocation(prog, "u_mvp");
    GLint u_light = gl.GetUniformLocation(prog, "u_light");
    GLint u_mode = gl.GetUniformLocation(prog, "u_mode");
    npr_stability_sum look = {0}, tone = {0};

    for (int i = 0; i < n; i++) {
        frame_buffers *b = &fb[i & 1], *a = &fb[(i + 1) & 1];
        int frame = i * stride;
        npr_frame f;
        npr_cell_frame_info(x, frame, &f);
        memcpy(b->view_proj, f.mvp, sizeof b->view_proj);

        /* The variant's image, as in the timed frames. */
        npr_cell_frame(x, frame);
        npr_cell_read_rgba(x, b->rgba);
        if (ref.variant)
            reference_frame(&ref, x, frame, b->rgba);

        /* The harness's surface: position and depth, then the tone. */
        gl.UseProgram(prog);
        gl.UniformMatrix4fv(u_mvp, 1, GL_FALSE, (const GLfloat *)f.mvp);
        gl.Uniform3fv(u_light, 1, f.light);
        npr_target_bind(&pos_target);
        gl.ClearColor(0.0f, 0.0f, 0.0f, 0.0f);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        npr_cell_apply_state(x);
        gl.Uniform1i(u_mode, 0);
        npr_gpu_mesh_draw(npr_cell_gpu_mesh(x));
        npr_target_read_rgba_float(&pos_target, b->position);
        npr_target_read_depth(&pos_target, b->depth);

        gl.ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        gl.UseProgram(prog);
        gl.Uniform1i(u_mode, 1);
        npr_gpu_mesh_draw(npr_cell_gpu_mesh(x));
        npr_target_read_rgba(&pos_target, b->tone); /* converted to bytes */

        if (save_dir && save_dir[0])
            save_frame(save_dir, i, b, w, h, (int)c->key[NPR_KEY_SAVE].i == 2);
        if (i == 0)
            continue;
        npr_capture ca = as_capture(a, w, h, a->rgba);
        npr_capture cb = as_capture(b, w, h, b->rgba);
        npr_pair_errors e;
        if (npr_stability_pair(&ca, &cb, NPR_CAPTURE_DEPTH_TOLERANCE, &e) == 0)
            npr_stability_add(&look, &e);
        ca.rgba = a->tone;
        cb.rgba = b->tone;
        if (npr_stability_pair(&ca, &cb, NPR_CAPTURE_DEPTH_TOLERANCE, &e) == 0)
            npr_stability_add(&tone, &e);
    }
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
    if (ref.frames > 0) {
        res->has_ref = 1;
        res->rmse_ref = ref.rmse / ref.frames;
        res->psnr_ref = ref.psnr / ref.frames;
        res->maxerr_ref = ref.maxerr / ref.frames;
        res->fail_pct_ref = ref.fail_pct / ref.frames;
    }
    rc = 0;
done:
    reference_close(&ref);
    free_frame(&fb[0]);
    free_frame(&fb[1]);
    if (have_target)
        npr_target_destroy(&pos_target);
    gl.DeleteProgram(prog);
    return rc;
}
