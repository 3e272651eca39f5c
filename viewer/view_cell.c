/*
 * The cell the viewer shows, changed only through its spec (view_int.h):
 * a change is the cell's spec with some keys set, expanded by the
 * harness's own parser into one new cell, and opened beside the one shown;
 * only when it opened does it replace it. A change of the camera's pose
 * alone needs no setup and is made in place.
 *
 * A model not loaded yet is loaded, with its derived data, by a thread of
 * its own (npr_cell_prepare touches no GL), while the window goes on
 * drawing the cell shown, or the panel alone, with a progress bar; the
 * GL part of the open follows on the render thread.
 */
#include <pthread.h>
#include <stdarg.h>
#include <sys/stat.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clock.h"
#include "view_int.h"

/* The keys a frame reads afresh, so that changing only them needs no
 * setup: the camera's pose and path, and the light. */
static const char *const pose_keys[] = {"camera",   "azimuth",
                                        "elevation", "distance",
                                        "speed",    "flight",
                                        "light",    "light_azimuth",
                                        "light_elevation"};

void npr_view_say(npr_viewer *v, int is_error, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(v->message, sizeof v->message, fmt, ap);
    va_end(ap);
    v->message_is_error = is_error;
    if (is_error)
        fprintf(stderr, "nprbench view: %s\n", v->message);
}

const npr_cell *npr_view_cell(const npr_viewer *v)
{
    return &v->cells[v->cur];
}

/* The spec without the pose keys, for telling whether setup must rerun. */
static void without_pose(const char *spec, char *out, size_t n)
{
    size_t nkeys = sizeof pose_keys / sizeof *pose_keys;
    npr_spec_without_keys(spec, pose_keys, nkeys, out, n);
}

/* Whether a variant shown after the change declares the parameter. */
static int declared(const npr_cell *c, const char *name)
{
    for (int s = 0; s < npr_cell_slot_count(c); s++)
        if (c->variant[s] && c->variant[s]->params &&
            npr_param_find(c->variant[s]->params, name) >= 0)
            return 1;
    return 0;
}

/* spec without its key= token, in place. */
static void drop_key(char *spec, char *tmp, size_t n, const char *key)
{
    npr_spec_without(spec, key, tmp, n);
    memcpy(spec, tmp, n);
}

/* The modification times and sizes of the files cell c reads (its
 * variants' PATH parameters), folded into one number (FNV-1a); a file
 * that is gone counts as a change too. */
static unsigned long long files_stamp(const npr_cell *c)
{
    unsigned long long h = 0xcbf29ce484222325ull;
    for (int s = 0; s < npr_cell_slot_count(c); s++) {
        const npr_variant *var = c->variant[s];
        for (int i = 0; var && var->params && var->params[i].name; i++) {
            struct stat st;
            if (var->params[i].type != NPR_PARAM_PATH ||
                !c->params[s][i].text[0])
                continue;
            long long w[3] = {-1, -1, -1};
            if (stat(c->params[s][i].text, &st) == 0) {
                w[0] = (long long)st.st_mtim.tv_sec;
                w[1] = (long long)st.st_mtim.tv_nsec;
                w[2] = (long long)st.st_size;
            }
            const unsigned char *b = (const unsigned char *)w;
            for (size_t k = 0; k < sizeof w; k++)
                h = (h ^ b[k]) * 0x100000001b3ull;
        }
    }
    return h;
}

/* The GL part of opening slot `into`, its model prepared, in place of the
 * cell shown. */
static int finish_open(npr_viewer *v, int into)
{
    npr_cell *c = &v->cells[into];
    npr_cell_result res;
    memset(&res, 0, sizeof res);
    npr_cell_ctx *x = npr_cell_open(v->runner, c, &res);
    if (!x) {
        npr_view_say(v, 1, "%s", res.error);
        return -1;
    }
    if (v->ctx)
        npr_cell_close(v->ctx);
    v->ctx = x;
    v->res = res;
    v->cur = into;
    v->files_stamp = files_stamp(c);
    if (v->first_shown_s == 0.0) {
        v->first_shown_s = (npr_now_ms() - v->start_ms) / 1000.0;
        npr_view_say(v, 0, "%s: %u faces, ready %.2f s after start",
                     c->key[NPR_KEY_MODEL].text, res.faces,
                     v->first_shown_s);
    }
    return 0;
}

static void *load_thread(void *arg)
{
    npr_viewer *v = arg;
    npr_cell_prepare(v->runner, &v->cells[v->load_slot], &v->load_res);
    pthread_mutex_lock(&v->load_lock);
    v->load_done = 1;
    pthread_mutex_unlock(&v->load_lock);
    return NULL;
}

/* Opens cell slot `into` (already filled) in place of the one shown: at
 * once when its model is loaded, else after a loading thread. */
static int open_slot(npr_viewer *v, int into)
{
    npr_cell *c = &v->cells[into];
    c->opts.backend = NPR_BACKEND_WINDOW; /* key text keeps backend= */
    npr_runner_forget_failed(v->runner);
    if (npr_runner_has_model(v->runner, c->key[NPR_KEY_MODEL].text))
        return finish_open(v, into);
    memset(&v->load_res, 0, sizeof v->load_res);
    v->load_slot = into;
    v->load_done = 0;
    v->load_t0 = npr_now_ms();
    if (pthread_create(&v->load_thread, NULL, load_thread, v) != 0)
        return finish_open(v, into); /* no thread: load here */
    v->loading = 1;
    return 0;
}

int npr_view_poll_load(npr_viewer *v)
{
    if (!v->loading)
        return 0;
    pthread_mutex_lock(&v->load_lock);
    int done = v->load_done;
    pthread_mutex_unlock(&v->load_lock);
    if (!done)
        return 1;
    pthread_join(v->load_thread, NULL);
    v->loading = 0;
    if (v->load_res.error[0]) {
        npr_view_say(v, 1, "%s", v->load_res.error);
        return -1;
    }
    return finish_open(v, v->load_slot) == 0 ? 0 : -1;
}

/* Expands spec into slot `into`: exactly one cell. */
static int expand_into(npr_viewer *v, const char *spec, int into)
{
    npr_cell_list list = {0};
    char err[NPR_VIEW_MSG];
    if (npr_spec_expand(spec, NULL, "view", &list, err, sizeof err) != 0) {
        npr_view_say(v, 1, "%s", err);
        return -1;
    }
    if (list.count != 1) {
        npr_view_say(v, 1, "the viewer shows one cell; that spec makes %zu "
                     "(a value with a comma is a sweep)", list.count);
        npr_cell_list_free(&list);
        return -1;
    }
    v->cells[into] = list.cells[0];
    npr_cell_list_free(&list);
    return 0;
}

int npr_view_set_spec(npr_viewer *v, const char *changes)
{
    if (v->loading) {
        npr_view_say(v, 1, "still loading %s: try again when it is shown",
                     v->cells[v->load_slot].key[NPR_KEY_MODEL].text);
        return -1;
    }
    static char spec[NPR_VIEW_SPEC_MAX], next[NPR_VIEW_SPEC_MAX];
    const npr_cell *cur = npr_view_cell(v);
    npr_cell_spec_text(cur, spec, sizeof spec);
    /* each key=value of changes set over the spec shown */
    const char *p = changes;
    while (*p) {
        size_t len = strcspn(p, ":");
        char tok[1024], key[256];
        snprintf(tok, sizeof tok, "%.*s", (int)len, p);
        p += len + (p[len] == ':');
        char *eq = strchr(tok, '=');
        if (!eq)
            continue;
        *eq = '\0';
        snprintf(key, sizeof key, "%s", tok);
        if (!eq[1])
            npr_spec_without(spec, key, next, sizeof next);
        else if (npr_spec_with(spec, key, eq + 1, next, sizeof next) != 0) {
            npr_view_say(v, 1, "the spec grew too long");
            return -1;
        }
        memcpy(spec, next, sizeof spec);
    }
    /* drop the parameters of a variant that is no longer shown, plain
     * and qualified by its name */
    npr_cell probe;
    memset(&probe, 0, sizeof probe);
    char name[NPR_VALUE_TEXT_MAX], err[8];
    npr_spec_value(spec, "shade", name, sizeof name);
    probe.variant[0] = npr_variant_find(NPR_KIND_SHADE, name);
    npr_spec_value(spec, "lines", name, sizeof name);
    probe.line_count = npr_lines_split(name, probe.variant + 1, err,
                                       sizeof err);
    probe.line_count = probe.line_count < 0 ? 0 : probe.line_count;
    for (int s = 0; s < npr_cell_slot_count(cur); s++) {
        const npr_variant *old = cur->variant[s];
        for (int i = 0; old && old->params && old->params[i].name; i++) {
            char qualified[256], item[NPR_VALUE_TEXT_MAX];
            char val[NPR_VALUE_TEXT_MAX];
            size_t at = 0; /* a UNIFORMS parameter's u_ keys, each */
            while (old->params[i].type == NPR_PARAM_UNIFORMS &&
                   !declared(&probe, old->params[i].name) &&
                   npr_param_uniform_next(&cur->params[s][i], &at, item,
                                          sizeof item, val, sizeof val))
                drop_key(spec, next, sizeof next, item);
            snprintf(qualified, sizeof qualified, "%s.%s", old->name,
                     old->params[i].name);
            if (!declared(&probe, old->params[i].name))
                drop_key(spec, next, sizeof next, old->params[i].name);
            if (npr_cell_slot_of(&probe, old) < 0)
                drop_key(spec, next, sizeof next, qualified);
        }
    }
    int other = 1 - v->cur;
    if (expand_into(v, spec, other) != 0)
        return -1;
    /* only the pose changed: the frame reads it afresh, no setup */
    char a[NPR_VIEW_SPEC_MAX], b[NPR_VIEW_SPEC_MAX];
    npr_cell_spec_text(&v->cells[other], next, sizeof next);
    npr_cell_spec_text(cur, spec, sizeof spec);
    without_pose(next, a, sizeof a);
    without_pose(spec, b, sizeof b);
    if (v->ctx && strcmp(a, b) == 0) {
        v->cells[v->cur] = v->cells[other];
        v->cells[v->cur].opts.backend = NPR_BACKEND_WINDOW;
        return 0;
    }
    return open_slot(v, other);
}

int npr_view_set(npr_viewer *v, const char *key, const char *value)
{
    char change[1300];
    snprintf(change, sizeof change, "%s=%s", key, value);
    return npr_view_set_spec(v, change);
}

int npr_view_open_model(npr_viewer *v, const char *path)
{
    if (!path[0]) {
        npr_view_say(v, 1, "type a model file's path (or a built-in model's "
                     "name) in the box first");
        return -1;
    }
    if (strchr(path, ':') || strchr(path, ',')) {
        npr_view_say(v, 1, "%s: a path with ':' or ',' cannot go in a spec; "
                     "rename or link the file", path);
        return -1;
    }
    if (npr_view_set(v, "model", path) != 0)
        return -1; /* the model shown stays: only a cell that opened
                      replaces it */
    npr_view_say(v, 0, "opened %s: %u faces", path, v->res.faces);
    return 0;
}

int npr_view_open(npr_viewer *v, const char *spec, int width, int height)
{
    v->width = width;
    v->height = height;
    pthread_mutex_init(&v->load_lock, NULL);
    v->runner = npr_runner_create();
    if (!v->runner) {
        npr_view_say(v, 1, "out of memory");
        return -1;
    }
    /* camera=static unless the spec names a path; the window's size */
    char sized[NPR_VIEW_SPEC_MAX], full[NPR_VIEW_SPEC_MAX], size[48];
    char camera[64];
    npr_spec_value(spec, "camera", camera, sizeof camera);
    snprintf(size, sizeof size, "%dx%d", width, height);
    if (npr_spec_with(spec, "size", size, sized, sizeof sized) != 0 ||
        npr_spec_with(sized, "camera", camera[0] ? camera : "static", full,
                      sizeof full) != 0) {
        npr_view_say(v, 1, "the spec is too long");
        return -1;
    }
    if (expand_into(v, full, 0) != 0)
        return -1;
    v->cur = 0; /* shown (as loading) until it opens */
    return open_slot(v, 0);
}

void npr_view_close(npr_viewer *v)
{
    if (v->loading) /* the model being loaded is waited for */
        pthread_join(v->load_thread, NULL);
    v->loading = 0;
    if (v->ctx)
        npr_cell_close(v->ctx);
    v->ctx = NULL;
    if (v->runner)
        npr_runner_destroy(v->runner);
    v->runner = NULL;
    free(v->rec);
    v->rec = NULL;
}

const char *npr_view_copy_spec(npr_viewer *v)
{
    npr_cell_spec_text(npr_view_cell(v), v->spec, sizeof v->spec);
    return v->spec;
}

double npr_view_crease(const npr_viewer *v, long *count)
{
    const npr_cell *c = npr_view_cell(v);
    const npr_variant *l = c->variant[NPR_KIND_LINES];
    *count = v->ctx ? (long)npr_cell_crease_count(v->ctx) : 0;
    if (!l || !(l->needs & NPR_NEED_CREASES))
        return -1.0;
    return npr_variant_param(l, c->params[NPR_KIND_LINES],
                             npr_derived_items[NPR_ITEM_creases]->param)
        ->f;
}

/* Reopens the cell shown when a file it reads changed on disk, looked at
 * every FILES_POLL_MS: the new cell replaces it only if it opens, so that
 * while an edited shader fails the last good one goes on drawing, its
 * error shown in the panel and on stderr. */
enum { FILES_POLL_MS = 250 };

static void poll_files(npr_viewer *v)
{
    double now = npr_now_ms();
    if (v->loading || now - v->files_polled_ms < FILES_POLL_MS)
        return;
    v->files_polled_ms = now;
    const npr_cell *c = npr_view_cell(v);
    unsigned long long stamp = files_stamp(c);
    if (stamp == v->files_stamp)
        return;
    v->files_stamp = stamp; /* a failing version is tried once */
    static char spec[NPR_VIEW_SPEC_MAX];
    npr_cell_spec_text(c, spec, sizeof spec);
    int other = 1 - v->cur;
    if (expand_into(v, spec, other) == 0 && open_slot(v, other) == 0)
        npr_view_say(v, 0, "reloaded the shaders of shade=%s",
                     c->key[NPR_KEY_SHADE].text);
    v->files_stamp = stamp;
}

void npr_view_render(npr_viewer *v, npr_view_times *t)
{
    memset(t, 0, sizeof *t);
    if (!v->ctx)
        return;
    poll_files(v);
    if (!v->ctx)
        return;
    double cpu0 = v->res.cpu_ms_sum, tested0 = v->res.tested_sum;
    long tf0 = v->res.tested_frames;
    t->frame_ms = npr_cell_time_frame(v->ctx, v->frame, &v->res);
    t->cpu_ms = v->res.cpu_ms_sum - cpu0;
    v->edges_tested = v->res.tested_frames > tf0
                          ? v->res.tested_sum - tested0
                          : -1.0;
    long segments;
    v->edges_drawn = (double)npr_cell_lines_drawn(v->ctx, &segments);
    v->segments_drawn = (double)segments;
}
