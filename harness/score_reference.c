/*
 * The reference scorer (ref=on, shading cells): the family's reference
 * variant, with the cell's shared parameters, drawn along the same frames
 * on a 4x4 larger target, box-filtered down and compared with the cell's
 * image: rmse_ref, psnr_ref, maxerr_ref, fail_pct_ref (results/README.md).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl.h"
#include "image.h"
#include "scorer.h"

enum { SUPERSAMPLE = 4 };

typedef struct reference {
    const npr_variant *variant;
    void *state;
    npr_target target;
    npr_value params[NPR_MAX_PARAMS];
    npr_scene scene;          /* its derived items held */
    unsigned char *big, *small;
    double rmse, psnr, maxerr, fail_pct;
    int frames;
} reference;

static int applies(const npr_cell *c)
{
    const npr_variant *v = c->variant[NPR_KIND_SHADE];
    return c->opts.ref && v &&
           npr_variant_reference_at(v, c->params[NPR_KIND_SHADE]) &&
           !c->variant[NPR_KIND_LINES];
}

static void ref_close(void *state, npr_cell_ctx *x)
{
    reference *ref = state;
    if (!ref)
        return;
    if (ref->state)
        ref->variant->teardown(ref->state);
    if (ref->scene.variant)
        npr_cell_scene_release(x, &ref->scene);
    npr_target_destroy(&ref->target);
    free(ref->big);
    free(ref->small);
    free(ref);
}

static int ref_open(npr_cell_ctx *x, void **state, npr_cell_result *res,
                    char *err, size_t errlen)
{
    const npr_cell *c = npr_cell_of(x);
    const npr_variant *v = c->variant[NPR_KIND_SHADE];
    reference *ref = calloc(1, sizeof *ref);
    if (!ref) {
        snprintf(err, errlen, "out of memory for the reference");
        return -1;
    }
    *state = ref;
    /* applies: not NULL */
    ref->variant = npr_variant_reference_at(v, c->params[NPR_KIND_SHADE]);
    if (npr_variant_shared_params(v, c->params[NPR_KIND_SHADE], ref->variant,
                                  ref->params, err, errlen) != 0)
        return -1;
    int w = npr_cell_width(x), h = npr_cell_height(x);
    if (npr_target_create(&ref->target, SUPERSAMPLE * w, SUPERSAMPLE * h, 0,
                          err, errlen) != 0)
        return -1;
    if (npr_cell_scene(x, ref->variant, ref->params, &ref->scene, res) != 0) {
        snprintf(err, errlen, "%s", res->error);
        return -1;
    }
    ref->scene.width = SUPERSAMPLE * w;
    ref->scene.height = SUPERSAMPLE * h;
    if (ref->variant->setup(&ref->scene, &ref->state, err, errlen) != 0)
        return -1;
    ref->big = malloc((size_t)w * h * SUPERSAMPLE * SUPERSAMPLE * 4);
    ref->small = malloc((size_t)w * h * 4);
    if (!ref->big || !ref->small) {
        snprintf(err, errlen, "out of memory for the reference");
        return -1;
    }
    return 0;
}

/* Renders the reference of the capture's frame, box-filters it 4x4 down
 * and compares it with the cell's image. */
static void ref_frame(void *state, npr_cell_ctx *x, npr_capture_frame *cf)
{
    reference *ref = state;
    int w = npr_cell_width(x), h = npr_cell_height(x);
    npr_target_bind(&ref->target);
    gl.ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    npr_cell_apply_state(x);
    ref->variant->draw(ref->state, cf->f);
    npr_target_read_rgba(&ref->target, ref->big);
    int bw = SUPERSAMPLE * w;
    for (int y = 0; y < h; y++)
        for (int xx = 0; xx < w; xx++)
            for (int k = 0; k < 4; k++) {
                unsigned sum = 0;
                for (int dy = 0; dy < SUPERSAMPLE; dy++)
                    for (int dx = 0; dx < SUPERSAMPLE; dx++)
                        sum += ref->big[((size_t)(SUPERSAMPLE * y + dy) * bw +
                                         SUPERSAMPLE * xx + dx) * 4 + k];
                ref->small[((size_t)y * w + xx) * 4 + k] =
                    (unsigned char)((sum + SUPERSAMPLE * SUPERSAMPLE / 2) /
                                    (SUPERSAMPLE * SUPERSAMPLE));
            }
    npr_image_diff d;
    if (npr_image_compare(cf->rgba, ref->small, w, h, 0.1, &d) != 0)
        return;
    ref->rmse += d.rms_error;
    ref->psnr += d.psnr;
    ref->maxerr += d.max_error;
    ref->fail_pct += 100.0 * (double)d.fail_count / ((double)w * h);
    ref->frames++;
}

static void ref_finish(void *state, npr_cell_ctx *x, int captures,
                       npr_cell_result *res)
{
    (void)x, (void)captures;
    const reference *ref = state;
    if (ref->frames == 0)
        return;
    npr_runs_metrics *m = &res->scored;
    m->rmse_ref = ref->rmse / ref->frames;
    m->psnr_ref = ref->psnr / ref->frames;
    m->maxerr_ref = ref->maxerr / ref->frames;
    m->fail_pct_ref = ref->fail_pct / ref->frames;
    m->has_rmse_ref = m->has_psnr_ref = m->has_maxerr_ref =
        m->has_fail_pct_ref = 1;
}

const npr_scorer npr_scorer_reference = {
    .name = "reference",
    .applies = applies,
    .open = ref_open,
    .frame = ref_frame,
    .finish = ref_finish,
    .close = ref_close,
};
