#include "model.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "analytic.h"
#include "mesh_cache.h"
#include "shapes.h"

#define GLMARK2_MODELS "/usr/share/glmark2/models/"
#define ASSIMP_MODELS "/usr/share/assimp/models/"

/* Generated models at fixed resolutions: one small wrapper each, so the
 * tables below stay static data. */
static int uv_sphere(npr_mesh *m) { return npr_shape_uv_sphere(m, 64, 128); }
static int uv_sphere_16(npr_mesh *m) { return npr_shape_uv_sphere(m, 16, 32); }
static int icosphere_1(npr_mesh *m) { return npr_shape_icosphere(m, 1); }
static int icosphere_3(npr_mesh *m) { return npr_shape_icosphere(m, 3); }
static int icosphere_5(npr_mesh *m) { return npr_shape_icosphere(m, 5); }
static int torus(npr_mesh *m) { return npr_shape_torus(m, 1.0, 0.4, 96, 48); }
static int torus_coarse(npr_mesh *m)
{
    return npr_shape_torus(m, 1.0, 0.4, 12, 4);
}
static int torus_24k(npr_mesh *m)
{
    return npr_shape_torus(m, 1.0, 0.4, 192, 64);
}
static int torus_98k(npr_mesh *m)
{
    return npr_shape_torus(m, 1.0, 0.4, 384, 128);
}
/* Noise of 0.1% and 1% of the bounding radius R + r = 1.4, seeded. */
static int torus_24k_noise_01(npr_mesh *m)
{
    return npr_shape_torus_noisy(m, 1.0, 0.4, 192, 64, 0.001 * 1.4, 1);
}
static int torus_24k_noise_1(npr_mesh *m)
{
    return npr_shape_torus_noisy(m, 1.0, 0.4, 192, 64, 0.01 * 1.4, 2);
}
/* A thin feature: a tube of radius 0.02, 50 times thinner than its ring. */
static int torus_thin(npr_mesh *m)
{
    return npr_shape_torus(m, 1.0, 0.02, 192, 16);
}
static int ellipsoid(npr_mesh *m)
{
    return npr_shape_ellipsoid(m, NPR_ELLIPSOID_A, NPR_ELLIPSOID_B,
                               NPR_ELLIPSOID_C, 80, 160);
}
static int heightfield(npr_mesh *m)
{
    return npr_shape_heightfield(m, 128, 128, NPR_HEIGHTFIELD_AMPLITUDE,
                                 NPR_HEIGHTFIELD_WAVENUMBER);
}
/* Noise of 0.01%, 0.1% and 1% of the bounding radius sqrt(2 + A^2). */
static int heightfield_noisy(npr_mesh *m, double fraction, uint64_t seed)
{
    double radius = sqrt(2.0 + NPR_HEIGHTFIELD_AMPLITUDE *
                                   NPR_HEIGHTFIELD_AMPLITUDE);
    return npr_shape_heightfield_noisy(m, 128, 128, NPR_HEIGHTFIELD_AMPLITUDE,
                                       NPR_HEIGHTFIELD_WAVENUMBER,
                                       fraction * radius, seed);
}
static int heightfield_noise_001(npr_mesh *m)
{
    return heightfield_noisy(m, 0.0001, 3);
}
static int heightfield_noise_01(npr_mesh *m)
{
    return heightfield_noisy(m, 0.001, 4);
}
static int heightfield_noise_1(npr_mesh *m)
{
    return heightfield_noisy(m, 0.01, 5);
}
static int cylinder(npr_mesh *m) { return npr_shape_cylinder(m, 64, 8); }
static int grid(npr_mesh *m) { return npr_shape_grid(m, 32, 32); }
static int bumpy_1k(npr_mesh *m) { return npr_shape_bumpy(m, 1000); }
static int bumpy_10k(npr_mesh *m) { return npr_shape_bumpy(m, 10000); }
static int bumpy_100k(npr_mesh *m) { return npr_shape_bumpy(m, 100000); }
static int bumpy_1m(npr_mesh *m) { return npr_shape_bumpy(m, 1000000); }
#define EXTREME(fn, which)                                                   \
    static int fn(npr_mesh *m) { return npr_shape_extreme(m, which); }
EXTREME(slivers, NPR_EXTREME_SLIVERS)
EXTREME(duplicates, NPR_EXTREME_DUPLICATES)
EXTREME(fan, NPR_EXTREME_FAN)
EXTREME(flipped, NPR_EXTREME_FLIPPED)
EXTREME(tiny, NPR_EXTREME_TINY)
EXTREME(huge, NPR_EXTREME_HUGE)
EXTREME(far, NPR_EXTREME_FAR)
EXTREME(nan_coord, NPR_EXTREME_NAN)
#undef EXTREME

const npr_model_info npr_models[] = {
    {"bunny", GLMARK2_MODELS "bunny.obj", NULL,
     "Stanford bunny, glmark2-data (OBJ)"},
    {"horse", GLMARK2_MODELS "horse.3ds", NULL, "horse, glmark2-data (3DS)"},
    {"cat", GLMARK2_MODELS "cat.3ds", NULL, "cat, glmark2-data (3DS)"},
    {"wuson", ASSIMP_MODELS "PLY/Wuson.ply", NULL,
     "Wuson, assimp-testmodels (PLY)"},
    {"wuson-off", ASSIMP_MODELS "OFF/Wuson.off", NULL,
     "Wuson, assimp-testmodels (OFF)"},
    {"cube-ply", ASSIMP_MODELS "PLY/cube_binary.ply", NULL,
     "cube, assimp-testmodels (binary PLY)"},
    {"sphere", NULL, uv_sphere, "UV sphere, 64 rings x 128 segments"},
    {"sphere-16", NULL, uv_sphere_16, "UV sphere, 16 rings x 32 segments"},
    {"icosphere-1", NULL, icosphere_1, "icosahedron subdivided once"},
    {"icosphere-3", NULL, icosphere_3, "icosahedron subdivided 3 times"},
    {"icosphere-5", NULL, icosphere_5, "icosahedron subdivided 5 times"},
    {"torus", NULL, torus, "torus, R 1, r 0.4, 96 x 48"},
    {"torus-coarse", NULL, torus_coarse, "torus, R 1, r 0.4, 12 x 4"},
    {"torus-24k", NULL, torus_24k, "torus, R 1, r 0.4, 192 x 64"},
    {"torus-98k", NULL, torus_98k, "torus, R 1, r 0.4, 384 x 128"},
    {"torus-24k-noise-0.1", NULL, torus_24k_noise_01,
     "torus-24k, vertices moved along the normal by up to 0.1% of the "
     "radius (uniform, seeded)"},
    {"torus-24k-noise-1", NULL, torus_24k_noise_1,
     "torus-24k, vertices moved along the normal by up to 1% of the "
     "radius (uniform, seeded)"},
    {"torus-thin", NULL, torus_thin,
     "thin torus, R 1, r 0.02, 192 x 16: a thin feature"},
    {"ellipsoid", NULL, ellipsoid,
     "ellipsoid, radii 1, 0.7, 0.45 on x, y, z, UV 80 rings x 160 "
     "segments (poles on y): ridges on its principal sections"},
    {"heightfield", NULL, heightfield,
     "z = 0.08 sin(3.5 pi x) over [-1,1]^2, 128 x 128: borders"},
    {"heightfield-noise-0.01", NULL, heightfield_noise_001,
     "heightfield, vertices moved along the normal by up to 0.01% of the "
     "radius (uniform, seeded)"},
    {"heightfield-noise-0.1", NULL, heightfield_noise_01,
     "heightfield, vertices moved along the normal by up to 0.1% of the "
     "radius (uniform, seeded)"},
    {"heightfield-noise-1", NULL, heightfield_noise_1,
     "heightfield, vertices moved along the normal by up to 1% of the "
     "radius (uniform, seeded)"},
    {"cube", NULL, npr_shape_cube, "cube, 8 shared corners: 12 creases"},
    {"cube-split", NULL, npr_shape_cube_split,
     "cube stored as 24 vertices (split normals): welds to 8"},
    {"cylinder", NULL, cylinder, "open cylinder: two rings of border edges"},
    {"grid", NULL, grid,
     "flat 32 x 32 grid: a ring of borders; silhouettes only edge-on"},
    {"bumpy-1k", NULL, bumpy_1k, "bumpy closed surface, ~10^3 triangles"},
    {"bumpy-10k", NULL, bumpy_10k, "bumpy closed surface, ~10^4 triangles"},
    {"bumpy-100k", NULL, bumpy_100k, "bumpy closed surface, ~10^5 triangles"},
    {"bumpy-1m", NULL, bumpy_1m, "bumpy closed surface, ~10^6 triangles"},
    {"slivers", NULL, slivers, "needle and zero-area triangles"},
    {"duplicates", NULL, duplicates, "every 4th face twice"},
    {"fan", NULL, fan, "non-manifold fan: 3+ faces on an edge"},
    {"flipped", NULL, flipped, "some faces reversed"},
    {"tiny", NULL, tiny, "icosphere scaled by 1e-6"},
    {"huge", NULL, huge, "icosphere scaled by 1e6"},
    {"far", NULL, far, "icosphere translated by 1e5"},
    {"nan", NULL, nan_coord, "a NaN and an infinite coordinate (rejected)"},
    {NULL, NULL, NULL, NULL},
};

static const char *const set_standard[] = {
    "bunny", "horse", "cat", "wuson", "wuson-off", "cube-ply", NULL};
static const char *const set_analytic[] = {
    "sphere", "sphere-16", "icosphere-1", "icosphere-3", "icosphere-5",
    "torus", "torus-coarse", "cube", "cube-split", "cylinder", "grid", NULL};
static const char *const set_scaling[] = {
    "bumpy-1k", "bumpy-10k", "bunny", "bumpy-100k", "bumpy-1m", NULL};
static const char *const set_extremes[] = {
    "slivers", "duplicates", "fan", "flipped", "tiny", "huge", "far", "nan",
    NULL};

const npr_model_set npr_model_sets[] = {
    {"standard", "the mesh files of glmark2-data and assimp-testmodels",
     set_standard},
    {"analytic", "generated shapes with known edge counts", set_analytic},
    {"scaling", "10^3 to 10^6 triangles, for cost against size",
     set_scaling},
    {"extremes", "meshes made to break numerics", set_extremes},
    {NULL, NULL, NULL},
};

const npr_model_info *npr_model_find(const char *name)
{
    for (const npr_model_info *i = npr_models; i->name; i++)
        if (strcmp(i->name, name) == 0)
            return i;
    return NULL;
}

const npr_model_set *npr_model_set_find(const char *name)
{
    for (const npr_model_set *s = npr_model_sets; s->name; s++)
        if (strcmp(s->name, name) == 0)
            return s;
    return NULL;
}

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

/* Counts the lines of f from its current position that hold anything but
 * white space; `rest` is what was read of them already. Sets *bad to the
 * first byte that cannot be part of a number (an ASCII PLY body holds
 * numbers only; assimp 5.2 turns a word there into a face whose index
 * count its triangulation then asserts on, found by fuzz_mesh), with
 * *bad_line its line (1 = the first after the header); *bad stays 0 when
 * there is none. nan and inf are let through: the loader names them. */
static unsigned long long count_lines(FILE *f, const char *rest, size_t n,
                                      char *buf, size_t cap, int *bad,
                                      unsigned long long *bad_line)
{
    unsigned long long lines = 0, line = 1;
    int content = 0;
    *bad = 0;
    for (;;) {
        for (size_t i = 0; i < n; i++) {
            unsigned char c = (unsigned char)rest[i];
            if (c == '\n') {
                lines += content;
                content = 0;
                line++;
            } else if (!isspace(c)) {
                content = 1;
                if (!*bad && !isdigit(c) && !strchr("+-.eEnaNAifIFtyTY", c)) {
                    *bad = c;
                    *bad_line = line;
                }
            }
        }
        n = fread(buf, 1, cap, f);
        rest = buf;
        if (n == 0)
            return lines + content;
    }
}

/* An ASCII PLY body against its header: each line holds exactly its
 * element's numbers, a list property its count and then that many, and a
 * list is not empty. assimp 5.2 makes faces of whatever it finds and its
 * triangulation asserts on the miscounted ones (fuzz_mesh found several
 * ways there); this names the line instead. head..end is the header, the
 * body starts at byte `body` of f. Returns 0, or -1 with a message. */
enum { PLY_MAX_ELEMENTS = 32, PLY_MAX_PROPS = 64 };

static int check_ply_body(FILE *f, const char *head, const char *end,
                          long body, const char *path, char *err,
                          size_t errlen)
{
    struct {
        unsigned long long count;
        int props;
        unsigned char list[PLY_MAX_PROPS]; /* 1: a list property */
    } el[PLY_MAX_ELEMENTS];
    int nel = 0;
    for (const char *l = head; l && l < end;) {
        unsigned long long count;
        char word[64];
        if (sscanf(l, "element %63s %llu", word, &count) == 2) {
            if (nel == PLY_MAX_ELEMENTS) {
                snprintf(err, errlen, "%s: the PLY header declares more "
                         "than %d elements", path, PLY_MAX_ELEMENTS);
                return -1;
            }
            el[nel].count = count;
            el[nel++].props = 0;
        } else if (strncmp(l, "property", 8) == 0 && nel > 0) {
            if (el[nel - 1].props == PLY_MAX_PROPS) {
                snprintf(err, errlen, "%s: a PLY element has more than %d "
                         "properties", path, PLY_MAX_PROPS);
                return -1;
            }
            el[nel - 1].list[el[nel - 1].props++] =
                sscanf(l, "property %63s", word) == 1 &&
                strcmp(word, "list") == 0;
        }
        l = strchr(l, '\n');
        l = l ? l + 1 : NULL;
    }
    if (fseek(f, body, SEEK_SET) != 0)
        return 0; /* not seekable: leave it to assimp */
    char *line = NULL;
    size_t cap = 0;
    unsigned long long number = 0;
    int rc = 0;
    for (int e = 0; e < nel && rc == 0; e++)
        for (unsigned long long i = 0; i < el[e].count && rc == 0;) {
            if (getline(&line, &cap, f) < 0)
                goto done; /* cut short: counted by the caller */
            number++;
            char *p = line, *next;
            while (isspace((unsigned char)*p))
                p++;
            if (!*p)
                continue; /* blank lines are skipped, as the count does */
            i++;
            const char *why = NULL;
            for (int k = 0; k < el[e].props && !why; k++) {
                double v = strtod(p, &next);
                if (next == p) {
                    why = "has fewer numbers than its element's properties";
                    break;
                }
                p = next;
                if (!el[e].list[k])
                    continue;
                if (v < 1 || v > 1e6 || v != (double)(long)v) {
                    why = "has a list whose length is not a whole number "
                          "from 1 to 10^6";
                    break;
                }
                for (long j = 0; j < (long)v && !why; j++) {
                    strtod(p, &next);
                    if (next == p)
                        why = "has fewer list entries than its length says";
                    p = next;
                }
            }
            while (!why && isspace((unsigned char)*p))
                p++;
            if (!why && *p)
                why = "has more numbers than its element's properties";
            if (why) {
                snprintf(err, errlen, "%s: line %llu after the PLY header "
                         "%s", path, number, why);
                rc = -1;
            }
        }
done:
    free(line);
    return rc;
}

/* The line "end_header" that ends a PLY header, or NULL. It must be the
 * whole line (up to trailing white space) and end in a newline: assimp
 * 5.2 reads the header word by word and can loop forever otherwise, on
 * "end_headerfloat x" or on a file that stops right after end_header
 * (both found by fuzz_mesh). */
static char *header_end(char *head)
{
    for (char *p = strstr(head, "end_header"); p;
         p = strstr(p + 1, "end_header")) {
        const char *q = p + strlen("end_header");
        while (*q == ' ' || *q == '\t' || *q == '\r')
            q++;
        if ((p == head || p[-1] == '\n') && *q == '\n')
            return p;
    }
    return NULL;
}

/* Looks at the start of a file (or of bytes in memory), for what assimp
 * reports badly or not at all: a PLY header cut short, on which assimp
 * 5.2 loops forever; and an ASCII PLY with fewer lines than its header declares
 * elements (one line each), which assimp reads as zeros, aborts on (an
 * ai_assert when the vertex list is short) or, for a header claiming
 * billions, allocates gigabytes for. */
static int check_stream(FILE *f, const char *path, char *err,
                        size_t errlen)
{
    static char head[65536];
    size_t n = fread(head, 1, sizeof head - 1, f);
    int rc = 0;
    head[n] = '\0';
    /* As assimp decides it: the first three bytes in any case, whatever
     * follows them ("PLYpl9" and "Ply" are PLY headers to it, and hang it
     * as such). */
    int ply = n >= 3 && strncasecmp(head, "ply", 3) == 0;
    char *end = ply ? header_end(head) : NULL;
    if (ply && !end) {
        snprintf(err, errlen, "%s: the PLY header is cut short (no "
                 "line end_header in its first %zu bytes)", path, n);
        rc = -1;
    } else if (ply && strstr(head, "format ascii") &&
               strstr(head, "format ascii") < end) {
        unsigned long long declared = 0, count;
        char kind[64];
        for (const char *l = head; l && l < end;) {
            if (sscanf(l, "element %63s %llu", kind, &count) == 2)
                declared += count;
            l = strchr(l, '\n');
            l = l ? l + 1 : NULL;
        }
        char *body = strchr(end, '\n');
        body = body ? body + 1 : head + n;
        static char buf[65536];
        int bad;
        unsigned long long bad_line = 0;
        unsigned long long lines =
            count_lines(f, body, (size_t)(head + n - body), buf, sizeof buf,
                        &bad, &bad_line);
        if (bad) {
            snprintf(err, errlen, "%s: line %llu after the PLY header "
                     "holds '%c' (byte 0x%02x), which is part of no "
                     "number; an ASCII PLY body holds numbers only", path,
                     bad_line, bad >= 0x20 && bad < 0x7f ? bad : '?', bad);
            rc = -1;
        } else if (lines < declared) {
            snprintf(err, errlen, "%s: the file is cut short: its PLY "
                     "header declares %llu elements, one a line, but only "
                     "%llu lines follow it", path, declared, lines);
            rc = -1;
        } else {
            rc = check_ply_body(f, head, end, (long)(body - head), path, err,
                                errlen);
        }
    }
    if (rc == 0 && ferror(f)) {
        snprintf(err, errlen, "%s: cannot read it: %s", path,
                 strerror(errno));
        rc = -1;
    }
    return rc;
}

/* check_stream on the file, which is opened here: assimp says only
 * "Unable to open file", not why. */
static int check_head(const char *path, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open it: %s", path,
                 strerror(errno));
        return -1;
    }
    int rc = check_stream(f, path, err, errlen);
    fclose(f);
    return rc;
}

/* Headroom for one import beyond what the process maps already. */
#define IMPORT_HEADROOM (4LL << 30)

/* Lowers the soft address-space limit to the current size plus
 * IMPORT_HEADROOM. Returns 1 when it did (old gets the previous limit). */
static int cap_address_space(struct rlimit *old)
{
    long long pages = 0, page = sysconf(_SC_PAGESIZE);
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f)
        return 0;
    int ok = fscanf(f, "%lld", &pages) == 1;
    fclose(f);
    if (!ok || getrlimit(RLIMIT_AS, old) != 0)
        return 0;
    struct rlimit cap = *old;
    rlim_t want = (rlim_t)(pages * page + IMPORT_HEADROOM);
    if (old->rlim_cur != RLIM_INFINITY && old->rlim_cur <= want)
        return 0;
    cap.rlim_cur = want;
    return setrlimit(RLIMIT_AS, &cap) == 0;
}

/* Reads through assimp, from the file at path or, when bytes is not NULL,
 * from n bytes in the format `hint` names (path then only names it in
 * messages), and converts the scene into m. */
static int import(const char *path, const void *bytes, size_t n,
                  const char *hint, npr_mesh *m, char *err, size_t errlen)
{
    /* A file whose header claims billions of elements (assimp-testmodels'
     * invalid/OutOfMemory.off) makes assimp touch gigabytes before it
     * notices: cap the address space while it reads, so the allocation
     * fails at once and assimp reports it. */
    struct rlimit old_limit;
    int limited = cap_address_space(&old_limit);
    /* No aiProcess_JoinIdenticalVertices: it keeps apart vertices that
     * differ in normal or uv (npr_mesh_weld joins by position) and took half
     * of the bunny's load time. */
    unsigned flags = aiProcess_Triangulate | aiProcess_PreTransformVertices |
                     aiProcess_SortByPType | aiProcess_ValidateDataStructure;
    const struct aiScene *sc =
        bytes ? aiImportFileFromMemory(bytes, (unsigned)n, flags, hint)
              : aiImportFile(path, flags);
    if (limited)
        setrlimit(RLIMIT_AS, &old_limit);
    if (!sc) {
        snprintf(err, errlen, "%s: assimp cannot read it: %s", path,
                 aiGetErrorString());
        return -1;
    }
    int rc = from_scene(sc, m, path, err, errlen);
    aiReleaseImport(sc);
    return rc;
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
    if (check_head(path, err, errlen) != 0)
        return -1;
    return import(path, NULL, 0, NULL, m, err, errlen);
}

int npr_model_load(const char *name, npr_mesh *m, char *err, size_t errlen)
{
    memset(m, 0, sizeof *m);
    err[0] = '\0';
    const npr_model_info *info = npr_model_find(name);
    const char *path = info && info->path ? info->path : name;
    char corrupt[PATH_MAX + 512] = "";
    int rc;
    if (info && info->generate) {
        rc = info->generate(m);
        if (rc != 0)
            snprintf(err, errlen, "%s: out of memory generating it", name);
        m->source = "generated";
    } else if (npr_mesh_cache_load(path, m, corrupt, sizeof corrupt) == 0) {
        m->source = "cache";
        return 0; /* stored checked, welded and normalised */
    } else {
        rc = load_file(path, m, err, errlen);
        m->source = "file";
    }
    char why[256];
    if (rc == 0 && npr_mesh_validate(m, why, sizeof why) != 0) {
        snprintf(err, errlen, "%s: %s", path, why);
        rc = -1;
    }
    if (rc == 0 && npr_mesh_weld(m, NPR_WELD_TOLERANCE) != 0) {
        snprintf(err, errlen, "%s: out of memory welding", name);
        rc = -1;
    }
    if (rc != 0) {
        npr_mesh_free(m);
        return -1;
    }
    npr_mesh_normalise(m);
    if (strcmp(m->source, "file") == 0) {
        int stored = npr_mesh_cache_store(path, m);
        /* Said here, once the entry is rewritten, so that one corrupt
         * entry gives one message. */
        if (corrupt[0])
            fprintf(stderr, "nprbench: %s: %s\n", corrupt,
                    stored == 0 ? "rebuilt it from the model file"
                                : "read the model file instead (the entry "
                                  "could not be rewritten)");
    }
    return 0;
}

int npr_model_load_memory(const void *bytes, size_t n, const char *hint,
                          npr_mesh *m, char *err, size_t errlen)
{
    memset(m, 0, sizeof *m);
    err[0] = '\0';
    char what[64];
    snprintf(what, sizeof what, "<%zu bytes of %s>", n, hint);
    if (n == 0 || n > UINT_MAX) {
        snprintf(err, errlen, "%s: empty or too large for assimp", what);
        return -1;
    }
    /* The same look at the start as for files (check_head). */
    FILE *f = fmemopen((void *)bytes, n, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: fmemopen: %s", what, strerror(errno));
        return -1;
    }
    int rc = check_stream(f, what, err, errlen);
    fclose(f);
    if (rc == 0)
        rc = import(what, bytes, n, hint, m, err, errlen);
    m->source = "memory";
    char why[256];
    if (rc == 0 && npr_mesh_validate(m, why, sizeof why) != 0) {
        snprintf(err, errlen, "%s: %s", what, why);
        rc = -1;
    }
    if (rc == 0 && npr_mesh_weld(m, NPR_WELD_TOLERANCE) != 0) {
        snprintf(err, errlen, "%s: out of memory welding", what);
        rc = -1;
    }
    if (rc != 0) {
        npr_mesh_free(m);
        return -1;
    }
    npr_mesh_normalise(m);
    return 0;
}
