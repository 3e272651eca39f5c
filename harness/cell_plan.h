/*
 * What a cell draws and what it is scored against: the model entries of
 * its levels of detail and of its full model, chosen by lod= (harness/
 * lod.h) and prepared with the derived data the cell needs. Private to
 * harness/runner.c.
 */
#ifndef NPR_CELL_PLAN_H
#define NPR_CELL_PLAN_H

#include "camera.h"
#include "lod.h"
#include "model_cache.h"

enum { MAX_CELL_LEVELS = 12 };

/* The model entries a cell's frames draw, coarsest first (one, but for
 * lod=path one per level its path can reach, the coarsest dropped past
 * MAX_CELL_LEVELS: a finer level than the rule allows never breaks it),
 * and the full model, which is one of them unless the cell simplifies.
 * Every entry is held in the model cache until npr_cell_plan_release. */
typedef struct cell_plan {
    model_entry *level[MAX_CELL_LEVELS];
    int k[MAX_CELL_LEVELS]; /* chain levels; -1: lod=1 or a fraction */
    int count;
    model_entry *full;
    npr_lod_rule rule;      /* lod=auto and path's */
    npr_camera camera;      /* the cell's path */
    double near, far;       /* the eye's least and greatest distance on it */
} cell_plan;

/* Opens a cell's model data in one direction: the plan (the camera
 * path's range of distances, then the levels it draws and the full
 * model, loaded or simplified and held), then what each entry needs (its
 * variants' derived items, with their parameters, and on the full model
 * the capture pass's references'), then one build of each entry's needs,
 * then res's model and lod fields. Returns 0, or -1 with res->error
 * (nothing held). */
int npr_cell_plan_make(npr_model_cache *mc, const npr_cell *c,
                       npr_cell_result *res, cell_plan *p);

void npr_cell_plan_release(cell_plan *p);

/* The NPR_NEED_ bits entry e of the plan is built with: the variants'
 * needs on a level drawn, the capture pass's on the full model. */
unsigned npr_cell_plan_needs(const npr_cell *c, const cell_plan *p,
                             const model_entry *e);

/* 1 when the cell draws another mesh than the full model. */
int npr_cell_plan_simplifies(const cell_plan *p);

/* lod=path: the eye's distance at `frame` of the cell's path. */
double npr_cell_path_distance(const npr_cell *c, int frame);

#endif
