#include "unit_merge.h"

#include <stdlib.h>
#include <string.h>

static void merge_fields(npr_cell_result *cell, const npr_cell_result *u,
                         int rep, double *ms, int frames,
                         npr_runs_metrics *rep_m);

/* Merges a unit's result into the cell's; a repetition's own metrics
 * (resume.h's NPR_REP_METRICS, for reps.csv) into rep_m. */
void npr_unit_merge(npr_cell_result *cell, const npr_cell_result *u,
                  int rep, double *ms, int frames,
                  npr_runs_metrics *rep_m)
{
    /* A repetition's fps from its frame times: the child's rep_fps array
     * lived in the child's memory. */
    double total = 0.0;
    for (int i = 0; i < frames; i++)
        total += ms[i];
    if (rep >= 0)
        cell->rep_fps[rep] = total > 0.0 ? frames / (total / 1e3) : 0.0;
    merge_fields(cell, u, rep, ms, frames, rep_m);
}

static void merge_fields(npr_cell_result *cell, const npr_cell_result *u,
                         int rep, double *ms, int frames,
                         npr_runs_metrics *rep_m)
{
    if (!cell->backend[0]) {
        memcpy(cell->backend, u->backend, sizeof cell->backend);
        memcpy(cell->gl_vendor, u->gl_vendor, sizeof cell->gl_vendor);
        memcpy(cell->gl_renderer, u->gl_renderer, sizeof cell->gl_renderer);
        memcpy(cell->gl_version, u->gl_version, sizeof cell->gl_version);
    }
    /* The metrics by their merge rule (results/runs_metrics.h): FINISH
     * and PREPARE are the parent's; FIRST from repetition 1 (a resumed
     * cell may have it from before: resume.h); MAX the
     * most any unit's process held (buffers grow with the frames); MEAN's
     * sum and count add over repetitions; CAPTURE from the capture unit. */
#define ONE_FIELD(a) a
#define MEAN_FIELDS(sum, count) sum, count
#define MERGE_MEAN_(sum, count) cell->sum += u->sum, cell->count += u->count
#define MERGE_MEAN_OF(...) MERGE_MEAN_(__VA_ARGS__)
#define MERGE_FINISH(col, f) (void)0
#define MERGE_PREPARE(col, f) (void)0
#define MERGE_FIRST(col, f)                                                  \
    (void)(rep == 0 ? cell->ONE_FIELD f = u->ONE_FIELD f : 0)
#define MERGE_MAX(col, f)                                                    \
    (void)(u->ONE_FIELD f > cell->ONE_FIELD f ? cell->ONE_FIELD f =          \
                                                     u->ONE_FIELD f : 0)
#define MERGE_MEAN(col, f)                                                   \
    (void)(rep >= 0 ? (MERGE_MEAN_OF(MEAN_FIELDS f), 0) : 0)
#define MERGE_CAPTURE(col, f)                                                \
    (void)(rep < 0 ? (cell->scored.col = u->scored.col,                  \
                          cell->scored.has_##col = u->scored.has_##col)      \
                       : 0)
#define MERGE_METRIC(col, type, fmt, when, merge, fields)                    \
    MERGE_##merge(col, fields);
    NPR_RUNS_METRICS(MERGE_METRIC)
#undef MERGE_METRIC
#undef MERGE_CAPTURE
#undef MERGE_MEAN
#undef MERGE_MAX
#undef MERGE_FIRST
#undef MERGE_PREPARE
#undef MERGE_FINISH
#undef MERGE_MEAN_OF
#undef MERGE_MEAN_
#undef MEAN_FIELDS
    if (rep >= 0) {
        /* the repetition's own: a MEAN's mean over its frames */
        memset(rep_m, 0, sizeof *rep_m);
#define REP_SUM_(sum, count) u->sum
#define REP_COUNT_(sum, count) u->count
#define REP_SUM(...) REP_SUM_(__VA_ARGS__)
#define REP_COUNT(...) REP_COUNT_(__VA_ARGS__)
#define REP_MEAN(col, f)                                                     \
    (void)((rep_m->has_##col = REP_COUNT f > 0) ? rep_m->col =              \
                                                      REP_SUM f / REP_COUNT f \
                                                : 0)
#define REP_MAX(col, f) (void)(rep_m->col = u->ONE_FIELD f, rep_m->has_##col = 1)
#define REP_FIRST REP_MAX
#define NPR_REP_METRIC(col, type, merge, fields) REP_##merge(col, fields);
        NPR_REP_METRICS
#undef NPR_REP_METRIC
#undef REP_FIRST
#undef REP_MAX
#undef REP_MEAN
#undef REP_COUNT
#undef REP_SUM
#undef REP_COUNT_
#undef REP_SUM_
    }
#undef ONE_FIELD
    if (rep >= 0) {
        free(cell->rep_ms[rep]);
        cell->rep_ms[rep] = ms;
        cell->rep_frames[rep] = frames;
        return;
    }
    /* the capture unit's tidy rows after the parent's (built.csv) */
    npr_tidy_append(&cell->tidy, &u->tidy);
    cell->captures = u->captures;
}

/* A repetition kept from before a resume, merged as npr_unit_merge merged it
 * then: its frame times, fps and metrics (its MEANs back to sums over
 * its frames). Takes g's frame times. */
void npr_unit_merge_resumed(npr_cell_result *cell, int rep, npr_resumed_rep *g)
{
    double total = 0.0;
    for (int i = 0; i < g->frames; i++)
        total += g->ms[i];
    cell->rep_fps[rep] = total > 0.0 ? g->frames / (total / 1e3) : 0.0;
    free(cell->rep_ms[rep]);
    cell->rep_ms[rep] = g->ms;
    cell->rep_frames[rep] = g->frames;
    g->ms = NULL;
    const npr_runs_metrics *m = &g->m;
#define ONE_FIELD(a) a
#define SUM_(sum, count) sum
#define COUNT_(sum, count) count
#define SUM(...) SUM_(__VA_ARGS__)
#define COUNT(...) COUNT_(__VA_ARGS__)
#define BACK_MEAN(col, f)                                                    \
    (void)(m->has_##col ? (cell->SUM f += m->col * g->frames,               \
                           cell->COUNT f += g->frames)                       \
                        : 0)
#define BACK_MAX(col, f)                                                     \
    (void)(m->has_##col && m->col > cell->ONE_FIELD f                        \
               ? cell->ONE_FIELD f = m->col                                  \
               : 0)
#define BACK_FIRST(col, f)                                                   \
    (void)(m->has_##col && rep == 0 ? cell->ONE_FIELD f = m->col : 0)
#define NPR_REP_METRIC(col, type, merge, fields) BACK_##merge(col, fields);
    NPR_REP_METRICS
#undef NPR_REP_METRIC
#undef BACK_FIRST
#undef BACK_MAX
#undef BACK_MEAN
#undef COUNT
#undef SUM
#undef COUNT_
#undef SUM_
#undef ONE_FIELD
}
