/*
 * The derived items of the mesh itself: vertex normals, face normals,
 * edge adjacency and crease sets (algorithms/mesh.h builds each; this file
 * declares them to the derived-data table, algorithms/derived.h).
 */
#include <stdlib.h>

#include "derived.h"
#include "mesh.h"

static const void *normals_present(const npr_mesh *m) { return m->normals; }

/* Written into the mesh, which owns and frees them (npr_mesh_free), so
 * that every draw of the mesh finds them. */
static int normals_build(const npr_derived_input *in, void **out,
                         size_t *bytes)
{
    if (npr_mesh_vertex_normals(in->mesh) != 0)
        return -1;
    *out = in->mesh->normals;
    *bytes = (size_t)in->mesh->vertex_count * 3 * sizeof(float);
    return 0;
}

const npr_derived_item npr_item_normals = {
    .name = "normals",
    .present = normals_present,
    .build = normals_build,
};

static int face_normals_build(const npr_derived_input *in, void **out,
                              size_t *bytes)
{
    /* one float more, so that an empty mesh still gets a block */
    size_t n = (size_t)in->mesh->face_count * 3 + 1;
    float *fn = malloc(n * sizeof *fn);
    if (!fn)
        return -1;
    npr_mesh_face_normals(in->mesh, fn);
    *out = fn;
    *bytes = n * sizeof *fn;
    return 0;
}

const npr_derived_item npr_item_face_normals = {
    .name = "face_normals",
    .build = face_normals_build,
    .free = free,
};

static int adjacency_build(const npr_derived_input *in, void **out,
                           size_t *bytes)
{
    npr_adjacency *a = calloc(1, sizeof *a);
    if (!a || npr_adjacency_build(in->mesh, a) != 0) {
        free(a);
        return -1;
    }
    *out = a;
    *bytes = sizeof *a + (size_t)a->edge_count * sizeof *a->edges;
    for (uint32_t e = 0; e < a->edge_count; e++)
        *bytes += a->edges[e].count * sizeof *a->faces;
    return 0;
}

static void adjacency_free(void *data)
{
    npr_adjacency_free(data);
    free(data);
}

const npr_derived_item npr_item_adjacency = {
    .name = "adjacency",
    .build = adjacency_build,
    .free = adjacency_free,
};

static int creases_build(const npr_derived_input *in, void **out,
                         size_t *bytes)
{
    npr_crease_set *cs = calloc(1, sizeof *cs);
    if (!cs || npr_creases_build(in->mesh, in->dep[NPR_ITEM_adjacency],
                                 in->dep[NPR_ITEM_face_normals], in->param,
                                 &cs->edges, &cs->count) != 0) {
        free(cs);
        return -1;
    }
    *out = cs;
    *bytes = sizeof *cs + (size_t)cs->count * sizeof *cs->edges;
    return 0;
}

static void creases_free(void *data)
{
    npr_crease_set *cs = data;
    free(cs->edges);
    free(cs);
}

const npr_derived_item npr_item_creases = {
    .name = "creases",
    .deps = NPR_NEED(adjacency) | NPR_NEED(face_normals),
    .param = "crease",
    .build = creases_build,
    .free = creases_free,
};
