/*
 * Level of detail by pixel error: the chain of levels a model is
 * simplified to, and the rule that picks one for a view.
 *
 * Level k of the chain is the full mesh simplified by meshopt_simplify
 * with a target error of NPR_LOD_COARSEST * 2^(-k/2), relative to the
 * mesh's extent (npr_mesh_extent); level NPR_LOD_FULL is the full mesh.
 * Fixed steps rather than a target per cell, so that cells of nearby
 * sizes and distances share the levels they build (the model cache keeps
 * each one once per model), at a cost of at most a factor sqrt(2) in
 * how close a level comes to the tolerance.
 *
 * The rule: a level may be drawn when its target error, in model units,
 * spans at most lod_px pixels where the eye comes closest to the model's
 * bounding sphere (the unit sphere). An error of e units at depth z spans
 * at most e / (2 z tan(fov/2) / H) pixels under perspective (fov 45
 * degrees, H the target's height), whatever its direction (a step along
 * the view spans fewer); under ortho the view height at the origin, 2 d
 * tan(fov/2), holds at every depth. The level's reached error is at most
 * its target, so the reached error meets the rule too.
 */
#ifndef NPR_LOD_H
#define NPR_LOD_H

/* Level 0's target error, relative to the extent: a tenth of the model. */
#define NPR_LOD_COARSEST 0.1
/* The full mesh; levels 0..NPR_LOD_FULL-1 are simplified (level 39:
 * about 1.5e-7 of the extent, the float positions' own precision). */
#define NPR_LOD_FULL 40
/* lod=path's hysteresis: a coarser level is taken only once it holds at
 * lod_px / NPR_LOD_HYSTERESIS pixels, so that a distance wandering about
 * one level's limit by less than this factor does not flip levels. A finer
 * level is taken at once, so the rule always holds. */
#define NPR_LOD_HYSTERESIS 1.25

/* Level k's target error relative to the extent (0 for NPR_LOD_FULL). */
double npr_lod_level_error(int k);

/* The coarsest level whose target error is at most `relative` (the
 * tolerance over the extent): NPR_LOD_FULL when no simplified level is. */
int npr_lod_level_for(double relative);

/* Model units one pixel spans at the nearest point of the unit sphere for
 * an eye `distance` from its centre and a target `height` pixels high
 * (ortho: at any depth). */
double npr_lod_pixel_units(int ortho, double distance, int height);

/* What the rule needs of a cell: its tolerance, projection and height,
 * and the full mesh's extent. */
typedef struct npr_lod_rule {
    double lod_px;
    int ortho, height;
    double extent;
} npr_lod_rule;

/* The coarsest level the rule allows for an eye at `distance`. */
int npr_lod_level_at(const npr_lod_rule *r, double distance);

/* Pixels level k's target error spans for an eye at `distance`. */
double npr_lod_level_px(const npr_lod_rule *r, int k, double distance);

/* lod=path's next level: the one the rule gives at `distance` when that is
 * finer than `current` or when current < 0 (the first frame); a coarser
 * one only once it holds at lod_px / NPR_LOD_HYSTERESIS; else current. */
int npr_lod_path_step(const npr_lod_rule *r, int current, double distance);

#endif
