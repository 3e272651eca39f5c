/*
 * nprbench view: the 2004 model viewer, live, for every variant
 * (view.h). A GLFW window with a GL 3.3 core context is the harness's
 * `window` backend; the cell renders into its own FBO through the runner,
 * timed as `nprbench run` times a frame, and is then copied to the window
 * beside the panel (view_panel.cpp). The cell's size is the part of the
 * window the panel leaves free, so that its size= (and so its camera's
 * fit, and what is timed) is what the window shows: hiding the panel,
 * moving it or resizing the window sets size= again, re-running the
 * setup as `run` would set up a cell of that size.
 */
#include "view.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* GLFW must not include GL/gl.h: algorithms/gl.h has the GL types */
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "clock.h"
#include "exit_codes.h"
#include "image.h"
#include "view_int.h"
#include "view_panel.h"

static const char usage_head[] =
    "usage: nprbench view [options] [SPEC]\n"
    "\n"
    "Opens a window on one cell of SPEC (model=, shade=, lines= and their\n"
    "parameters; default model=bunny:shade=gooch.vertex) and renders it\n"
    "live through the same variant setup and timed frame as nprbench run.\n"
    "The camera starts at camera=static's pose (azimuth=, elevation=,\n"
    "distance=); \"Copy spec\" (k) prints the spec of what is shown, which\n"
    "`nprbench run -b` renders the same. The model is drawn in the part of\n"
    "the window the panel leaves free, a cell of that size (the whole window\n"
    "while the panel is hidden, or where the part left is too narrow).\n"
    "\n"
    "  --size WxH      the window's size (default 1086x640: the panel and\n"
    "                  640x640 for the model beside it)\n"
    "  --out DIR       where screenshots and flights go (default .)\n"
    "  --script FILE   input events by frame number, for tests (see\n"
    "                  viewer/view_script.c)\n"
    "  --frames N      exit after N frames (0: run until quit)\n"
    "  --times FILE    with --frames: each frame's times as CSV (frame, ms\n"
    "                  as run times it, cpu_ms, blit_ms, panel_ms, swap_ms)\n"
    "                  for harness/bench-view.sh\n"
    "  --warmup N      with --times: leave out the first N frames\n"
    "\n"
    "keys (to the panel instead while one of its widgets has the keyboard):\n";

static const char usage_tail[] =
    "  Esc    exit\n"
    "\n"
    "exit status: 0 the viewer ran and was quit; 2 bad arguments or spec;\n"
    "4 it cannot start: no display (run it under xvfb-run -a, or time the\n"
    "spec with nprbench run -b) or no OpenGL 3.3 core context.\n";

/* One key's line of --help: its help wrapped at 76 columns, under a
 * 9-column indent. */
static void usage_key(FILE *f, const char *key, const char *help)
{
    fprintf(f, "  %-6s ", key);
    int col = 9;
    for (const char *p = help; *p;) {
        size_t len = strcspn(p, " ");
        if (col > 9 && col + 1 + (int)len > 76) {
            fprintf(f, "\n%9s", "");
            col = 9;
        } else if (col > 9) {
            fputc(' ', f);
            col++;
        }
        fprintf(f, "%.*s", (int)len, p);
        col += (int)len;
        p += len + (p[len] == ' ');
    }
    fputc('\n', f);
}

static void usage(FILE *f)
{
    fputs(usage_head, f);
#define NPR_VIEW_USAGE_(id, key, help) usage_key(f, key, help);
    NPR_VIEW_KEYS(NPR_VIEW_USAGE_)
#undef NPR_VIEW_USAGE_
    fputs(usage_tail, f);
}

static void on_key(GLFWwindow *w, int key, int scancode, int action, int mods)
{
    (void)scancode;
    (void)mods;
    npr_viewer *v = glfwGetWindowUserPointer(w);
    if (action == GLFW_RELEASE || npr_panel_wants_keyboard())
        return; /* ImGui's own callback, chained after this one, has it */
    if (key == GLFW_KEY_ESCAPE) {
        v->quit = 1;
        return;
    }
    char name[8] = "";
    if (key == GLFW_KEY_SPACE)
        snprintf(name, sizeof name, "space");
    else if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z)
        snprintf(name, sizeof name, "%c", 'a' + (key - GLFW_KEY_A));
    npr_view_key(v, name); /* the panel does not have the keyboard */
}

static npr_gl_proc glfw_getproc(const char *name)
{
    return (npr_gl_proc)glfwGetProcAddress(name);
}

/* The window with a current GL 3.3 core context, or NULL said on stderr. */
static GLFWwindow *open_window(int w, int h)
{
    if (!getenv("DISPLAY") && !getenv("WAYLAND_DISPLAY")) {
        fprintf(stderr, "nprbench view: no display (DISPLAY is not set): "
                "run it under a virtual one, `xvfb-run -a nprbench view "
                "...`, or time the spec without a window with `nprbench run "
                "-b SPEC`\n");
        return NULL;
    }
    if (!glfwInit()) {
        fprintf(stderr, "nprbench view: GLFW cannot open the display %s: "
                "check it, or run under `xvfb-run -a`\n", getenv("DISPLAY"));
        return NULL;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    char title[64];
    snprintf(title, sizeof title, "nprbench view");
    GLFWwindow *win = glfwCreateWindow(w, h, title, NULL, NULL);
    if (!win) {
        fprintf(stderr, "nprbench view: the display gave no OpenGL 3.3 core "
                "context: check its GL (glxinfo), or use `nprbench run`\n");
        glfwTerminate();
        return NULL;
    }
    glfwMakeContextCurrent(win);
    glfwSwapInterval(0); /* the frame rate is what is measured */
    npr_backend_window_set_loader(glfw_getproc);
    char err[128];
    if (npr_gl_load(glfw_getproc, err, sizeof err) != 0) {
        /* the window draws before the first cell opens the backend */
        fprintf(stderr, "nprbench view: the window's GL: %s\n", err);
        glfwDestroyWindow(win);
        glfwTerminate();
        return NULL;
    }
    return win;
}

void npr_view_free_region(int fw, int fh, int x0, int x1, int *x, int *w)
{
    *x = 0;
    *w = fw;
    if (x1 <= 0)
        return;
    int left = x0 - NPR_VIEW_GAP, right = fw - (x1 + NPR_VIEW_GAP);
    int at = left > right ? 0 : x1 + NPR_VIEW_GAP;
    int width = left > right ? left : right;
    if (width >= NPR_VIEW_MIN_ASPECT * fh) {
        *x = at;
        *w = width;
    }
}

/* The region the cell is drawn in, for the panel as last drawn. */
static void place(npr_viewer *v, int fw, int fh)
{
    npr_view_free_region(fw, fh, v->panel_x0, v->panel ? v->panel_x1 : 0,
                         &v->view_x, &v->view_w);
}

/* A script's `window` dump: the window's back buffer as this frame left
 * it (the cell beside the panel), as PNG, opaque as the window shows it. */
static void dump_window(npr_viewer *v, int fw, int fh)
{
    unsigned char *rgba = malloc((size_t)fw * fh * 4);
    char err[1024];
    if (!rgba) {
        npr_view_say(v, 1, "out of memory for a window dump");
        return;
    }
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadPixels(0, 0, fw, fh, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    for (size_t i = 0; i < (size_t)fw * fh; i++)
        rgba[4 * i + 3] = 255;
    if (npr_image_write_png(v->window_shot, rgba, fw, fh, 1, err,
                            sizeof err) != 0)
        npr_view_say(v, 1, "%s", err);
    free(rgba);
}

/* The cell's frame onto the window, in its region, scaled to fit (none
 * yet while the first model loads; 1:1 once the cell has the region's
 * size). */
static void blit(npr_viewer *v, int fw, int fh)
{
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    gl.Viewport(0, 0, fw, fh);
    gl.ClearColor(0.2f, 0.2f, 0.2f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    if (v->ctx) {
        GLuint fbo = npr_cell_color_fbo(v->ctx);
        int w = npr_cell_width(v->ctx), h = npr_cell_height(v->ctx);
        gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
        gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        gl.BlitFramebuffer(0, 0, w, h, v->view_x, 0, v->view_x + v->view_w,
                           fh, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
}

/* One frame: the timed cell frame, the blit, the panel and the swap. */
static void frame(npr_viewer *v, GLFWwindow *win)
{
    int fw, fh;
    glfwGetFramebufferSize(win, &fw, &fh);
    place(v, fw, fh);
    if (v->ctx && !v->loading && v->view_w > 0 && fh > 0 &&
        (v->view_w != v->width || fh != v->height)) {
        char size[48];
        snprintf(size, sizeof size, "%dx%d", v->view_w, fh);
        v->width = v->view_w;
        v->height = fh;
        npr_view_set(v, "size", size); /* a new size re-runs the setup */
    }
    npr_view_times t;
    npr_view_render(v, &t);
    npr_view_record_frame(v);
    npr_view_stability_frame(v); /* untimed, and its cost shown */
    double t0 = npr_now_ms();
    blit(v, fw, fh);
    gl.Finish();
    double t1 = npr_now_ms();
    npr_panel_frame(v, v->panel);
    gl.Finish();
    double t2 = npr_now_ms();
    t.blit_ms = t1 - t0;
    t.panel_ms = t2 - t1;
    if (v->panel) /* where it is, for the next frame's region */
        npr_panel_extent(&v->panel_x0, &v->panel_x1);
    if (v->window_shot[0]) { /* untimed */
        dump_window(v, fw, fh);
        v->window_shot[0] = '\0';
        t2 = npr_now_ms();
    }
    glfwSwapBuffers(win);
    t.swap_ms = npr_now_ms() - t2;
    if (!v->ctx)
        return; /* the first model is loading: no cell frame yet */
    v->hist[v->frame % NPR_VIEW_HISTORY] = t;
    if (v->nhist < NPR_VIEW_HISTORY)
        v->nhist++;
    v->frame++;
}

typedef struct view_args {
    const char *spec, *script, *out, *times;
    int width, height;
    long frames, warmup;
} view_args;

static int parse_args(int argc, char **argv, view_args *a)
{
    *a = (view_args){.spec = "model=bunny:shade=gooch.vertex",
                     .width = 1086, .height = 640};
    for (int i = 0; i < argc; i++) {
        const char *s = argv[i];
        int more = i + 1 < argc;
        if (strcmp(s, "-h") == 0 || strcmp(s, "--help") == 0) {
            usage(stdout);
            return 1;
        } else if (strcmp(s, "--size") == 0 && more) {
            if (sscanf(argv[++i], "%dx%d", &a->width, &a->height) != 2 ||
                a->width < 16 || a->height < 16 || a->width > 8192 ||
                a->height > 8192) {
                fprintf(stderr, "nprbench view: --size %s: give WxH, each "
                        "16..8192\n", argv[i]);
                return -1;
            }
        } else if (strcmp(s, "--script") == 0 && more) {
            a->script = argv[++i];
        } else if (strcmp(s, "--out") == 0 && more) {
            a->out = argv[++i];
        } else if (strcmp(s, "--frames") == 0 && more) {
            a->frames = strtol(argv[++i], NULL, 10);
        } else if (strcmp(s, "--warmup") == 0 && more) {
            a->warmup = strtol(argv[++i], NULL, 10);
        } else if (strcmp(s, "--times") == 0 && more) {
            a->times = argv[++i];
        } else if (s[0] == '-') {
            fprintf(stderr, "nprbench view: unknown option or missing value: "
                    "%s (see nprbench view --help)\n", s);
            return -1;
        } else {
            a->spec = s;
        }
    }
    if (a->times && (a->frames <= 0 || a->warmup < 0 ||
                     a->warmup >= a->frames)) {
        fprintf(stderr, "nprbench view: --times needs --frames N, and "
                "--warmup below N\n");
        return -1;
    }
    return 0;
}

/* --times: the frames after the warmup, as CSV. */
static int write_times(const char *path, const npr_view_times *t, long n,
                       long warmup)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "frame,ms,cpu_ms,blit_ms,panel_ms,swap_ms\n");
    for (long i = warmup; i < n; i++)
        fprintf(f, "%ld,%.6f,%.6f,%.6f,%.6f,%.6f\n", i - warmup,
                t[i].frame_ms, t[i].cpu_ms, t[i].blit_ms, t[i].panel_ms,
                t[i].swap_ms);
    return fclose(f);
}

int npr_view_main(int argc, char **argv)
{
    double start_ms = npr_now_ms();
    view_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc != 0)
        return rc > 0 ? NPR_EXIT_OK : NPR_EXIT_USAGE;
    npr_view_script script = {0};
    char err[1024];
    if (a.script && npr_view_script_load(a.script, &script, err,
                                         sizeof err) != 0) {
        fprintf(stderr, "nprbench view: %s\n", err);
        return NPR_EXIT_USAGE;
    }
    GLFWwindow *win = open_window(a.width, a.height);
    if (!win) {
        npr_view_script_free(&script);
        return NPR_EXIT_START;
    }
    npr_view_times *times = a.times ? calloc((size_t)a.frames,
                                             sizeof *times)
                                    : NULL;
    static npr_viewer v; /* large: its history and two cells */
    memset(&v, 0, sizeof v);
    v.start_ms = start_ms;
    v.panel = 1;
    v.stab.on = 1;
    snprintf(v.out_dir, sizeof v.out_dir, "%s", a.out ? a.out : ".");
    glfwSetWindowUserPointer(win, &v);
    glfwSetKeyCallback(win, on_key);
    int fw, fh, ww, wh;
    glfwGetFramebufferSize(win, &fw, &fh);
    glfwGetWindowSize(win, &ww, &wh);
    /* the panel where it will open, until it has been drawn, so that the
     * first cell already has the free region's size */
    double scale = ww > 0 ? (double)fw / ww : 1.0;
    v.panel_x0 = (int)(NPR_PANEL_X * scale + 0.5);
    v.panel_x1 = (int)((NPR_PANEL_X + NPR_PANEL_WIDTH) * scale + 0.5);
    place(&v, fw, fh);
    rc = NPR_EXIT_OK;
    int panel_ok = npr_panel_init(win) == 0;
    if (!panel_ok) {
        fprintf(stderr, "nprbench view: Dear ImGui could not start on the "
                "window's context\n");
        rc = NPR_EXIT_START;
    } else if (npr_view_open(&v, a.spec, v.view_w, fh) != 0) {
        rc = NPR_EXIT_USAGE; /* the message is on stderr */
    }
    while (rc == NPR_EXIT_OK && !v.quit && !glfwWindowShouldClose(win) &&
           (a.frames <= 0 || v.frame < a.frames)) {
        glfwPollEvents();
        int load = npr_view_poll_load(&v);
        if (load < 0 && !v.ctx) {
            rc = NPR_EXIT_USAGE; /* the first model did not open */
            break;
        }
        if (load == 0) /* a script waits for a model being loaded */
            npr_view_script_run(&script, &v, v.frame);
        if (!v.quit)
            frame(&v, win);
        if (times && v.frame > 0 && v.frame <= a.frames)
            times[v.frame - 1] = v.hist[(v.frame - 1) % NPR_VIEW_HISTORY];
    }
    if (times && rc == NPR_EXIT_OK &&
        write_times(a.times, times, v.frame, a.warmup) != 0) {
        fprintf(stderr, "nprbench view: cannot write %s\n", a.times);
        rc = NPR_EXIT_OUTPUT;
    }
    free(times);
    npr_view_stability_free(&v.stab); /* its GL objects, before the cell's */
    npr_view_close(&v);
    if (panel_ok)
        npr_panel_shutdown();
    npr_view_script_free(&script);
    glfwDestroyWindow(win);
    glfwTerminate();
    return rc;
}
