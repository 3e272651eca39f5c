/*
 * The viewer's live image stability (view_int.h): flicker and shower_door
 * over the last frames shown, from the same code as the capture pass of
 * `nprbench run` (the harness's surface pass, harness/capture.h, and
 * results/stability.h's pair errors), after each frame's timed part. What
 * it costs a frame is measured and shown beside it.
 */
#include <stdlib.h>
#include <string.h>

#include "clock.h"
#include "stability.h"
#include "view_int.h"

static void drop(npr_view_stability *s)
{
    if (s->have_pass)
        npr_surface_pass_close(&s->pass);
    for (int k = 0; k < 2; k++) {
        free(s->rgba[k]);
        free(s->depth[k]);
        free(s->position[k]);
    }
    int on = s->on;
    memset(s, 0, sizeof *s);
    s->on = on;
}

/* Buffers and the surface pass for the cell shown, made afresh when it
 * changed (another setup, another size). */
static int ready(npr_view_stability *s, npr_cell_ctx *x)
{
    int w = npr_cell_width(x), h = npr_cell_height(x);
    if (s->ctx == x && s->have_pass)
        return 0;
    drop(s);
    size_t px = (size_t)w * h;
    char err[512];
    for (int k = 0; k < 2; k++) {
        s->rgba[k] = malloc(px * 4);
        s->depth[k] = malloc(px * sizeof(float));
        s->position[k] = malloc(px * 4 * sizeof(float));
        if (!s->rgba[k] || !s->depth[k] || !s->position[k])
            return -1;
    }
    if (npr_surface_pass_open(&s->pass, w, h, err, sizeof err) != 0)
        return -1;
    s->have_pass = 1;
    s->ctx = x;
    s->w = w;
    s->h = h;
    return 0;
}

static npr_capture capture(const npr_view_stability *s, int k)
{
    npr_capture c = {.width = s->w, .height = s->h, .rgba = s->rgba[k],
                     .depth = s->depth[k], .position = s->position[k]};
    memcpy(c.view_proj, s->view_proj[k], sizeof c.view_proj);
    return c;
}

void npr_view_stability_frame(npr_viewer *v)
{
    npr_view_stability *s = &v->stab;
    if (!s->on || !v->ctx || v->loading)
        return;
    double t0 = npr_now_ms();
    if (ready(s, v->ctx) != 0) {
        s->on = 0;
        drop(s);
        npr_view_say(v, 1, "live stability: out of memory or no float "
                     "target: turned off");
        return;
    }
    int k = s->taken & 1;
    npr_frame f;
    npr_cell_frame_info(v->ctx, v->frame, &f);
    memcpy(s->view_proj[k], f.mvp, sizeof s->view_proj[k]);
    npr_cell_read_rgba(v->ctx, s->rgba[k]);
    npr_surface_pass_run(&s->pass, v->ctx, &f, s->position[k], s->depth[k],
                         NULL);
    if (s->taken++ > 0) {
        npr_capture a = capture(s, k ^ 1), b = capture(s, k);
        npr_pair_errors e;
        if (npr_stability_pair(&a, &b, NPR_CAPTURE_DEPTH_TOLERANCE, &e) == 0) {
            s->ring[s->next++ % NPR_VIEW_STABILITY_PAIRS] = e;
            if (s->pairs < NPR_VIEW_STABILITY_PAIRS)
                s->pairs++;
        }
    }
    npr_stability_sum sum = {0};
    for (int i = 0; i < s->pairs; i++)
        npr_stability_add(&sum, &s->ring[i]);
    npr_stability st;
    npr_stability_finish(&sum, &st);
    s->flicker = st.flicker;
    s->static_diff = st.static_diff;
    s->shower_door = st.shower_door;
    s->cost_ms = npr_now_ms() - t0;
}

void npr_view_stability_free(npr_view_stability *s)
{
    drop(s);
}
