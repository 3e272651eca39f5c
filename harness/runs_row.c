#include "runs_row.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "csv.h"
#include "plugin_variant.h"
#include "runs_csv.h"
#include "runs_metrics.h"

enum { FIELD = NPR_RUNS_METRIC_TEXT };

/* When each metric is filled (results/runs_metrics.h's `when`). */
#define WHEN_OK(r) ((r)->ok)
#define WHEN_LOADED(r) ((r)->loaded)
#define WHEN_LOD(r) ((r)->loaded && (r)->has_lod)
#define WHEN_LOD_HAUSDORFF(r) (WHEN_LOD(r) && !isnan((r)->lod_hausdorff))
#define WHEN_CI(r) ((r)->ok && !isnan((r)->fps_ci_lo)) /* >= 6 reps */
#define WHEN_SCORED(r) ((r)->ok)
/* A metric's value from its fields, by merge rule: the field itself, for
 * MEAN the sum over the count (filled only while the count is > 0), for
 * CAPTURE what its scorer set in r->scored. */
#define ONE_FIELD(a) a
#define VALUE_ONE(r, col, f) ((r)->ONE_FIELD f)
#define VALUE_FINISH VALUE_ONE
#define VALUE_PREPARE VALUE_ONE
#define VALUE_FIRST VALUE_ONE
#define VALUE_MAX VALUE_ONE
#define VALUE_CAPTURE(r, col, f) ((r)->scored.col)
#define MEAN_FIELDS(sum, count) sum, count
#define MEAN_OF(...) MEAN_OF_(__VA_ARGS__)
#define MEAN_OF_(r, sum, count) ((r)->sum / (double)(r)->count)
#define MEAN_HAS(...) MEAN_HAS_(__VA_ARGS__)
#define MEAN_HAS_(r, sum, count) ((r)->count > 0)
#define VALUE_MEAN(r, col, f) MEAN_OF(r, MEAN_FIELDS f)
#define HAS_ONE(r, col, f) 1
#define HAS_FINISH HAS_ONE
#define HAS_PREPARE HAS_ONE
#define HAS_FIRST HAS_ONE
#define HAS_MAX HAS_ONE
#define HAS_CAPTURE(r, col, f) ((r)->scored.has_##col)
#define HAS_MEAN(r, col, f) MEAN_HAS(r, MEAN_FIELDS f)

/* The row's metrics from the cell's result, by the table. */
static void npr_runs_row_metrics(const npr_cell_result *res,
                                 npr_runs_metrics *m)
{
#define METRIC(col, type, fmt, when, merge, fields)                          \
    m->has_##col = WHEN_##when(res) && HAS_##merge(res, col, fields);        \
    m->col = m->has_##col ? VALUE_##merge(res, col, fields) : 0;
    NPR_RUNS_METRICS(METRIC)
#undef METRIC
}

int npr_runs_csv_row(FILE *f, int index, const npr_cell *c,
                     const npr_cell_result *res, const char *malloc_tuning)
{
    static char params[4096], spec[8192], rep_fps[4096];
    char num[NPR_RUNS_COLUMN_COUNT][FIELD];
    npr_runs_metrics m;
    const char *v[NPR_RUNS_COLUMN_COUNT] = {0};
    const npr_variant *shade = c->variant[NPR_KIND_SHADE];
    const npr_variant *lines = c->variant[NPR_KIND_LINES];

    npr_cell_params_text(c, params, sizeof params);
    npr_cell_spec_text(c, spec, sizeof spec);
#define NUM(col, ...) (snprintf(num[col], FIELD, __VA_ARGS__), v[col] = num[col])
    NUM(NPR_RUNS_COL_cell, "%d", index);
    v[NPR_RUNS_COL_origin] = c->origin;
    v[NPR_RUNS_COL_set] = c->set[0] ? c->set : "";
    v[NPR_RUNS_COL_model] = c->key[NPR_KEY_MODEL].text;
    v[NPR_RUNS_COL_shade] = shade ? shade->name : "none";
    /* the line variants in order, joined by '+' as lines= names them */
    static char line_names[NPR_CELL_SLOTS * 64];
    size_t used = 0;
    line_names[0] = '\0';
    for (int k = NPR_KIND_LINES; k < NPR_CELL_SLOTS; k++)
        if (c->variant[k] && used < sizeof line_names)
            used += (size_t)snprintf(line_names + used,
                                     sizeof line_names - used, "%s%s",
                                     used ? "+" : "", c->variant[k]->name);
    v[NPR_RUNS_COL_lines] = lines ? line_names : "none";
    int exact = 1; /* a composite drawing is exact when each part is */
    for (int k = NPR_KIND_LINES; k < NPR_CELL_SLOTS; k++)
        exact &= !c->variant[k] || c->variant[k]->exact;
    v[NPR_RUNS_COL_lines_exact] = lines ? exact ? "1" : "0" : "";
    v[NPR_RUNS_COL_params] = params;
    /* The backend that started, or the one asked for if none did. */
    v[NPR_RUNS_COL_backend] =
        res->backend[0] ? res->backend : c->key[NPR_KEY_BACKEND].text;
    v[NPR_RUNS_COL_gl_vendor] = res->gl_vendor;
    v[NPR_RUNS_COL_gl_renderer] = res->gl_renderer;
    v[NPR_RUNS_COL_gl_version] = res->gl_version;
    NUM(NPR_RUNS_COL_width, "%d", c->opts.width);
    NUM(NPR_RUNS_COL_height, "%d", c->opts.height);
    v[NPR_RUNS_COL_samples] = c->key[NPR_KEY_SAMPLES].text;
    v[NPR_RUNS_COL_camera] = c->key[NPR_KEY_CAMERA].text;
    v[NPR_RUNS_COL_speed] = c->key[NPR_KEY_SPEED].text;
    v[NPR_RUNS_COL_light] = c->key[NPR_KEY_LIGHT].text;
    v[NPR_RUNS_COL_seed] = c->key[NPR_KEY_SEED].text;
    v[NPR_RUNS_COL_sync] = c->key[NPR_KEY_SYNC].text;
    v[NPR_RUNS_COL_opt] = c->key[NPR_KEY_OPT].text;
    v[NPR_RUNS_COL_lod] = c->key[NPR_KEY_LOD].text;
    v[NPR_RUNS_COL_lod_px] = c->key[NPR_KEY_LOD_PX].text;
    v[NPR_RUNS_COL_split] = c->key[NPR_KEY_SPLIT].text;
    v[NPR_RUNS_COL_frames] = c->key[NPR_KEY_FRAMES].text;
    v[NPR_RUNS_COL_warmup] = c->key[NPR_KEY_WARMUP].text;
    v[NPR_RUNS_COL_repeat] = c->key[NPR_KEY_REPEAT].text;
    v[NPR_RUNS_COL_duration] = c->key[NPR_KEY_DURATION].text;
    v[NPR_RUNS_COL_captures] = c->key[NPR_KEY_CAPTURES].text;
    v[NPR_RUNS_COL_capture_stride] = c->key[NPR_KEY_CAPTURE_STRIDE].text;
    v[NPR_RUNS_COL_ref] = c->key[NPR_KEY_REF].text;
    v[NPR_RUNS_COL_malloc_tuning] = malloc_tuning;
    v[NPR_RUNS_COL_spec] = spec;
    v[NPR_RUNS_COL_status] =
        res->status ? npr_cell_status_name(res->status) : res->ok ? "ok" : "error";
    v[NPR_RUNS_COL_error] = res->ok ? "" : res->error;
    v[NPR_RUNS_COL_warning] = res->warning;
    if (res->resumed_reps > 0)
        NUM(NPR_RUNS_COL_resumed, "%d", res->resumed_reps);
    /* the plugin files of the cell's variants, each once, joined by '+' */
    static char plugins[NPR_CELL_SLOTS * 1024];
    used = 0;
    plugins[0] = '\0';
    for (int k = 0; k < NPR_CELL_SLOTS; k++) {
        const char *file = npr_plugin_variant_file(c->variant[k]);
        int again = 0;
        for (int j = 0; file && j < k; j++)
            again |= npr_plugin_variant_file(c->variant[j]) &&
                     strcmp(npr_plugin_variant_file(c->variant[j]), file) == 0;
        if (file && !again && used < sizeof plugins)
            used += (size_t)snprintf(plugins + used, sizeof plugins - used,
                                     "%s%s", used ? "+" : "", file);
    }
    v[NPR_RUNS_COL_plugin] = plugins;
    if (res->ok && res->scored.has_line_precision)
        v[NPR_RUNS_COL_line_scoring] =
            res->scored.has_line_tol_px ? "pixels" : "edges";
    if (res->loaded) {
        const npr_mesh_stats *ms = &res->stats;
        NUM(NPR_RUNS_COL_vertices, "%u", res->vertices);
        NUM(NPR_RUNS_COL_faces, "%u", res->faces);
        NUM(NPR_RUNS_COL_edges, "%u", ms->edges);
        NUM(NPR_RUNS_COL_border_edges, "%u", ms->border_edges);
        NUM(NPR_RUNS_COL_nonmanifold_edges, "%u", ms->nonmanifold_edges);
        NUM(NPR_RUNS_COL_degenerate_faces, "%u", ms->degenerate_faces);
        NUM(NPR_RUNS_COL_components, "%u", ms->components);
        NUM(NPR_RUNS_COL_closed, "%d", ms->closed);
        NUM(NPR_RUNS_COL_oriented, "%d", ms->oriented);
        NUM(NPR_RUNS_COL_model_scale, "%.9g", res->model_scale);
        v[NPR_RUNS_COL_model_source] = res->model_source;
        NUM(NPR_RUNS_COL_lod_error, "%.6g", res->lod_error);
        NUM(NPR_RUNS_COL_cull, "%d", res->cull);
        if (res->has_lod)
            v[NPR_RUNS_COL_lod_levels] = res->lod_levels;
        v[NPR_RUNS_COL_built] = res->built;
    }
    if (res->ok) {
        used = 0;
        rep_fps[0] = '\0';
        for (int i = 0; i < res->repeats && used < sizeof rep_fps; i++)
            used += (size_t)snprintf(rep_fps + used, sizeof rep_fps - used,
                                     "%s%.3f", i ? ";" : "", res->rep_fps[i]);
        v[NPR_RUNS_COL_rep_fps] = rep_fps;
        NUM(NPR_RUNS_COL_reps, "%d", res->repeats);
        if (res->auto_capped >= 0)
            NUM(NPR_RUNS_COL_reps_capped, "%d", res->auto_capped);
    }
#undef NUM
    npr_runs_row_metrics(res, &m);
    npr_runs_metrics_format(&m, num, v);
    return npr_csv_write_row(f, v, NPR_RUNS_COLUMN_COUNT);
}
