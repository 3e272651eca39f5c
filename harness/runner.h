/*
 * Running cells: the timing loop and the per-cell GL lifecycle.
 *
 * A runner keeps what outlives one cell: the GL backend (reopened only
 * when a cell asks for another) and the loaded models with the derived data
 * built for them, each built at most once per model per run.
 */
#ifndef NPR_RUNNER_H
#define NPR_RUNNER_H

#include <stddef.h>
#include <stdint.h>

#include "runs_metrics.h"
#include "spec.h"
#include "stats.h"
#include "variant.h"

typedef struct npr_runner npr_runner;
typedef struct npr_cell_ctx npr_cell_ctx;

/* Where a cell's result stands: X(NAME, the name runs.csv writes). NONE
 * (zero) until known. */
#define NPR_CELL_STATUS(X)                                                   \
    X(NONE, "")                                                              \
    X(OK, "ok")                                                              \
    X(ERROR, "error")                                                        \
    X(CRASHED, "crashed")                                                    \
    X(TIMEOUT, "timeout")                                                    \
    X(INTERRUPTED, "interrupted")                                            \
    X(RUNNING, "running")

typedef enum npr_cell_status {
#define NPR_CELL_STATUS_ENUM_(name, text) NPR_CELL_##name,
    NPR_CELL_STATUS(NPR_CELL_STATUS_ENUM_)
#undef NPR_CELL_STATUS_ENUM_
    NPR_CELL_STATUS_COUNT
} npr_cell_status;

/* The status's name, as runs.csv writes it ("" for NONE). */
static inline const char *npr_cell_status_name(npr_cell_status s)
{
    static const char *const names[] = {
#define NPR_CELL_STATUS_NAME_(name, text) text,
        NPR_CELL_STATUS(NPR_CELL_STATUS_NAME_)
#undef NPR_CELL_STATUS_NAME_
    };
    return (unsigned)s < NPR_CELL_STATUS_COUNT ? names[s] : "";
}

/* Rows of the scorers' tidy files (lines.csv ...), as "FILE\tROW\n"
 * lines: plain bytes, so that they come back from a cell's child process
 * inside its result. */
enum { NPR_TIDY_BYTES = 8192 };
typedef struct npr_tidy_rows {
    char text[NPR_TIDY_BYTES];
    size_t used;
    int dropped; /* rows that did not fit */
} npr_tidy_rows;

/* The harness's own tidy file beside the scorers': built.csv, one row
 * per derived item a cell built (results/README.md). */
#define NPR_BUILT_CSV "built.csv"
#define NPR_BUILT_CSV_HEADER "item,param,ms,bytes"

typedef struct npr_cell_result {
    int ok;
    npr_cell_status status; /* ok, error, crashed, timeout (NONE until
                               known) */
    char error[1024];
    char warning[512];   /* what the row's numbers should be read with */
    char backend[32]; /* what started: egl-device, egl-surfaceless, osmesa */
    char gl_vendor[128], gl_renderer[256], gl_version[128];
    int loaded;          /* the model loaded: the fields below are set */
    unsigned vertices, faces;
    npr_mesh_stats stats; /* of the mesh as drawn */
    double model_scale;  /* the file's bounding-sphere radius */
    const char *model_source; /* "file", "cache" or "generated" */
    /* Level of detail (lod= other than 1; has_lod): the coarsest level
     * drawn's reached error (meshoptimizer's estimate) relative to the
     * full mesh's extent and in model units, the most pixels it spans
     * along the path, what simplifying the levels drawn took when they
     * were built, and their face counts, coarsest first, joined by ';'. */
    int has_lod;
    double lod_error, lod_units, lod_px, lod_ms;
    double lod_hausdorff; /* sampled, of the coarsest level against the
                             full mesh (model units); NaN when not taken */
    char lod_levels[128];
    int cull;            /* back faces culled (closed, oriented mesh) */
    double load_ms;      /* reading and welding the model (0 if cached) */
    double prep_ms;      /* derived data this cell built */
    char built[128];     /* what it built, "normals,cache_order"; "" if none */
    double setup_ms;     /* uploads, framebuffer, variants' setup */

    /* Repetitions: filled one by one (in any order with --interleave). */
    int repeats;         /* asked for (repeat=auto: repeat_max); after
                            npr_cell_result_finish, those that ran */
    int auto_capped;     /* repeat=auto: 1 when it stopped at repeat_max,
                            0 when the interval was narrow enough; -1
                            for a fixed repeat= */
    double **rep_ms;     /* rep_ms[r]: rep_frames[r] frame times, or NULL */
    int *rep_frames;
    double *rep_fps;     /* frames / sum of frame times, per repetition */
    double gpu_ms_sum;   /* GL_TIME_ELAPSED over timed frames (GPUs only) */
    long gpu_frames;
    double cpu_ms_sum;   /* variants' CPU stages over timed frames */
    long cpu_frames;     /* 0 when no variant of the cell has one */
    double faces_sum;    /* triangles drawn, over timed frames */
    long faces_frames;
    double tested_sum;   /* line variant's fraction of edges examined, */
    long tested_frames;  /* over timed frames; 0 frames: none examined */
    size_t gpu_bytes;    /* mesh, targets and the variants' own buffers,
                            the most the cell held */
    size_t tex_bytes;    /* the variants' textures, part of gpu_bytes */

    /* Filled by npr_cell_result_finish. */
    double fps;          /* median over repetitions */
    double fps_ci_lo, fps_ci_hi; /* 95% bootstrap interval of that median */
    double *frame_ms;    /* every timed frame, repetitions in order */
    size_t frame_count;
    npr_ft_stats ft;     /* over all timed frames */

    /* Filled by the capture pass's scorers (harness/scorer.h): their
     * runs.csv columns, each with its has_ flag, and their tidy rows. */
    npr_runs_metrics scored;
    npr_tidy_rows tidy;
    int captures;        /* frames captured */
    int resumed_reps;    /* --resume: repetitions kept from before
                            (harness/resume.h), 0 otherwise */
} npr_cell_result;

/* Appends one row (text after the cell's index, without a newline) to
 * the tidy file `file` in res's tidy rows; rows past the room are
 * dropped and counted. */
void npr_tidy_add_to(npr_cell_result *res, const char *file,
                     const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Appends src's rows (another unit's result) to dst's, whole or not at
 * all (then counted as dropped). */
void npr_tidy_append(npr_tidy_rows *dst, const npr_tidy_rows *src);

npr_runner *npr_runner_create(void);
/* 1 when the runner holds the model of that name, loaded without error. */
int npr_runner_has_model(const npr_runner *r, const char *name);
/* Closes the backend and frees the models. */
void npr_runner_destroy(npr_runner *r);

/* Opens a cell: backend, model, derived data, GPU mesh, framebuffer and the
 * variants' setup, filling the descriptive fields of res (backend, GL
 * strings, counts, cull, load/prep/setup times). Returns the context, or
 * NULL with res->error set. */
npr_cell_ctx *npr_cell_open(npr_runner *r, const npr_cell *c,
                            npr_cell_result *res);
/* Clears the target and issues frame `frame` of the path; does not sync. */
void npr_cell_frame(npr_cell_ctx *x, int frame);
/* The same into another target of the cell's size (the capture pass's
 * float target, where a NaN the shaders make survives). */
void npr_cell_frame_into(npr_cell_ctx *x, int frame, npr_target *t);
/* Waits for the GPU as the cell's sync= says. */
void npr_cell_sync(npr_cell_ctx *x);
/* Reads the colour buffer (width*height*4 bytes, bottom row first). */
void npr_cell_read_rgba(npr_cell_ctx *x, unsigned char *rgba);
void npr_cell_close(npr_cell_ctx *x);

/* The light of `frame` as a unit vector towards the light in object space,
 * for the cell's light= and camera path. */
void npr_cell_light(const npr_cell *c, int frame, float light[3]);

/* Called after each repetition with the number done and the total. */
typedef void (*npr_progress_fn)(void *user, int done, int total);

/* Allocates res's per-repetition arrays for the cell's repeat=. Returns 0
 * or -1 (memory, with res->error set). */
int npr_cell_result_init(npr_cell_result *res, const npr_cell *c);

/* Runs repetition `rep` of an open cell: warmup frames untimed, then
 * frames= timed frames (or as many as fit in duration= seconds), storing
 * them in res->rep_ms[rep]. Returns 0 or -1 (memory, GL error; res->error
 * set). */
int npr_cell_run_rep(npr_cell_ctx *x, int rep, npr_cell_result *res);

/* Raises res->gpu_bytes and res->tex_bytes to what the open cell holds
 * now. Variants' buffers grow with what frames draw (the line index
 * buffer, the lines' edge lists, pencil.bins's band buffers), so this runs
 * after setup, after each repetition and after the capture pass, and the
 * row reports the most the cell held. */
void npr_cell_note_bytes(const npr_cell_ctx *x, npr_cell_result *res);

/* Computes fps, its interval and the frame-time statistics from every
 * repetition in res, and sets ok and status. Returns 0 or -1 (a repetition
 * is missing, or memory). */
int npr_cell_result_finish(const npr_cell *c, npr_cell_result *res);

/* In one process: opens the cell, runs every repetition (calling progress,
 * which may be NULL, after each, outside the timed frames), closes it and
 * finishes res. No capture pass. Never aborts the run: failures land in
 * res->ok and res->error. */
void npr_cell_time(npr_runner *r, const npr_cell *c, npr_cell_result *res,
                   npr_progress_fn progress, void *user);

/* The CPU half of npr_cell_open: loads the model and builds the derived
 * data the cell's variants need, and vertex normals for the capture pass
 * when captures= > 0, filling res's model fields. No GL. Returns 0, or -1
 * with res->error. A parent process calls it before forking the cell, so
 * that derived data is built once per model per run. */
int npr_cell_prepare(npr_runner *r, const npr_cell *c, npr_cell_result *res);

/* The open cell's target, frame matrices and mesh, for the capture pass.
 * The mesh functions give the full model, which the capture pass scores
 * against (the reference, the exact lines, the stability metrics'
 * positions and depth): the mesh drawn, unless lod= simplifies it. */
const npr_cell *npr_cell_of(const npr_cell_ctx *x);
int npr_cell_width(const npr_cell_ctx *x);
int npr_cell_height(const npr_cell_ctx *x);
/* Reads the depth buffer (width*height floats, window depth). */
void npr_cell_read_depth(npr_cell_ctx *x, float *depth);
/* The frame's matrices and light, as the variants get them. */
void npr_cell_frame_info(const npr_cell_ctx *x, int frame, npr_frame *f);
/* The full model's GPU mesh and its culling and depth state, for the
 * harness's own draws (the capture pass's position and tone images). */
const npr_gpu_mesh *npr_cell_gpu_mesh(const npr_cell_ctx *x);
void npr_cell_apply_state(const npr_cell_ctx *x);
/* 1 when the cell draws a simplified mesh (lod=), not the full model. */
int npr_cell_simplifies(const npr_cell_ctx *x);
/* The chain level (harness/lod.h) of the last frame drawn, or -1 (lod=1
 * or a fraction). */
int npr_cell_level(const npr_cell_ctx *x);

typedef enum npr_surface_mode {
    NPR_SURFACE_SHADED,     /* the frame's own surface */
    NPR_SURFACE_DEPTH,      /* the depth-only pass, of the mesh drawn */
    NPR_SURFACE_FULL_DEPTH  /* the same of the full model (the exact
                               lines' mask) */
} npr_surface_mode;

/* The surface part of a frame, after the clear: the shading variant, or
 * for line cells with faces=off (or another mode) the depth-only pass
 * that hides lines, drawn with the hidden-line polygon offset when the
 * cell draws lines. Leaves the lines to the caller. */
void npr_cell_draw_surface(npr_cell_ctx *x, const npr_frame *f,
                           npr_surface_mode mode);
/* 1 when the cell's lines are hidden by the surface: faces=off, or a
 * shading variant; 0 for lines with shade=none and faces=on. */
int npr_cell_hides_lines(const npr_cell_ctx *x);
/* The mesh drawn into depth only (line cells; colour writes off). */
void npr_cell_depth_pass(const npr_cell_ctx *x, const npr_frame *f);
/* The full model of the open cell, and its adjacency when something
 * built it (NULL otherwise). */
const npr_mesh *npr_cell_mesh(const npr_cell_ctx *x);
const npr_adjacency *npr_cell_adjacency(const npr_cell_ctx *x);
/* The scene of variant v with parameter values `params` on the cell's
 * full model (its GPU mesh, the cell's size and seed), made as the cell's
 * own variants' scenes are (npr_model_cache_scene: every derived item v
 * needs, built if missing, held until npr_cell_scene_release). For the
 * capture pass's references. Returns 0, or -1 with res->error. */
int npr_cell_scene(npr_cell_ctx *x, const npr_variant *v,
                   const npr_value *params, npr_scene *out,
                   npr_cell_result *res);
void npr_cell_scene_release(npr_cell_ctx *x, npr_scene *s);
/* Derived item `id` of the full model at `param`, built if missing and
 * held until npr_cell_item_release (for scorers). NULL with res->error. */
const void *npr_cell_item(npr_cell_ctx *x, npr_item_id id, double param,
                          npr_cell_result *res);
void npr_cell_item_release(npr_cell_ctx *x, npr_item_id id, double param);
/* The state of the cell's variant in `slot` (npr_cell's slots: 0 the
 * shading, NPR_KIND_LINES the first line variant) at the level of the
 * last frame drawn; NULL when the slot is empty. */
void *npr_cell_state(const npr_cell_ctx *x, int slot);
/* Binds the cell's target for drawing. */
void npr_cell_bind_target(npr_cell_ctx *x);

void npr_cell_result_free(npr_cell_result *res);

/* ---- for nprbench view -------------------------------------------------- */

/* One frame `index` of an open cell timed exactly as a repetition's timed
 * frames are (the variants' CPU stage, the draws and the sync; cpu_ms,
 * gpu_ms and edges tested added to res's sums). Returns its time in ms. */
double npr_cell_time_frame(npr_cell_ctx *x, int index, npr_cell_result *res);

/* Forgets the models that failed to load, so that the next cell naming
 * one tries the file again (it may have been fixed or created since). */
void npr_runner_forget_failed(npr_runner *r);

/* The framebuffer holding the cell's last frame, single-sampled (an MSAA
 * target is resolved into it first), for a copy to a window. */
unsigned npr_cell_color_fbo(npr_cell_ctx *x);

/* The crease edges the cell's line variant was set up with (0: none). */
uint32_t npr_cell_crease_count(const npr_cell_ctx *x);

/* The edges the line variants drew in their last frame, when they know
 * them on the CPU (npr_line_report); -1 otherwise. Into *segments the
 * segments inside faces they drew, likewise. */
long npr_cell_lines_drawn(const npr_cell_ctx *x, long *segments);

#endif
