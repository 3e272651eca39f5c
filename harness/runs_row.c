#include "runs_row.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "csv.h"
#include "runs_csv.h"

enum { FIELD = 64 };

int npr_runs_csv_row(FILE *f, int index, const npr_cell *c,
                     const npr_cell_result *res, const char *malloc_tuning)
{
    static char params[4096], spec[8192], rep_fps[4096];
    char num[NPR_RUNS_COLUMN_COUNT][FIELD];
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
    v[NPR_RUNS_COL_lines] = lines ? lines->name : "none";
    v[NPR_RUNS_COL_params] = params;
    /* The backend that started, or the one asked for if none did. */
    v[NPR_RUNS_COL_backend] =
        res->backend[0] ? res->backend : c->key[NPR_KEY_BACKEND].text;
    v[NPR_RUNS_COL_gl_vendor] = res->gl_vendor;
    v[NPR_RUNS_COL_gl_renderer] = res->gl_renderer;
    v[NPR_RUNS_COL_gl_version] = res->gl_version;
    NUM(NPR_RUNS_COL_width, "%ld", c->key[NPR_KEY_SIZE].i);
    NUM(NPR_RUNS_COL_height, "%ld", c->key[NPR_KEY_SIZE].j);
    v[NPR_RUNS_COL_samples] = c->key[NPR_KEY_SAMPLES].text;
    v[NPR_RUNS_COL_camera] = c->key[NPR_KEY_CAMERA].text;
    v[NPR_RUNS_COL_speed] = c->key[NPR_KEY_SPEED].text;
    v[NPR_RUNS_COL_light] = c->key[NPR_KEY_LIGHT].text;
    v[NPR_RUNS_COL_seed] = c->key[NPR_KEY_SEED].text;
    v[NPR_RUNS_COL_sync] = c->key[NPR_KEY_SYNC].text;
    v[NPR_RUNS_COL_opt] = c->key[NPR_KEY_OPT].text;
    v[NPR_RUNS_COL_lod] = c->key[NPR_KEY_LOD].text;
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
        res->status[0] ? res->status : res->ok ? "ok" : "error";
    v[NPR_RUNS_COL_error] = res->ok ? "" : res->error;
    v[NPR_RUNS_COL_warning] = res->warning;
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
        NUM(NPR_RUNS_COL_load_ms, "%.3f", res->load_ms);
        NUM(NPR_RUNS_COL_prep_ms, "%.3f", res->prep_ms);
        v[NPR_RUNS_COL_built] = res->built;
    }
    if (res->ok) {
        const npr_ft_stats *s = &res->ft;
        size_t used = 0;
        rep_fps[0] = '\0';
        for (int i = 0; i < res->repeats && used < sizeof rep_fps; i++)
            used += (size_t)snprintf(rep_fps + used, sizeof rep_fps - used,
                                     "%s%.3f", i ? ";" : "", res->rep_fps[i]);
        v[NPR_RUNS_COL_rep_fps] = rep_fps;
        NUM(NPR_RUNS_COL_reps, "%d", res->repeats);
        if (res->auto_capped >= 0)
            NUM(NPR_RUNS_COL_reps_capped, "%d", res->auto_capped);
        NUM(NPR_RUNS_COL_fps, "%.3f", res->fps);
        if (!isnan(res->fps_ci_lo)) { /* none below 6 repetitions */
            NUM(NPR_RUNS_COL_fps_ci_lo, "%.3f", res->fps_ci_lo);
            NUM(NPR_RUNS_COL_fps_ci_hi, "%.3f", res->fps_ci_hi);
        }
        if (res->cpu_frames > 0)
            NUM(NPR_RUNS_COL_cpu_ms, "%.4f",
                res->cpu_ms_sum / (double)res->cpu_frames);
        NUM(NPR_RUNS_COL_gpu_bytes, "%zu", res->gpu_bytes);
        NUM(NPR_RUNS_COL_tex_bytes, "%zu", res->tex_bytes);
        if (res->gpu_frames > 0)
            NUM(NPR_RUNS_COL_gpu_ms, "%.4f",
                res->gpu_ms_sum / (double)res->gpu_frames);
        if (res->has_stability) {
            NUM(NPR_RUNS_COL_flicker, "%.6f", res->flicker);
            NUM(NPR_RUNS_COL_static_diff, "%.6f", res->static_diff);
            NUM(NPR_RUNS_COL_shower_door, "%.6f", res->shower_door);
            NUM(NPR_RUNS_COL_flicker_tone, "%.6f", res->flicker_tone);
        }
        if (res->has_line_pop)
            NUM(NPR_RUNS_COL_line_pop, "%.6f", res->line_pop);
        if (res->has_sil) {
            NUM(NPR_RUNS_COL_sil_precision, "%.6f", res->sil_precision);
            NUM(NPR_RUNS_COL_sil_recall, "%.6f", res->sil_recall);
        }
        if (res->tested_frames > 0)
            NUM(NPR_RUNS_COL_edges_tested, "%.6f",
                res->tested_sum / (double)res->tested_frames);
        if (res->has_nan)
            NUM(NPR_RUNS_COL_nan_pixels, "%ld", res->nan_pixels);
        if (res->has_ref) {
            NUM(NPR_RUNS_COL_rmse_ref, "%.6f", res->rmse_ref);
            NUM(NPR_RUNS_COL_psnr_ref, "%.3f", res->psnr_ref);
            NUM(NPR_RUNS_COL_maxerr_ref, "%.6f", res->maxerr_ref);
            NUM(NPR_RUNS_COL_fail_pct_ref, "%.4f", res->fail_pct_ref);
        }
        NUM(NPR_RUNS_COL_ft_mean_ms, "%.4f", s->mean);
        NUM(NPR_RUNS_COL_ft_median_ms, "%.4f", s->median);
        NUM(NPR_RUNS_COL_ft_p95_ms, "%.4f", s->p95);
        NUM(NPR_RUNS_COL_ft_p99_ms, "%.4f", s->p99);
        NUM(NPR_RUNS_COL_ft_min_ms, "%.4f", s->min);
        NUM(NPR_RUNS_COL_ft_max_ms, "%.4f", s->max);
        NUM(NPR_RUNS_COL_ft_sd_ms, "%.4f", s->sd);
        NUM(NPR_RUNS_COL_ft_cv, "%.4f", s->cv);
        NUM(NPR_RUNS_COL_ft_outliers, "%zu", s->outliers);
        NUM(NPR_RUNS_COL_setup_ms, "%.3f", res->setup_ms);
    }
#undef NUM
    return npr_csv_write_row(f, v, NPR_RUNS_COLUMN_COUNT);
}
