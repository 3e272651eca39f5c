#include "cell_plan.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "camera.h"

/* What the cell's variants need of the mesh they draw. Line cells draw it
 * into depth alone to hide lines (faces=off, and the capture pass's line
 * masks). */
static unsigned variant_needs(const npr_cell *c)
{
    unsigned needs = 0;
    for (int k = 0; k < NPR_CELL_SLOTS; k++)
        if (c->variant[k])
            needs |= c->variant[k]->needs;
    if (c->variant[NPR_KIND_LINES] &&
        (c->opts.faces == NPR_FACES_OFF || c->variant[NPR_KIND_SHADE]))
        needs |= NPR_NEED_GPU_MESH;
    return needs;
}

/* The reference variant of slot k's variant with the parameters it
 * shares with it, for the capture pass, or NULL (none, or the cell is not
 * captured). */
static const npr_variant *reference_of(const npr_cell *c, int k,
                                       npr_value *params)
{
    const npr_variant *v = c->variant[k];
    if (c->opts.captures <= 0 || !v)
        return NULL;
    const npr_variant *ref = npr_variant_reference_at(v, c->params[k]);
    char err[256];
    if (!ref || npr_variant_shared_params(v, c->params[k], ref, params, err,
                                          sizeof err) != 0)
        return NULL; /* the capture pass reports it */
    return ref;
}

/* What the capture pass needs of the full model: it draws it itself
 * (positions, depth, a tone image), and sets up the references of the
 * cell's variants on it. */
static unsigned capture_needs(const npr_cell *c)
{
    if (c->opts.captures <= 0)
        return 0;
    unsigned needs = NPR_NEED_GPU_MESH;
    npr_value params[NPR_MAX_PARAMS];
    for (int k = 0; k < NPR_CELL_SLOTS; k++) {
        const npr_variant *ref = reference_of(c, k, params);
        if (ref)
            needs |= ref->needs;
    }
    return needs;
}

/* Adds variant v's parametrised items, at its values, to n. */
static void add_param_items(npr_item_needs *n, const npr_variant *v,
                            const npr_value *params)
{
    unsigned bits = npr_derived_closure(v->needs);
    for (int id = 0; id < NPR_ITEM_COUNT; id++) {
        const char *name = npr_derived_items[id]->param;
        if (!(bits & (1u << id)) || !name ||
            n->count == NPR_ITEM_NEEDS_MAX)
            continue;
        double value = npr_variant_param(v, params, name)->f;
        int known = 0;
        for (int i = 0; i < n->count; i++)
            known |= n->param[i].id == id && n->param[i].value == value;
        if (!known)
            n->param[n->count++] = (npr_item_param){id, value};
    }
}

/* What entry e of the plan is built with: the items without a parameter
 * (and the GPU mesh's normals) of npr_cell_plan_needs, then each
 * variant's parametrised ones on a level drawn, and on the full model
 * each reference's, at their values. */
static void entry_needs(const npr_cell *c, const cell_plan *p,
                        const model_entry *e, npr_item_needs *n)
{
    memset(n, 0, sizeof *n);
    n->bits = npr_cell_plan_needs(c, p, e);
    int drawn = 0;
    for (int i = 0; i < p->count; i++)
        drawn |= p->level[i] == e;
    for (int k = 0; k < NPR_CELL_SLOTS; k++) {
        if (drawn && c->variant[k])
            add_param_items(n, c->variant[k], c->params[k]);
        npr_value params[NPR_MAX_PARAMS];
        const npr_variant *ref = e == p->full ? reference_of(c, k, params)
                                              : NULL;
        if (ref)
            add_param_items(n, ref, params);
    }
}

double npr_cell_path_distance(const npr_cell *c, int frame)
{
    npr_camera cam = npr_cell_camera(c);
    npr_pose pose;
    npr_camera_pose(&cam, frame, &pose);
    return pose.distance;
}

static int hold(model_entry *e, npr_cell_result *res)
{
    if (!e) {
        snprintf(res->error, sizeof res->error, "the model cache is full: "
                 "all %d models are held by open cells", MAX_MODELS);
        return -1;
    }
    if (e->failed) {
        snprintf(res->error, sizeof res->error, "%s", e->error);
        return -1;
    }
    npr_model_cache_hold(e);
    return 0;
}

/* The chain levels the cell draws into p->k: one for lod=auto, the range
 * its path can reach for lod=path (finest kept). */
static void choose_levels(const npr_cell *c, cell_plan *p)
{
    int fine = npr_lod_level_at(&p->rule, p->near);
    int coarse = c->opts.lod_mode == NPR_LOD_PATH
                     ? npr_lod_level_at(&p->rule, p->far)
                     : fine;
    if (fine - coarse + 1 > MAX_CELL_LEVELS)
        coarse = fine - MAX_CELL_LEVELS + 1;
    p->count = fine - coarse + 1;
    for (int i = 0; i < p->count; i++)
        p->k[i] = coarse + i;
}

/* The entries: the full model, then the levels built from it. */
static int get_entries(npr_model_cache *mc, const npr_cell *c,
                       npr_cell_result *res, cell_plan *p)
{
    if (c->opts.lod_mode == NPR_LOD_FRACTION) {
        model_entry *e = npr_model_cache_get(mc, c, c->opts.lod, res);
        if (hold(e, res) != 0)
            return -1;
        p->count = 1;
        p->k[0] = -1;
        p->level[0] = p->full = e;
        if (c->opts.lod >= 1.0 || c->opts.captures <= 0)
            return 0;
        e = npr_model_cache_get(mc, c, 1.0, res);
        if (hold(e, res) != 0)
            return -1;
        p->full = e;
        return 0;
    }
    model_entry *full = npr_model_cache_get(mc, c, 1.0, res);
    if (hold(full, res) != 0)
        return -1;
    p->full = full;
    p->rule = (npr_lod_rule){.lod_px = c->opts.lod_px,
                             .ortho = c->opts.projection,
                             .height = c->opts.height,
                             .extent = p->full->extent};
    choose_levels(c, p);
    int count = p->count;
    p->count = 0; /* the levels held so far, for npr_cell_plan_release */
    for (int i = 0; i < count; i++) {
        model_entry *e = npr_model_cache_level(mc, full, p->k[i], res);
        if (e != full && hold(e, res) != 0)
            return -1;
        p->level[p->count++] = e;
    }
    return 0;
}

/* The most pixels the reached error of the levels drawn spans along the
 * path: at the nearest distance for one level, frame by frame through
 * the timed frames for lod=path (as npr_cell_frame picks them). */
static double error_px(const npr_cell *c, const cell_plan *p)
{
    double lo = p->near;
    int ortho = c->opts.projection, h = c->opts.height;
    const model_entry *coarse = p->level[0];
    if (c->opts.lod_mode != NPR_LOD_PATH)
        return coarse->lod_error * coarse->extent /
               npr_lod_pixel_units(ortho, lo, h);
    int frames = c->opts.duration > 0 ? 3600 : c->opts.frames;
    double most = 0.0;
    for (int f = 0, k = -1; f < frames; f++) {
        npr_pose pose;
        npr_camera_pose(&p->camera, f, &pose);
        double d = pose.distance;
        k = npr_lod_path_step(&p->rule, k, d);
        int slot = k - p->k[0] < 0 ? 0 : k - p->k[0];
        const model_entry *e = p->level[slot];
        double px = e->lod_error * e->extent /
                    npr_lod_pixel_units(ortho, d, h);
        most = px > most ? px : most;
    }
    return most;
}

/* The sampled Hausdorff distance of the coarsest level drawn to the full
 * model (measured once per level by the model cache). */
static void measure_hausdorff(cell_plan *p, npr_cell_result *res)
{
    if (p->level[0] != p->full)
        npr_model_cache_hausdorff(p->level[0], p->full, res);
}

/* res's model fields, of the finest level drawn, and its lod fields. */
static void fill_result(const npr_cell *c, const cell_plan *p,
                        npr_cell_result *res)
{
    const model_entry *e = p->level[p->count - 1];
    res->loaded = 1;
    res->vertices = e->mesh.vertex_count;
    res->faces = e->mesh.face_count;
    res->stats = e->mesh.stats;
    res->model_scale = e->mesh.model_scale;
    res->model_source = p->full->mesh.source;
    res->cull = e->mesh.stats.closed && e->mesh.stats.oriented;
    res->has_lod = c->opts.lod_mode != NPR_LOD_FRACTION || c->opts.lod < 1.0;
    if (!res->has_lod)
        return;
    res->lod_hausdorff = p->level[0] == p->full ? 0.0
                         : p->level[0]->has_hausdorff ? p->level[0]->hausdorff
                                                      : NAN;
    res->lod_error = p->level[0]->lod_error;
    res->lod_units = res->lod_error * p->level[0]->extent;
    res->lod_px = error_px(c, p);
    res->lod_ms = 0.0;
    size_t used = 0;
    res->lod_levels[0] = '\0';
    for (int i = 0; i < p->count; i++) {
        res->lod_ms += p->level[i]->lod_ms;
        if (used < sizeof res->lod_levels)
            used += (size_t)snprintf(res->lod_levels + used,
                                     sizeof res->lod_levels - used, "%s%u",
                                     i ? ";" : "",
                                     p->level[i]->mesh.face_count);
    }
}

unsigned npr_cell_plan_needs(const npr_cell *c, const cell_plan *p,
                             const model_entry *e)
{
    int drawn = 0;
    for (int i = 0; i < p->count; i++)
        drawn |= p->level[i] == e;
    return (drawn ? variant_needs(c) : 0) |
           (e == p->full ? capture_needs(c) : 0);
}

int npr_cell_plan_make(npr_model_cache *mc, const npr_cell *c,
                       npr_cell_result *res, cell_plan *p)
{
    memset(p, 0, sizeof *p);
    /* the path's camera and its range of distances, once */
    p->camera = npr_cell_camera(c);
    npr_camera_distance_range(&p->camera, &p->near, &p->far);
    if (get_entries(mc, c, res, p) != 0) {
        npr_cell_plan_release(p);
        return -1;
    }
    /* what each entry needs, then one build of it */
    for (int i = 0; i <= p->count; i++) {
        model_entry *e = i < p->count ? p->level[i] : p->full;
        if (i == p->count && !npr_cell_plan_simplifies(p))
            break; /* the full model is one of the levels */
        npr_item_needs needs;
        entry_needs(c, p, e, &needs);
        if (npr_model_cache_build(e, &needs, res) != 0)
            goto fail;
    }
    measure_hausdorff(p, res);
    fill_result(c, p, res);
    return 0;
fail:
    npr_cell_plan_release(p);
    return -1;
}

/* Each entry was held once: the levels, and the full model. */
void npr_cell_plan_release(cell_plan *p)
{
    for (int i = 0; i < p->count; i++)
        if (p->level[i] != p->full)
            npr_model_cache_release(p->level[i]);
    if (p->full)
        npr_model_cache_release(p->full);
    memset(p, 0, sizeof *p);
}

int npr_cell_plan_simplifies(const cell_plan *p)
{
    for (int i = 0; i < p->count; i++)
        if (p->level[i] == p->full)
            return 0;
    return 1;
}
