/*
 * What the panel reads and changes (view_panel.h), in C over the viewer's
 * state, so that the panel's C++ sees no harness header. Every change goes
 * through npr_view_set_spec: a widget is a way of writing a spec.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cel.h"
#include "cel_common.h"
#include "clock.h"
#include "family.h"
#include "view_int.h"
#include "view_panel.h"

const char *npr_viewp_message(const npr_viewer *v, int *is_error)
{
    *is_error = v->message_is_error;
    return v->message;
}

int npr_viewp_frame_times(const npr_viewer *v, float *out, int max)
{
    int n = v->nhist < max ? v->nhist : max;
    for (int i = 0; i < n; i++) {
        int at = (v->frame - n + i) % NPR_VIEW_HISTORY;
        out[i] = (float)v->hist[at].frame_ms;
    }
    return n;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void npr_viewp_medians(const npr_viewer *v, double ms[5])
{
    static double col[NPR_VIEW_HISTORY];
    for (int k = 0; k < 5; k++) {
        for (int i = 0; i < v->nhist; i++) {
            const npr_view_times *t = &v->hist[i];
            col[i] = k == 0 ? t->frame_ms : k == 1 ? t->cpu_ms
                     : k == 2 ? t->blit_ms : k == 3 ? t->panel_ms
                              : t->swap_ms;
        }
        qsort(col, (size_t)v->nhist, sizeof *col, cmp_double);
        ms[k] = v->nhist ? col[v->nhist / 2] : NAN;
    }
}

void npr_viewp_edges(const npr_viewer *v, double *drawn, double *segments,
                     double *tested)
{
    *drawn = v->edges_drawn;
    *segments = v->segments_drawn;
    *tested = v->edges_tested;
}

const char *npr_viewp_title(const npr_viewer *v)
{
    static char t[512];
    const npr_cell *c = npr_view_cell(v);
    snprintf(t, sizeof t, "%s, %u faces: shade=%s lines=%s",
             c->key[NPR_KEY_MODEL].text, v->res.faces,
             c->key[NPR_KEY_SHADE].text, c->key[NPR_KEY_LINES].text);
    return t;
}

/* Parameter i of the variants shown, slot by slot: its slot and index in
 * the slot's variant's table. */
static const npr_param_def *param_at(const npr_viewer *v, int i, int *slot,
                                     int *index)
{
    const npr_cell *c = npr_view_cell(v);
    for (int s = 0; s < npr_cell_slot_count(c); s++) {
        const npr_variant *var = c->variant[s];
        int n = var && var->params ? npr_param_count(var->params) : 0;
        if (i < n) {
            *slot = s;
            *index = i;
            return &var->params[i];
        }
        i -= n;
    }
    return NULL;
}

int npr_viewp_param_count(const npr_viewer *v)
{
    const npr_cell *c = npr_view_cell(v);
    int n = 0;
    for (int s = 0; s < npr_cell_slot_count(c); s++)
        if (c->variant[s] && c->variant[s]->params)
            n += npr_param_count(c->variant[s]->params);
    return n;
}

void npr_viewp_param(const npr_viewer *v, int i, npr_panel_param *p)
{
    int k, j;
    const npr_param_def *d = param_at(v, i, &k, &j);
    memset(p, 0, sizeof *p);
    if (!d)
        return;
    const npr_value *val = &npr_view_cell(v)->params[k][j];
    p->variant = npr_view_cell(v)->variant[k]->name;
    p->name = d->name;
    p->help = d->help;
    p->choices = d->choices;
    p->min = d->min;
    p->max = d->max;
    p->type = d->type == NPR_PARAM_INT     ? NPR_PANEL_INT
              : d->type == NPR_PARAM_FLOAT ? NPR_PANEL_FLOAT
              : d->type == NPR_PARAM_COLOR ? NPR_PANEL_COLOR
              : d->type == NPR_PARAM_ENUM  ? NPR_PANEL_ENUM
                                           : -1; /* edited as text */
    snprintf(p->text, sizeof p->text, "%s", val->text);
    p->i = val->i;
    p->f = val->f;
    memcpy(p->rgb, val->rgb, sizeof p->rgb);
}

void npr_viewp_param_set(npr_viewer *v, int i, const char *text)
{
    int k, j;
    const npr_param_def *d = param_at(v, i, &k, &j);
    const npr_cell *c = npr_view_cell(v);
    if (!d || strcmp(c->params[k][j].text, text) == 0)
        return;
    if (d->type == NPR_PARAM_UNIFORMS) { /* its text is u_NAME=VALUE keys */
        npr_view_set_spec(v, text);
        return;
    }
    char key[256]; /* the key the cell's spec text sets it by */
    npr_cell_param_key(c, k, d->name, key, sizeof key);
    npr_view_set(v, key, text);
}

/* ---- the 2004 sub-window ------------------------------------------------ */

/* The slider is the 2004 program's: the shading families that have a
 * place on it (their in_2004.slider, algorithms/family.c), in that order,
 * each by its base variant; a base with cel's ramp (levels= and colors=)
 * takes one place a level, 1 to SLIDER_LEVELS (more through the levels
 * widget). */
enum { SLIDER_LEVELS = 16 };

/* Whether shading variant s draws cel's ramp of colours. */
static int has_ramp(const npr_variant *s)
{
    return s && s->params && npr_param_find(s->params, "levels") >= 0 &&
           npr_param_find(s->params, "colors") >= 0;
}

/* The family at slider place `place` (from 1), or NULL. */
static const npr_family *slider_family(int place)
{
    for (const npr_family *f = npr_families; f->name; f++)
        if (f->in_2004.slider == place && f->base)
            return f;
    return NULL;
}

/* How many of the slider's positions family f's base takes. */
static int slider_span(const npr_family *f)
{
    return has_ramp(npr_variant_find(NPR_KIND_SHADE, f->base)) ? SLIDER_LEVELS
                                                                : 1;
}

int npr_viewp_shading(const npr_viewer *v, int *max, char *label, size_t n)
{
    const npr_cell *c = npr_view_cell(v);
    const npr_variant *s = c->variant[NPR_KIND_SHADE];
    int pos = -1, first = 0;
    for (int place = 1; slider_family(place); place++) {
        const npr_family *f = slider_family(place);
        int span = slider_span(f);
        if (s && pos < 0 && strcmp(s->name, f->base) == 0) {
            int level = span > 1 ? (int)npr_variant_param(
                                       s, c->params[NPR_KIND_SHADE],
                                       "levels")->i
                                 : 1;
            pos = first + level - 1;
            if (span > 1)
                snprintf(label, n, "%s, %d levels", f->title, level);
            else
                snprintf(label, n, "%s", f->title);
        }
        first += span;
    }
    *max = first - 1;
    if (pos < 0)
        snprintf(label, n, "%s (not on the slider)", s ? s->name : "none");
    return pos;
}

void npr_viewp_set_shading(npr_viewer *v, int pos)
{
    char change[128];
    int first = 0;
    pos = pos < 0 ? 0 : pos;
    for (int place = 1; slider_family(place); place++) {
        const npr_family *f = slider_family(place);
        int span = slider_span(f);
        if (pos < first + span || !slider_family(place + 1)) {
            int level = pos - first + 1;
            if (span > 1)
                snprintf(change, sizeof change, "shade=%s:faces=on:levels=%d",
                         f->base, level < span ? level : span);
            else
                snprintf(change, sizeof change, "shade=%s:faces=on", f->base);
            npr_view_set_spec(v, change);
            return;
        }
        first += span;
    }
}

/* The names of the shading's two ends, or 0. */
static int end_names(const npr_viewer *v, const char **hi, const char **lo)
{
    const npr_variant *s = npr_view_cell(v)->variant[NPR_KIND_SHADE];
    if (!s || !s->params)
        return 0;
    if (npr_param_find(s->params, "warm") >= 0 &&
        npr_param_find(s->params, "cool") >= 0) {
        *hi = "warm";
        *lo = "cool";
        return 1;
    }
    if (npr_param_find(s->params, "base") >= 0 &&
        npr_param_find(s->params, "shadow") >= 0) {
        *hi = "base";
        *lo = "shadow";
        return 1;
    }
    return 0;
}

int npr_viewp_ends(const npr_viewer *v, float hi[3], float lo[3])
{
    const char *h, *l;
    if (!end_names(v, &h, &l))
        return 0;
    const npr_cell *c = npr_view_cell(v);
    const npr_variant *s = c->variant[NPR_KIND_SHADE];
    memcpy(hi, npr_variant_param(s, c->params[NPR_KIND_SHADE], h)->rgb,
           3 * sizeof *hi);
    memcpy(lo, npr_variant_param(s, c->params[NPR_KIND_SHADE], l)->rgb,
           3 * sizeof *lo);
    return 1;
}

static void hex(const float rgb[3], char out[8])
{
    int c[3];
    for (int k = 0; k < 3; k++) {
        float x = rgb[k] < 0.0f ? 0.0f : rgb[k] > 1.0f ? 1.0f : rgb[k];
        c[k] = (int)lrintf(x * 255.0f);
    }
    snprintf(out, 8, "#%02x%02x%02x", c[0], c[1], c[2]);
}

void npr_viewp_set_ends(npr_viewer *v, const float hi[3], const float lo[3])
{
    const char *h, *l;
    if (!end_names(v, &h, &l))
        return;
    char a[8], b[8], change[128];
    hex(hi, a);
    hex(lo, b);
    snprintf(change, sizeof change, "%s=%s:%s=%s", h, a, l, b);
    npr_view_set_spec(v, change);
}

int npr_viewp_ramp(const npr_viewer *v, float out[][3], int max)
{
    const npr_cell *c = npr_view_cell(v);
    const npr_variant *s = c->variant[NPR_KIND_SHADE];
    if (!has_ramp(s) || max < NPR_CEL_MAX_LEVELS)
        return 0;
    char err[256];
    int n = npr_cel_params_palette(s, c->params[NPR_KIND_SHADE], out, err,
                                   sizeof err);
    return n > 0 ? n : 0;
}

void npr_viewp_set_band(npr_viewer *v, int band, const float rgb[3])
{
    float pal[NPR_CEL_MAX_LEVELS][3];
    int n = npr_viewp_ramp(v, pal, NPR_CEL_MAX_LEVELS);
    if (band < 0 || band >= n || n > NPR_COLOR_LIST_MAX) {
        npr_view_say(v, 1, "a band's colour is set through colors=, which "
                     "holds at most %d bands", NPR_COLOR_LIST_MAX);
        return;
    }
    memcpy(pal[band], rgb, sizeof pal[band]);
    char change[16 + 8 * NPR_COLOR_LIST_MAX] = "colors=";
    for (int k = 0; k < n; k++) {
        char h[8];
        hex(pal[k], h);
        strcat(change, k ? "+" : "");
        strcat(change, h);
    }
    npr_view_set_spec(v, change);
}

double npr_viewp_crease(const npr_viewer *v, long *count)
{
    return npr_view_crease(v, count);
}

void npr_viewp_set_crease(npr_viewer *v, double degrees)
{
    const npr_variant *l = npr_view_cell(v)->variant[NPR_KIND_LINES];
    char deg[32];
    snprintf(deg, sizeof deg, "%.4g", degrees);
    if (l && (l->needs & NPR_NEED_CREASES))
        npr_view_set(v, npr_derived_items[NPR_ITEM_creases]->param, deg);
}

char *npr_viewp_file_box(npr_viewer *v, size_t *n)
{
    *n = sizeof v->file_box;
    return v->file_box;
}

void npr_viewp_open_file(npr_viewer *v)
{
    npr_view_open_model(v, v->file_box);
}

void npr_viewp_action(npr_viewer *v, const char *key)
{
    npr_view_action a = npr_view_action_of(key);
    if (a != NPR_VIEW_ACTION_COUNT)
        npr_view_act(v, a);
}

const char *npr_viewp_spec(const npr_viewer *v)
{
    return v->spec;
}

int npr_viewp_recording(const npr_viewer *v)
{
    return v->recording;
}

int npr_viewp_loading(const npr_viewer *v, const char **name,
                      double *seconds)
{
    if (!v->loading)
        return 0;
    *name = v->cells[v->load_slot].key[NPR_KEY_MODEL].text;
    *seconds = (npr_now_ms() - v->load_t0) / 1000.0;
    return 1;
}

int npr_viewp_stability(const npr_viewer *v, double *flicker,
                        double *shower_door, double *cost_ms, int *on)
{
    *on = v->stab.on;
    *flicker = v->stab.flicker;
    *shower_door = v->stab.static_diff > 0.0 ? v->stab.shower_door : -1.0;
    *cost_ms = v->stab.cost_ms;
    return v->stab.on && v->stab.pairs > 0;
}

void npr_viewp_set_stability(npr_viewer *v, int on)
{
    v->stab.on = on;
    if (!on)
        npr_view_stability_free(&v->stab);
}

void npr_viewp_light(const npr_viewer *v, float *azimuth, float *elevation)
{
    *azimuth = (float)npr_view_cell(v)->opts.light_azimuth;
    *elevation = (float)npr_view_cell(v)->opts.light_elevation;
}

void npr_viewp_set_light(npr_viewer *v, float azimuth, float elevation)
{
    char change[128];
    snprintf(change, sizeof change, "light_azimuth=%.4g:light_elevation=%.4g",
             azimuth, elevation);
    npr_view_set_spec(v, change);
}
