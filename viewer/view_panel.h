/*
 * The viewer's panel: Dear ImGui behind a C interface, in one C++ file
 * (view_panel.cpp), as results/image_oiio.cpp keeps OpenImageIO behind
 * results/image.h. The panel sees the viewer only through the plain C
 * functions below (view_panel_model.c), so no harness header needs to be
 * C++.
 */
#ifndef NPR_VIEW_PANEL_H
#define NPR_VIEW_PANEL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

struct npr_viewer;
struct GLFWwindow;

enum { NPR_PANEL_HISTORY = 300 }; /* frames the frame-time graph shows */

/* ---- the panel, called by view.c --------------------------------------- */

/* Sets up Dear ImGui on the window, chaining GLFW callbacks the window
 * already has. Returns 0 or -1. */
int npr_panel_init(struct GLFWwindow *w);
void npr_panel_shutdown(void);
/* Builds the panel for this frame (when shown) and draws it over what the
 * window holds. */
void npr_panel_frame(struct npr_viewer *v, int shown);
/* Where the panel opens, in the window's coordinates (GLFW's screen
 * units): its left edge and its width. Until the panel has been drawn
 * once, the viewer frames the model beside this place. */
enum { NPR_PANEL_X = 8, NPR_PANEL_WIDTH = 430 };
/* The panel's left and right edges as drawn by the last npr_panel_frame,
 * in framebuffer pixels (*x1 0 while it is collapsed to its title bar).
 * Returns 0, leaving them, when that frame did not show it. */
int npr_panel_extent(int *x0, int *x1);
/* 1 while a widget has the keyboard: keys then go to the panel. */
int npr_panel_wants_keyboard(void);
/* The next frame gives the file box the keyboard (for scripts). */
void npr_panel_focus_file_box(void);
/* A character into the panel's input queue, as typing gives it. */
void npr_panel_add_char(unsigned c);

/* ---- what the panel reads and changes (view_panel_model.c) -------------- */

/* A parameter of a variant shown, as its widget needs it. type is an
 * npr_param_type (variants/params.h) */
typedef struct npr_panel_param {
    const char *variant, *name, *help, *choices;
    int type;
    double min, max;
    char text[256]; /* the value as a spec writes it */
    long i;
    double f;
    float rgb[3];
} npr_panel_param;

enum { NPR_PANEL_INT, NPR_PANEL_FLOAT, NPR_PANEL_COLOR, NPR_PANEL_ENUM };

const char *npr_viewp_message(const struct npr_viewer *v, int *is_error);
/* The last frames' times (ms), oldest first, into out (max of them);
 * returns how many. */
int npr_viewp_frame_times(const struct npr_viewer *v, float *out, int max);
/* Medians over the last frames: the timed part, the variants' CPU stage,
 * the blit, the panel and the swap. */
void npr_viewp_medians(const struct npr_viewer *v, double ms[5]);
/* Edges and segments inside faces drawn in the last frame, and the
 * fraction of edges or faces tested (the line variants' added); -1
 * unknown. */
void npr_viewp_edges(const struct npr_viewer *v, double *drawn,
                     double *segments, double *tested);
const char *npr_viewp_title(const struct npr_viewer *v); /* model, variants */

int npr_viewp_param_count(const struct npr_viewer *v);
void npr_viewp_param(const struct npr_viewer *v, int i, npr_panel_param *p);
/* Sets parameter i to text (re-running the variant's setup). */
void npr_viewp_param_set(struct npr_viewer *v, int i, const char *text);

/* The shading slider: pencil, cool-to-warm, then cel with 1..N levels.
 * Returns the position shown (-1: a variant the slider has no place for)
 * and sets *max and a label of the position. */
int npr_viewp_shading(const struct npr_viewer *v, int *max, char *label,
                      size_t n);
void npr_viewp_set_shading(struct npr_viewer *v, int pos);

/* The active family's two ends, "High" and "Low": warm and cool, or
 * base and shadow. Returns 0 when the shading has none. */
int npr_viewp_ends(const struct npr_viewer *v, float hi[3], float lo[3]);
void npr_viewp_set_ends(struct npr_viewer *v, const float hi[3],
                        const float lo[3]);

/* cel's bands, band 0 (away from the light) first; returns how many (0
 * when the shading is not cel). */
int npr_viewp_ramp(const struct npr_viewer *v, float out[][3], int max);
void npr_viewp_set_band(struct npr_viewer *v, int band, const float rgb[3]);

/* The light's azimuth and elevation about its frame (light=), degrees. */
void npr_viewp_light(const struct npr_viewer *v, float *azimuth,
                     float *elevation);
void npr_viewp_set_light(struct npr_viewer *v, float azimuth,
                         float elevation);

/* The crease threshold (-1: no line variant with creases) and edges. */
double npr_viewp_crease(const struct npr_viewer *v, long *count);
void npr_viewp_set_crease(struct npr_viewer *v, double degrees);

char *npr_viewp_file_box(struct npr_viewer *v, size_t *n);
void npr_viewp_open_file(struct npr_viewer *v);
void npr_viewp_action(struct npr_viewer *v, const char *key);
const char *npr_viewp_spec(const struct npr_viewer *v);
int npr_viewp_recording(const struct npr_viewer *v);
/* Live flicker and shower_door over the last frames, and what computing
 * them costs a frame (ms); returns 0 when they are off or not yet known.
 * shower_door is -1 while nothing changes at fixed screen positions (a
 * still camera and a still image: the ratio says nothing then).
 * npr_viewp_set_stability turns them on or off. */
int npr_viewp_stability(const struct npr_viewer *v, double *flicker,
                        double *shower_door, double *cost_ms, int *on);
void npr_viewp_set_stability(struct npr_viewer *v, int on);
/* While a model loads off the render thread: 1, its name and the seconds
 * so far; else 0. */
int npr_viewp_loading(const struct npr_viewer *v, const char **name,
                      double *seconds);

#ifdef __cplusplus
}
#endif

#endif
