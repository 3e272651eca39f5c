/*
 * runs.csv: one row per cell. Every column is defined in
 * results/README.md.
 */
#ifndef NPR_RUNS_CSV_H
#define NPR_RUNS_CSV_H

#include <stdio.h>

/* The schema only: the columns, their names and the header. A cell's row
 * is filled by the harness, which knows cells (harness/runs_row.h). */
#define NPR_RUNS_COLUMNS(X)                                                  \
    X(cell) X(origin) X(set) X(model) X(shade) X(lines) X(params)            \
    X(backend) X(gl_vendor) X(gl_renderer) X(gl_version) X(width)            \
    X(height) X(samples) X(camera) X(speed) X(light) X(seed) X(sync)         \
    X(opt) X(lod) X(split) X(frames) X(warmup) X(repeat) X(reps)         \
    X(reps_capped) X(vertices)         \
    X(faces) X(edges) X(border_edges) X(nonmanifold_edges)                   \
    X(degenerate_faces) X(components) X(closed) X(oriented) X(model_scale)   \
    X(model_source)                                                          \
    X(lod_px) X(lod_error) X(lod_units) X(lod_error_px) X(lod_hausdorff)     \
    X(lod_levels)                                                            \
    X(lod_ms) X(faces_drawn) X(lod_switches) X(cull)                         \
    X(duration) X(captures) X(capture_stride) X(ref)                         \
    X(malloc_tuning) X(fps) X(fps_ci_lo) X(fps_ci_hi) X(rep_fps)             \
    X(ft_mean_ms) X(ft_median_ms)                                            \
    X(ft_p95_ms) X(ft_p99_ms) X(ft_min_ms) X(ft_max_ms) X(ft_sd_ms)          \
    X(ft_cv) X(ft_outliers) X(cpu_ms) X(gpu_ms) X(gpu_bytes) X(tex_bytes)   \
    X(load_ms)                                                               \
    X(prep_ms) X(built)                                                      \
    X(setup_ms) X(flicker) X(static_diff) X(shower_door) X(flicker_tone)     \
    X(line_pop) X(rmse_ref) X(psnr_ref) X(maxerr_ref) X(fail_pct_ref)        \
    X(tone_err) X(tone_err_abs) X(tone_slope) X(tone_intercept)             \
    X(tone_rank)                                                             \
    X(line_precision) X(line_recall) X(line_f1) X(line_scoring)              \
    X(line_tol_px) X(line_chamfer_px) X(edges_tested)                        \
    X(nan_pixels)                                                            \
    X(pareto) X(spec) X(status) X(error) X(warning) X(lines_exact)  \
    X(resumed) X(plugin)

typedef enum npr_runs_column {
#define NPR_RUNS_ENUM(name) NPR_RUNS_COL_##name,
    NPR_RUNS_COLUMNS(NPR_RUNS_ENUM)
#undef NPR_RUNS_ENUM
    NPR_RUNS_COLUMN_COUNT
} npr_runs_column;

extern const char *const npr_runs_column_names[];

/* Writes the header row. Returns 0 or -1 (I/O). */
int npr_runs_csv_header(FILE *f);

#endif
