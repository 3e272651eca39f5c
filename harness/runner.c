#include "runner.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cglm/cglm.h>

#include "backend.h"
#include "clock.h"
#include "gl.h"
#include "mesh_gl.h"
#include "model.h"
#include "cell_plan.h"
#include "model_cache.h"
#include "variant.h"


struct npr_runner {
    npr_backend backend;
    int backend_open;
    npr_backend_kind backend_kind;
    char backend_error[1024]; /* why backend_kind could not start */
    npr_model_cache models;
};

enum { GPU_QUERIES = 4 };

/* One level of detail a cell draws: its model entry, its GPU mesh and its
 * variants' states. A cell has one, but lod=path one per level its path
 * can use, so that a variant carrying state from frame to frame
 * (silhouette.randomized) keeps one state per level. */
typedef struct cell_level {
    model_entry *entry;
    int k;                        /* chain level (harness/lod.h), or -1 */
    npr_gpu_mesh gpu;
    void *state[NPR_CELL_SLOTS];  /* the cell's variants', by slot */
    npr_scene scene[NPR_CELL_SLOTS]; /* what each was set up with (its
                                        derived items held) */
    int cull;
    GLenum front_face;
} cell_level;

struct npr_cell_ctx {
    const npr_cell *cell;
    npr_runner *runner;
    cell_level levels[MAX_CELL_LEVELS];
    int level_count;
    cell_level *lv;               /* the level of the frame being drawn */
    cell_level own_full;          /* the full mesh, when no level is it */
    cell_level *full;             /* what the capture pass scores against */
    npr_lod_rule rule;            /* lod=path's, per frame */
    unsigned char *path_slot;     /* lod=path: each frame's level (slot),
                                     filled in frame order */
    size_t path_known, path_cap;
    npr_target target;
    int software;                 /* llvmpipe & co: no GPU timer queries */
    int has_cpu_stage;            /* a variant has a cpu() hook */
    GLuint queries[GPU_QUERIES];  /* GL_TIME_ELAPSED ring, made on first use */
    unsigned next_query;
    GLuint depth_prog;            /* the depth-only pass, for line cells */
    GLint depth_u_mvp;
};

/* The depth-only pass that hides lines behind the surface when faces=off
 * (and in the capture pass's line masks). */
static const char depth_vs[] =
    "in vec3 a_position;\n"
    "uniform mat4 u_mvp;\n"
    "void main() { gl_Position = u_mvp * vec4(a_position, 1.0); }\n";
static const char depth_fs[] =
    "out vec4 frag_color;\n"
    "void main() { frag_color = vec4(0.0); }\n";

/* Timer queries on a software rasterizer do not track its work: on
 * llvmpipe, GL_TIME_ELAPSED does not follow fragment cost (a fragment loop
 * made 30 times heavier moved it about 2x), so gpu_ms is left empty there
 * and frames are timed on the CPU clock up to the frame's sync. */
static int is_software(const char *renderer)
{
    return strstr(renderer, "llvmpipe") || strstr(renderer, "softpipe") ||
           strstr(renderer, "swrast") || strstr(renderer, "Software");
}


npr_runner *npr_runner_create(void)
{
    npr_runner *r = calloc(1, sizeof *r);
    if (r)
        r->backend_kind = NPR_BACKEND_COUNT;
    return r;
}

void npr_runner_destroy(npr_runner *r)
{
    if (!r)
        return;
    if (r->backend_open)
        npr_backend_close(&r->backend);
    npr_model_cache_free(&r->models);
    free(r);
}

/* Makes the cell's backend current, reopening only on a change of kind. A
 * kind that failed is not retried: its message is repeated. */
static int use_backend(npr_runner *r, npr_backend_kind kind, char *err,
                       size_t errlen)
{
    if (r->backend_kind == kind) {
        if (r->backend_open)
            return 0;
        snprintf(err, errlen, "%s", r->backend_error);
        return -1;
    }
    if (r->backend_open)
        npr_backend_close(&r->backend);
    r->backend_open = 0;
    r->backend_kind = kind;
    if (npr_backend_open(&r->backend, kind, r->backend_error,
                         sizeof r->backend_error) != 0) {
        snprintf(err, errlen, "%s", r->backend_error);
        return -1;
    }
    r->backend_open = 1;
    return 0;
}

int npr_runner_has_model(const npr_runner *r, const char *name)
{
    return npr_model_cache_has(&r->models, name);
}

/* Colour and depth, 4 bytes a sample each, plus the resolve buffers. */
static size_t target_bytes(const npr_target *t)
{
    size_t px = (size_t)t->width * (size_t)t->height;
    size_t samples = t->samples > 0 ? (size_t)t->samples : 1;
    return px * 8 * samples + (t->samples > 0 ? px * 8 : 0);
}

/* The coarsest depth step, in model units at the model's back, at which
 * lines are still hidden. The hidden-line offset (glPolygonOffset(1, 1),
 * algorithms/lines.h) pushes the surface back by its depth slope plus one
 * depth step, so a line less than about a step behind a surface shows
 * through it, and outlines widen as more of their inner half clears the
 * surface. Measured on the torus at camera=static, 256x256, against the
 * automatic planes (tests/test_depth.c): up to a step of 0.095 units every
 * line pixel lies within a pixel of the automatic planes' lines (outlines
 * up to a pixel thicker: 0.0095 units, far/near = 1e6, changes 9.7% of the
 * line pixels); at 0.32 units hidden lines appear, at 0.95 units 82
 * pixels of them. 0.02 is 1% of the unit sphere's diameter, a factor of
 * five under the last clean step, for models with thinner gaps between a
 * line and the surface in front of it than the torus has. */
#define NPR_DEPTH_STEP_MAX 0.02

/* Appends to warning (n bytes, "; " after what is there) what the cell's
 * near= and far= cost: a depth buffer too coarse at the model's back
 * (eye distance + 1, at the path's greatest distance, where a perspective
 * step is largest) for the hidden-line offset, or planes that cut into
 * the unit sphere at some distance of the path. Automatic planes never
 * warn: 2.1 units over 2^24 steps. */
static void depth_warning(const npr_cell *c, char *warning, size_t n)
{
    double near_key = c->opts.near, far_key = c->opts.far;
    if (near_key <= 0.0 && far_key <= 0.0)
        return;
    int ortho = c->opts.projection;
    double lo, hi;
    npr_camera cam = npr_cell_camera(c);
    npr_camera_distance_range(&cam, &lo, &hi);
    double near = near_key > 0.0 ? near_key : hi - NPR_CAMERA_MARGIN;
    double far = far_key > 0.0 ? far_key : hi + NPR_CAMERA_MARGIN;
    double back = hi + 1.0;
    double step = npr_camera_depth_step(ortho, near, far, back,
                                        NPR_TARGET_DEPTH_BITS);
    char msg[256] = "";
    if (step > NPR_DEPTH_STEP_MAX)
        snprintf(msg, sizeof msg, "depth buffer resolves only %.3g units at "
                 "the model's back (near=%s, far=%s, %d-bit depth): %s",
                 step, c->key[NPR_KEY_NEAR].text, c->key[NPR_KEY_FAR].text,
                 NPR_TARGET_DEPTH_BITS,
                 c->variant[NPR_KIND_LINES]
                     ? "hidden lines may show through"
                     : "surfaces closer than that may show through each "
                       "other");
    else if ((near_key > 0.0 && near_key > lo - 1.0) ||
             (far_key > 0.0 && far_key < hi + 1.0))
        snprintf(msg, sizeof msg, "near=%s, far=%s cut into the model, "
                 "which lies %g to %g units from the eye on this path",
                 c->key[NPR_KEY_NEAR].text, c->key[NPR_KEY_FAR].text, lo - 1.0,
                 hi + 1.0);
    if (!msg[0])
        return;
    size_t used = strlen(warning);
    snprintf(warning + used, n - used, "%s%s", used ? "; " : "", msg);
}

/* The cell's plan (harness/cell_plan.h), its entries held, and its
 * warnings; or -1 with res->error. */
static int prepare(npr_runner *r, const npr_cell *c, npr_cell_result *res,
                   cell_plan *p)
{
    if (npr_cell_plan_make(&r->models, c, res, p) != 0)
        return -1;
    const npr_mesh_stats *st = &res->stats;
    /* Written whole, not appended to: the parent prepares a cell and
     * npr_cell_open prepares it again. */
    res->warning[0] = '\0';
    if (c->variant[NPR_KIND_LINES] && st->misoriented_edges)
        snprintf(res->warning, sizeof res->warning, "%u edges join faces "
                 "wound opposite ways (flipped faces): the silhouette test "
                 "negates one normal there (algorithms/silhouette.h)",
                 st->misoriented_edges);
    depth_warning(c, res->warning, sizeof res->warning);
    return 0;
}

int npr_cell_prepare(npr_runner *r, const npr_cell *c, npr_cell_result *res)
{
    cell_plan p;
    if (prepare(r, c, res, &p) != 0)
        return -1;
    npr_cell_plan_release(&p);
    return 0;
}

/* Culling is only right when every back face is hidden by a front face:
 * a closed mesh whose faces agree on their orientation. */
static void level_init(cell_level *lv, model_entry *e, int k)
{
    memset(lv, 0, sizeof *lv);
    lv->entry = e;
    lv->k = k;
    lv->cull = e->mesh.stats.closed && e->mesh.stats.oriented;
    lv->front_face = e->mesh.stats.signed_volume >= 0 ? GL_CCW : GL_CW;
}

/* The variants' setup on one level's scene. Returns 0, or -1 with
 * res->error. */
static int setup_level(npr_cell_ctx *x, cell_level *lv, npr_cell_result *res)
{
    const npr_cell *c = x->cell;
    char err[1024] = "";
    for (int k = 0; k < NPR_CELL_SLOTS; k++) {
        const npr_variant *v = c->variant[k];
        if (!v)
            continue;
        npr_scene *scene = &lv->scene[k];
        if (npr_model_cache_scene(lv->entry, v, c->params[k], &lv->gpu, scene,
                                  res) != 0)
            return -1;
        scene->width = c->opts.width;
        scene->height = c->opts.height;
        scene->seed = c->opts.seed;
        if (v->setup(scene, &lv->state[k], err, sizeof err) != 0) {
            snprintf(res->error, sizeof res->error, "%s", err);
            return -1;
        }
    }
    return 0;
}

/* The levels' GPU meshes and variants, and the full model's GPU mesh for
 * the capture pass when the cell draws another. */
static int open_levels(npr_cell_ctx *x, const cell_plan *p,
                       npr_cell_result *res)
{
    const npr_cell *c = x->cell;
    for (int i = 0; i < p->count; i++) {
        cell_level *lv = &x->levels[i];
        level_init(lv, p->level[i], p->k[i]);
        npr_model_cache_hold(lv->entry);
        x->level_count++;
        int gpu = npr_cell_plan_needs(c, p, lv->entry) & NPR_NEED_GPU_MESH;
        if (gpu && npr_gpu_mesh_create(&lv->gpu, &lv->entry->mesh,
                                       c->opts.split, npr_model_cache_gpu_format(c)) != 0) {
            snprintf(res->error, sizeof res->error, "out of memory "
                     "uploading the mesh");
            return -1;
        }
        if (setup_level(x, lv, res) != 0)
            return -1;
        if (p->level[i] == p->full)
            x->full = lv;
    }
    x->lv = &x->levels[0];
    if (x->full)
        return 0;
    level_init(&x->own_full, p->full, -1);
    npr_model_cache_hold(p->full);
    x->full = &x->own_full;
    if (c->opts.captures > 0 &&
        npr_gpu_mesh_create(&x->own_full.gpu, &p->full->mesh,
                            c->opts.split, npr_model_cache_gpu_format(c)) != 0) {
        snprintf(res->error, sizeof res->error, "out of memory uploading "
                 "the full mesh");
        return -1;
    }
    return 0;
}

static cell_level *level_of(npr_cell_ctx *x, int frame);

/* The path frames a cell's repetitions and capture pass draw (a duration
 * run's are counted as they come). */
static int path_frames(const npr_cell *c)
{
    int n = c->opts.duration > 0 ? 1 : c->opts.frames;
    if (c->opts.warmup > n)
        n = c->opts.warmup;
    int captured = (c->opts.captures - 1) * c->opts.capture_stride + 1;
    return captured > n ? captured : n;
}

/* The backend and its GL strings into res. Returns 0, or -1 with
 * res->error. */
static int start_backend(npr_runner *r, const npr_cell *c,
                         npr_cell_result *res)
{
    char err[1024] = "";
    if (use_backend(r, c->opts.backend, err, sizeof err) != 0) {
        snprintf(res->error, sizeof res->error, "%s", err);
        return -1;
    }
    snprintf(res->backend, sizeof res->backend, "%s", r->backend.name);
    snprintf(res->gl_vendor, sizeof res->gl_vendor, "%s",
             r->backend.gl_vendor);
    snprintf(res->gl_renderer, sizeof res->gl_renderer, "%s",
             r->backend.gl_renderer);
    snprintf(res->gl_version, sizeof res->gl_version, "%s",
             r->backend.gl_version);
    return 0;
}

npr_cell_ctx *npr_cell_open(npr_runner *r, const npr_cell *c,
                            npr_cell_result *res)
{
    cell_plan p;
    if (prepare(r, c, res, &p) != 0)
        return NULL;
    npr_cell_ctx *x = NULL;
    if (start_backend(r, c, res) != 0)
        goto fail;
    x = calloc(1, sizeof *x);
    if (!x) {
        snprintf(res->error, sizeof res->error, "out of memory");
        goto fail;
    }
    x->cell = c;
    x->runner = r;
    x->rule = p.rule;
    x->software = is_software(r->backend.gl_renderer);

    double t0 = npr_now_ms();
    char err[1024] = "";
    if (npr_target_create(&x->target, c->opts.width, c->opts.height,
                          c->opts.samples, err, sizeof err) != 0) {
        snprintf(res->error, sizeof res->error, "%s", err);
        goto fail;
    }
    if (c->variant[NPR_KIND_LINES]) {
        static const char *const attribs[] = {"a_position", NULL};
        x->depth_prog = npr_gl_program("depth-only pass", depth_vs, depth_fs,
                                       attribs, err, sizeof err);
        if (!x->depth_prog) {
            snprintf(res->error, sizeof res->error, "%s", err);
            goto fail;
        }
        x->depth_u_mvp = gl.GetUniformLocation(x->depth_prog, "u_mvp");
    }
    if (open_levels(x, &p, res) != 0)
        goto fail;
    if (c->opts.lod_mode == NPR_LOD_PATH) /* the frames' levels, untimed */
        level_of(x, path_frames(c) - 1);
    npr_cell_plan_release(&p); /* the context holds its entries now */
    for (int k = 0; k < NPR_CELL_SLOTS; k++)
        x->has_cpu_stage |= c->variant[k] && c->variant[k]->cpu;
    npr_cell_note_bytes(x, res);
    gl.Finish();
    GLenum glerr = gl.GetError();
    if (glerr != GL_NO_ERROR) {
        snprintf(res->error, sizeof res->error, "GL error 0x%x during setup",
                 glerr);
        npr_cell_close(x);
        return NULL;
    }
    res->setup_ms = npr_now_ms() - t0;
    return x;
fail:
    npr_cell_plan_release(&p);
    npr_cell_close(x);
    return NULL;
}

/* The light for view v, as a unit vector towards the light in object
 * space: light_azimuth= and light_elevation= in the frame of light=, the
 * viewer's (light=camera: x to the right, y up, z towards the viewer) or
 * the world's. */
static void light_for_view(const npr_cell *c, const npr_view *v,
                           float light[3])
{
    const double deg = 3.14159265358979323846 / 180.0;
    double az = c->opts.light_azimuth * deg;
    double el = c->opts.light_elevation * deg;
    vec3 l0 = {(float)(cos(el) * sin(az)), (float)sin(el),
               (float)(cos(el) * cos(az))};
    glm_vec3_normalize(l0);
    if (c->opts.light != NPR_LIGHT_CAMERA) { /* world, object: the same here */
        glm_vec3_copy(l0, light);
        return;
    }
    /* View to object space: the transpose of the view's rotation. */
    mat4 view;
    mat3 rot, inv;
    glm_mat4_copy((vec4 *)v->view, view); /* cglm takes no const */
    glm_mat4_pick3(view, rot);
    glm_mat3_transpose_to(rot, inv);
    glm_mat3_mulv(inv, l0, light);
    glm_vec3_normalize(light);
}

void npr_cell_light(const npr_cell *c, int frame, float light[3])
{
    npr_view v;
    npr_camera cam = npr_cell_camera(c);
    npr_camera_eval(&cam, frame, 1.0, c->opts.projection, &v);
    light_for_view(c, &v, light);
}

void npr_cell_frame_info(const npr_cell_ctx *x, int frame, npr_frame *f)
{
    const npr_cell *c = x->cell;
    npr_view v;
    npr_camera cam = npr_cell_camera(c);
    npr_camera_eval_planes(&cam, frame,
                           (double)x->target.width / x->target.height,
                           c->opts.projection, c->opts.near, c->opts.far,
                           &v);
    f->index = frame;
    f->unfaded = 0;
    f->ortho = c->opts.projection;
    f->width = x->target.width;
    f->height = x->target.height;
    glm_mat4_copy(v.view, f->view);
    glm_mat4_copy(v.proj, f->proj);
    glm_mat4_mul(v.proj, v.view, f->mvp);
    glm_vec3_copy(v.eye, f->eye);
    light_for_view(c, &v, f->light);
}

static void apply_level_state(const cell_level *lv)
{
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    if (lv->cull) {
        gl.Enable(GL_CULL_FACE);
        gl.CullFace(GL_BACK);
        gl.FrontFace(lv->front_face);
    } else {
        gl.Disable(GL_CULL_FACE);
    }
}

void npr_cell_apply_state(const npr_cell_ctx *x)
{
    apply_level_state(x->full);
}

static void depth_pass(const npr_cell_ctx *x, const npr_frame *f,
                       const cell_level *lv)
{
    gl.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    gl.UseProgram(x->depth_prog);
    gl.UniformMatrix4fv(x->depth_u_mvp, 1, GL_FALSE, (const GLfloat *)f->mvp);
    npr_gpu_mesh_draw(&lv->gpu);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

void npr_cell_depth_pass(const npr_cell_ctx *x, const npr_frame *f)
{
    depth_pass(x, f, x->lv);
}

int npr_cell_hides_lines(const npr_cell_ctx *x)
{
    const npr_cell *c = x->cell;
    return c->variant[NPR_KIND_LINES] &&
           (c->opts.faces == NPR_FACES_OFF || c->variant[NPR_KIND_SHADE]);
}

void npr_cell_draw_surface(npr_cell_ctx *x, const npr_frame *f,
                           npr_surface_mode mode)
{
    const npr_cell *c = x->cell;
    const npr_variant *shade = c->variant[NPR_KIND_SHADE];
    int lines = c->variant[NPR_KIND_LINES] != NULL;
    const cell_level *lv = mode == NPR_SURFACE_FULL_DEPTH ? x->full : x->lv;
    apply_level_state(lv);
    if (lines) { /* the hidden-line offset (algorithms/lines.h) */
        gl.Enable(GL_POLYGON_OFFSET_FILL);
        gl.PolygonOffset(1.0f, 1.0f);
    }
    if (lines && (mode != NPR_SURFACE_SHADED ||
                  c->opts.faces == NPR_FACES_OFF)) {
        if (npr_cell_hides_lines(x))
            depth_pass(x, f, lv);
    } else if (shade) {
        shade->draw(lv->state[NPR_KIND_SHADE], f);
    }
    if (lines)
        gl.Disable(GL_POLYGON_OFFSET_FILL);
}

/* lod=path: the level of `frame`, by the rule and its hysteresis from
 * frame 0 on (harness/lod.h), remembered so that it depends on the frame
 * alone, as the camera does: the capture pass replays what was timed. */
static cell_level *level_of(npr_cell_ctx *x, int frame)
{
    if (x->cell->opts.lod_mode != NPR_LOD_PATH || frame < 0)
        return &x->levels[0];
    size_t want = (size_t)frame + 1;
    if (want > x->path_cap) {
        size_t cap = want > 2 * x->path_cap ? want : 2 * x->path_cap;
        unsigned char *grown = realloc(x->path_slot, cap);
        if (!grown)
            return x->lv; /* no memory: the level stays */
        x->path_slot = grown;
        x->path_cap = cap;
    }
    for (size_t i = x->path_known; i < want; i++) {
        int prev = i ? x->levels[x->path_slot[i - 1]].k : -1;
        int k = npr_lod_path_step(&x->rule, prev,
                                  npr_cell_path_distance(x->cell, (int)i));
        int slot = k - x->levels[0].k;
        slot = slot < 0 ? 0 : slot >= x->level_count ? x->level_count - 1
                                                     : slot;
        x->path_slot[i] = (unsigned char)slot;
    }
    x->path_known = want > x->path_known ? want : x->path_known;
    return &x->levels[x->path_slot[frame]];
}

/* The frame f into target t: the variants' CPU stages (timed on their own
 * into *cpu_ms when it is not NULL), then the clear, the surface and the
 * lines. */
static void frame(npr_cell_ctx *x, const npr_frame *fp, npr_target *t,
                  double *cpu_ms)
{
    const npr_cell *c = x->cell;
    npr_frame f = *fp;
    double t0 = npr_now_ms();
    x->lv = level_of(x, f.index);
    for (int k = 0; k < NPR_CELL_SLOTS; k++)
        if (c->variant[k] && c->variant[k]->cpu)
            c->variant[k]->cpu(x->lv->state[k], &f);
    if (cpu_ms)
        *cpu_ms = npr_now_ms() - t0;
    npr_target_bind(t);
    gl.ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    gl.ClearDepth(1.0);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    npr_cell_draw_surface(x, &f, NPR_SURFACE_SHADED);
    /* the line variants in the order lines= gives them */
    for (int k = NPR_KIND_LINES; k < NPR_CELL_SLOTS; k++)
        if (c->variant[k])
            c->variant[k]->draw(x->lv->state[k], &f);
}

void npr_cell_frame(npr_cell_ctx *x, int index)
{
    npr_cell_frame_into(x, index, &x->target);
}

void npr_cell_frame_into(npr_cell_ctx *x, int index, npr_target *t)
{
    npr_frame f;
    npr_cell_frame_info(x, index, &f);
    frame(x, &f, t, NULL);
}

void npr_cell_sync(npr_cell_ctx *x)
{
    if (x->cell->opts.sync == NPR_SYNC_FINISH) {
        gl.Finish();
        return;
    }
    GLsync s = gl.FenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
    while (gl.ClientWaitSync(s, GL_SYNC_FLUSH_COMMANDS_BIT,
                             1000000000ull) == GL_TIMEOUT_EXPIRED)
        ;
    gl.DeleteSync(s);
}

void npr_cell_read_rgba(npr_cell_ctx *x, unsigned char *rgba)
{
    npr_target_read_rgba(&x->target, rgba);
}

void npr_cell_read_depth(npr_cell_ctx *x, float *depth)
{
    npr_target_read_depth(&x->target, depth);
}

const npr_cell *npr_cell_of(const npr_cell_ctx *x) { return x->cell; }
int npr_cell_width(const npr_cell_ctx *x) { return x->target.width; }
int npr_cell_height(const npr_cell_ctx *x) { return x->target.height; }
const npr_gpu_mesh *npr_cell_gpu_mesh(const npr_cell_ctx *x)
{
    return &x->full->gpu;
}
const npr_mesh *npr_cell_mesh(const npr_cell_ctx *x)
{
    return &x->full->entry->mesh;
}
const npr_adjacency *npr_cell_adjacency(const npr_cell_ctx *x)
{
    return npr_derived_find(&x->full->entry->derived, NPR_ITEM_adjacency, 0);
}

int npr_cell_scene(npr_cell_ctx *x, const npr_variant *v,
                   const npr_value *params, npr_scene *out,
                   npr_cell_result *res)
{
    const npr_cell *c = x->cell;
    if (npr_model_cache_scene(x->full->entry, v, params, &x->full->gpu, out,
                              res) != 0)
        return -1;
    out->width = c->opts.width;
    out->height = c->opts.height;
    out->seed = c->opts.seed;
    return 0;
}

void npr_cell_scene_release(npr_cell_ctx *x, npr_scene *s)
{
    npr_model_cache_scene_release(x->full->entry, s);
}

const void *npr_cell_item(npr_cell_ctx *x, npr_item_id id, double param,
                          npr_cell_result *res)
{
    return npr_model_cache_item(x->full->entry, id, param, res);
}

void npr_cell_item_release(npr_cell_ctx *x, npr_item_id id, double param)
{
    npr_model_cache_item_release(x->full->entry, id, param);
}
int npr_cell_simplifies(const npr_cell_ctx *x)
{
    return x->full == &x->own_full;
}
int npr_cell_level(const npr_cell_ctx *x) { return x->lv->k; }
void *npr_cell_state(const npr_cell_ctx *x, int slot)
{
    return slot >= 0 && slot < NPR_CELL_SLOTS ? x->lv->state[slot] : NULL;
}
void npr_cell_bind_target(npr_cell_ctx *x) { npr_target_bind(&x->target); }

static void level_close(const npr_cell *c, cell_level *lv)
{
    for (int k = 0; k < NPR_CELL_SLOTS; k++) {
        if (lv->state[k])
            c->variant[k]->teardown(lv->state[k]);
        if (lv->scene[k].variant)
            npr_model_cache_scene_release(lv->entry, &lv->scene[k]);
    }
    npr_gpu_mesh_destroy(&lv->gpu);
    npr_model_cache_release(lv->entry);
}

void npr_cell_close(npr_cell_ctx *x)
{
    if (!x)
        return;
    for (int i = 0; i < x->level_count; i++)
        level_close(x->cell, &x->levels[i]);
    if (npr_cell_simplifies(x))
        level_close(x->cell, &x->own_full);
    if (x->queries[0] && gl.DeleteQueries)
        gl.DeleteQueries(GPU_QUERIES, x->queries);
    if (x->depth_prog)
        gl.DeleteProgram(x->depth_prog);
    npr_target_destroy(&x->target);
    free(x->path_slot);
    free(x);
}

/* What the cell's line variants report of the last frame: into *tested
 * the fractions of edges (or faces) they examined, added up, into *drawn
 * and *segments the edges and segments drawn by those that know them (-1
 * when none does). Returns 1 when some variant examined any. */
static int lines_report(const npr_cell_ctx *x, double *tested, long *drawn,
                        long *segments)
{
    int examined = 0;
    double sum = 0.0;
    long edges = -1, segs = -1;
    for (int k = NPR_KIND_LINES; k < NPR_CELL_SLOTS; k++) {
        const npr_variant *v = x->cell->variant[k];
        if (!v || !v->report)
            continue;
        npr_line_report r = {.tested = -1.0};
        v->report(x->lv->state[k], &r);
        if (r.tested >= 0.0) {
            sum += r.tested;
            examined = 1;
        }
        if (r.edges)
            edges = (edges < 0 ? 0 : edges) + (long)r.count;
        if (r.segments)
            segs = (segs < 0 ? 0 : segs) + (long)r.segment_count;
    }
    *tested = sum;
    *drawn = edges;
    *segments = segs;
    return examined;
}

/* One timed frame: the variant's work and its sync, and the GPU time of
 * the frame's draws where timer queries mean something. */
static double timed_frame(npr_cell_ctx *x, int index, npr_cell_result *res)
{
    GLuint q = 0;
    if (!x->software) {
        if (!x->queries[0])
            gl.GenQueries(GPU_QUERIES, x->queries);
        /* A ring, so that no query is reused while it may be in flight
         * (sync=fence returns before every query has landed). */
        q = x->queries[x->next_query++ % GPU_QUERIES];
        gl.BeginQuery(GL_TIME_ELAPSED, q);
    }
    /* The camera and light are the harness's work: outside the clock. */
    npr_frame f;
    npr_cell_frame_info(x, index, &f);
    double t0 = npr_now_ms(), cpu_ms = 0.0;
    frame(x, &f, &x->target, &cpu_ms);
    if (q)
        gl.EndQuery(GL_TIME_ELAPSED);
    npr_cell_sync(x);
    double ms = npr_now_ms() - t0;
    if (q) { /* after the clock stopped: reading the query is not timed */
        GLuint64 ns = 0;
        gl.GetQueryObjectui64v(q, GL_QUERY_RESULT, &ns);
        res->gpu_ms_sum += (double)ns / 1e6;
        res->gpu_frames++;
    }
    if (x->has_cpu_stage) {
        res->cpu_ms_sum += cpu_ms;
        res->cpu_frames++;
    }
    res->faces_sum += x->lv->entry->mesh.face_count;
    res->faces_frames++;
    /* edges_tested over the frames cpu_ms is timed on. (The capture pass
     * replays a few frames from a fresh start, where a search that carries
     * state, like silhouette.randomized, tests every edge on the first.) */
    double tested;
    long drawn, segments;
    if (lines_report(x, &tested, &drawn, &segments)) {
        res->tested_sum += tested;
        res->tested_frames++;
    }
    return ms;
}

void npr_cell_note_bytes(const npr_cell_ctx *x, npr_cell_result *res)
{
    /* Every level's mesh and variants' buffers, and the full mesh the
     * capture pass draws when the cell draws another. */
    size_t gpu = target_bytes(&x->target), tex = 0;
    if (npr_cell_simplifies(x))
        gpu += x->own_full.gpu.bytes;
    for (int i = 0; i < x->level_count; i++) {
        const cell_level *lv = &x->levels[i];
        gpu += lv->gpu.bytes;
        for (int k = 0; k < NPR_CELL_SLOTS; k++) {
            const npr_variant *v = x->cell->variant[k];
            if (v && v->gpu_bytes)
                gpu += v->gpu_bytes(lv->state[k]);
            if (v && v->texture_bytes)
                tex += v->texture_bytes(lv->state[k]);
        }
    }
    if (gpu > res->gpu_bytes)
        res->gpu_bytes = gpu;
    if (tex > res->tex_bytes)
        res->tex_bytes = tex;
}

int npr_cell_run_rep(npr_cell_ctx *x, int rep, npr_cell_result *res)
{
    const npr_cell *c = x->cell;
    int frames = c->opts.frames;
    int warmup = c->opts.warmup;
    double duration_ms = c->opts.duration * 1e3;
    size_t cap = duration_ms > 0 ? 1024 : (size_t)frames;
    double *ms = malloc(cap * sizeof *ms);
    if (!ms) {
        snprintf(res->error, sizeof res->error, "out of memory for %zu frame "
                 "times", cap);
        return -1;
    }
    for (int i = 0; i < warmup; i++) {
        npr_cell_frame(x, i);
        npr_cell_sync(x);
    }
    double total = 0.0;
    size_t n = 0;
    for (;;) {
        if (duration_ms > 0 ? total >= duration_ms : n == (size_t)frames)
            break;
        if (n == cap) {
            double *grown = realloc(ms, 2 * cap * sizeof *ms);
            if (!grown) {
                free(ms);
                snprintf(res->error, sizeof res->error, "out of memory for "
                         "frame times");
                return -1;
            }
            ms = grown;
            cap *= 2;
        }
        ms[n] = timed_frame(x, (int)n, res);
        total += ms[n];
        n++;
    }
    GLenum glerr = gl.GetError();
    if (glerr != GL_NO_ERROR) {
        free(ms);
        snprintf(res->error, sizeof res->error, "GL error 0x%x while drawing",
                 glerr);
        return -1;
    }
    free(res->rep_ms[rep]);
    res->rep_ms[rep] = ms;
    res->rep_frames[rep] = (int)n;
    res->rep_fps[rep] = total > 0.0 ? (double)n / (total / 1e3) : 0.0;
    npr_cell_note_bytes(x, res);
    return 0;
}

void npr_cell_time(npr_runner *r, const npr_cell *c, npr_cell_result *res,
                   npr_progress_fn progress, void *user)
{
    memset(res, 0, sizeof *res);
    res->status = NPR_CELL_ERROR;
    if (npr_cell_result_init(res, c) != 0)
        return;
    npr_cell_ctx *x = npr_cell_open(r, c, res);
    if (!x)
        return;
    for (int rep = 0; rep < res->repeats; rep++) {
        if (npr_cell_run_rep(x, rep, res) != 0) {
            npr_cell_close(x);
            return;
        }
        if (progress)
            progress(user, rep + 1, res->repeats);
    }
    npr_cell_close(x);
    npr_cell_result_finish(c, res);
}

/* ---- for nprbench view (runner.h) ------------------------------------- */

double npr_cell_time_frame(npr_cell_ctx *x, int index, npr_cell_result *res)
{
    return timed_frame(x, index, res);
}

void npr_runner_forget_failed(npr_runner *r)
{
    npr_model_cache_forget_failed(&r->models);
}

unsigned npr_cell_color_fbo(npr_cell_ctx *x)
{
    npr_target *t = &x->target;
    if (!t->resolve_fbo)
        return t->fbo;
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, t->fbo);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, t->resolve_fbo);
    gl.BlitFramebuffer(0, 0, t->width, t->height, 0, 0, t->width, t->height,
                       GL_COLOR_BUFFER_BIT, GL_NEAREST);
    return t->resolve_fbo;
}

uint32_t npr_cell_crease_count(const npr_cell_ctx *x)
{
    return x->lv->scene[NPR_KIND_LINES].crease_count;
}

long npr_cell_lines_drawn(const npr_cell_ctx *x, long *segments)
{
    double tested;
    long drawn;
    lines_report(x, &tested, &drawn, segments);
    return drawn;
}
