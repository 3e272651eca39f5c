/*
 * Models by name or path: the built-in names (glmark2-data's meshes and the
 * analytic sphere) and any file assimp reads.
 */
#ifndef NPR_MODEL_H
#define NPR_MODEL_H

#include <stddef.h>

#include "mesh.h"

typedef struct npr_model_info {
    const char *name;
    const char *path; /* NULL for analytic models */
    const char *about;
} npr_model_info;

/* The built-in models, a static table ending in a NULL name. */
extern const npr_model_info npr_models[];

/* Loads `name` (a built-in name or a file path) as one welded, normalised
 * triangle mesh with its topology statistics. Returns 0, or -1 with a
 * message naming the file and the reason (assimp's own where it has one).
 * The caller frees m with npr_mesh_free. */
int npr_model_load(const char *name, npr_mesh *m, char *err, size_t errlen);

#endif
