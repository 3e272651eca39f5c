/*
 * Models by name or path, and model sets.
 *
 * A built-in model is a file (glmark2-data's and assimp-testmodels'
 * meshes) or a generator (harness/shapes.h); any other `model=` value is a
 * path that assimp reads. A model set (`set=` in a spec) names a list of
 * built-in models. Both tables are static and end with a NULL name.
 */
#ifndef NPR_MODEL_H
#define NPR_MODEL_H

#include <stddef.h>

#include "mesh.h"

typedef struct npr_model_info {
    const char *name;
    const char *path;               /* a file, or NULL */
    int (*generate)(npr_mesh *m);   /* when path is NULL */
    const char *about;
} npr_model_info;

typedef struct npr_model_set {
    const char *name;
    const char *about;
    const char *const *models;      /* NULL-terminated built-in names */
} npr_model_set;

extern const npr_model_info npr_models[];
extern const npr_model_set npr_model_sets[];

/* The built-in model or set of that name, or NULL. */
const npr_model_info *npr_model_find(const char *name);
const npr_model_set *npr_model_set_find(const char *name);

/* Loads `name` (a built-in name or a file path) as one triangle mesh:
 * read (assimp's C API, or the generator), checked for non-finite
 * coordinates and indices past the vertex count, welded with
 * NPR_WELD_TOLERANCE and normalised into the unit sphere. Topology is left
 * to the caller (npr_mesh_topology), since level of detail may change it.
 * Returns 0, or -1 with a message naming the file and the reason (assimp's
 * own where it has one). The caller frees m with npr_mesh_free. */
int npr_model_load(const char *name, npr_mesh *m, char *err, size_t errlen);

/* npr_model_load for n bytes of a mesh file in memory, in the format whose
 * extension `hint` is ("obj", "ply", "off", "stl"); no cache. Same checks,
 * weld, normalisation and error contract; messages name "<n bytes of hint>". */
int npr_model_load_memory(const void *bytes, size_t n, const char *hint,
                          npr_mesh *m, char *err, size_t errlen);

#endif
