/*
 * The viewer's test script (view_int.h): input events keyed by frame
 * number, so that a test drives the viewer with a fixed step and no
 * timing. GLFW 3.3 cannot inject window events, so a key goes through the
 * same gate the window's keys do (the panel first when one of its widgets
 * has the keyboard) and then the action layer; text for the panel's
 * widgets goes to Dear ImGui's input queue, as the window's characters do.
 *
 * One step a line, "FRAME COMMAND [ARGUMENT]", in frame order (steps of
 * one frame run in the order given), '#' starting a comment:
 *   key NAME      a key, by its --help name (a, space, ...)
 *   set SPEC      key=value pairs set on the cell, as the panel's widgets do
 *   crease DEG    the crease slider
 *   param NAME V  the panel's widget of parameter NAME (or VARIANT.NAME,
 *                 of that variant) given V, as a slider's release or a
 *                 box's Enter gives it (ridge_thresh: the ridges' slider)
 *   open PATH     the file box's Open
 *   focus file    gives the file box the keyboard
 *   type TEXT     characters to the widget with the keyboard
 *   dump PATH     the frame as PNG (and PATH's .txt: spec and camera)
 *   window PATH   the window as PNG (the cell in its region beside the
 *                 panel), as this frame, drawn next, leaves it
 *   spec PATH     the copied spec into a file
 *   state PATH    what the viewer shows, as key: value lines
 *   copy SRC DST  copies file SRC over DST (an edit of a shader the cell
 *                 reads), and has the next frame look at the cell's files
 *                 at once rather than after its poll interval
 *   quit          ends the viewer (status 0)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "view_int.h"
#include "view_panel.h"

typedef struct npr_view_step {
    int frame;
    char cmd[16];
    char arg[1024];
} npr_view_step;

static const char *const commands[] = {
    "key",  "set",  "crease", "param", "open",  "focus", "type",
    "dump", "window", "spec", "state", "copy", "quit"};

static int known(const char *cmd)
{
    for (size_t i = 0; i < sizeof commands / sizeof *commands; i++)
        if (strcmp(cmd, commands[i]) == 0)
            return 1;
    return 0;
}

int npr_view_script_load(const char *path, npr_view_script *s, char *err,
                         size_t errlen)
{
    memset(s, 0, sizeof *s);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "--script %s: cannot read it", path);
        return -1;
    }
    char line[1200];
    size_t cap = 0;
    for (int no = 1; fgets(line, sizeof line, f); no++) {
        line[strcspn(line, "\r\n")] = '\0';
        char *p = line + strspn(line, " \t");
        if (!*p || *p == '#')
            continue;
        npr_view_step st = {0};
        int used = 0;
        if (sscanf(p, "%d %15s %n", &st.frame, st.cmd, &used) < 2 ||
            st.frame < 0 || !known(st.cmd)) {
            snprintf(err, errlen, "%s:%d: not FRAME COMMAND [ARGUMENT] "
                     "with a known command: %s", path, no, p);
            fclose(f);
            npr_view_script_free(s);
            return -1;
        }
        if (s->n > 0 && st.frame < s->steps[s->n - 1].frame) {
            snprintf(err, errlen, "%s:%d: frame %d comes after frame %d: "
                     "give the steps in frame order", path, no, st.frame,
                     s->steps[s->n - 1].frame);
            fclose(f);
            npr_view_script_free(s);
            return -1;
        }
        snprintf(st.arg, sizeof st.arg, "%s", used ? p + used : "");
        if (s->n == cap) {
            cap = cap ? 2 * cap : 32;
            npr_view_step *g = realloc(s->steps, cap * sizeof *g);
            if (!g) {
                snprintf(err, errlen, "out of memory reading %s", path);
                fclose(f);
                npr_view_script_free(s);
                return -1;
            }
            s->steps = g;
        }
        s->steps[s->n++] = st;
    }
    fclose(f);
    return 0;
}

/* What the viewer shows, as "key: value" lines, for a test to read. */
static void write_state(npr_viewer *v, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        npr_view_say(v, 1, "cannot write %s", path);
        return;
    }
    const npr_cell *c = npr_view_cell(v);
    long creases = 0, segments = -1;
    double crease = npr_view_crease(v, &creases);
    if (v->ctx) /* what the line variants report, before any frame too */
        npr_cell_lines_drawn(v->ctx, &segments);
    fprintf(f, "model: %s\nfaces: %u\nshade: %s\nlines: %s\nfaces_key: %s\n"
            "azimuth: %.9g\nelevation: %.9g\ndistance: %.9g\ncrease: %g\n"
            "crease_edges: %ld\nsegments: %ld\nbuilt: %s\nmessage: %s\n"
            "error: %d\nframe: %d\n"
            "panel_keyboard: %d\nfile_box: %s\nflicker: %.6f\n"
            "shower_door: %.6f\nstability_pairs: %d\nready_s: %.3f\n"
            "panel: %d\npanel_x0: %d\npanel_x1: %d\nview_x: %d\n"
            "view_width: %d\ncell_size: %dx%d\n",
            c->key[NPR_KEY_MODEL].text, v->res.faces,
            c->key[NPR_KEY_SHADE].text, c->key[NPR_KEY_LINES].text,
            c->key[NPR_KEY_FACES].text, c->opts.azimuth, c->opts.elevation,
            c->opts.distance, crease, creases, segments, v->res.built,
            v->message, v->message_is_error, v->frame,
            npr_panel_wants_keyboard(), v->file_box, v->stab.flicker,
            v->stab.shower_door, v->stab.pairs, v->first_shown_s, v->panel,
            v->panel_x0, v->panel_x1, v->view_x, v->view_w,
            v->ctx ? npr_cell_width(v->ctx) : 0,
            v->ctx ? npr_cell_height(v->ctx) : 0);
    fclose(f);
}

/* "NAME VALUE": the panel's widget of that parameter given VALUE. */
static void set_param(npr_viewer *v, const char *arg)
{
    char name[256], value[256];
    if (sscanf(arg, "%255s %255s", name, value) != 2) {
        npr_view_say(v, 1, "param: give NAME VALUE, not %s", arg);
        return;
    }
    for (int i = 0; i < npr_viewp_param_count(v); i++) {
        npr_panel_param p;
        npr_viewp_param(v, i, &p);
        char qualified[512];
        snprintf(qualified, sizeof qualified, "%s.%s", p.variant, p.name);
        if (strcmp(name, p.name) == 0 || strcmp(name, qualified) == 0) {
            npr_viewp_param_set(v, i, value);
            return;
        }
    }
    npr_view_say(v, 1, "param: no variant shown has a parameter %s", name);
}

/* "SRC DST": SRC's bytes written over DST. */
static void copy_file(npr_viewer *v, const char *arg)
{
    char src[512], dst[512], buf[8192];
    if (sscanf(arg, "%511s %511s", src, dst) != 2) {
        npr_view_say(v, 1, "copy: give SRC DST, not %s", arg);
        return;
    }
    FILE *in = fopen(src, "rb"), *out = in ? fopen(dst, "wb") : NULL;
    size_t n;
    while (out && (n = fread(buf, 1, sizeof buf, in)) > 0)
        fwrite(buf, 1, n, out);
    if (!out || fclose(out) != 0)
        npr_view_say(v, 1, "copy: cannot copy %s to %s", src, dst);
    if (in)
        fclose(in);
    v->files_polled_ms = 0.0;
}

static void run_step(npr_viewer *v, const npr_view_step *st)
{
    const char *a = st->arg;
    if (strcmp(st->cmd, "key") == 0) {
        npr_view_key(v, a);
    } else if (strcmp(st->cmd, "set") == 0) {
        npr_view_set_spec(v, a);
    } else if (strcmp(st->cmd, "crease") == 0) {
        const npr_variant *l = npr_view_cell(v)->variant[NPR_KIND_LINES];
        if (l && (l->needs & NPR_NEED_CREASES))
            npr_view_set(v, npr_derived_items[NPR_ITEM_creases]->param, a);
        else
            npr_view_say(v, 1, "crease: no line variant with creases shown");
    } else if (strcmp(st->cmd, "param") == 0) {
        set_param(v, a);
    } else if (strcmp(st->cmd, "open") == 0) {
        snprintf(v->file_box, sizeof v->file_box, "%s", a);
        npr_view_open_model(v, a);
    } else if (strcmp(st->cmd, "focus") == 0) {
        npr_panel_focus_file_box();
    } else if (strcmp(st->cmd, "type") == 0) {
        for (const char *p = a; *p; p++)
            npr_view_key_char(v, (unsigned char)*p);
    } else if (strcmp(st->cmd, "dump") == 0) {
        npr_view_screenshot(v, a);
    } else if (strcmp(st->cmd, "window") == 0) {
        snprintf(v->window_shot, sizeof v->window_shot, "%s", a);
    } else if (strcmp(st->cmd, "spec") == 0) {
        FILE *f = fopen(a, "w");
        if (f) {
            fprintf(f, "%s\n", npr_view_copy_spec(v));
            fclose(f);
        }
    } else if (strcmp(st->cmd, "state") == 0) {
        write_state(v, a);
    } else if (strcmp(st->cmd, "copy") == 0) {
        copy_file(v, a);
    } else if (strcmp(st->cmd, "quit") == 0) {
        v->quit = 1;
    }
}

void npr_view_script_run(npr_view_script *s, npr_viewer *v, int frame)
{
    while (s->next < s->n && s->steps[s->next].frame <= frame && !v->quit)
        run_step(v, &s->steps[s->next++]);
}

void npr_view_script_free(npr_view_script *s)
{
    free(s->steps);
    memset(s, 0, sizeof *s);
}

/* ---- keys by name, from the window and from scripts -------------------- */

void npr_view_key(npr_viewer *v, const char *name)
{
    if (npr_panel_wants_keyboard()) {
        /* the widget with the keyboard gets it as text */
        unsigned c = strcmp(name, "space") == 0 ? ' ' : (unsigned char)name[0];
        npr_view_key_char(v, c);
        return;
    }
    npr_view_action a = npr_view_action_of(name);
    if (a != NPR_VIEW_ACTION_COUNT)
        npr_view_act(v, a);
}

void npr_view_key_char(npr_viewer *v, unsigned c)
{
    (void)v;
    npr_panel_add_char(c);
}
