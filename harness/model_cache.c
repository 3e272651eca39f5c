#include "model_cache.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clock.h"
#include "lod.h"
#include "mesh_distance.h"
#include "model.h"

static void entry_free(model_entry *e)
{
    npr_derived_free(&e->derived); /* before the mesh some items borrow */
    npr_mesh_free(&e->mesh);
    memset(e, 0, sizeof *e);
}

void npr_model_cache_free(npr_model_cache *mc)
{
    for (int i = 0; i < mc->model_count; i++)
        entry_free(&mc->models[i]);
}

static void add_built(npr_cell_result *res, const char *what)
{
    size_t n = strlen(res->built);
    snprintf(res->built + n, sizeof res->built - n, "%s%s", n ? "," : "",
             what);
}

/* Puts m in the order opt= (npr_opt) asks for; sets *what to the name
 * built.csv gives the step, NULL for the file's order. Returns 0 or -1. */
static int order_for(npr_mesh *m, long opt, const char **what)
{
    *what = NULL;
    if (opt == NPR_OPT_NONE)
        return 0;
    if (opt == NPR_OPT_OVERDRAW) {
        *what = "overdraw_order";
        return npr_mesh_optimise_overdraw(m, 1.05f);
    }
    *what = "cache_order"; /* cache and the packed formats */
    return npr_mesh_optimise(m);
}

npr_gpu_format npr_model_cache_gpu_format(const npr_cell *c)
{
    return c->opts.opt == NPR_OPT_PACKED16 ? NPR_GPU_PACKED16
           : c->opts.opt == NPR_OPT_PACKED ? NPR_GPU_PACKED
                                            : NPR_GPU_FLOAT;
}

/* Loads the cell's model into e: read, weld, normalise, level of detail,
 * topology, vertex order. Load time and the preparation steps go to res. */
static void load_entry(model_entry *e, const npr_cell *c,
                       npr_cell_result *res)
{
    const char *name = c->key[NPR_KEY_MODEL].text;
    double t0 = npr_now_ms();
    if (npr_model_load(name, &e->mesh, e->error, sizeof e->error) != 0) {
        e->failed = 1;
        res->load_ms = npr_now_ms() - t0;
        return;
    }
    res->load_ms = npr_now_ms() - t0;
    /* The probe read the file in a child (npr_isolate_probe_model) and
     * filled the cache that this load read. */
    if (res->model_source && strcmp(res->model_source, "file") == 0)
        e->mesh.source = "file";
    e->extent = npr_mesh_extent(&e->mesh);
    int oom = 0;
    if (e->lod < 1.0) {
        t0 = npr_now_ms();
        oom |= npr_mesh_simplify(&e->mesh, e->lod, &e->lod_error) != 0;
        e->lod_ms = npr_now_ms() - t0;
        res->prep_ms += e->lod_ms;
        add_built(res, "lod");
    }
    /* Statistics and the culling decision: always, on the mesh as drawn. */
    t0 = npr_now_ms();
    oom |= npr_mesh_topology(&e->mesh) != 0;
    res->load_ms += npr_now_ms() - t0;
    if (!oom && e->mesh.stats.degenerate_faces == e->mesh.face_count) {
        snprintf(e->error, sizeof e->error, "%s: all %u faces are degenerate "
                 "(zero area): nothing to draw", name, e->mesh.face_count);
        e->failed = 1;
        return;
    }
    if (!oom) {
        const char *what;
        t0 = npr_now_ms();
        oom |= order_for(&e->mesh, e->opt, &what) != 0;
        res->prep_ms += npr_now_ms() - t0;
        if (what)
            add_built(res, what);
    }
    if (oom) {
        snprintf(e->error, sizeof e->error, "%s: out of memory preparing it",
                 name);
        e->failed = 1;
    }
}

/* One row of built.csv: a derived item the cell built, its time and
 * size. */
static void built_row(void *ctx, const char *name, int has_param,
                      double param, double ms, size_t bytes)
{
    char p[32] = "";
    if (has_param)
        snprintf(p, sizeof p, "%g", param);
    npr_tidy_add_to(ctx, "built.csv", "%s,%s,%.3f,%zu", name, p, ms, bytes);
}

/* The log that building e's derived items writes into res. */
static npr_derived_log log_of(npr_cell_result *res)
{
    return (npr_derived_log){.built = res->built,
                             .built_len = sizeof res->built,
                             .item = built_row, .ctx = res};
}

/* Builds what `needs` asks for and e lacks (the GPU mesh is drawn with
 * normals). Returns 0, or -1 with res->error. */
static int build_needs(model_entry *e, unsigned needs, npr_cell_result *res)
{
    if (needs & NPR_NEED_GPU_MESH)
        needs |= NPR_NEED_NORMALS;
    npr_derived_log log = log_of(res);
    char err[256];
    int rc = npr_derived_build(&e->derived, &e->mesh,
                               needs & ~NPR_NEED_GPU_MESH, &log, err,
                               sizeof err);
    res->prep_ms += log.ms;
    if (rc != 0)
        snprintf(res->error, sizeof res->error, "%s: %s", e->name, err);
    return rc;
}

/* The value of the parameter item `id` takes from variant v. */
static double item_param(const npr_variant *v, const npr_value *params,
                         int id)
{
    const char *name = npr_derived_items[id]->param;
    return name ? npr_variant_param(v, params, name)->f : 0.0;
}

int npr_model_cache_scene(model_entry *e, const npr_variant *v,
                          const npr_value *params, const npr_gpu_mesh *gpu,
                          npr_scene *out, npr_cell_result *res)
{
    *out = (npr_scene){.variant = v, .model = e->name, .mesh = &e->mesh,
                       .params = params};
    if (v->needs & NPR_NEED_GPU_MESH)
        out->gpu = gpu;
    npr_derived_log log = log_of(res);
    char err[256];
    /* the items it names and those they are built from (crease edges
     * index the adjacency) */
    unsigned needs = npr_derived_closure(v->needs);
    int id = 0;
    for (; id < NPR_ITEM_COUNT; id++) {
        if (!(needs & (1u << id)))
            continue;
        out->item[id] = npr_derived_get(&e->derived, &e->mesh, id,
                                        item_param(v, params, id), &log, err,
                                        sizeof err);
        if (!out->item[id])
            break;
    }
    res->prep_ms += log.ms;
    if (id < NPR_ITEM_COUNT) {
        snprintf(res->error, sizeof res->error, "%s: %s, which %s needs",
                 e->name, err, v->name);
        npr_model_cache_scene_release(e, out);
        return -1;
    }
    out->face_normals = out->item[NPR_ITEM_face_normals];
    out->adjacency = out->item[NPR_ITEM_adjacency];
    const npr_crease_set *cs = out->item[NPR_ITEM_creases];
    if (cs) {
        out->creases = cs->edges;
        out->crease_count = cs->count;
    }
    return 0;
}

void npr_model_cache_scene_release(model_entry *e, npr_scene *s)
{
    for (int id = 0; id < NPR_ITEM_COUNT; id++)
        if (s->item[id]) {
            npr_derived_release(&e->derived, id,
                                item_param(s->variant, s->params, id));
            s->item[id] = NULL;
        }
}

const void *npr_model_cache_item(model_entry *e, int id, double param,
                                 npr_cell_result *res)
{
    npr_derived_log log = log_of(res);
    char err[256];
    const void *data = npr_derived_get(&e->derived, &e->mesh, id, param,
                                       &log, err, sizeof err);
    res->prep_ms += log.ms;
    if (!data)
        snprintf(res->error, sizeof res->error, "%s: %s", e->name, err);
    return data;
}

void npr_model_cache_item_release(model_entry *e, int id, double param)
{
    npr_derived_release(&e->derived, id, param);
}

/* A slot for a new entry: a free one, a new one, or the oldest entry no
 * cell holds (freed). NULL when every slot is held. */
static model_entry *free_slot(npr_model_cache *r)
{
    for (int i = 0; i < r->model_count; i++)
        if (!r->models[i].name[0])
            return &r->models[i]; /* npr_model_cache_forget_failed freed it */
    if (r->model_count < MAX_MODELS)
        return &r->models[r->model_count++];
    model_entry *old = NULL;
    for (int i = 0; i < MAX_MODELS; i++) {
        model_entry *m = &r->models[i];
        if (m->users == 0 && (!old || m->stamp < old->stamp))
            old = m;
    }
    if (old)
        entry_free(old);
    return old;
}

static model_entry *find(npr_model_cache *r, const char *name, long opt,
                         double lod, int level)
{
    for (int i = 0; i < r->model_count; i++) {
        model_entry *m = &r->models[i];
        if (m->name[0] && strcmp(m->name, name) == 0 && m->opt == opt &&
            m->lod == lod && m->level == level)
            return m;
    }
    return NULL;
}

static model_entry *new_entry(npr_model_cache *r, const char *name, long opt,
                              double lod, int level)
{
    model_entry *e = free_slot(r);
    if (!e)
        return NULL;
    memset(e, 0, sizeof *e);
    snprintf(e->name, sizeof e->name, "%s", name);
    e->opt = opt;
    e->lod = lod;
    e->level = level;
    e->stamp = ++r->loads;
    return e;
}

/* The cell's model entry, loading it if no earlier cell did. */
static model_entry *get_model(npr_model_cache *r, const npr_cell *c,
                              double lod, npr_cell_result *res)
{
    const char *name = c->key[NPR_KEY_MODEL].text;
    model_entry *e = find(r, name, c->opts.opt, lod, -1);
    if (e)
        return e;
    e = new_entry(r, name, c->opts.opt, lod, -1);
    if (e)
        load_entry(e, c, res);
    return e;
}

/* Builds chain level k of full into e: simplified from the full mesh,
 * then its topology and the full mesh's vertex order. */
static void build_level(model_entry *e, const model_entry *full, int k,
                        npr_cell_result *res)
{
    double t0 = npr_now_ms();
    int oom = npr_mesh_simplify_to_error(&full->mesh, npr_lod_level_error(k),
                                         &e->mesh, &e->lod_error) != 0;
    oom |= !oom && npr_mesh_topology(&e->mesh) != 0;
    const char *order;
    if (!oom)
        oom |= order_for(&e->mesh, full->opt, &order) != 0;
    e->lod_ms = npr_now_ms() - t0;
    e->extent = full->extent;
    res->prep_ms += e->lod_ms;
    char what[32];
    snprintf(what, sizeof what, "lod(%d)", k);
    add_built(res, what);
    if (oom) {
        snprintf(e->error, sizeof e->error, "%s: out of memory simplifying "
                 "it to level %d", full->name, k);
        e->failed = 1;
    }
}

model_entry *npr_model_cache_level(npr_model_cache *mc, model_entry *full,
                                   int k, npr_cell_result *res)
{
    if (k >= NPR_LOD_FULL)
        return full;
    model_entry *e = find(mc, full->name, full->opt, 1.0, k);
    if (e)
        return e;
    full->users++; /* not the slot the level takes */
    e = new_entry(mc, full->name, full->opt, 1.0, k);
    full->users--;
    if (e)
        build_level(e, full, k, res);
    return e;
}

/* Samples a side for lod_hausdorff: enough that a 10^6-face mesh is
 * measured in seconds, with every vertex sampled besides. */
enum { HAUSDORFF_SAMPLES = 100000 };

void npr_model_cache_hausdorff(model_entry *e, const model_entry *full,
                               npr_cell_result *res)
{
    if (e->has_hausdorff)
        return;
    double t0 = npr_now_ms();
    npr_mesh_distance d;
    if (npr_mesh_distance_sampled(&e->mesh, &full->mesh, HAUSDORFF_SAMPLES,
                                  1, &d) != 0)
        return; /* no memory: the column stays empty */
    e->hausdorff = d.hausdorff;
    e->has_hausdorff = 1;
    res->prep_ms += npr_now_ms() - t0;
    add_built(res, "hausdorff");
}

void npr_model_cache_hold(model_entry *e) { e->users++; }

void npr_model_cache_release(model_entry *e)
{
    if (e->users > 0)
        e->users--;
}

model_entry *npr_model_cache_get(npr_model_cache *mc, const npr_cell *c,
                                 double lod, npr_cell_result *res)
{
    return get_model(mc, c, lod, res);
}

int npr_model_cache_build(model_entry *e, const npr_item_needs *needs,
                          npr_cell_result *res)
{
    if (build_needs(e, needs->bits, res) != 0)
        return -1;
    for (int i = 0; i < needs->count; i++) {
        const npr_item_param *p = &needs->param[i];
        if (!npr_model_cache_item(e, p->id, p->value, res))
            return -1;
        npr_model_cache_item_release(e, p->id, p->value);
    }
    return 0;
}

int npr_model_cache_has(const npr_model_cache *r, const char *name)
{
    for (int i = 0; i < r->model_count; i++)
        if (r->models[i].name[0] && strcmp(r->models[i].name, name) == 0 &&
            !r->models[i].error[0])
            return 1;
    return 0;
}

/* In place, without moving the other entries (an open cell points at its
 * own): a failed entry becomes a free slot, with no name, that the next
 * model loaded takes. */
void npr_model_cache_forget_failed(npr_model_cache *mc)
{
    for (int i = 0; i < mc->model_count; i++)
        if (mc->models[i].failed && mc->models[i].name[0]) {
            entry_free(&mc->models[i]);
            memset(&mc->models[i], 0, sizeof mc->models[i]);
        }
}
