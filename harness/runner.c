#include "runner.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cglm/cglm.h>

#include "backend.h"
#include "gl.h"
#include "mesh_gl.h"
#include "model.h"
#include "variant.h"

enum { MAX_MODELS = 64 };

/* A crease set built for one threshold. */
typedef struct crease_set {
    double degrees;
    uint32_t *edges;
    uint32_t count;
} crease_set;

enum { MAX_CREASE_SETS = 8 };

/* A loaded model, as drawn (after level of detail and vertex order), and
 * the derived data built for it so far. */
typedef struct model_entry {
    char name[NPR_VALUE_TEXT_MAX];
    long opt;   /* the cell's opt= index: cache order or the file's */
    double lod; /* the cell's lod= ratio */
    npr_mesh mesh;
    double lod_error;
    int failed;
    char error[1024];
    float *face_normals;
    npr_adjacency adjacency;
    int has_adjacency;
    crease_set creases[MAX_CREASE_SETS];
    int crease_sets;
} model_entry;

struct npr_runner {
    npr_backend backend;
    int backend_open;
    npr_backend_kind backend_kind;
    char backend_error[1024]; /* why backend_kind could not start */
    model_entry models[MAX_MODELS];
    int model_count;
};

struct npr_cell_ctx {
    const npr_cell *cell;
    npr_runner *runner;
    npr_mesh *mesh;
    npr_gpu_mesh gpu;
    npr_target target;
    void *state[NPR_KIND_COUNT];
    int cull;
    GLenum front_face;
};

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static void entry_free(model_entry *e)
{
    npr_mesh_free(&e->mesh);
    free(e->face_normals);
    npr_adjacency_free(&e->adjacency);
    for (int i = 0; i < e->crease_sets; i++)
        free(e->creases[i].edges);
    memset(e, 0, sizeof *e);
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
    for (int i = 0; i < r->model_count; i++)
        entry_free(&r->models[i]);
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

static void add_built(npr_cell_result *res, const char *what)
{
    size_t n = strlen(res->built);
    snprintf(res->built + n, sizeof res->built - n, "%s%s", n ? "," : "",
             what);
}

/* Loads the cell's model into e: read, weld, normalise, level of detail,
 * topology, vertex order. Load time and the preparation steps go to res. */
static void load_entry(model_entry *e, const npr_cell *c,
                       npr_cell_result *res)
{
    const char *name = c->key[NPR_KEY_MODEL].text;
    double t0 = now_ms();
    if (npr_model_load(name, &e->mesh, e->error, sizeof e->error) != 0) {
        e->failed = 1;
        res->load_ms = now_ms() - t0;
        return;
    }
    res->load_ms = now_ms() - t0;
    int oom = 0;
    if (e->lod < 1.0) {
        t0 = now_ms();
        oom |= npr_mesh_simplify(&e->mesh, e->lod, &e->lod_error) != 0;
        res->prep_ms += now_ms() - t0;
        add_built(res, "lod");
    }
    /* Statistics and the culling decision: always, on the mesh as drawn. */
    t0 = now_ms();
    oom |= npr_mesh_topology(&e->mesh) != 0;
    res->load_ms += now_ms() - t0;
    if (!oom && e->mesh.stats.degenerate_faces == e->mesh.face_count) {
        snprintf(e->error, sizeof e->error, "%s: all %u faces are degenerate "
                 "(zero area): nothing to draw", name, e->mesh.face_count);
        e->failed = 1;
        return;
    }
    if (e->opt == 0) {
        t0 = now_ms();
        oom |= npr_mesh_optimise(&e->mesh) != 0;
        res->prep_ms += now_ms() - t0;
        add_built(res, "cache_order");
    }
    if (oom) {
        snprintf(e->error, sizeof e->error, "%s: out of memory preparing it",
                 name);
        e->failed = 1;
    }
}

/* The crease set of e at `degrees`, built if missing; NULL on OOM. */
static crease_set *get_creases(model_entry *e, double degrees,
                               npr_cell_result *res)
{
    for (int i = 0; i < e->crease_sets; i++)
        if (e->creases[i].degrees == degrees)
            return &e->creases[i];
    if (e->crease_sets == MAX_CREASE_SETS) { /* forget the oldest */
        free(e->creases[0].edges);
        memmove(&e->creases[0], &e->creases[1],
                (MAX_CREASE_SETS - 1) * sizeof e->creases[0]);
        e->crease_sets--;
    }
    crease_set *cs = &e->creases[e->crease_sets];
    double t0 = now_ms();
    if (npr_creases_build(&e->adjacency, e->face_normals, degrees,
                          &cs->edges, &cs->count) != 0)
        return NULL;
    res->prep_ms += now_ms() - t0;
    cs->degrees = degrees;
    e->crease_sets++;
    char what[48];
    snprintf(what, sizeof what, "creases(%g)", degrees);
    add_built(res, what);
    return cs;
}

/* Builds what `needs` asks for and e lacks. Returns 0, or -1 (memory). */
static int build_needs(model_entry *e, unsigned needs, npr_cell_result *res)
{
    if (needs & NPR_NEED_GPU_MESH)
        needs |= NPR_NEED_NORMALS;
    if (needs & NPR_NEED_CREASES)
        needs |= NPR_NEED_ADJACENCY | NPR_NEED_FACE_NORMALS;
    double t0;
    if ((needs & NPR_NEED_NORMALS) && !e->mesh.normals) {
        t0 = now_ms();
        if (npr_mesh_vertex_normals(&e->mesh) != 0)
            return -1;
        res->prep_ms += now_ms() - t0;
        add_built(res, "normals");
    }
    if ((needs & NPR_NEED_FACE_NORMALS) && !e->face_normals) {
        t0 = now_ms();
        e->face_normals = malloc(((size_t)e->mesh.face_count * 3 + 1) *
                                 sizeof(float));
        if (!e->face_normals)
            return -1;
        npr_mesh_face_normals(&e->mesh, e->face_normals);
        res->prep_ms += now_ms() - t0;
        add_built(res, "face_normals");
    }
    if ((needs & NPR_NEED_ADJACENCY) && !e->has_adjacency) {
        t0 = now_ms();
        if (npr_adjacency_build(&e->mesh, &e->adjacency) != 0)
            return -1;
        e->has_adjacency = 1;
        res->prep_ms += now_ms() - t0;
        add_built(res, "adjacency");
    }
    return 0;
}

/* The cell's model entry, loading it if no earlier cell did. */
static model_entry *get_model(npr_runner *r, const npr_cell *c,
                              npr_cell_result *res)
{
    const char *name = c->key[NPR_KEY_MODEL].text;
    long opt = c->key[NPR_KEY_OPT].i;
    double lod = c->key[NPR_KEY_LOD].f;
    for (int i = 0; i < r->model_count; i++) {
        model_entry *e = &r->models[i];
        if (strcmp(e->name, name) == 0 && e->opt == opt && e->lod == lod)
            return e;
    }
    if (r->model_count == MAX_MODELS) { /* evict the oldest */
        entry_free(&r->models[0]);
        memmove(&r->models[0], &r->models[1],
                (MAX_MODELS - 1) * sizeof r->models[0]);
        r->model_count--;
    }
    model_entry *e = &r->models[r->model_count++];
    memset(e, 0, sizeof *e);
    snprintf(e->name, sizeof e->name, "%s", name);
    e->opt = opt;
    e->lod = lod;
    load_entry(e, c, res);
    return e;
}

npr_cell_ctx *npr_cell_open(npr_runner *r, const npr_cell *c,
                            npr_cell_result *res)
{
    unsigned needs = 0;
    for (int k = 0; k < NPR_KIND_COUNT; k++)
        if (c->variant[k])
            needs |= c->variant[k]->needs;

    char err[1024] = "";
    if (use_backend(r, (npr_backend_kind)c->key[NPR_KEY_BACKEND].i, err,
                    sizeof err) != 0) {
        snprintf(res->error, sizeof res->error, "%s", err);
        return NULL;
    }
    snprintf(res->backend, sizeof res->backend, "%s", r->backend.name);
    snprintf(res->gl_vendor, sizeof res->gl_vendor, "%s",
             r->backend.gl_vendor);
    snprintf(res->gl_renderer, sizeof res->gl_renderer, "%s",
             r->backend.gl_renderer);
    snprintf(res->gl_version, sizeof res->gl_version, "%s",
             r->backend.gl_version);

    model_entry *e = get_model(r, c, res);
    if (e->failed) {
        snprintf(res->error, sizeof res->error, "%s", e->error);
        return NULL;
    }
    if (build_needs(e, needs, res) != 0) {
        snprintf(res->error, sizeof res->error, "%s: out of memory building "
                 "derived data", e->name);
        return NULL;
    }
    npr_mesh *mesh = &e->mesh;
    res->loaded = 1;
    res->vertices = mesh->vertex_count;
    res->faces = mesh->face_count;
    res->stats = mesh->stats;
    res->model_scale = mesh->model_scale;
    res->model_source = mesh->source;
    res->lod_error = e->lod_error;

    npr_cell_ctx *x = calloc(1, sizeof *x);
    if (!x) {
        snprintf(res->error, sizeof res->error, "out of memory");
        return NULL;
    }
    x->cell = c;
    x->runner = r;
    x->mesh = mesh;
    /* Culling is only right when every back face is hidden by a front
     * face: a closed mesh whose faces agree on their orientation. */
    x->cull = mesh->stats.closed && mesh->stats.oriented;
    x->front_face = mesh->stats.signed_volume >= 0 ? GL_CCW : GL_CW;
    res->cull = x->cull;

    double t0 = now_ms();
    int w = (int)c->key[NPR_KEY_SIZE].i, h = (int)c->key[NPR_KEY_SIZE].j;
    if (npr_target_create(&x->target, w, h, (int)c->key[NPR_KEY_SAMPLES].i,
                          err, sizeof err) != 0) {
        snprintf(res->error, sizeof res->error, "%s", err);
        free(x);
        return NULL;
    }
    if ((needs & NPR_NEED_GPU_MESH) &&
        npr_gpu_mesh_create(&x->gpu, mesh,
                            (int)c->key[NPR_KEY_SPLIT].i) != 0) {
        snprintf(res->error, sizeof res->error, "out of memory uploading "
                 "the mesh");
        npr_cell_close(x);
        return NULL;
    }
    for (int k = 0; k < NPR_KIND_COUNT; k++) {
        const npr_variant *v = c->variant[k];
        if (!v)
            continue;
        npr_scene scene = {
            .mesh = mesh,
            .gpu = (v->needs & NPR_NEED_GPU_MESH) ? &x->gpu : NULL,
            .face_normals = (v->needs & (NPR_NEED_FACE_NORMALS |
                                         NPR_NEED_CREASES))
                                ? e->face_normals
                                : NULL,
            .adjacency = (v->needs & (NPR_NEED_ADJACENCY | NPR_NEED_CREASES))
                             ? &e->adjacency
                             : NULL,
            .params = c->params[k],
            .width = w,
            .height = h,
            .seed = (unsigned)c->key[NPR_KEY_SEED].i,
        };
        if (v->needs & NPR_NEED_CREASES) {
            double deg = npr_variant_param(v, c->params[k],
                                           v->crease_param)->f;
            crease_set *cs = get_creases(e, deg, res);
            if (!cs) {
                snprintf(res->error, sizeof res->error, "%s: out of memory "
                         "building creases", e->name);
                npr_cell_close(x);
                return NULL;
            }
            scene.creases = cs->edges;
            scene.crease_count = cs->count;
        }
        if (v->setup(&scene, &x->state[k], err, sizeof err) != 0) {
            snprintf(res->error, sizeof res->error, "%s", err);
            npr_cell_close(x);
            return NULL;
        }
    }
    gl.Finish();
    GLenum glerr = gl.GetError();
    if (glerr != GL_NO_ERROR) {
        snprintf(res->error, sizeof res->error, "GL error 0x%x during setup",
                 glerr);
        npr_cell_close(x);
        return NULL;
    }
    res->setup_ms = now_ms() - t0;
    return x;
}

/* The light for view v, as a unit vector towards the light in object
 * space. Above, to the left of and in front of the viewer (light=camera)
 * or of the world's +z axis (world, object): lit from the upper left, as
 * illustrations conventionally are. */
static void light_for_view(const npr_cell *c, const npr_view *v,
                           float light[3])
{
    vec3 l0 = {-0.3f, 0.5f, 1.0f};
    glm_vec3_normalize(l0);
    if (c->key[NPR_KEY_LIGHT].i != 0) { /* world, object: the same here */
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
    npr_camera_eval((npr_camera_path)c->key[NPR_KEY_CAMERA].i,
                    c->key[NPR_KEY_SPEED].f, frame, 1.0, &v);
    light_for_view(c, &v, light);
}

void npr_cell_frame(npr_cell_ctx *x, int frame)
{
    const npr_cell *c = x->cell;
    npr_frame f;
    npr_view v;
    npr_camera_eval((npr_camera_path)c->key[NPR_KEY_CAMERA].i,
                    c->key[NPR_KEY_SPEED].f, frame,
                    (double)x->target.width / x->target.height, &v);
    f.index = frame;
    glm_mat4_copy(v.view, f.view);
    glm_mat4_copy(v.proj, f.proj);
    glm_mat4_mul(v.proj, v.view, f.mvp);
    glm_vec3_copy(v.eye, f.eye);
    light_for_view(c, &v, f.light);

    npr_target_bind(&x->target);
    gl.ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    gl.ClearDepth(1.0);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    if (x->cull) {
        gl.Enable(GL_CULL_FACE);
        gl.CullFace(GL_BACK);
        gl.FrontFace(x->front_face);
    } else {
        gl.Disable(GL_CULL_FACE);
    }
    for (int k = 0; k < NPR_KIND_COUNT; k++)
        if (c->variant[k])
            c->variant[k]->draw(x->state[k], &f);
}

void npr_cell_sync(npr_cell_ctx *x)
{
    if (x->cell->key[NPR_KEY_SYNC].i == 0) {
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

void npr_cell_close(npr_cell_ctx *x)
{
    if (!x)
        return;
    for (int k = 0; k < NPR_KIND_COUNT; k++)
        if (x->state[k])
            x->cell->variant[k]->teardown(x->state[k]);
    npr_gpu_mesh_destroy(&x->gpu);
    npr_target_destroy(&x->target);
    free(x);
}

void npr_cell_time(npr_runner *r, const npr_cell *c, npr_cell_result *res,
                   npr_progress_fn progress, void *user)
{
    memset(res, 0, sizeof *res);
    npr_cell_ctx *x = npr_cell_open(r, c, res);
    if (!x)
        return;
    int frames = (int)c->key[NPR_KEY_FRAMES].i;
    int warmup = (int)c->key[NPR_KEY_WARMUP].i;
    int repeat = (int)c->key[NPR_KEY_REPEAT].i;
    res->frame_ms = malloc((size_t)frames * (size_t)repeat * sizeof(double));
    res->rep_fps = malloc((size_t)repeat * sizeof(double));
    if (!res->frame_ms || !res->rep_fps) {
        snprintf(res->error, sizeof res->error, "out of memory for %d x %d "
                 "frame times", repeat, frames);
        npr_cell_close(x);
        return;
    }
    for (int rep = 0; rep < repeat; rep++) {
        for (int i = 0; i < warmup; i++) {
            npr_cell_frame(x, i);
            npr_cell_sync(x);
        }
        double total = 0.0;
        double *ms = &res->frame_ms[(size_t)rep * (size_t)frames];
        for (int i = 0; i < frames; i++) {
            double t0 = now_ms();
            npr_cell_frame(x, i);
            npr_cell_sync(x);
            ms[i] = now_ms() - t0;
            total += ms[i];
        }
        res->rep_fps[rep] = total > 0.0 ? frames / (total / 1e3) : 0.0;
        if (progress)
            progress(user, rep + 1, repeat);
    }
    res->repeats = repeat;
    res->frame_count = (size_t)frames * (size_t)repeat;
    GLenum glerr = gl.GetError();
    npr_cell_close(x);
    if (glerr != GL_NO_ERROR) {
        snprintf(res->error, sizeof res->error, "GL error 0x%x while drawing",
                 glerr);
        return;
    }
    double *sorted = malloc((size_t)repeat * sizeof *sorted);
    if (!sorted || npr_ft_stats_compute(res->frame_ms, res->frame_count,
                                        &res->ft) != 0) {
        free(sorted);
        snprintf(res->error, sizeof res->error, "out of memory for "
                 "statistics");
        return;
    }
    memcpy(sorted, res->rep_fps, (size_t)repeat * sizeof *sorted);
    res->fps = npr_median(sorted, (size_t)repeat);
    free(sorted);
    res->ok = 1;
}

void npr_cell_result_free(npr_cell_result *res)
{
    free(res->frame_ms);
    free(res->rep_fps);
    res->frame_ms = NULL;
    res->rep_fps = NULL;
}
