/*
 * The runner's model cache: each model loaded once per run (per opt= and
 * lod=) and its derived items (algorithms/derived.h) built once per
 * model, as cells first ask for them. Private to
 * harness/runner.c; not the on-disk cache of welded meshes (mesh_cache.h).
 */
#ifndef NPR_MODEL_CACHE_H
#define NPR_MODEL_CACHE_H

#include <stdint.h>

#include "derived.h"
#include "mesh.h"
#include "mesh_gl.h"
#include "runner.h"

enum { MAX_MODELS = 64 };

/* A loaded model, as drawn (after level of detail and vertex order), and
 * the derived data built for it so far. */
typedef struct model_entry {
    char name[NPR_VALUE_TEXT_MAX];
    long opt;   /* the cell's opt= index (npr_opt): the order it is in */
    double lod; /* the cell's lod= ratio (1 for a chain level) */
    int level;  /* a chain level k of harness/lod.h, or -1: the file's mesh
                   (at lod=, a fraction) */
    npr_mesh mesh;
    double lod_error; /* meshoptimizer's reached error, relative to extent */
    double extent;    /* the full mesh's extent (npr_mesh_extent) */
    double lod_ms;    /* what simplifying it took, when it was built */
    int has_hausdorff;
    double hausdorff; /* sampled Hausdorff distance to the full mesh */
    int users;          /* open cells (and a level being built from it):
                           not evicted while any is */
    unsigned long stamp; /* load order: the oldest unheld is evicted */
    int failed;
    char error[1024];
    npr_derived_set derived; /* the derived items built for it so far */
} model_entry;

/* The models loaded so far. Entries never move (an open cell points at
 * its own); a full cache reuses the oldest slot no cell holds. Zeroed:
 * empty. */
typedef struct npr_model_cache {
    model_entry models[MAX_MODELS];
    int model_count;
    unsigned long loads;
} npr_model_cache;

/* Frees every entry and empties the cache. */
void npr_model_cache_free(npr_model_cache *mc);

/* The cell's model at `lod` (a fraction of its faces; 1: the full
 * model), loading it if no earlier cell did (the oldest unheld entry is
 * evicted when the cache is full; NULL when every one is held). Load time
 * goes to res. */
model_entry *npr_model_cache_get(npr_model_cache *mc, const npr_cell *c,
                                 double lod, npr_cell_result *res);

/* The vertex format the cell's opt= uploads its GPU meshes in; the
 * entries hold the order opt= asks for (load and level building). */
npr_gpu_format npr_model_cache_gpu_format(const npr_cell *c);

/* Chain level k (harness/lod.h) of the full model `full` (level -1,
 * lod 1), built from it if no earlier cell did, with the same vertex
 * order. Build time goes to res. NULL when every slot is held. */
model_entry *npr_model_cache_level(npr_model_cache *mc, model_entry *full,
                                   int k, npr_cell_result *res);

/* The sampled Hausdorff distance of level e to the full model `full`
 * (every vertex and 100,000 area-uniform points a side, seed 1), measured
 * once into e->hausdorff, its time added to res's prep_ms and "hausdorff"
 * to its built; e->has_hausdorff stays 0 when memory runs out. */
void npr_model_cache_hausdorff(model_entry *e, const model_entry *full,
                               npr_cell_result *res);

/* An open cell holds e (not evicted) until it lets go. */
void npr_model_cache_hold(model_entry *e);
void npr_model_cache_release(model_entry *e);

/* Drops the entries of models that failed to load. */
void npr_model_cache_forget_failed(npr_model_cache *mc);

/* Whether a model of that name loaded without error. */
int npr_model_cache_has(const npr_model_cache *mc, const char *name);

/* What an entry is built with: NPR_NEED bits of items without a
 * parameter (NPR_NEED_GPU_MESH: normals), and parametrised items at
 * their values. */
enum { NPR_ITEM_NEEDS_MAX = 16 };
typedef struct npr_item_param {
    int id;
    double value;
} npr_item_param;
typedef struct npr_item_needs {
    unsigned bits;
    npr_item_param param[NPR_ITEM_NEEDS_MAX];
    int count;
} npr_item_needs;

/* Builds what `needs` names and e lacks (the items without a parameter in
 * table order, then the parametrised ones in order), their time and
 * names into res's prep_ms and built. Nothing is held. Returns 0, or -1
 * with res->error naming the item. */
int npr_model_cache_build(model_entry *e, const npr_item_needs *needs,
                          npr_cell_result *res);

/* The scene of variant v with parameter values `params` on entry e: the
 * mesh, gpu when v needs the GPU mesh, and every derived item v's needs
 * name (with a parameter: at the value of v's parameter the item names),
 * built if e lacks it and held until npr_model_cache_scene_release. The
 * one place a scene is made: the cell's variants and the capture pass's
 * references alike. width, height and seed are the caller's to set.
 * Returns 0, or -1 with res->error naming the item that could not be had
 * (nothing held). */
int npr_model_cache_scene(model_entry *e, const npr_variant *v,
                          const npr_value *params, const npr_gpu_mesh *gpu,
                          npr_scene *out, npr_cell_result *res);
void npr_model_cache_scene_release(model_entry *e, npr_scene *s);

/* One derived item of e, built if missing and held until
 * npr_model_cache_item_release (for the capture pass's scorers). NULL
 * with res->error. */
const void *npr_model_cache_item(model_entry *e, int id, double param,
                                 npr_cell_result *res);
void npr_model_cache_item_release(model_entry *e, int id, double param);

#endif
