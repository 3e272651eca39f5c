/* realpath() is an XSI extension. */
#define _XOPEN_SOURCE 700

#include "mesh_cache.h"

#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fs.h"

enum { CACHE_VERSION = 1 };

/* The entry's header; positions and indices follow. */
typedef struct header {
    char magic[8]; /* "nprmesh" */
    uint32_t version;
    uint32_t vertex_count, face_count;
    uint32_t path_len;
    int64_t size, mtime_sec, mtime_nsec;
    uint64_t inode;
    double weld_tolerance;
    double model_scale, model_center[3];
} header;

static int cache_dir(char *dir, size_t n)
{
    const char *env = getenv("NPR_CACHE_DIR");
    if (env && strcmp(env, "off") == 0)
        return -1;
    if (env && *env)
        snprintf(dir, n, "%s", env);
    else if ((env = getenv("XDG_CACHE_HOME")) && *env)
        snprintf(dir, n, "%s/nprbench", env);
    else if ((env = getenv("HOME")) && *env)
        snprintf(dir, n, "%s/.cache/nprbench", env);
    else
        return -1;
    return 0;
}

/* The entry's file name: a 64-bit FNV-1a hash of the real path. */
static int entry_path(const char *real, char *out, size_t n)
{
    char dir[PATH_MAX];
    if (cache_dir(dir, sizeof dir) != 0)
        return -1;
    uint64_t h = 14695981039346656037ull;
    for (const unsigned char *p = (const unsigned char *)real; *p; p++)
        h = (h ^ *p) * 1099511628211ull;
    snprintf(out, n, "%s/%016llx.mesh", dir, (unsigned long long)h);
    return 0;
}

/* The header fields that identify the file as it is now. */
static int identify(const char *path, char *real, header *h)
{
    struct stat st;
    if (!realpath(path, real) || stat(real, &st) != 0)
        return -1;
    memset(h, 0, sizeof *h);
    memcpy(h->magic, "nprmesh", 8);
    h->version = CACHE_VERSION;
    h->path_len = (uint32_t)strlen(real);
    h->size = (int64_t)st.st_size;
    h->mtime_sec = (int64_t)st.st_mtim.tv_sec;
    h->mtime_nsec = (int64_t)st.st_mtim.tv_nsec;
    h->inode = (uint64_t)st.st_ino;
    h->weld_tolerance = NPR_WELD_TOLERANCE;
    return 0;
}

int npr_mesh_cache_load(const char *path, npr_mesh *m)
{
    char real[PATH_MAX], file[PATH_MAX + 64], stored[PATH_MAX];
    header want, got;
    memset(m, 0, sizeof *m);
    if (identify(path, real, &want) != 0 ||
        entry_path(real, file, sizeof file) != 0)
        return -1;
    FILE *f = fopen(file, "rb");
    if (!f)
        return -1;
    int ok = fread(&got, sizeof got, 1, f) == 1 &&
             memcmp(got.magic, want.magic, 8) == 0 &&
             got.version == want.version && got.path_len == want.path_len &&
             got.size == want.size && got.mtime_sec == want.mtime_sec &&
             got.mtime_nsec == want.mtime_nsec && got.inode == want.inode &&
             got.weld_tolerance == want.weld_tolerance &&
             got.path_len < sizeof stored &&
             fread(stored, 1, got.path_len, f) == got.path_len &&
             memcmp(stored, real, got.path_len) == 0 &&
             got.vertex_count <= UINT32_MAX / 3 &&
             got.face_count <= UINT32_MAX / 3;
    if (ok) {
        size_t nv = (size_t)got.vertex_count * 3, ni = (size_t)got.face_count * 3;
        m->positions = malloc((nv + 1) * sizeof(float));
        m->indices = malloc((ni + 1) * sizeof(uint32_t));
        ok = m->positions && m->indices &&
             fread(m->positions, sizeof(float), nv, f) == nv &&
             fread(m->indices, sizeof(uint32_t), ni, f) == ni &&
             fgetc(f) == EOF;
        m->vertex_count = got.vertex_count;
        m->face_count = got.face_count;
        m->model_scale = got.model_scale;
        memcpy(m->model_center, got.model_center, sizeof m->model_center);
    }
    fclose(f);
    if (ok) {
        char why[128];
        ok = npr_mesh_validate(m, why, sizeof why) == 0;
    }
    if (!ok) {
        npr_mesh_free(m);
        return -1;
    }
    return 0;
}

void npr_mesh_cache_store(const char *path, const npr_mesh *m)
{
    char real[PATH_MAX], file[PATH_MAX + 64], tmp[PATH_MAX + 96];
    char dir[PATH_MAX];
    header h;
    if (identify(path, real, &h) != 0 ||
        entry_path(real, file, sizeof file) != 0 ||
        cache_dir(dir, sizeof dir) != 0)
        return;
    npr_mkdir_p(dir);
    h.vertex_count = m->vertex_count;
    h.face_count = m->face_count;
    h.model_scale = m->model_scale;
    memcpy(h.model_center, m->model_center, sizeof h.model_center);
    snprintf(tmp, sizeof tmp, "%s.%ld.tmp", file, (long)getpid());
    FILE *f = fopen(tmp, "wb");
    if (!f)
        return;
    size_t nv = (size_t)m->vertex_count * 3, ni = (size_t)m->face_count * 3;
    int ok = fwrite(&h, sizeof h, 1, f) == 1 &&
             fwrite(real, 1, h.path_len, f) == h.path_len &&
             fwrite(m->positions, sizeof(float), nv, f) == nv &&
             fwrite(m->indices, sizeof(uint32_t), ni, f) == ni;
    ok = fclose(f) == 0 && ok;
    if (!ok || rename(tmp, file) != 0)
        unlink(tmp);
}
