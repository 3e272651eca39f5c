/*
 * The tone scorer (ref=on, a shading family whose reference is the
 * target tone: pencil): each capture's luminance against the target tone
 * t = (1 + n.l) / 2 through results/tone_repro.h, with the one filter
 * width of every cell: tone_err, tone_err_abs, tone_slope,
 * tone_intercept, tone_rank (results/README.md).
 */
#include <stdio.h>
#include <stdlib.h>

#include "image.h"
#include "scorer.h"
#include "stability.h"
#include "tone_repro.h"

typedef struct tone_score {
    float *lum, *tone, *rgba;
    unsigned char *mask;
    double err, err_abs, slope, intercept, rank;
    int frames, ranked;
} tone_score;

static int applies(const npr_cell *c)
{
    const npr_variant *v = c->variant[NPR_KIND_SHADE];
    return c->opts.ref && v &&
           npr_variant_target_tone_at(v, c->params[NPR_KIND_SHADE]) &&
           !c->variant[NPR_KIND_LINES];
}

static void tone_close(void *state, npr_cell_ctx *x)
{
    (void)x;
    tone_score *ts = state;
    if (!ts)
        return;
    free(ts->lum);
    free(ts->tone);
    free(ts->rgba);
    free(ts->mask);
    free(ts);
}

static int tone_open(npr_cell_ctx *x, void **state, npr_cell_result *res,
                     char *err, size_t errlen)
{
    (void)res;
    size_t n = (size_t)npr_cell_width(x) * (size_t)npr_cell_height(x);
    tone_score *ts = calloc(1, sizeof *ts);
    *state = ts;
    if (ts) {
        ts->lum = malloc(n * sizeof *ts->lum);
        ts->tone = malloc(n * sizeof *ts->tone);
        ts->rgba = malloc(4 * n * sizeof *ts->rgba);
        ts->mask = malloc(n);
    }
    if (!ts || !ts->lum || !ts->tone || !ts->rgba || !ts->mask) {
        snprintf(err, errlen, "out of memory for the tone score");
        return -1;
    }
    return 0;
}

/* The target tone of the capture's frame, and the cell's image scored
 * against it over the surface the position pass found. */
static void tone_frame(void *state, npr_cell_ctx *x, npr_capture_frame *cf)
{
    tone_score *ts = state;
    int w = npr_cell_width(x), h = npr_cell_height(x);
    size_t n = (size_t)w * (size_t)h;
    npr_surface_pass_tone(cf->pass, x, cf->f, ts->rgba, ts->tone);
    for (size_t i = 0; i < n; i++) {
        ts->lum[i] = (float)npr_luminance(cf->rgba + 4 * i);
        ts->mask[i] = cf->position[4 * i + 3] == 1.0f;
    }
    npr_tone_score sc;
    if (npr_tone_score_image(ts->lum, ts->tone, ts->mask, w, h,
                             NPR_TONE_SIGMA_PX, &sc) != 0)
        return; /* no surface in view, or no memory: not scored */
    ts->err += sc.err;
    ts->err_abs += sc.err_abs;
    ts->slope += sc.slope;
    ts->intercept += sc.intercept;
    ts->frames++;
    if (sc.has_rank) {
        ts->rank += sc.rank;
        ts->ranked++;
    }
}

static void tone_finish(void *state, npr_cell_ctx *x, int captures,
                        npr_cell_result *res)
{
    (void)x, (void)captures;
    const tone_score *ts = state;
    if (ts->frames == 0)
        return;
    npr_runs_metrics *m = &res->scored;
    m->tone_err = ts->err / ts->frames;
    m->tone_err_abs = ts->err_abs / ts->frames;
    m->tone_slope = ts->slope / ts->frames;
    m->tone_intercept = ts->intercept / ts->frames;
    m->has_tone_err = m->has_tone_err_abs = m->has_tone_slope =
        m->has_tone_intercept = 1;
    if (ts->ranked > 0) {
        m->tone_rank = ts->rank / ts->ranked;
        m->has_tone_rank = 1;
    }
}

const npr_scorer npr_scorer_tone = {
    .name = "tone",
    .applies = applies,
    .open = tone_open,
    .frame = tone_frame,
    .finish = tone_finish,
    .close = tone_close,
};
