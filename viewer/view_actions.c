/*
 * The viewer's action layer (view_int.h): what each key does, as the
 * window's keys, the panel's buttons and a test script all call it.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "family.h"
#include "image.h"
#include "view_int.h"

static const char *const key_names[] = {
#define NPR_VIEW_KEY_NAME_(id, key, help) key,
    NPR_VIEW_KEYS(NPR_VIEW_KEY_NAME_)
#undef NPR_VIEW_KEY_NAME_
};

npr_view_action npr_view_action_of(const char *key)
{
    for (int a = 0; a < NPR_VIEW_ACTION_COUNT; a++)
        if (strcmp(key, key_names[a]) == 0)
            return (npr_view_action)a;
    return NPR_VIEW_ACTION_COUNT;
}

/* The pose keys set to the pose moved by the action (camera=static from
 * the pose shown). */
static void move(npr_viewer *v, npr_view_action a)
{
    const npr_cell_opts *o = &npr_view_cell(v)->opts;
    double az = o->azimuth, el = o->elevation, dist = o->distance;
    switch (a) {
    case NPR_VIEW_LEFT: az -= NPR_VIEW_TURN_DEG; break;
    case NPR_VIEW_RIGHT: az += NPR_VIEW_TURN_DEG; break;
    case NPR_VIEW_CLOSER: dist /= NPR_VIEW_DOLLY; break;
    case NPR_VIEW_FARTHER: dist *= NPR_VIEW_DOLLY; break;
    case NPR_VIEW_UP: el += NPR_VIEW_TURN_DEG; break;
    case NPR_VIEW_DOWN: el -= NPR_VIEW_TURN_DEG; break;
    default: break;
    }
    az = fmod(az, 360.0);
    el = el > 85.0 ? 85.0 : el < -85.0 ? -85.0 : el;
    dist = dist < 1.25 ? 1.25 : dist > 50.0 ? 50.0 : dist;
    char change[256];
    snprintf(change, sizeof change,
             "camera=static:azimuth=%.6g:elevation=%.6g:distance=%.6g", az,
             el, dist);
    npr_view_set_spec(v, change);
}

/* x: the faces off and only lines, or back to the spec shown before,
 * its shading's parameters included, at the camera and light shown now. */
static void toggle_faces(npr_viewer *v)
{
    const npr_cell *c = npr_view_cell(v);
    if (!v->faces_only) {
        npr_cell_spec_text(c, v->saved_spec, sizeof v->saved_spec);
        /* without lines of its own: the 2004 program's, the base of the
         * lines family it had */
        const npr_family *f = npr_families;
        while (f->name &&
               (f->kind != NPR_FAMILY_LINES || !f->in_2004.technique))
            f++;
        char change[160] = "faces=off:shade=none";
        if (c->variant[NPR_KIND_LINES] == NULL && f->name)
            snprintf(change, sizeof change, "faces=off:shade=none:lines=%s",
                     f->base);
        if (npr_view_set_spec(v, change) == 0)
            v->faces_only = 1;
        return;
    }
    static const char *const now[] = {"camera", "azimuth", "elevation",
                                      "distance", "light_azimuth",
                                      "light_elevation"};
    static char back[NPR_VIEW_SPEC_MAX], tmp[NPR_VIEW_SPEC_MAX];
    snprintf(back, sizeof back, "%s", v->saved_spec);
    for (size_t i = 0; i < sizeof now / sizeof *now; i++) {
        char val[NPR_VALUE_TEXT_MAX];
        const npr_value *k = NULL;
        for (int j = 0; j < NPR_KEY_COUNT && !k; j++)
            if (strcmp(npr_harness_params[j].name, now[i]) == 0)
                k = &c->key[j];
        snprintf(val, sizeof val, "%s", k ? k->text : "");
        if (npr_spec_with(back, now[i], val, tmp, sizeof tmp) == 0)
            memcpy(back, tmp, sizeof back);
    }
    if (npr_view_set_spec(v, back) == 0)
        v->faces_only = 0;
}

/* z: the pencil variants' swap= between random and none. */
static void toggle_swap(npr_viewer *v)
{
    const npr_cell *c = npr_view_cell(v);
    const npr_variant *s = c->variant[NPR_KIND_SHADE];
    if (!s || !s->params || npr_param_find(s->params, "swap") < 0) {
        npr_view_say(v, 0, "z: the shower-door fix is a pencil variant's "
                     "(swap=); %s has none", s ? s->name : "shade=none");
        return;
    }
    int random = strcmp(npr_variant_param(s, c->params[NPR_KIND_SHADE],
                                          "swap")->text,
                        "random") == 0;
    if (npr_view_set(v, "swap", random ? "none" : "random") == 0)
        npr_view_say(v, 0, "swap=%s: %s", random ? "none" : "random",
                     random ? "one texture per band, the shower door shows"
                            : "textures swapped at random per frame");
}

/* c and v: the next variant of a kind after the one shown, none after
 * the last; the harness's own test variants (a hidden family's) are left
 * out, as `nprbench list` does, and so is shade=glsl (a family placed by
 * a key), which draws nothing without the user's files. */
static void cycle(npr_viewer *v, npr_variant_kind kind)
{
    const npr_variant *cur = npr_view_cell(v)->variant[kind];
    const npr_variant *next = NULL;
    int passed = cur == NULL;
    for (int i = 0; npr_variants[i]; i++) {
        const npr_variant *x = npr_variants[i];
        const npr_family *f = npr_family_of_variant(x->name);
        if (x->kind != kind || (f && (f->hidden || f->family_key)))
            continue;
        if (passed) {
            next = x;
            break;
        }
        passed = x == cur;
    }
    char change[128];
    snprintf(change, sizeof change, "%s=%s%s",
             kind == NPR_KIND_SHADE ? "shade" : "lines",
             next ? next->name : "none",
             kind == NPR_KIND_SHADE && next ? ":faces=on" : "");
    if (npr_view_set_spec(v, change) == 0)
        npr_view_say(v, 0, "%s", change);
}

/* f: starts a flight, or stops it and writes the file. */
static void toggle_record(npr_viewer *v)
{
    if (!v->recording) {
        v->nrec = 0;
        v->recording = 1;
        npr_view_say(v, 0, "recording the camera (f again to stop)");
        return;
    }
    v->recording = 0;
    snprintf(v->rec_path, sizeof v->rec_path, "%s/flight-%d.txt",
             v->out_dir[0] ? v->out_dir : ".", ++v->shots);
    char err[512];
    if (npr_flight_write(v->rec_path, v->rec, v->nrec, err, sizeof err) !=
        0) {
        npr_view_say(v, 1, "%s", err);
        return;
    }
    npr_view_say(v, 0, "%zu frames in %s: replay with camera=flight:flight=%s",
                 v->nrec, v->rec_path, v->rec_path);
}

/* One frame's pose onto the flight being recorded. */
void npr_view_record_frame(npr_viewer *v)
{
    if (!v->recording)
        return;
    if (v->nrec == v->caprec) {
        size_t cap = v->caprec ? 2 * v->caprec : 256;
        npr_pose *p = realloc(v->rec, cap * sizeof *p);
        if (!p) {
            v->recording = 0;
            npr_view_say(v, 1, "out of memory recording the flight");
            return;
        }
        v->rec = p;
        v->caprec = cap;
    }
    const npr_cell_opts *o = &npr_view_cell(v)->opts;
    v->rec[v->nrec++] = (npr_pose){o->azimuth, o->elevation, o->distance};
}

int npr_view_screenshot(npr_viewer *v, const char *path)
{
    int w = npr_cell_width(v->ctx), h = npr_cell_height(v->ctx);
    unsigned char *rgba = malloc((size_t)w * h * 4);
    char err[1024];
    if (!rgba) {
        npr_view_say(v, 1, "out of memory for a screenshot");
        return -1;
    }
    npr_cell_read_rgba(v->ctx, rgba);
    int rc = npr_image_write_png(path, rgba, w, h, 1, err, sizeof err);
    free(rgba);
    if (rc != 0) {
        npr_view_say(v, 1, "%s", err);
        return -1;
    }
    char txt[1100];
    size_t len = strlen(path);
    snprintf(txt, sizeof txt, "%.*s.txt",
             (int)(len > 4 && strcmp(path + len - 4, ".png") == 0 ? len - 4
                                                                  : len),
             path);
    FILE *f = fopen(txt, "w");
    const npr_cell_opts *o = &npr_view_cell(v)->opts;
    if (!f || fprintf(f, "spec: %s\ncamera: azimuth %.9g, elevation %.9g, "
                         "distance %.9g\n",
                      npr_view_copy_spec(v), o->azimuth, o->elevation,
                      o->distance) < 0) {
        if (f)
            fclose(f);
        npr_view_say(v, 1, "cannot write %s", txt);
        return -1;
    }
    fclose(f);
    npr_view_say(v, 0, "saved %s and %s", path, txt);
    return 0;
}

void npr_view_act(npr_viewer *v, npr_view_action a)
{
    char path[1100];
    switch (a) {
    case NPR_VIEW_LEFT:
    case NPR_VIEW_RIGHT:
    case NPR_VIEW_CLOSER:
    case NPR_VIEW_FARTHER:
    case NPR_VIEW_UP:
    case NPR_VIEW_DOWN:
        move(v, a);
        break;
    case NPR_VIEW_FACES: toggle_faces(v); break;
    case NPR_VIEW_SWAP: toggle_swap(v); break;
    case NPR_VIEW_PANEL: v->panel = !v->panel; break;
    case NPR_VIEW_SHADE: cycle(v, NPR_KIND_SHADE); break;
    case NPR_VIEW_LINES: cycle(v, NPR_KIND_LINES); break;
    case NPR_VIEW_SHOT:
        snprintf(path, sizeof path, "%s/shot-%d.png",
                 v->out_dir[0] ? v->out_dir : ".", ++v->shots);
        npr_view_screenshot(v, path);
        break;
    case NPR_VIEW_RECORD: toggle_record(v); break;
    case NPR_VIEW_SPEC:
        printf("%s\n", npr_view_copy_spec(v));
        fflush(stdout);
        npr_view_say(v, 0, "spec printed on stdout and shown below");
        break;
    case NPR_VIEW_QUIT: v->quit = 1; break;
    default: break;
    }
}
