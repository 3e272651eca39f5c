/*
 * nprbench's plugin interface: a variant of a shading or line technique
 * built outside nprbench's source tree, as a shared library that
 * nprbench loads with `--plugin FILE.so` or from a directory of
 * NPR_PLUGIN_PATH. Once loaded, a plugin variant is listed, swept, timed,
 * scored, compared and viewed like a built-in one.
 *
 * This header is the whole contract, and it is self-contained: it needs
 * only the C standard library's <stddef.h> and <stdint.h>, and a plugin
 * links nothing of nprbench's, nor GL itself (build it with
 * `cc -shared -fPIC $(pkg-config --cflags nprbench)`). GL's entry points
 * come from the harness (npr_plugin_scene.gl_proc); a plugin that wants
 * GL's types and constants includes <GL/glcorearb.h>, which is headers
 * only.
 *
 * A plugin exports one symbol, its table:
 *
 *   static const npr_plugin_variant variants[] = {{.name = "my.flat", ...}};
 *   NPR_PLUGIN_EXPORT const npr_plugin npr_plugin_entry = {
 *       NPR_PLUGIN_ABI, 1, variants};
 *
 * nprbench first opens the file in a child process, which checks the
 * table (ABI version, names, kinds, parameter types, callbacks), so that
 * a library that crashes on load is refused with a message instead of
 * ending nprbench; it then opens it itself. A table of another ABI
 * version is refused, naming both versions; so is a variant whose name a
 * built-in variant or an earlier plugin already has.
 *
 * Each cell runs in its own process: a plugin that crashes in setup or
 * draw fails that cell's row (status crashed, the signal in its error)
 * and the run goes on.
 *
 * The lifecycle is the harness's (glmark2's): setup once per cell,
 * untimed; then per frame cpu (optional, timed on its own as cpu_ms too)
 * and draw, both timed; teardown. Before draw the harness has bound the
 * cell's framebuffer, set its viewport, cleared colour and depth, enabled
 * the depth test and, where the mesh allows, back-face culling. A variant
 * never writes files or reads the clock; GL state it changes beyond
 * programs, vertex arrays and textures it restores.
 */
#ifndef NPRBENCH_PLUGIN_H
#define NPRBENCH_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The version of this interface. A change to any struct below, or to
 * what its fields mean, raises it; nprbench loads only tables of its own
 * version. */
#define NPR_PLUGIN_ABI 1

/* The name of the one symbol a plugin exports. */
#define NPR_PLUGIN_ENTRY_NAME "npr_plugin_entry"

/* Marks the table visible, for a plugin built with -fvisibility=hidden. */
#if defined(__GNUC__)
#define NPR_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define NPR_PLUGIN_EXPORT
#endif

/* What a variant draws: the surface (spec key shade=) or lines over it
 * (lines=). */
typedef enum npr_plugin_kind {
    NPR_PLUGIN_SHADE = 0,
    NPR_PLUGIN_LINES = 1
} npr_plugin_kind;

/* A parameter's type, as specs write it: INT "12", FLOAT "0.5", COLOR
 * "#rrggbb", ENUM one of `choices` ("a|b|c"). */
typedef enum npr_plugin_param_type {
    NPR_PLUGIN_INT = 0,
    NPR_PLUGIN_FLOAT = 1,
    NPR_PLUGIN_COLOR = 2,
    NPR_PLUGIN_ENUM = 3
} npr_plugin_param_type;

/* One parameter of a variant. A spec sets it as NAME=VALUE (or
 * VARIANT.NAME=VALUE); `nprbench list` shows help, range and default.
 * min and max bound INT and FLOAT (inclusive; give both, `nprbench list`
 * shows them); def is the default as a spec writes it and must parse. Tables end with an entry whose name is
 * NULL. */
typedef struct npr_plugin_param {
    const char *name;
    npr_plugin_param_type type;
    const char *def;
    double min, max;
    const char *choices; /* ENUM only: "a|b|c" */
    const char *help;
} npr_plugin_param;

/* A parameter's value for a cell, parsed and checked by the harness. */
typedef struct npr_plugin_value {
    const char *text; /* canonical text, as runs.csv writes it */
    long i;           /* INT; ENUM: index into choices */
    double f;         /* FLOAT (and INT, as a double) */
    float rgb[3];     /* COLOR, each channel in [0, 1] */
} npr_plugin_value;

/* A GL entry point, to be cast to its PFNGL...PROC type. */
typedef void (*npr_plugin_glproc)(void);

/* What setup receives. Everything is the harness's and outlives the
 * variant's state (until teardown returns). */
typedef struct npr_plugin_scene {
    const char *model; /* the model's name as specs write it ("bunny") */
    /* The mesh, normalised into the unit sphere around the origin:
     * 3 floats a vertex for positions and normals (area-weighted, unit
     * length), 3 indices a face, counter-clockwise seen from outside. */
    const float *positions;
    const float *normals;
    const uint32_t *indices;
    uint32_t vertex_count, face_count;
    /* The same mesh uploaded: a vertex array with position at attribute
     * 0 and normal at attribute 1 (vec3 in GLSL whatever the vertex
     * format), and its index buffer: index_count indices of index_type
     * (GL_UNSIGNED_SHORT or GL_UNSIGNED_INT). draw_mesh binds it and
     * draws every triangle as the harness draws it for built-in
     * variants (in the parts split= asks for); prefer it to drawing
     * the vertex array by hand, so that timings compare. */
    unsigned vao;
    int32_t index_count;
    unsigned index_type;
    void (*draw_mesh)(const struct npr_plugin_scene *scene);
    /* One value per entry of the variant's parameter table, in its
     * order. */
    const npr_plugin_value *params;
    int param_count;
    int width, height; /* the cell's target in pixels */
    unsigned seed;     /* the cell's seed= */
    /* GL's entry point of that name ("glCreateShader"), NULL when the
     * driver lacks it. Valid from setup to teardown, on the harness's
     * thread; the context is OpenGL 3.3 core or later. */
    npr_plugin_glproc (*gl_proc)(const char *name);
    const void *harness; /* the harness's own; do not touch */
} npr_plugin_scene;

/* What cpu and draw receive each frame. Matrices are column-major, as
 * glUniformMatrix4fv takes them without transposing; the model matrix is
 * the identity, so object and world space coincide. */
typedef struct npr_plugin_frame {
    int index;      /* frame number along the camera path */
    float view[16], proj[16], mvp[16];
    float eye[3];   /* the eye in object space */
    int ortho;      /* 1: orthographic projection, looking at the origin */
    int width, height; /* the viewport in pixels */
    float light[3]; /* unit direction towards the light, object space */
    /* Line variants: 1 when the harness asks for every line drawn opaque,
     * whatever fading the variant does (the capture pass's line masks);
     * 0 for frames as they are shown and timed. */
    int unfaded;
} npr_plugin_frame;

/* One variant. Zero-initialised fields are "none". */
typedef struct npr_plugin_variant {
    const char *name;    /* as specs write it: "my.flat"; letters, digits,
                            '.', '_' and '-' */
    npr_plugin_kind kind;
    const char *summary; /* one line for `nprbench list` */
    const char *cite;    /* the paper or program it follows */
    /* Optional: the family (`nprbench list families`) of the kind's
     * built-in variants it joins, e.g. "gooch": its cells are then
     * scored against that family's reference and given their speed
     * ratio to its base, like the family's own. NULL: none (ratio_base=
     * names a base). */
    const char *family;
    const npr_plugin_param *params; /* NULL-terminated; NULL: none */
    /* Creates the cell's GL objects into *state. Returns 0, or -1 with a
     * message in err (errlen bytes), which becomes the row's error. */
    int (*setup)(const npr_plugin_scene *scene, void **state, char *err,
                 size_t errlen);
    /* Optional: the frame's CPU work, before draw. */
    void (*cpu)(void *state, const npr_plugin_frame *frame);
    /* Issues the frame's GL work. */
    void (*draw)(void *state, const npr_plugin_frame *frame);
    /* Releases what setup made. */
    void (*teardown)(void *state);
    /* Optional: bytes of GL buffers and textures setup allocated, for
     * runs.csv's gpu_bytes. */
    size_t (*gpu_bytes)(const void *state);
} npr_plugin_variant;

/* The table a plugin exports as npr_plugin_entry. */
typedef struct npr_plugin {
    /* NPR_PLUGIN_ABI of the header it was built with. First in every
     * version, so that any nprbench can read it and refuse a table of
     * another version before reading on. */
    unsigned abi;
    unsigned count; /* entries of variants */
    const npr_plugin_variant *variants;
} npr_plugin;

#ifdef __cplusplus
}
#endif

#endif
