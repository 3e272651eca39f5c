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

/* The models loaded so far, oldest first. Zeroed: empty. */
typedef struct npr_model_cache {
    model_entry models[MAX_MODELS];
    int model_count;
} npr_model_cache;

/* Frees every entry and empties the cache. */
void npr_model_cache_free(npr_model_cache *mc);

/* The cell's model entry, loading it if no earlier cell did (the oldest
 * is evicted when the cache is full). Load time goes to res. */
model_entry *npr_model_cache_get(npr_model_cache *mc, const npr_cell *c,
                                 npr_cell_result *res);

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
