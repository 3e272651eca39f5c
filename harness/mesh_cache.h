/*
 * A cache on disk of meshes loaded from files, after checking, welding and
 * normalising, so that a model's second load skips assimp's parser (the
 * bunny's OBJ takes ~150 ms to parse on a 2-core VM; its cache file ~2 ms
 * to read).
 *
 * An entry is keyed by the file's real path and checked against its size,
 * modification time and inode, the weld tolerance and the format version,
 * so an edited file is re-read. Entries live in $NPR_CACHE_DIR, else
 * $XDG_CACHE_HOME/nprbench, else $HOME/.cache/nprbench; NPR_CACHE_DIR=off
 * disables the cache. Every failure to read or write it is a miss, never
 * an error.
 */
#ifndef NPR_MESH_CACHE_H
#define NPR_MESH_CACHE_H

#include "mesh.h"

/* Fills m from the cache entry of the file at path. Returns 0 on a hit,
 * -1 on a miss (m then empty). */
int npr_mesh_cache_load(const char *path, npr_mesh *m);

/* Writes m as the entry of the file at path (best effort, atomic). */
void npr_mesh_cache_store(const char *path, const npr_mesh *m);

#endif
