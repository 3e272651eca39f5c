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

#include "spec.h"
#include "stats.h"

typedef struct npr_runner npr_runner;
typedef struct npr_cell_ctx npr_cell_ctx;

typedef struct npr_cell_result {
    int ok;
    char error[1024];
    char backend[32]; /* what started: egl-device, egl-surfaceless, osmesa */
    char gl_vendor[128], gl_renderer[256], gl_version[128];
    int loaded;          /* the model loaded: the fields below are set */
    unsigned vertices, faces;
    npr_mesh_stats stats; /* of the mesh as drawn */
    double model_scale;  /* the file's bounding-sphere radius */
    const char *model_source; /* "file", "cache" or "generated" */
    double lod_error;    /* meshopt_simplify's relative error (lod < 1) */
    int cull;            /* back faces culled (closed, oriented mesh) */
    double load_ms;      /* reading and welding the model (0 if cached) */
    double prep_ms;      /* derived data this cell built */
    char built[128];     /* what it built, "normals,cache_order"; "" if none */
    double setup_ms;     /* uploads, framebuffer, variants' setup */
    double fps;          /* median over repetitions of frames / sum(times) */
    double *rep_fps;     /* one per repetition */
    int repeats;
    double *frame_ms;    /* every timed frame, repetitions one after another */
    size_t frame_count;
    npr_ft_stats ft;     /* over all timed frames */
} npr_cell_result;

npr_runner *npr_runner_create(void);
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

/* Opens, times (warmup then frames, repeat times) and closes the cell,
 * calling progress (may be NULL) after each repetition, outside the timed
 * frames. Never aborts the run: failures land in res->ok and res->error. */
void npr_cell_time(npr_runner *r, const npr_cell *c, npr_cell_result *res,
                   npr_progress_fn progress, void *user);

void npr_cell_result_free(npr_cell_result *res);

#endif
