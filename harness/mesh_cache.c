/* realpath() is an XSI extension. */
#define _XOPEN_SOURCE 700

#include "mesh_cache.h"

#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include "fs.h"

typedef npr_mesh_cache_header header;

/* The checksum covers the header's bytes, so none may be padding. */
_Static_assert(sizeof(header) == 104, "npr_mesh_cache_header is packed");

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

int npr_mesh_cache_entry_path(const char *path, char *out, size_t n)
{
    char real[PATH_MAX];
    return realpath(path, real) ? entry_path(real, out, n) : -1;
}

/* The header fields that identify the file as it is now. */
static int identify(const char *path, char *real, header *h)
{
    struct stat st;
    if (!realpath(path, real) || stat(real, &st) != 0)
        return -1;
    memset(h, 0, sizeof *h);
    memcpy(h->magic, "nprmesh", 8);
    h->version = NPR_MESH_CACHE_VERSION;
    h->path_len = (uint32_t)strlen(real);
    h->size = (int64_t)st.st_size;
    h->mtime_sec = (int64_t)st.st_mtim.tv_sec;
    h->mtime_nsec = (int64_t)st.st_mtim.tv_nsec;
    h->inode = (uint64_t)st.st_ino;
    h->weld_tolerance = NPR_WELD_TOLERANCE;
    return 0;
}

/* Whether entry header a describes the file as b does. */
static int same_file(const header *a, const header *b)
{
    return a->path_len == b->path_len && a->size == b->size &&
           a->mtime_sec == b->mtime_sec && a->mtime_nsec == b->mtime_nsec &&
           a->inode == b->inode && a->weld_tolerance == b->weld_tolerance;
}

/* Starts an entry's checksum with its header, the checksum field zero. */
static void hash_header(XXH3_state_t *s, header h)
{
    h.checksum = 0;
    XXH3_64bits_reset(s);
    XXH3_64bits_update(s, &h, sizeof h);
}

/* Reads n bytes of f into dst and adds them to the checksum. */
static int read_hashed(FILE *f, void *dst, size_t n, XXH3_state_t *s)
{
    if (fread(dst, 1, n, f) != n)
        return -1;
    XXH3_64bits_update(s, dst, n);
    return 0;
}

/* Says in bad what is wrong with a corrupt entry; returns -2. */
static int corrupt(char *bad, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(bad, n, fmt, ap);
    va_end(ap);
    return -2;
}

/* npr_mesh_cache_load's reading of the open entry f, with what is wrong
 * with a corrupt one in bad. */
static int read_entry(FILE *f, XXH3_state_t *s, const header *want,
                      const char *real, npr_mesh *m, char *bad, size_t n)
{
    header got;
    char stored[PATH_MAX];
    struct stat st;
    if (fstat(fileno(f), &st) != 0)
        return -1;
    if (fread(&got, sizeof got, 1, f) != 1)
        return corrupt(bad, n, "cut short in its header");
    if (memcmp(got.magic, want->magic, sizeof got.magic) != 0)
        return corrupt(bad, n, "bad magic");
    /* Entries of version 1 carried no checksum: stale, not corrupt. */
    if (got.version == 1)
        return -1;
    hash_header(s, got);
    if (got.version != want->version) {
        /* Another version's entry: stale if whole, else corrupt. */
        size_t k;
        while ((k = fread(stored, 1, sizeof stored, f)) > 0)
            XXH3_64bits_update(s, stored, k);
        if (XXH3_64bits_digest(s) == got.checksum)
            return -1;
        return corrupt(bad, n, "checksum mismatch");
    }
    /* The size first, so that nothing is allocated for counts the file
     * does not hold. */
    uint64_t nv = (uint64_t)got.vertex_count * 3;
    uint64_t ni = (uint64_t)got.face_count * 3;
    uint64_t size = sizeof got + (uint64_t)got.path_len + 4 * (nv + ni);
    if (got.path_len >= sizeof stored || size != (uint64_t)st.st_size)
        return corrupt(bad, n, "%lld bytes where its header gives %llu",
                       (long long)st.st_size, (unsigned long long)size);
    m->positions = malloc((nv + 1) * sizeof(float));
    m->indices = malloc((ni + 1) * sizeof(uint32_t));
    if (!m->positions || !m->indices)
        return -1;
    if (read_hashed(f, stored, got.path_len, s) != 0 ||
        read_hashed(f, m->positions, nv * sizeof(float), s) != 0 ||
        read_hashed(f, m->indices, ni * sizeof(uint32_t), s) != 0)
        return corrupt(bad, n, "cut short while read");
    if (XXH3_64bits_digest(s) != got.checksum)
        return corrupt(bad, n, "checksum mismatch");
    /* Whole; now whether it is of this file as the file is now. */
    if (!same_file(&got, want) || memcmp(stored, real, got.path_len) != 0)
        return -1;
    m->vertex_count = got.vertex_count;
    m->face_count = got.face_count;
    m->model_scale = got.model_scale;
    memcpy(m->model_center, got.model_center, sizeof m->model_center);
    /* Past a matching checksum, only a faulty writer's entry fails here. */
    if (npr_mesh_validate(m, bad, n) != 0)
        return -2;
    return 0;
}

int npr_mesh_cache_load(const char *path, npr_mesh *m, char *why, size_t n)
{
    char real[PATH_MAX], file[PATH_MAX + 64], bad[128];
    header want;
    memset(m, 0, sizeof *m);
    why[0] = '\0';
    if (identify(path, real, &want) != 0 ||
        entry_path(real, file, sizeof file) != 0)
        return -1;
    FILE *f = fopen(file, "rb");
    if (!f)
        return -1;
    XXH3_state_t *s = XXH3_createState();
    int rc = s ? read_entry(f, s, &want, real, m, bad, sizeof bad) : -1;
    XXH3_freeState(s);
    fclose(f);
    if (rc == -2)
        snprintf(why, n, "the mesh cache entry %s of %s is corrupt (%s)",
                 file, real, bad);
    if (rc != 0)
        npr_mesh_free(m);
    return rc;
}

int npr_mesh_cache_store(const char *path, const npr_mesh *m)
{
    char real[PATH_MAX], file[PATH_MAX + 64], tmp[PATH_MAX + 96];
    char dir[PATH_MAX];
    header h;
    if (identify(path, real, &h) != 0 ||
        entry_path(real, file, sizeof file) != 0 ||
        cache_dir(dir, sizeof dir) != 0)
        return -1;
    npr_mkdir_p(dir);
    h.vertex_count = m->vertex_count;
    h.face_count = m->face_count;
    h.model_scale = m->model_scale;
    memcpy(h.model_center, m->model_center, sizeof h.model_center);
    size_t np = (size_t)m->vertex_count * 3 * sizeof(float);
    size_t ni = (size_t)m->face_count * 3 * sizeof(uint32_t);
    XXH3_state_t *s = XXH3_createState();
    if (!s)
        return -1;
    hash_header(s, h);
    XXH3_64bits_update(s, real, h.path_len);
    XXH3_64bits_update(s, m->positions, np);
    XXH3_64bits_update(s, m->indices, ni);
    h.checksum = XXH3_64bits_digest(s);
    XXH3_freeState(s);
    /* A reader sees the old entry or the new one, never half of one. */
    snprintf(tmp, sizeof tmp, "%s.%ld.tmp", file, (long)getpid());
    FILE *f = fopen(tmp, "wb");
    if (!f)
        return -1;
    int ok = fwrite(&h, sizeof h, 1, f) == 1 &&
             fwrite(real, 1, h.path_len, f) == h.path_len &&
             fwrite(m->positions, 1, np, f) == np &&
             fwrite(m->indices, 1, ni, f) == ni;
    ok = fclose(f) == 0 && ok;
    if (ok && rename(tmp, file) == 0)
        return 0;
    unlink(tmp);
    return -1;
}
