/*
 * Inside `nprbench view` (view.h is its interface): the viewer's state,
 * the action layer the keys, the panel and a test script all call
 * (view_actions.c), the cell it edits (view_cell.c) and the panel
 * (view_panel.cpp, Dear ImGui behind a C interface).
 *
 * The viewer renders one npr_cell through the harness's own runner: the
 * same npr_cell_open (model, derived data, the variants' setup) and the
 * same timed frame (npr_cell_time_frame: the variants' CPU stage, draw and
 * sync) as `nprbench run`, into the cell's FBO, which it then copies to
 * the window. It changes what it shows only by changing the cell's spec,
 * so that every state it reaches is a spec `nprbench run -b` reproduces.
 */
#ifndef NPR_VIEW_INT_H
#define NPR_VIEW_INT_H

#include <pthread.h>
#include <stddef.h>

#include "capture.h"
#include "flight.h"
#include "runner.h"
#include "spec.h"
#include "stability.h"

/* The keys: X(ACTION, key name as --help and scripts write it, what it
 * does). The 2004 program's keys first, as it had them. */
#define NPR_VIEW_KEYS(X)                                                     \
    X(LEFT, "a", "turn around the model's centre to the left")              \
    X(RIGHT, "d", "turn around the model's centre to the right")            \
    X(CLOSER, "w", "move towards the model")                                \
    X(FARTHER, "s", "move away from the model")                             \
    X(UP, "q", "move up")                                                    \
    X(DOWN, "r", "move down")                                                \
    X(FACES, "x", "faces off, lines only (faces=off, shade=none; the "      \
                  "2004 program's lines family's base when no line "         \
                  "variant is on); again: back")                             \
    X(SWAP, "z", "the shower-door fix on or off (pencil swap=random/none)")  \
    X(PANEL, "h", "hide or show the panel (the model framed anew in the "  \
                  "window's free part: size= changes)")                      \
    X(SHADE, "c", "next shading variant (none after the last)")             \
    X(LINES, "v", "next line variant (none after the last)")                \
    X(SHOT, "p", "screenshot: PNG and a .txt of its spec and camera")       \
    X(RECORD, "f", "start or stop recording the camera to a flight file")   \
    X(SPEC, "k", "copy spec: print the spec of what is shown")              \
    X(QUIT, "space", "exit (Esc too)")

typedef enum npr_view_action {
#define NPR_VIEW_ACTION_ENUM_(id, key, help) NPR_VIEW_##id,
    NPR_VIEW_KEYS(NPR_VIEW_ACTION_ENUM_)
#undef NPR_VIEW_ACTION_ENUM_
    NPR_VIEW_ACTION_COUNT
} npr_view_action;

/* The action of a key name ("a", "space"), or NPR_VIEW_ACTION_COUNT. */
npr_view_action npr_view_action_of(const char *key);

/* One press's step of the camera keys. */
#define NPR_VIEW_TURN_DEG 5.0
#define NPR_VIEW_DOLLY 1.05

enum {
    NPR_VIEW_HISTORY = 300, /* frames the graph and averages cover */
    NPR_VIEW_SPEC_MAX = 8192,
    NPR_VIEW_MSG = 1024
};

typedef struct npr_view_times {
    double frame_ms; /* the timed part: variants' work through the sync */
    double cpu_ms;   /* the variants' CPU stages within it */
    double blit_ms, panel_ms, swap_ms; /* the viewer's own, untimed by run */
} npr_view_times;

struct npr_viewer;

enum { NPR_VIEW_STABILITY_PAIRS = 30 }; /* pairs the live numbers span */

/* Live flicker and shower_door (view_stability.c). */
typedef struct npr_view_stability {
    int on;
    const npr_cell_ctx *ctx; /* the cell the buffers are for */
    int w, h, have_pass;
    npr_surface_pass pass;
    unsigned char *rgba[2];
    float *depth[2], *position[2];
    float view_proj[2][16];
    long taken;                 /* frames captured */
    npr_pair_errors ring[NPR_VIEW_STABILITY_PAIRS];
    int pairs, next;
    double flicker, static_diff, shower_door; /* over the ring */
    double cost_ms;             /* the last frame's capture and pair */
} npr_view_stability;

/* After a frame's timed part: captures it and updates the numbers. */
void npr_view_stability_frame(struct npr_viewer *v);
void npr_view_stability_free(npr_view_stability *s);

typedef struct npr_viewer {
    /* The cell shown is cells[cur]; a change is built in the other slot
     * and swapped in only when it opened, so a bad file or value leaves
     * what is shown as it was. ctx points at cells[cur]. */
    npr_cell cells[2];
    int cur;
    npr_runner *runner;
    npr_cell_ctx *ctx;
    npr_cell_result res;

    int frame;      /* frames shown */
    int quit;
    int panel;      /* the panel is shown */
    int width, height; /* the cell's size: the free region's (size=) */
    /* the panel's edges as last drawn (framebuffer pixels; x1 0: none),
     * and the free region beside it that the cell is drawn in: from
     * view_x, view_w wide, the window's height (npr_view_free_region) */
    int panel_x0, panel_x1;
    int view_x, view_w;
    char window_shot[1024]; /* a script's window dump, after this frame */

    /* x: the spec before the press turned the faces off, restored by the
     * next */
    int faces_only;
    char saved_spec[NPR_VIEW_SPEC_MAX];

    /* the numbers on screen, the last NPR_VIEW_HISTORY frames */
    npr_view_times hist[NPR_VIEW_HISTORY];
    int nhist;
    double edges_drawn, segments_drawn, edges_tested; /* line variants,
                                                         last frame; -1 */
    npr_view_stability stab;

    char message[NPR_VIEW_MSG]; /* what the panel shows under its title */
    int message_is_error;
    char file_box[1024];
    char spec[NPR_VIEW_SPEC_MAX]; /* the last "Copy spec" */

    /* the flight being recorded (f), one pose a frame */
    int recording;
    npr_pose *rec;
    size_t nrec, caprec;
    char rec_path[1024];
    char out_dir[1024]; /* screenshots and flights go here */
    int shots;

    double start_ms;      /* when the viewer started */
    double first_shown_s; /* start to the first cell's first frame's setup */

    /* a model loading off the render thread (view_cell.c) */
    int loading;
    int load_slot;
    double load_t0;
    pthread_t load_thread;
    pthread_mutex_t load_lock;
    int load_done; /* under load_lock */
    npr_cell_result load_res;

    /* The files the cell shown reads (shade=glsl's shaders): their
     * modification times and sizes folded into one stamp when last
     * looked at, and when that was; a change reopens the cell, which
     * replaces the one shown only if it opens (view_cell.c). */
    unsigned long long files_stamp;
    double files_polled_ms;
} npr_viewer;

/* The gap between the panel and the model's region, in pixels. */
#define NPR_VIEW_GAP 8
/* The least width of a free region, as a fraction of its height: every
 * model lies in the unit sphere, which at the default pose (distance 3,
 * 45 degrees of view height) spans 2 tan(asin(1/3)) / (2 tan(22.5 deg)),
 * 0.854 of the view's height. A narrower region would cut the model's
 * sides, so the cell then takes the whole window, under the panel. */
#define NPR_VIEW_MIN_ASPECT 0.86

/* The part of an fw x fh window the cell is drawn in, beside a panel
 * whose edges are x0 and x1 (x1 <= 0: none shown): the wider of the
 * strips left and right of it, less NPR_VIEW_GAP, when that is at least
 * NPR_VIEW_MIN_ASPECT of fh wide, else the whole window. Its left edge
 * goes to *x and its width to *w; its height is fh. */
void npr_view_free_region(int fw, int fh, int x0, int x1, int *x, int *w);

/* Finishes a load that is done (the GL part of its open). Returns 1 while
 * one is still loading, 0 when none is (or it opened), -1 when it failed
 * (said in v->message; the cell shown stays). */
int npr_view_poll_load(npr_viewer *v);

/* Opens the viewer on spec (shade, lines, model, pose...) with the window
 * backend current. Returns 0, or -1 with the reason in v->message. */
int npr_view_open(npr_viewer *v, const char *spec, int width, int height);
void npr_view_close(npr_viewer *v);

/* The cell shown. */
const npr_cell *npr_view_cell(const npr_viewer *v);

/* Sets key=value in the cell shown (a harness key or a parameter of one
 * of its variants; "" removes it, giving the default) and reopens the
 * cell when the change needs its setup again. On failure the cell shown
 * stays, and the reason is in v->message. Returns 0 or -1. */
int npr_view_set(npr_viewer *v, const char *key, const char *value);

/* Several at once, as a spec ("shade=cel.texture:levels=3"), keys of a
 * variant that is no longer shown dropped. Same contract. */
int npr_view_set_spec(npr_viewer *v, const char *changes);

/* Runs an action, as its key does. */
void npr_view_act(npr_viewer *v, npr_view_action a);

/* A key by name, as the window gives it: to the panel as text while one
 * of its widgets has the keyboard, else its action (view_script.c). */
void npr_view_key(npr_viewer *v, const char *name);
/* A character to the panel's widget with the keyboard. */
void npr_view_key_char(npr_viewer *v, unsigned c);

/* Appends the frame's pose to the flight being recorded, if one is. */
void npr_view_record_frame(npr_viewer *v);

/* Opens the model file (the panel's file box). A missing or bad file
 * keeps the model shown and sets the error in v->message. */
int npr_view_open_model(npr_viewer *v, const char *path);

/* The spec of what is shown, camera included, into v->spec (and
 * returned): `nprbench run -b` on it renders the same first frame. */
const char *npr_view_copy_spec(npr_viewer *v);

/* Renders one frame into the cell's target, timed as `run` times it. */
void npr_view_render(npr_viewer *v, npr_view_times *t);

/* Writes the cell's current frame as a PNG at path and its spec and
 * camera beside it (path with .txt for .png). Returns 0 or -1
 * (v->message). */
int npr_view_screenshot(npr_viewer *v, const char *path);

/* The crease threshold of the line variant shown, or -1 without one, and
 * the number of crease edges it uses. */
double npr_view_crease(const npr_viewer *v, long *count);

/* Says msg in the panel (and on stderr when it is an error). */
void npr_view_say(npr_viewer *v, int is_error, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* ---- the test script (view_script.c) ---------------------------------- */

/* A script: lines "FRAME COMMAND [ARGUMENT]", run before frame FRAME is
 * drawn (see npr_view_script_load for the commands). */
typedef struct npr_view_script {
    struct npr_view_step *steps;
    size_t n, next;
} npr_view_script;

int npr_view_script_load(const char *path, npr_view_script *s, char *err,
                         size_t errlen);
/* Runs the steps due by frame `frame`, in order. */
void npr_view_script_run(npr_view_script *s, npr_viewer *v, int frame);
void npr_view_script_free(npr_view_script *s);

#endif
