/*
 * What the CPU silhouette variants share (algorithms/silhouette.h): the
 * parameters, the per-model edge data, the lines drawn (algorithms/
 * lines.h) and the report the capture pass scores. Each variant supplies
 * only its per-frame search, as its cpu() hook:
 *
 *   silhouette.perframe    everything every frame (the 2004 baseline)
 *   silhouette.cached      borders and creases once, silhouettes by brute
 *                          force (the 2004 program)
 *   silhouette.exact       brute force in double: the family's reference
 *   silhouette.randomized  Markosian et al. 1997
 *   silhouette.tree        Sander et al. 2000
 */
#ifndef NPR_SILHOUETTE_COMMON_H
#define NPR_SILHOUETTE_COMMON_H

#include "lines.h"
#include "silhouette.h"
#include "variant.h"

/* width, color: the first entries of every line variant's table. */
#define NPR_SIL_STROKE_PARAMS                                                \
    {"width", NPR_PARAM_FLOAT, "2", 0.5, 64, NULL, "line width in pixels"},  \
    {"color", NPR_PARAM_COLOR, "#000000", 0, 0, NULL, "line colour"}

/* width, color, crease: the first entries of every edge-based line
 * variant's table. */
#define NPR_SIL_COMMON_PARAMS                                                \
    NPR_SIL_STROKE_PARAMS,                                                   \
    {"crease", NPR_PARAM_FLOAT, "60", 0, 180, NULL,                          \
     "crease threshold: the angle in degrees between two faces' normals "    \
     "above which their edge is drawn (the 2004 crease bar)"}

/* precision=: the arithmetic of a brute-force variant's per-frame
 * silhouette test. The zero value is the 2004 program's float test;
 * double is npr_sil_test_d, so that the variant's edge set is
 * silhouette.exact's on every view, grazing ones included. */
typedef enum npr_sil_precision {
    NPR_SIL_FLOAT,
    NPR_SIL_DOUBLE,
    NPR_SIL_PRECISION_COUNT
} npr_sil_precision;

#define NPR_SIL_PRECISION_PARAM                                              \
    {"precision", NPR_PARAM_ENUM, "float", 0, 0, "float|double",             \
     "arithmetic of the per-frame silhouette test: float (the 2004 "         \
     "program) or double, which finds silhouette.exact's edges also at "     \
     "grazing views"}

/* NPR_SIL_COMMON_PARAMS, and the table with precision= as well. */
extern const npr_param_def npr_sil_params[];
extern const npr_param_def npr_sil_precision_params[];

/* The needs of every CPU line variant. */
#define NPR_SIL_NEEDS (NPR_NEED_ADJACENCY | NPR_NEED_FACE_NORMALS)

/* The fields every CPU line variant's npr_variant shares: it differs only
 * in its name, texts, parameters, needs, setup and cpu(). */
#define NPR_SIL_CPU_VARIANT                                                  \
    .kind = NPR_KIND_LINES, .draw = npr_sil_draw, .report = npr_sil_report,  \
    .gpu_bytes = npr_sil_gpu_bytes, .teardown = npr_sil_teardown

typedef struct npr_sil_state {
    const npr_variant *variant;
    const npr_mesh *mesh;
    const npr_adjacency *adj;
    npr_sil_mesh sm;
    npr_line_mesh lm;
    npr_lines fixed;      /* borders and creases, uploaded once */
    npr_lines live;       /* the frame's silhouettes */
    npr_lines other;      /* the frame's other lines (perframe) */
    float width, color[3];
    double crease;        /* degrees */
    npr_sil_precision precision; /* precision= where the variant has it,
                                    else NPR_SIL_FLOAT */
    uint32_t *found;      /* the frame's silhouettes (edge_count room) */
    uint32_t found_count;
    uint32_t *others;     /* the frame's other lines, when the variant finds
                             them per frame (edge_count room), else NULL */
    uint32_t others_count;
    double tested;        /* fraction of the edges examined by the frame */
    int dirty;            /* found / others changed since the upload */
    int last_frame;       /* the frame cpu() saw last; -1 before any */
    void *algo;           /* the search's own data */
    void (*algo_free)(void *algo);
} npr_sil_state;

/* Builds the edge data and the line buffers. With fixed_lines, the
 * borders (npr_sil_mesh) and the harness's creases (scene->creases, so
 * the variant needs NPR_NEED_CREASES) go into s->fixed once; without, the
 * variant finds them each frame into s->others. Returns 0, or -1 with a
 * message. */
int npr_sil_setup(const npr_scene *scene, int fixed_lines,
                  npr_sil_state **out, char *err,
                  size_t errlen);
/* width= and color= of v's parameters (NPR_SIL_STROKE_PARAMS). */
void npr_sil_stroke(const npr_variant *v, const npr_value *params,
                    float *width, float color[3]);

/* Uploads what the frame's cpu() found (when it changed) and draws every
 * set. */
void npr_sil_draw(void *state, const npr_frame *frame);
void npr_sil_report(const void *state, npr_line_report *out);
size_t npr_sil_gpu_bytes(const void *state);
void npr_sil_teardown(void *state);

#endif
