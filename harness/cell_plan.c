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
    for (int k = 0; k < NPR_KIND_COUNT; k++)
        if (c->variant[k])
            needs |= c->variant[k]->needs;
    if (c->variant[NPR_KIND_LINES] &&
        (c->opts.faces == NPR_FACES_OFF || c->variant[NPR_KIND_SHADE]))
        needs |= NPR_NEED_GPU_MESH;
    return needs;
}

/* What the capture pass needs of the full model: it draws it itself
 * (positions, depth, a tone image, the reference), and scores lines
 * against its exact edge set. */
static unsigned capture_needs(const npr_cell *c)
{
    if (c->opts.captures <= 0)
        return 0;
    unsigned needs = NPR_NEED_GPU_MESH;
    if (c->variant[NPR_KIND_LINES])
        needs |= NPR_NEED_ADJACENCY | NPR_NEED_FACE_NORMALS;
    return needs;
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
    double lo, hi;
    npr_camera cam = npr_cell_camera(c);
    npr_camera_distance_range(&cam, &lo, &hi);
    int fine = npr_lod_level_at(&p->rule, lo);
    int coarse = c->opts.lod_mode == NPR_LOD_PATH
                     ? npr_lod_level_at(&p->rule, hi)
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
static double error_px(const npr_cell *c, const cell_plan *p, double lo)
{
    int ortho = c->opts.projection, h = c->opts.height;
    const model_entry *coarse = p->level[0];
    if (c->opts.lod_mode != NPR_LOD_PATH)
        return coarse->lod_error * coarse->extent /
               npr_lod_pixel_units(ortho, lo, h);
    int frames = c->opts.duration > 0 ? 3600 : c->opts.frames;
    double most = 0.0;
    for (int f = 0, k = -1; f < frames; f++) {
        double d = npr_cell_path_distance(c, f);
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
    double lo, hi;
    npr_camera cam = npr_cell_camera(c);
    npr_camera_distance_range(&cam, &lo, &hi);
    res->lod_hausdorff = p->level[0] == p->full ? 0.0
                         : p->level[0]->has_hausdorff ? p->level[0]->hausdorff
                                                      : NAN;
    res->lod_error = p->level[0]->lod_error;
    res->lod_units = res->lod_error * p->level[0]->extent;
    res->lod_px = error_px(c, p, lo);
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
    if (get_entries(mc, c, res, p) != 0) {
        npr_cell_plan_release(p);
        return -1;
    }
    for (int i = 0; i < p->count; i++)
        if (npr_model_cache_build(p->level[i],
                                  npr_cell_plan_needs(c, p, p->level[i]),
                                  res) != 0)
            goto oom;
    if (npr_cell_plan_simplifies(p) &&
        npr_model_cache_build(p->full, npr_cell_plan_needs(c, p, p->full),
                              res) != 0)
        goto oom;
    measure_hausdorff(p, res);
    fill_result(c, p, res);
    return 0;
oom:
    snprintf(res->error, sizeof res->error, "%s: out of memory building "
             "derived data", p->full->name);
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
