/*
 * libFuzzer target: mesh import from bytes and the preparation every cell
 * gets. The first byte picks the format assimp is told (obj, ply, off,
 * stl), the rest is the file; a mesh that loads is welded again, then gets
 * topology, vertex and face normals, edge adjacency and creases.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "mesh.h"
#include "model.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const hints[] = {"obj", "ply", "off", "stl"};
    if (size < 1)
        return 0;
    npr_mesh m;
    char err[1024];
    if (npr_model_load_memory(data + 1, size - 1, hints[data[0] % 4], &m, err,
                              sizeof err) != 0)
        return 0;
    npr_adjacency a = {0};
    uint32_t *creases = NULL, ncreases = 0;
    float *fn = malloc((size_t)m.face_count * 3 * sizeof *fn);
    if (fn && npr_mesh_weld(&m, NPR_WELD_TOLERANCE) == 0 &&
        npr_mesh_topology(&m) == 0 && npr_mesh_vertex_normals(&m) == 0) {
        npr_mesh_face_normals(&m, fn);
        if (npr_adjacency_build(&m, &a) == 0)
            npr_creases_build(&m, &a, fn, 30.0, &creases, &ncreases);
    }
    free(creases);
    npr_adjacency_free(&a);
    free(fn);
    npr_mesh_free(&m);
    return 0;
}
