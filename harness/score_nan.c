/*
 * The NaN scorer (every captured cell): the captured frames drawn again
 * into a float target, where a NaN or an infinity the variant's shaders
 * compute survives (an 8-bit target turns it into some colour), and the
 * pixels with a non-finite channel counted: nan_pixels. It draws in
 * finish, after every capture, so that stateful variants replay the
 * captures undisturbed.
 */
#include <math.h>
#include <stdlib.h>

#include "gl.h"
#include "scorer.h"

static int applies(const npr_cell *c) { return c->opts.captures > 0; }

/* The target or the memory cannot be had: the column stays empty. */
static void nan_finish(void *state, npr_cell_ctx *x, int captures,
                       npr_cell_result *res)
{
    (void)state;
    const npr_cell *c = npr_cell_of(x);
    int w = npr_cell_width(x), h = npr_cell_height(x);
    npr_target t;
    char err[256];
    if (npr_target_create_format(&t, w, h, 0, GL_RGBA32F, err,
                                 sizeof err) != 0)
        return;
    float *px = malloc((size_t)w * (size_t)h * 4 * sizeof *px);
    if (!px) {
        npr_target_destroy(&t);
        return;
    }
    long bad = 0;
    for (int i = 0; i < captures; i++) {
        npr_cell_frame_into(x, i * c->opts.capture_stride, &t);
        npr_target_read_rgba_float(&t, px);
        for (size_t p = 0; p < (size_t)w * (size_t)h; p++)
            bad += !isfinite(px[4 * p]) || !isfinite(px[4 * p + 1]) ||
                   !isfinite(px[4 * p + 2]) || !isfinite(px[4 * p + 3]);
    }
    free(px);
    npr_target_destroy(&t);
    res->scored.nan_pixels = bad;
    res->scored.has_nan_pixels = 1;
}

const npr_scorer npr_scorer_nan = {
    .name = "nan",
    .applies = applies,
    .finish = nan_finish,
};
