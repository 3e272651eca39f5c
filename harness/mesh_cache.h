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
 * disables the cache. Every failure to read or write it is a miss or a
 * corrupt entry, never an error: the caller reads the file instead.
 *
 * An entry is an npr_mesh_cache_header, the real path (path_len bytes, no
 * terminator), the positions (3 floats a vertex) and the indices (3
 * uint32 a face), in the machine's byte order. Its checksum is XXH3-64
 * (xxHash) of the whole entry with the checksum field zero, so a flipped
 * bit anywhere, in the header as in the data, is caught before the entry
 * is used. Every version from 2 on keeps magic, version and checksum where
 * they are, so an entry of another version is told from a corrupt one.
 */
#ifndef NPR_MESH_CACHE_H
#define NPR_MESH_CACHE_H

#include <stddef.h>
#include <stdint.h>

#include "mesh.h"

enum { NPR_MESH_CACHE_VERSION = 2 };

typedef struct npr_mesh_cache_header {
    char magic[8]; /* "nprmesh" */
    uint32_t version;
    uint32_t path_len;
    uint64_t checksum;
    uint32_t vertex_count, face_count;
    /* The file as it was read: st_size, st_mtim and st_ino. */
    int64_t size, mtime_sec, mtime_nsec;
    uint64_t inode;
    double weld_tolerance;
    double model_scale, model_center[3];
} npr_mesh_cache_header;

/* Writes into out (n bytes) the entry's file name for the model file at
 * path. Returns 0, or -1 when the cache is off or path does not resolve. */
int npr_mesh_cache_entry_path(const char *path, char *out, size_t n);

/* Fills m from the cache entry of the file at path. Returns 0 on a hit;
 * -1 on a miss: no entry, or one of another version or weld tolerance, or
 * one that is stale (the file has changed since); -2 when the entry is
 * corrupt (cut short or too long, a bad magic, a checksum that does not
 * match, an index out of range or a non-finite position), with why (n
 * bytes) naming the entry, the model file and what was wrong. m is empty
 * unless the call returns 0; the caller frees it then. */
int npr_mesh_cache_load(const char *path, npr_mesh *m, char *why, size_t n);

/* Writes m as the entry of the file at path, through a temporary file
 * renamed into place, so that a reader never sees half an entry. Returns
 * 0, or -1 when the cache is off or the entry could not be written. */
int npr_mesh_cache_store(const char *path, const npr_mesh *m);

#endif
