/*
 * The runner's model cache: each model loaded once per run (per opt= and
 * lod=) and the derived data (normals, face normals, adjacency, crease
 * sets) built once per model, as cells first ask for it. Private to
 * harness/runner.c; not the on-disk cache of welded meshes (mesh_cache.h).
 */
#ifndef NPR_MODEL_CACHE_H
#define NPR_MODEL_CACHE_H

#include <stdint.h>

#include "mesh.h"
#include "runner.h"

enum { MAX_MODELS = 64 };

/* A crease set built for one threshold. */
typedef struct crease_set {
    double degrees;
    uint32_t *edges;
    uint32_t count;
    int users; /* open cells holding it: it is not evicted while any is */
} crease_set;

enum { MAX_CREASE_SETS = 8 };

/* A loaded model, as drawn (after level of detail and vertex order), and
 * the derived data built for it so far. */
typedef struct model_entry {
    char name[NPR_VALUE_TEXT_MAX];
    long opt;   /* the cell's opt= index: cache order or the file's */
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
    float *face_normals;
    npr_adjacency adjacency;
    int has_adjacency;
    crease_set creases[MAX_CREASE_SETS];
    int crease_sets;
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

/* Lets go of a crease set npr_model_cache_creases gave (by its edges). */
void npr_model_cache_release_creases(model_entry *e, const uint32_t *edges);

/* Whether a model of that name loaded without error. */
int npr_model_cache_has(const npr_model_cache *mc, const char *name);

/* The crease set of e at `degrees`, built if missing; NULL on OOM. */
/* The caller holds the set until npr_model_cache_release_creases: the
 * oldest set no cell holds is evicted when MAX_CREASE_SETS are built. */
crease_set *npr_model_cache_creases(model_entry *e, double degrees,
                                    npr_cell_result *res);

/* Builds what `needs` (NPR_NEED_ bits) asks for and e lacks. Returns 0,
 * or -1 (memory). */
int npr_model_cache_build(model_entry *e, unsigned needs,
                          npr_cell_result *res);

#endif
