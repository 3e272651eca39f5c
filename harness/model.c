#include "model.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#define GLMARK2_MODELS "/usr/share/glmark2/models/"

const npr_model_info npr_models[] = {
    {"bunny", GLMARK2_MODELS "bunny.obj",
     "Stanford bunny from glmark2-data (69,666 triangles, closed)"},
    {"horse", GLMARK2_MODELS "horse.3ds", "horse from glmark2-data"},
    {"cat", GLMARK2_MODELS "cat.3ds", "cat from glmark2-data"},
    {"sphere", NULL, "analytic unit UV sphere, 64 rings x 128 segments"},
    {NULL, NULL, NULL},
};

/* Copies every triangle of every mesh of the scene (already transformed to
 * world space by aiProcess_PreTransformVertices) into m. */
static int from_scene(const struct aiScene *sc, npr_mesh *m, const char *path,
                      char *err, size_t errlen)
{
    size_t nv = 0, nf = 0;
    for (unsigned i = 0; i < sc->mNumMeshes; i++) {
        const struct aiMesh *am = sc->mMeshes[i];
        nv += am->mNumVertices;
        for (unsigned f = 0; f < am->mNumFaces; f++)
            nf += am->mFaces[f].mNumIndices == 3;
    }
    if (nf == 0 || nv == 0) {
        snprintf(err, errlen, "%s: the file holds no triangles", path);
        return -1;
    }
    if (nv > UINT32_MAX / 3 || nf > UINT32_MAX / 3) {
        snprintf(err, errlen, "%s: too large (%zu vertices, %zu faces)", path,
                 nv, nf);
        return -1;
    }
    m->positions = malloc(nv * 3 * sizeof(float));
    m->indices = malloc(nf * 3 * sizeof(uint32_t));
    if (!m->positions || !m->indices) {
        snprintf(err, errlen, "%s: out of memory", path);
        return -1;
    }
    size_t v0 = 0, t = 0;
    for (unsigned i = 0; i < sc->mNumMeshes; i++) {
        const struct aiMesh *am = sc->mMeshes[i];
        for (unsigned v = 0; v < am->mNumVertices; v++) {
            const struct aiVector3D *p = &am->mVertices[v];
            if (!isfinite(p->x) || !isfinite(p->y) || !isfinite(p->z)) {
                snprintf(err, errlen, "%s: vertex %zu has a NaN or infinite "
                         "coordinate", path, v0 + v);
                return -1;
            }
            m->positions[3 * (v0 + v) + 0] = p->x;
            m->positions[3 * (v0 + v) + 1] = p->y;
            m->positions[3 * (v0 + v) + 2] = p->z;
        }
        for (unsigned f = 0; f < am->mNumFaces; f++) {
            const struct aiFace *face = &am->mFaces[f];
            if (face->mNumIndices != 3)
                continue;
            for (int k = 0; k < 3; k++) {
                if (face->mIndices[k] >= am->mNumVertices) {
                    snprintf(err, errlen, "%s: face %u uses vertex %u of %u",
                             path, f, face->mIndices[k], am->mNumVertices);
                    return -1;
                }
                m->indices[t++] = (uint32_t)(v0 + face->mIndices[k]);
            }
        }
        v0 += am->mNumVertices;
    }
    m->vertex_count = (uint32_t)nv;
    m->face_count = (uint32_t)nf;
    return 0;
}

static int load_file(const char *path, npr_mesh *m, char *err, size_t errlen)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        snprintf(err, errlen, "%s: %s (not a built-in model name either; "
                 "`nprbench list` shows those)", path, strerror(errno));
        return -1;
    }
    if (!S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "%s: not a regular file", path);
        return -1;
    }
    const struct aiScene *sc = aiImportFile(
        path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                  aiProcess_PreTransformVertices | aiProcess_SortByPType |
                  aiProcess_ValidateDataStructure);
    if (!sc) {
        snprintf(err, errlen, "%s: assimp cannot read it: %s", path,
                 aiGetErrorString());
        return -1;
    }
    int rc = from_scene(sc, m, path, err, errlen);
    aiReleaseImport(sc);
    return rc;
}

int npr_model_load(const char *name, npr_mesh *m, char *err, size_t errlen)
{
    memset(m, 0, sizeof *m);
    err[0] = '\0';
    const npr_model_info *info = NULL;
    for (const npr_model_info *i = npr_models; i->name; i++)
        if (strcmp(i->name, name) == 0)
            info = i;

    int rc;
    if (info && !info->path)
        rc = npr_mesh_sphere(m, 64, 128);
    else
        rc = load_file(info ? info->path : name, m, err, errlen);
    if (rc == 0 && npr_mesh_weld_exact(m) != 0)
        rc = -1;
    if (rc == 0) {
        npr_mesh_normalise(m);
        rc = npr_mesh_topology(m);
    }
    if (rc != 0) {
        if (!err[0])
            snprintf(err, errlen, "%s: out of memory", name);
        npr_mesh_free(m);
        return -1;
    }
    return 0;
}
