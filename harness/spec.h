/*
 * Specs, sweeps and suites: from text to cells.
 *
 * A spec is key=value pairs joined by ':' (model=bunny:shade=gooch.vertex).
 * A value with commas is a sweep: one cell per value, and the cells of a
 * line are the product of all its sweeps. A suite file holds one spec a
 * line; '#' at the start of a line or after white space starts a comment
 * (so colours such as cool=#3045b5 need no escaping); a line starting with
 * ':' sets defaults for the lines after it.
 *
 * The harness owns the keys in NPR_HARNESS_KEYS (results/spec_keys.h, the
 * table with their attributes); every other key belongs to a variant. In a
 * line that sweeps several variants, a variant key applies to the cells
 * whose variants declare it; a key that no variant of the line declares is
 * an error.
 *
 * lines= may name several line variants joined by '+'
 * (lines=silhouette.tree+silhouette.image), drawn in that order; a comma
 * still starts the next value of a sweep. A plain variant key (width=3)
 * applies to every variant of the cell that declares it; one qualified
 * with a variant's full name (silhouette.tree.width=3) to that variant
 * alone, and over a plain one given at the same level (the defaults, or
 * the spec itself). A qualified key of the spec must name a variant of
 * its line and a parameter that variant has.
 *
 * shade=glsl (variants/glsl.c) takes any key u_NAME (u_tint=0.2/0.4/0.6,
 * u_cool=#3045b5): its uniforms are known only once its shaders link, so
 * the parser checks the value's grammar (params.h, UNIFORMS) and the
 * setup its name and type. A file path (vert=FILE) is made absolute at
 * parse time and cannot hold ':' or ',', which the grammar takes; the
 * parser says so where one cut a path.
 */
#ifndef NPR_SPEC_H
#define NPR_SPEC_H

#include <stddef.h>

#include "backend.h"
#include "camera.h"
#include "params.h"
#include "spec_text.h"
#include "variant.h"

/* Order matches the `save` key's choices; first, the zero value, is the
 * default. */
typedef enum npr_save {
    NPR_SAVE_FIRST,  /* capture-0000.png only: one frame a cell */
    NPR_SAVE_NONE,
    NPR_SAVE_FRAMES, /* every capture as PNG */
    NPR_SAVE_ALL,    /* and each one's depth and position as EXR */
    NPR_SAVE_COUNT
} npr_save;

#define NPR_SAVE_CHOICES "first|none|frames|all"

typedef enum npr_key {
#define NPR_KEY_ENUM(id, ...) NPR_KEY_##id,
    NPR_HARNESS_KEYS(NPR_KEY_ENUM)
#undef NPR_KEY_ENUM
    NPR_KEY_COUNT
} npr_key;

/* The harness keys as a parameter table (NULL-terminated). */
extern const npr_param_def npr_harness_params[];

enum { NPR_MAX_PARAMS = 16, NPR_MAX_CELLS = 20000 };

/* repeat=auto's value of opts.repeat (and of key[NPR_KEY_REPEAT].i), and
 * the fewest repetitions it runs: the smallest sample with a
 * distribution-free 95% interval of a median. */
enum { NPR_REPEAT_AUTO = 0, NPR_REPEAT_AUTO_MIN = 6 };


/* Orders match the keys' choices. */
typedef enum npr_faces { NPR_FACES_ON, NPR_FACES_OFF } npr_faces;
typedef enum npr_projection {
    NPR_PROJECTION_PERSPECTIVE,
    NPR_PROJECTION_ORTHO
} npr_projection;
typedef enum npr_light {
    NPR_LIGHT_CAMERA,
    NPR_LIGHT_WORLD,
    NPR_LIGHT_OBJECT
} npr_light;
typedef enum npr_sync { NPR_SYNC_FINISH, NPR_SYNC_FENCE } npr_sync;
/* ref=: off, on (the family's reference), analytic (on, and suggestive
 * contours against the closed-form truth). */
typedef enum npr_ref { NPR_REF_OFF, NPR_REF_ON, NPR_REF_ANALYTIC } npr_ref;
/* opt=: the mesh as the GPU gets it: its triangle and vertex order (the
 * model cache puts it in that order) and its vertex format (the runner
 * uploads it in that one). */
typedef enum npr_opt {
    NPR_OPT_CACHE,
    NPR_OPT_NONE,
    NPR_OPT_OVERDRAW,
    NPR_OPT_PACKED,
    NPR_OPT_PACKED16
} npr_opt;
/* lod=: a fraction of the faces, or a level chosen by pixel error once
 * for the cell (auto) or each frame (path); the word's index + 1, as the
 * FLOAT parser gives it. */
typedef enum npr_lod_mode {
    NPR_LOD_FRACTION,
    NPR_LOD_AUTO,
    NPR_LOD_PATH
} npr_lod_mode;

/* The numeric harness keys, decoded once from key[] when the cell is made
 * (key[].text stays the canonical text that specs and runs.csv write). */
typedef struct npr_cell_opts {
    npr_faces faces;
    npr_backend_kind backend;
    int width, height;
    int samples, frames, warmup;
    int repeat;       /* NPR_REPEAT_AUTO for repeat=auto */
    double target;    /* target= as a fraction (3 -> 0.03) */
    int repeat_max;
    npr_camera_path camera;
    double azimuth, elevation, distance; /* camera=static's pose */
    /* camera=flight's poses, in npr_flight_load's process-wide cache (see
     * there why a cell points at them); set by npr_cell_camera_resolve,
     * not by npr_cell_opts_decode; NULL for other paths. */
    const npr_flight *flight;
    npr_projection projection;
    double near, far; /* 0: automatic */
    double speed;
    npr_light light;
    double light_azimuth, light_elevation; /* degrees */
    unsigned seed;
    npr_sync sync;
    npr_opt opt;
    npr_lod_mode lod_mode;
    double lod;       /* lod=FRACTION's fraction; 1 for auto and path */
    double lod_px;    /* auto and path's tolerance, pixels */
    double duration;  /* seconds; 0: off */
    int captures, capture_stride;
    npr_save save;
    int ref;          /* NPR_REF_OFF, _ON or _ANALYTIC */
    int line_tol_px;  /* pixel scoring's tolerance */
    double cell_timeout;
    int split;
} npr_cell_opts;

/* A cell's variants, each in a slot: slot 0 holds the shading variant
 * (NULL: none), slots 1 .. line_count the line variants in the order
 * lines= names them. Slot k of a cell of at most one line variant is thus
 * its variant of kind k: variant[NPR_KIND_LINES] is the first line
 * variant, NULL when the cell draws no lines. */
enum { NPR_MAX_LINE_VARIANTS = 4, NPR_CELL_SLOTS = 1 + NPR_MAX_LINE_VARIANTS };
_Static_assert(NPR_KIND_SHADE == 0 && NPR_KIND_LINES == 1,
               "a cell's slot 0 is its shading, slot 1 its first lines");

/* One cell: a suite line after sweep expansion. */
typedef struct npr_cell {
    char origin[300];           /* "file.suite:12" or "-b #1" */
    char set[64];               /* the set= its model came from, or "" */
    npr_value key[NPR_KEY_COUNT];
    npr_cell_opts opts;         /* key[] decoded (npr_cell_opts_decode) */
    const npr_variant *variant[NPR_CELL_SLOTS]; /* by slot; NULL for none */
    /* each slot's parameter values, one per entry of its variant's table */
    npr_value params[NPR_CELL_SLOTS][NPR_MAX_PARAMS];
    int line_count;             /* 0 .. NPR_MAX_LINE_VARIANTS */
} npr_cell;

/* The slots in use: loops over a cell's variants read
 * for (s = 0; s < npr_cell_slot_count(c); s++) if (c->variant[s]) ... */
static inline int npr_cell_slot_count(const npr_cell *c)
{
    return 1 + c->line_count;
}

/* The slot that holds v in c, or -1 (also for v NULL). */
static inline int npr_cell_slot_of(const npr_cell *c, const npr_variant *v)
{
    for (int s = 0; v && s < npr_cell_slot_count(c); s++)
        if (c->variant[s] == v)
            return s;
    return -1;
}

/* The line variants a lines= value names, in order, into out: none for
 * "none", else up to NPR_MAX_LINE_VARIANTS names joined by '+' (white
 * space around a name is ignored). Returns their count, or -1 with a
 * message naming the value and the name that is unknown, repeated or one
 * too many. */
int npr_lines_split(const char *text,
                    const npr_variant *out[NPR_MAX_LINE_VARIANTS], char *err,
                    size_t errlen);

/* The variant key that sets parameter `param` of slot s's variant alone,
 * as npr_cell_params_text writes it: qualified ("silhouette.tree.width")
 * in a cell of several line variants, plain ("width") otherwise. */
void npr_cell_param_key(const npr_cell *c, int s, const char *param,
                        char *out, size_t n);

typedef struct npr_cell_list {
    npr_cell *cells;
    size_t count, cap;
} npr_cell_list;

void npr_cell_list_free(npr_cell_list *l);

/* Fills c->opts from c->key[]; npr_spec_expand calls it for every cell. */
void npr_cell_opts_decode(npr_cell *c);

/* The most repetitions the cell can run: repeat=, or repeat_max= for
 * repeat=auto. */
int npr_cell_max_reps(const npr_cell *c);

/* Parses one spec (no comment, no leading ':') and appends its cells to out,
 * with `defaults` (a spec, may be NULL or empty) under it. origin names the
 * spec in messages. Returns 0, or -1 with a message that names origin, the
 * key and what is allowed; out is unchanged on error. */
int npr_spec_expand(const char *spec, const char *defaults,
                    const char *origin, npr_cell_list *out, char *err,
                    size_t errlen);

/* Reads a suite file and appends all its cells, with `base` (a spec, may be
 * NULL) as the defaults under the suite's own. Same error contract. */
int npr_suite_load(const char *path, const char *base, npr_cell_list *out,
                   char *err, size_t errlen);

/* A suite argument as `run` and `ab` take it: an existing path, or a name
 * in the suites folder, npr_suites_dir() (harness/paths.h): "default" ->
 * .../default.suite. */
void npr_suite_path(const char *arg, char *out, size_t n);

/* npr_suite_load for suite text in memory: n bytes (no NUL needed), `name`
 * standing for the file in origins and messages ("name:12"). */
int npr_suite_parse(const char *text, size_t n, const char *name,
                    const char *base, npr_cell_list *out, char *err,
                    size_t errlen);

/* The cell's variant parameters with their effective values, in spec
 * grammar ("cool=#3045b5:warm=#f2c84b"), slot by slot; "" when none. Each
 * key is npr_cell_param_key's: plain in a cell of at most one line
 * variant, qualified by its variant's name in one of several
 * ("silhouette.tree.width=2:silhouette.image.width=2:..."). */
void npr_cell_params_text(const npr_cell *c, char *buf, size_t n);

/* 1 when late key k's default is the value builds without k implied
 * (within k's tolerance): where a cell holds that default, a spec without
 * k means the same to this build and to those. 0 for a key that is not
 * NPR_ATTR_LATE (results/spec_keys.h). */
int npr_key_default_is_implied(npr_key k);

/* 1 when the cell holds the value builds without late key k implied,
 * numbers within k's tolerance: such a build runs the cell as this one
 * does with k left out. 0 for a key that is not NPR_ATTR_LATE. */
int npr_cell_key_is_implied(const npr_cell *c, npr_key k);

/* 1 when the cell holds key k's default, the values compared as parsed
 * (target=3.0 holds the default 3). */
int npr_cell_key_at_default(const npr_cell *c, npr_key k);

/* The cell's full spec: every harness key, then the params; a late key
 * that holds a default builds without it implied is left out, unless it
 * is NPR_ATTR_WRITTEN (results/spec_keys.h says why). Running it with -b
 * reproduces the cell. */
void npr_cell_spec_text(const npr_cell *c, char *buf, size_t n);

/* Checks the cell's camera keys against its path and loads camera=flight's
 * poses into c->opts.flight: a pose key away from its default needs
 * camera=static, flight= needs camera=flight and camera=flight needs a
 * readable flight=, and near= and far= must clear the path's distances.
 * npr_spec_expand calls it for every cell; a caller that edits key[] (the
 * viewer) calls npr_cell_opts_decode and then this. Returns 0, or -1 with
 * a message naming the key, the file and line of a bad flight, and what
 * to do. */
int npr_cell_camera_resolve(npr_cell *c, char *err, size_t errlen);

/* The cell's camera for npr_camera_eval: path, speed, pose and flight. */
npr_camera npr_cell_camera(const npr_cell *c);

/* Checks that truth variant `truth` (algorithms/analytic.h) has a closed
 * form on the cell's model for every frame of the cell's camera
 * (npr_analytic_truth_available). Returns 0, or -1 with a message that
 * begins with `who`, names the truth and the model, and says which
 * models have it and, for those that need their axis view, the keys
 * that give it (projection=ortho:camera=static:azimuth=0:elevation=0 for
 * the height field). */
int npr_cell_truth_check(const npr_cell *c, const char *truth,
                         const char *who, char *err, size_t errlen);

/* Every truth the cell needs: each of its line variants that is a truth
 * variant (it draws nothing without its closed form), and with
 * ref=analytic each truth its line variants' families score against
 * (algorithms/family.h, `truth`). npr_spec_expand calls it for every
 * cell, after npr_cell_camera_resolve. Returns 0, or -1 with
 * npr_cell_truth_check's message. */
int npr_cell_truths_check(const npr_cell *c, char *err, size_t errlen);

#endif
