/*
 * The one interface every pluggable variant fills.
 *
 * A variant is a static const npr_variant: its name as written in specs,
 * its parameter table, the derived model data it needs, and a glmark2-style
 * lifecycle: setup (untimed), draw (timed, once per frame), teardown. The
 * harness owns everything else: it parses parameters, builds what `needs`
 * asks for, binds the cell's framebuffer, clears it, enables culling where
 * the mesh allows it, and times and syncs each frame. A variant never
 * writes files, reads the clock or parses options itself.
 *
 * Adding a variant is one file in variants/, one line in
 * variants/variant_list.h and its name in its family's list
 * (algorithms/family.c), which also gives its reference. A variant built
 * outside the tree is a plugin instead: include/nprbench/plugin.h is its
 * stable interface, which variants/plugin_variant.c adapts to this one.
 */
#ifndef NPR_VARIANT_H
#define NPR_VARIANT_H

#include <stddef.h>

#include <cglm/cglm.h>

#include "derived.h"
#include "mesh.h"
#include "mesh_gl.h"
#include "params.h"

typedef enum npr_variant_kind {
    NPR_KIND_SHADE, /* `shade=`: fills the surface */
    NPR_KIND_LINES, /* `lines=`: draws edges over it */
    NPR_KIND_COUNT
} npr_variant_kind;

/* Derived model data a variant may ask for (bit set): NPR_NEED(id) for
 * any item of algorithms/derived_list.h, built at most once per model per
 * run and only for cells that ask; the names below for the mesh's own.
 * NPR_NEED_GPU_MESH is no derived item but the mesh uploaded (the
 * harness's, with normals). A parametrised item (creases) takes its
 * parameter from the variant's FLOAT parameter the item names ("crease"). */
#define NPR_NEED_NORMALS NPR_NEED(normals)
#define NPR_NEED_FACE_NORMALS NPR_NEED(face_normals)
#define NPR_NEED_ADJACENCY NPR_NEED(adjacency)
#define NPR_NEED_CREASES NPR_NEED(creases) /* implies adjacency and face
                                              normals */
#define NPR_NEED_GPU_MESH (1u << 31)
_Static_assert(NPR_ITEM_COUNT < 31, "derived items fit below the GPU bit");

/* What setup receives. Everything is owned by the harness and outlives the
 * variant's state; what the variant did not ask for is NULL. The harness
 * builds it in one place (npr_cell_scene, harness/runner.h) for the
 * cell's variants and the capture pass's references alike. */
typedef struct npr_scene {
    const struct npr_variant *variant; /* the variant being set up */
    const char *model; /* the model's name as specs name it ("bunny") */
    const npr_mesh *mesh;
    const npr_gpu_mesh *gpu;
    /* Every derived item the variant's needs name, by id (npr_scene_item);
     * the mesh's own are also given typed below. */
    const void *item[NPR_ITEM_COUNT];
    const float *face_normals;       /* 3 per face */
    const npr_adjacency *adjacency;
    const uint32_t *creases;         /* edge indices into adjacency */
    uint32_t crease_count;
    const npr_value *params;  /* one per entry of the variant's table */
    int width, height;
    unsigned seed;
} npr_scene;

/* What draw receives each frame. The model matrix is the identity (models
 * are normalised into the unit sphere at load), so object and world space
 * coincide. */
typedef struct npr_frame {
    int index;             /* frame number along the camera path */
    mat4 view, proj, mvp;
    vec3 eye;              /* eye position in object space */
    int ortho;             /* orthographic projection: the view direction
                              is eye (the camera looks at the origin) */
    int width, height;     /* the target's viewport in pixels */
    vec3 light;            /* unit direction towards the light, object space */
    /* 1 when the harness asks for every line the variant emits drawn
     * opaque, whatever its fade (the capture pass's line masks for
     * accuracy: fade changes how lines look, not where they are); 0 for
     * the frame as it is shown and timed. */
    int unfaded;
} npr_frame;

/* What a line variant drew in its last frame, for the line scores and
 * edges_tested (the capture pass asks after each frame). Either mesh
 * edges (the silhouette family) or segments inside faces (lines where a
 * function on the surface crosses zero), or neither when the variant
 * does not know its lines on the CPU: its lines are then scored on
 * pixels. */
typedef struct npr_line_report {
    const uint32_t *edges; /* indices into the adjacency, no duplicates,
                              any order; NULL when it draws no edges */
    uint32_t count;
    /* Segments inside faces: segment i runs from segments[6i .. 6i+2] to
     * segments[6i+3 .. 6i+5] (object space) and lies on face
     * segment_faces[i]. NULL when it draws none. */
    const float *segments;
    const uint32_t *segment_faces;
    uint32_t segment_count;
    double tested; /* fraction of the adjacency's edges (or faces, for
                      segments) the frame examined; < 0 when the variant
                      examines none (image space) */
} npr_line_report;

typedef struct npr_variant {
    const char *name;     /* "gooch.vertex" */
    npr_variant_kind kind;
    const char *summary;  /* one line for `nprbench list` */
    const char *cite;     /* the paper or program it follows */
    const npr_param_def *params; /* NULL-terminated; may be NULL */
    /* Parameters added after runs were recorded, as results/spec_keys.h's
     * late harness keys are: "NAME=VALUE[:NAME=VALUE...]", each VALUE what
     * builds before NAME behaved as if it held. `nprbench ab` leaves NAME
     * out of the spec it gives a build that lacks it where the cell holds
     * VALUE, and refuses the cell otherwise (harness/ab.h). NULL: none. */
    const char *late;
    unsigned needs;       /* NPR_NEED bits */
    /* Line variants: 1 when the edge set it finds is exactly the
     * reference's (an exact search, not an approximation); runs.csv's
     * lines_exact. 0 otherwise. */
    int exact;
    /* What the family's shared code needs of this variant (its shaders, its
     * pencil kind), for a setup shared by a family (npr_gooch_setup,
     * npr_cel_setup, npr_pencil_create), which reads it as
     * scene->variant->impl. NULL if none. */
    const void *impl;
    /* Creates GL objects for the cell. Returns 0, or -1 with a message. */
    int (*setup)(const npr_scene *scene, void **state, char *err,
                 size_t errlen);
    /* Optional: the frame's CPU work before any draw is submitted (edge
     * extraction, face binning, texture choice). The harness calls it just
     * before draw, inside the frame's time, and also times it on its own
     * as cpu_ms. NULL when the variant has no CPU stage. */
    void (*cpu)(void *state, const npr_frame *frame);
    /* Issues the frame's work. GL state it changes beyond programs, VAOs
     * and textures it must restore. */
    void (*draw)(void *state, const npr_frame *frame);
    /* Optional: bytes of GL buffers and textures the variant allocated in
     * setup (beyond the harness's mesh and target), for gpu_bytes. */
    size_t (*gpu_bytes)(const void *state);
    /* Optional: the part of gpu_bytes that is textures (stroke textures,
     * a tone ramp, G-buffer attachments), for tex_bytes. NULL: none. */
    size_t (*texture_bytes)(const void *state);
    /* Line variants: what the last frame found (see npr_line_report). */
    void (*report)(const void *state, npr_line_report *out);
    void (*teardown)(void *state);
} npr_variant;

/* The registry: a NULL-terminated list, the built-ins generated from
 * variants/variant_list.h (variants/registry.c), then any registered at
 * run time (plugins, harness/plugin.h). */
extern const npr_variant *const *npr_variants;

/* Adds v (which must outlive the process's use of the registry) after
 * the variants there. Returns 0, or -1 with a message when its name is
 * taken, by a variant of either kind. */
int npr_variant_register(const npr_variant *v, char *err, size_t errlen);

/* The variant of that kind and name, or NULL. */
const npr_variant *npr_variant_find(npr_variant_kind kind, const char *name);

/* A parameter's value by name. A name the variant does not declare (a
 * misspelling) aborts with the variant's and the parameter's names, in
 * every build (NPR_CHECK). */
const npr_value *npr_variant_param(const npr_variant *v,
                                   const npr_value *params, const char *name);

/* Values for the parameters of `to` (out: one per entry of its table):
 * those of `from` (values) where the two share a name, else, where from
 * has a UNIFORMS parameter (params.h) holding u_NAME, that value for
 * to's parameter NAME (shade=glsl's u_cool=#3045b5 is gooch.pixel's
 * cool=), else to's defaults, as a family's reference gets them.
 * Returns 0, or -1 with a message. */
int npr_variant_shared_params(const npr_variant *from,
                              const npr_value *values, const npr_variant *to,
                              npr_value *out, char *err, size_t errlen);

/* The reference of v's family (algorithms/family.h: the most accurate
 * way the harness renders what v approximates), a registered variant of
 * v's kind that gets v's values for the parameters they share; NULL when
 * the family has none (or is judged against the target tone). */
const npr_variant *npr_variant_reference(const npr_variant *v);

/* 1 when v's family is judged against the target tone t = (1 + n.l) / 2
 * its strokes are meant to convey (pencil; results/tone_repro.h). */
int npr_variant_target_tone(const npr_variant *v);

struct npr_family; /* algorithms/family.h */

/* The family a cell's variant v with those parameter values (one per
 * entry of v's table) is judged as: the one v's family_key parameter
 * names (shade=glsl:glsl_family=gooch is judged as gooch), else v's
 * family (algorithms/family.h). NULL when no family lists v. */
const struct npr_family *npr_variant_family(const npr_variant *v,
                                            const npr_value *params);

/* npr_variant_reference and npr_variant_target_tone of v as a cell with
 * those parameter values is judged (npr_variant_family). */
const npr_variant *npr_variant_reference_at(const npr_variant *v,
                                            const npr_value *params);
int npr_variant_target_tone_at(const npr_variant *v, const npr_value *params);

/* npr_variant_param of the scene's variant and parameters. */
const npr_value *npr_scene_param(const npr_scene *scene, const char *name);

/* Derived item `id` of the scene. An item the variant's needs do not name
 * (nor the items they are built from) aborts with the variant's and the item's names, in every build. */
const void *npr_scene_item(const npr_scene *scene, npr_item_id id);

#endif
