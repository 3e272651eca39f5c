/*
 * nprbench view, in process, under Xvfb (ctest runs it through xvfb-run):
 * the viewer is driven by its script of input events keyed by frame
 * number (viewer/view_script.c), which goes through the same key gate and
 * action layer as the window's keys, and writes its frames and state. No
 * assertion depends on timing.
 *   - a turns the camera and changes the image;
 *   - x leaves only lines (no shaded pixel), and x again brings them back;
 *   - z switches pencil.bins's per-frame texture swap off and on, and the
 *     live flicker follows;
 *   - the crease slider changes the crease count, and a crease set stays
 *     alive while a cell holds it;
 *   - the ridge_thresh slider rebuilds ridges.cached's ridges item for a
 *     new threshold (more segments at a lower one) and reuses the one
 *     built for a threshold seen before, also in a cell of two line
 *     variants, where the widget sets ridges.cached.ridge_thresh;
 *   - a bad file in the file box keeps the model and shows the error, and
 *     a name that failed opens once the file exists (the 2004 bug);
 *   - a space typed into the file box goes to the box, not to quit;
 *   - "Copy spec" run through `nprbench run -b` gives the same first frame;
 *   - a recorded flight replays in `nprbench run` frame for frame;
 *   - the model is drawn in the part of the window the panel leaves free,
 *     centred there, and in the whole window, centred, once h hides the
 *     panel (the window read back as shown, panel included).
 *   - shade=glsl reloads a shader edited on disk, and keeps the last good
 *     program while the edited one does not compile.
 * Without a display the viewer exits 4 (cannot start).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "image.h"
#include "runner.h"
#include "spec.h"
#include "spec_text.h"
#include "view.h"
#include "view_int.h" /* npr_view_free_region and its constants */
#include "tmp_test.h"

static char tmpdir[256];

/* The group setup: the directory that this file's tests write in. */
static int make_tmp(void **state)
{
    (void)state;
    return tmp_test_make(tmpdir, sizeof tmpdir, "/tmp", "nprbench-test-view");
}

static void path_in(char *out, size_t n, const char *name)
{
    snprintf(out, n, "%s/%s", tmpdir, name);
}

/* Runs the viewer on spec with the script text (%s in it stands for the
 * test's directory), in a window of size WxH. Returns its exit status. */
static int view_at(const char *size, const char *spec,
                   const char *script_fmt)
{
    char script[4096], text[8192], path[400];
    snprintf(text, sizeof text, script_fmt, tmpdir, tmpdir, tmpdir, tmpdir,
             tmpdir, tmpdir, tmpdir, tmpdir, tmpdir, tmpdir);
    path_in(path, sizeof path, "script.txt");
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    snprintf(script, sizeof script, "%s", path);
    char *argv[] = {"--size", (char *)size, "--out", tmpdir, "--script",
                    script, "--frames", "400", (char *)spec, NULL};
    return npr_view_main(9, argv);
}

/* At 160x160 the panel (430 wide) leaves no room: the cell is the whole
 * window, as `run`'s size=160x160. */
static int view(const char *spec, const char *script_fmt)
{
    return view_at("160x160", spec, script_fmt);
}

/* The value of "key: " in a state file the script wrote. */
static void state(const char *name, const char *key, char *out, size_t n)
{
    char path[400], line[1200];
    path_in(path, sizeof path, name);
    FILE *f = fopen(path, "r");
    if (!f)
        fail_msg("%s: not written", path);
    out[0] = '\0';
    size_t k = strlen(key);
    while (fgets(line, sizeof line, f))
        if (strncmp(line, key, k) == 0 && line[k] == ':') {
            snprintf(out, n, "%s", line + k + 2);
            out[strcspn(out, "\n")] = '\0';
        }
    fclose(f);
}

static unsigned char *image(const char *name, int *w, int *h)
{
    char path[400], err[600];
    unsigned char *rgba;
    path_in(path, sizeof path, name);
    if (npr_image_read_rgba(path, w, h, &rgba, err, sizeof err) != 0)
        fail_msg("%s", err);
    return rgba;
}

/* The RMS difference of two dumped frames, in [0,1]. */
static double rms(const char *a, const char *b)
{
    int w, h, w2, h2;
    unsigned char *x = image(a, &w, &h), *y = image(b, &w2, &h2);
    assert_int_equal(w, w2);
    assert_int_equal(h, h2);
    npr_image_diff d;
    assert_int_equal(npr_image_compare(x, y, w, h, 1.0 / 255, &d), 0);
    free(x);
    free(y);
    return d.rms_error;
}

static void a_turns_the_camera_and_changes_the_image(void **unused)
{
    assert_int_equal(view("model=bunny:shade=gooch.vertex",
                          "1 dump %s/a0.png\n2 state %s/a0.state\n"
                          "3 key a\n5 dump %s/a1.png\n6 state %s/a1.state\n"
                          "7 key d\n9 dump %s/a2.png\n10 quit\n"),
                     0);
    char az0[64], az1[64];
    state("a0.state", "azimuth", az0, sizeof az0);
    state("a1.state", "azimuth", az1, sizeof az1);
    assert_string_equal(az0, "30");
    assert_string_equal(az1, "25");
    assert_true(rms("a0.png", "a1.png") > 0.01);
    assert_true(rms("a0.png", "a2.png") == 0.0); /* d undoes a */
}

/* The fraction of pixels that are neither white nor grey: shading. */
static double coloured(const char *name)
{
    int w, h;
    unsigned char *p = image(name, &w, &h);
    long n = 0;
    for (long i = 0; i < (long)w * h; i++) {
        int r = p[4 * i], g = p[4 * i + 1], b = p[4 * i + 2];
        int mx = r > g ? (r > b ? r : b) : (g > b ? g : b);
        int mn = r < g ? (r < b ? r : b) : (g < b ? g : b);
        n += mx - mn > 16;
    }
    free(p);
    return (double)n / ((double)w * h);
}

static void x_leaves_only_lines_and_brings_the_faces_back(void **unused)
{
    assert_int_equal(view("model=bunny:shade=gooch.vertex:cool=#2060ff",
                          "1 dump %s/x0.png\n2 key x\n4 dump %s/x1.png\n"
                          "5 state %s/x1.state\n6 key x\n8 dump %s/x2.png\n"
                          "9 state %s/x2.state\n10 quit\n"),
                     0);
    char v[64];
    assert_true(coloured("x0.png") > 0.1);
    assert_true(coloured("x1.png") == 0.0);
    int w, h;
    unsigned char *p = image("x1.png", &w, &h);
    long dark = 0;
    for (long i = 0; i < (long)w * h; i++)
        dark += p[4 * i] < 128;
    free(p);
    assert_true(dark > 50); /* the silhouettes are there */
    state("x1.state", "lines", v, sizeof v);
    assert_string_equal(v, "silhouette.cached");
    state("x1.state", "faces_key", v, sizeof v);
    assert_string_equal(v, "off");
    state("x2.state", "shade", v, sizeof v);
    assert_string_equal(v, "gooch.vertex");
    state("x2.state", "lines", v, sizeof v);
    assert_string_equal(v, "none");
    assert_true(rms("x0.png", "x2.png") == 0.0);
}

static void z_turns_the_texture_swap_off_and_on(void **unused)
{
    assert_int_equal(view("model=sphere:shade=pencil.bins",
                          "1 dump %s/z0.png\n2 dump %s/z1.png\n"
                          "2 state %s/z1.state\n3 key z\n"
                          "5 dump %s/z2.png\n6 dump %s/z3.png\n"
                          "6 state %s/z3.state\n7 key z\n"
                          "9 dump %s/z4.png\n10 dump %s/z5.png\n11 quit\n"),
                     0);
    /* swap=random: another texture per band each frame; none: the same */
    assert_true(rms("z0.png", "z1.png") > 0.0);
    assert_true(rms("z2.png", "z3.png") == 0.0);
    assert_true(rms("z4.png", "z5.png") > 0.0);
    /* and the live numbers say so: the camera stands still, so with
     * swap=none nothing flickers, with random the strokes do */
    char v[64];
    state("z1.state", "flicker", v, sizeof v);
    assert_true(atof(v) > 0.01);
    state("z3.state", "stability_pairs", v, sizeof v);
    assert_true(atoi(v) >= 1);
    state("z3.state", "flicker", v, sizeof v);
    assert_true(atof(v) == 0.0);
}

static void the_crease_slider_changes_the_crease_count(void **unused)
{
    assert_int_equal(view("model=bunny:lines=silhouette.cached",
                          "1 state %s/c0.state\n2 crease 30\n"
                          "3 state %s/c1.state\n"
                          "4 crease 60\n5 state %s/c2.state\n6 quit\n"),
                     0);
    char a[32], b[32], c[32], deg[32];
    state("c0.state", "crease_edges", a, sizeof a);
    state("c1.state", "crease_edges", b, sizeof b);
    state("c2.state", "crease_edges", c, sizeof c);
    state("c1.state", "crease", deg, sizeof deg);
    assert_string_equal(deg, "30");
    assert_true(atol(b) > atol(a)); /* a lower threshold: more creases */
    assert_true(atol(a) > 0);
    assert_string_equal(a, c); /* back at 60: the set built first */
}

static void the_ridge_slider_rebuilds_the_ridges_item(void **unused)
{
    static const char *const lines[] = {"ridges.cached",
                                        "silhouette.cached+ridges.cached"};
    for (int k = 0; k < 2; k++) {
        char spec[256];
        snprintf(spec, sizeof spec, "model=bunny:lines=%s", lines[k]);
        assert_int_equal(view(spec, "1 state %s/r0.state\n"
                                    "2 param ridge_thresh 0.04\n"
                                    "3 state %s/r1.state\n"
                                    "4 param ridge_thresh 0.1\n"
                                    "5 state %s/r2.state\n"
                                    "6 param ridges.cached.ridge_thresh "
                                    "0.04\n7 state %s/r3.state\n8 quit\n"),
                         0);
        char a[64], b[64], c[64], d[64], built[256], err[8];
        state("r0.state", "segments", a, sizeof a);
        state("r1.state", "segments", b, sizeof b);
        state("r2.state", "segments", c, sizeof c);
        state("r3.state", "segments", d, sizeof d);
        print_message("%s: %s segments at 0.1, %s at 0.04, %s, %s\n", spec,
                      a, b, c, d);
        assert_true(atol(a) > 0);
        assert_true(atol(b) > atol(a)); /* a lower threshold: more */
        assert_string_equal(a, c);      /* back at 0.1 */
        assert_string_equal(b, d);
        state("r1.state", "error", err, sizeof err);
        assert_string_equal(err, "0");
        /* the first change builds the item at 0.04 (and nothing else:
         * the curvature is the model's already); going back and forth
         * builds nothing */
        state("r1.state", "built", built, sizeof built);
        assert_string_equal(built, "ridges(0.04)");
        state("r2.state", "built", built, sizeof built);
        assert_string_equal(built, "");
        state("r3.state", "built", built, sizeof built);
        assert_string_equal(built, "");
    }
}

static void a_bad_file_keeps_the_model_and_shows_the_error(void **unused)
{
    char late[400];
    path_in(late, sizeof late, "late.obj");
    unlink(late);
    assert_int_equal(view("model=sphere:shade=gooch.vertex",
                          "1 dump %s/b0.png\n2 open %s/late.obj\n"
                          "3 state %s/b1.state\n4 dump %s/b1.png\n5 quit\n"),
                     0);
    char v[1200];
    state("b1.state", "model", v, sizeof v);
    assert_string_equal(v, "sphere");
    state("b1.state", "error", v, sizeof v);
    assert_string_equal(v, "1");
    state("b1.state", "message", v, sizeof v);
    assert_non_null(strstr(v, "late.obj"));
    assert_true(rms("b0.png", "b1.png") == 0.0);
}

/* The 2004 bug ("loading works wrong if a file it was looking for was not
 * found"), at the runner the viewer keeps: a name that failed to load is
 * tried again on the next open, and opens once the file exists. */
static void a_file_that_failed_opens_once_it_exists(void **unused)
{
    char late[400], spec[600], err[1024];
    path_in(late, sizeof late, "later.obj");
    unlink(late);
    snprintf(spec, sizeof spec, "model=%s:shade=gooch.vertex:size=32x32",
             late);
    npr_cell_list cells = {0};
    assert_int_equal(npr_spec_expand(spec, NULL, "test", &cells, err,
                                     sizeof err), 0);
    npr_runner *r = npr_runner_create();
    npr_cell_result res;
    memset(&res, 0, sizeof res);
    assert_null(npr_cell_open(r, &cells.cells[0], &res));
    assert_non_null(strstr(res.error, "later.obj"));
    FILE *f = fopen(late, "w");
    assert_non_null(f);
    fputs("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
          "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n", f);
    fclose(f);
    memset(&res, 0, sizeof res);
    assert_null(npr_cell_open(r, &cells.cells[0], &res)); /* remembered */
    npr_runner_forget_failed(r);
    memset(&res, 0, sizeof res);
    npr_cell_ctx *x = npr_cell_open(r, &cells.cells[0], &res);
    assert_non_null(x);
    assert_int_equal(res.faces, 4);
    npr_cell_close(x);
    npr_runner_destroy(r);
    npr_cell_list_free(&cells);
}

/* The crease set a line cell was set up with stays alive while the cell
 * is open, however many other thresholds are built meanwhile (the model
 * cache keeps MAX_CREASE_SETS and evicts only sets no open cell holds):
 * the held cell still draws its creases afterwards (under ASan a freed
 * set would be a use after free) and counts as many. */
static void a_held_crease_set_outlives_newer_thresholds(void **unused)
{
    char err[1024];
    npr_cell_list cells = {0};
    assert_int_equal(npr_spec_expand("model=bunny:lines=silhouette.cached:"
                                     "size=64x64:crease=60,10,15,20,25,30,"
                                     "35,40,45,50,55",
                                     NULL, "test", &cells, err, sizeof err),
                     0);
    assert_int_equal(cells.count, 11);
    npr_runner *r = npr_runner_create();
    npr_cell_result res;
    memset(&res, 0, sizeof res);
    npr_cell_ctx *held = npr_cell_open(r, &cells.cells[0], &res);
    assert_non_null(held);
    uint32_t count = npr_cell_crease_count(held);
    assert_true(count > 0);
    unsigned char *before = malloc(64 * 64 * 4), *after = malloc(64 * 64 * 4);
    npr_cell_time_frame(held, 0, &res);
    npr_cell_read_rgba(held, before);
    for (size_t i = 1; i < cells.count; i++) {
        npr_cell_result other;
        memset(&other, 0, sizeof other);
        npr_cell_ctx *x = npr_cell_open(r, &cells.cells[i], &other);
        assert_non_null(x);
        npr_cell_close(x);
    }
    npr_cell_time_frame(held, 0, &res);
    npr_cell_read_rgba(held, after);
    assert_int_equal(npr_cell_crease_count(held), count);
    assert_memory_equal(before, after, 64 * 64 * 4);
    free(before);
    free(after);
    npr_cell_close(held);
    npr_runner_destroy(r);
    npr_cell_list_free(&cells);
}

static void a_space_typed_in_the_file_box_does_not_quit(void **unused)
{
    assert_int_equal(view("model=sphere:shade=gooch.vertex",
                          "1 focus file\n3 type ab\n4 key space\n5 key c\n"
                          "6 state %s/t1.state\n7 quit\n"),
                     0);
    char v[256];
    state("t1.state", "panel_keyboard", v, sizeof v);
    assert_string_equal(v, "1");
    state("t1.state", "frame", v, sizeof v);
    assert_string_equal(v, "6"); /* the space did not end it at 4 */
    state("t1.state", "shade", v, sizeof v);
    assert_string_equal(v, "gooch.vertex"); /* c went to the box too */
    state("t1.state", "file_box", v, sizeof v);
    assert_string_equal(v, "ab c");
}

static char *slurp_line(const char *name)
{
    char path[400];
    static char line[8192];
    path_in(path, sizeof path, name);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    fclose(f);
    line[strcspn(line, "\n")] = '\0';
    return line;
}

static void copy_spec_renders_the_same_first_frame_in_run(void **unused)
{
    assert_int_equal(view("model=bunny:shade=cel.texture:lines="
                          "silhouette.cached",
                          "1 key a\n2 key q\n3 key w\n5 dump %s/s0.png\n"
                          "6 spec %s/s0.spec\n7 quit\n"),
                     0);
    char spec[8400], a[8400], out[400];
    snprintf(spec, sizeof spec, "%s", slurp_line("s0.spec"));
    static const char *const quick[][2] = {
        {"frames", "1"}, {"warmup", "0"}, {"repeat", "1"}, {"captures", "1"}};
    for (int i = 0; i < 4; i++) {
        assert_int_equal(npr_spec_with(spec, quick[i][0], quick[i][1], a,
                                       sizeof a), 0);
        memcpy(spec, a, sizeof spec);
    }
    path_in(out, sizeof out, "s0-run");
    const char *argv[] = {"nprbench", "run", "-b", spec, "--out", out};
    assert_int_equal(npr_cli_main(6, (char **)argv), 0);
    assert_true(rms("s0.png", "s0-run/frames/cell-001/capture-0000.png") <=
                1.0 / 255);
}

static void a_recorded_flight_replays_frame_for_frame(void **unused)
{
    assert_int_equal(view("model=bunny:shade=gooch.vertex",
                          "1 key f\n2 dump %s/f0.png\n2 key a\n"
                          "3 dump %s/f1.png\n3 key q\n4 dump %s/f2.png\n"
                          "4 key w\n5 dump %s/f3.png\n5 key f\n6 quit\n"),
                     0);
    /* f before frame 1 records frames 1..4; a dump before frame i + 1
     * holds frame i, the last one drawn */
    char spec[1200], out[400], flight[400];
    path_in(flight, sizeof flight, "flight-1.txt");
    snprintf(spec, sizeof spec, "model=bunny:shade=gooch.vertex:size="
             "160x160:camera=flight:flight=%s:frames=4:warmup=0:repeat=1:"
             "captures=4:save=frames", flight);
    path_in(out, sizeof out, "f-run");
    const char *argv[] = {"nprbench", "run", "-b", spec, "--out", out};
    assert_int_equal(npr_cli_main(6, (char **)argv), 0);
    for (int i = 0; i < 4; i++) {
        char a[64], b[128];
        snprintf(a, sizeof a, "f%d.png", i);
        snprintf(b, sizeof b, "f-run/frames/cell-001/capture-%04d.png", i);
        assert_true(rms(a, b) <= 1.0 / 255);
    }
    assert_true(rms("f0.png", "f1.png") > 0.01);
}

/* The rule for the free region: beside the panel when the strip is at
 * least NPR_VIEW_MIN_ASPECT of the height wide, on the wider side. */
static void the_free_region_is_beside_the_panel_when_it_is_wide_enough(
    void **unused)
{
    int x, w;
    npr_view_free_region(900, 500, 8, 438, &x, &w);
    assert_int_equal(x, 446);
    assert_int_equal(w, 454);
    npr_view_free_region(1086, 640, 8, 438, &x, &w); /* the default */
    assert_int_equal(x, 446);
    assert_int_equal(w, 640);
    npr_view_free_region(640, 640, 8, 438, &x, &w); /* 194 < 0.86 * 640 */
    assert_int_equal(x, 0);
    assert_int_equal(w, 640);
    npr_view_free_region(900, 500, 8, 0, &x, &w); /* hidden, collapsed */
    assert_int_equal(x, 0);
    assert_int_equal(w, 900);
    npr_view_free_region(1000, 500, 560, 990, &x, &w); /* moved right */
    assert_int_equal(x, 0);
    assert_int_equal(w, 552);
}

/* The bounding box of a frame's pixels that are not the background's
 * white, as x0, y0, x1, y1 (inclusive, PNG rows from the top). Returns
 * how many there are. */
static long model_box(const unsigned char *p, int w, int h, int box[4])
{
    long n = 0;
    box[0] = w;
    box[1] = h;
    box[2] = box[3] = -1;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            const unsigned char *q = p + 4 * ((size_t)y * w + x);
            if (q[0] == 255 && q[1] == 255 && q[2] == 255)
                continue;
            n++;
            box[0] = x < box[0] ? x : box[0];
            box[1] = y < box[1] ? y : box[1];
            box[2] = x > box[2] ? x : box[2];
            box[3] = y > box[3] ? y : box[3];
        }
    return n;
}

static int state_int(const char *name, const char *key)
{
    char v[64];
    state(name, key, v, sizeof v);
    return atoi(v);
}

/* The window's columns from x on are the cell's frame (w x h), colour
 * for colour (the window's alpha is not the cell's to keep). */
static void assert_shown_at(const unsigned char *win, int ww,
                            const unsigned char *cell, int w, int h, int x)
{
    for (int y = 0; y < h; y++)
        for (int i = 0; i < w; i++) {
            const unsigned char *a = win + 4 * ((size_t)y * ww + x + i);
            const unsigned char *b = cell + 4 * ((size_t)y * w + i);
            if (memcmp(a, b, 3) != 0)
                fail_msg("pixel (%d, %d) of the window is not the cell's "
                         "(%d, %d)", x + i, y, i, y);
        }
}

/* The sphere's box in a frame is centred in it (within 2 pixels: the
 * mesh's silhouette is a polygon) and not cut at the sides. */
static void assert_centred(const int box[4], int w, int h)
{
    double cx = (box[0] + box[2]) / 2.0, cy = (box[1] + box[3]) / 2.0;
    print_message("sphere from x %d to %d, y %d to %d, in %dx%d\n", box[0],
                  box[2], box[1], box[3], w, h);
    assert_true(fabs(cx - (w - 1) / 2.0) <= 2.0);
    assert_true(fabs(cy - (h - 1) / 2.0) <= 2.0);
    assert_true(box[0] > 0 && box[2] < w - 1);
}

/* The window's pixel (x, y) (PNG rows from the top) is its clear grey,
 * 0.2: neither the cell nor the panel is drawn there. */
static int window_grey(const unsigned char *win, int ww, int x, int y)
{
    const unsigned char *p = win + 4 * ((size_t)y * ww + x);
    return p[0] == 51 && p[1] == 51 && p[2] == 51;
}

static void the_model_is_framed_beside_the_panel_and_without_it(
    void **unused)
{
    /* 900x500: the panel leaves 454 pixels beside it, above 0.86 * 500 */
    assert_int_equal(view_at("900x500", "model=sphere:shade=gooch.vertex",
                             "1 state %s/w0.state\n1 window %s/w0-win.png\n"
                             "2 dump %s/w0.png\n3 key h\n"
                             "3 window %s/w1-win.png\n4 dump %s/w1.png\n"
                             "4 state %s/w1.state\n5 key h\n"
                             "6 dump %s/w2.png\n6 state %s/w2.state\n"
                             "7 quit\n"),
                     0);
    int ww, wh, w, h, box[4];
    /* with the panel: the panel as ImGui drew it, the cell beside it */
    int x0 = state_int("w0.state", "panel_x0");
    int x1 = state_int("w0.state", "panel_x1");
    int vx = state_int("w0.state", "view_x");
    print_message("panel from x %d to %d, the model's region from %d\n", x0,
                  x1, vx);
    assert_int_equal(state_int("w0.state", "panel"), 1);
    assert_true(x1 > x0 && x1 < 900);
    assert_int_equal(vx, x1 + NPR_VIEW_GAP);
    char v[64];
    state("w0.state", "cell_size", v, sizeof v);
    char want[64];
    snprintf(want, sizeof want, "%dx500", 900 - vx);
    assert_string_equal(v, want); /* the cell is the free region's */
    unsigned char *win = image("w0-win.png", &ww, &wh);
    unsigned char *cell = image("w0.png", &w, &h);
    assert_int_equal(ww, 900);
    assert_int_equal(wh, 500);
    assert_int_equal(w, 900 - vx);
    assert_int_equal(h, 500);
    assert_shown_at(win, ww, cell, w, h, vx);
    assert_true(model_box(cell, w, h, box) > 1000);
    assert_centred(box, w, h);
    /* in the window, right of the panel's edge, which the window shows
     * where the state says: the panel left of it, the bare gap right */
    assert_true(vx + box[0] > x1);
    assert_false(window_grey(win, ww, x1 - 4, wh / 2));
    assert_true(window_grey(win, ww, x1 + NPR_VIEW_GAP / 2, wh / 2));
    free(win);
    free(cell);

    /* h: no panel, the whole window, the sphere centred in it */
    assert_int_equal(state_int("w1.state", "panel"), 0);
    assert_int_equal(state_int("w1.state", "view_x"), 0);
    state("w1.state", "cell_size", v, sizeof v);
    assert_string_equal(v, "900x500");
    win = image("w1-win.png", &ww, &wh);
    cell = image("w1.png", &w, &h);
    assert_int_equal(w, 900);
    assert_shown_at(win, ww, cell, w, h, 0);
    int hidden_box[4];
    assert_true(model_box(cell, w, h, hidden_box) > 1000);
    assert_centred(hidden_box, w, h);
    /* the fit is the view height's in both: the same sphere, to a pixel */
    assert_true(abs((hidden_box[3] - hidden_box[1]) - (box[3] - box[1])) <=
                1);
    free(win);
    free(cell);

    /* h again: back beside the panel, the first frame again */
    assert_int_equal(state_int("w2.state", "view_x"), vx);
    assert_true(rms("w0.png", "w2.png") == 0.0);
}

/* shade=glsl: a shader edited on disk is reloaded; one that does not
 * compile leaves the last good program drawing and its error shown. */
static void an_edited_shader_reloads_and_a_broken_one_keeps_the_last(
    void **unused)
{
    char frag[400], spec[1200];
    path_in(frag, sizeof frag, "my.frag");
    FILE *in = fopen(NPR_TEST_DATA "/glsl/gooch.frag", "rb");
    FILE *out = fopen(frag, "wb");
    assert_non_null(in);
    assert_non_null(out);
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        assert_int_equal(fwrite(buf, 1, n, out), n);
    fclose(in);
    assert_int_equal(fclose(out), 0);
    snprintf(spec, sizeof spec, "model=sphere:shade=glsl:vert="
             NPR_TEST_DATA "/glsl/gooch.vert:frag=%s", frag);
    assert_int_equal(
        view(spec, "1 dump %s/g0.png\n"
                   "2 copy " NPR_TEST_DATA "/glsl/broken.frag %s/my.frag\n"
                   "4 state %s/g1.state\n5 dump %s/g1.png\n"
                   "6 copy " NPR_TEST_DATA "/glsl/red.frag %s/my.frag\n"
                   "8 state %s/g2.state\n9 dump %s/g2.png\n10 quit\n"),
        0);
    char v[1200]; /* the state before the dump, whose message it replaces */
    state("g1.state", "error", v, sizeof v);
    assert_string_equal(v, "1");
    state("g1.state", "message", v, sizeof v);
    assert_non_null(strstr(v, "my.frag: fragment shader does not compile"));
    assert_true(rms("g0.png", "g1.png") == 0.0); /* the last good one */
    state("g2.state", "error", v, sizeof v);
    assert_string_equal(v, "0");
    state("g2.state", "message", v, sizeof v);
    assert_non_null(strstr(v, "reloaded"));
    assert_true(rms("g0.png", "g2.png") > 0.05); /* now red */
}

/* The panel's box of shade=glsl's u_ keys sets them: the warm colour
 * turned black changes the picture. */
static void the_uniforms_box_sets_u_keys(void **unused)
{
    assert_int_equal(
        view("model=sphere:shade=glsl:vert=" NPR_TEST_DATA "/glsl/gooch.vert"
             ":frag=" NPR_TEST_DATA "/glsl/gooch.frag:u_cool=#3045b5",
             "1 dump %s/u0.png\n2 param u_NAME u_warm=#000000\n"
             "4 state %s/u1.state\n5 dump %s/u1.png\n6 quit\n"),
        0);
    char v[1200];
    state("u1.state", "error", v, sizeof v);
    assert_string_equal(v, "0");
    assert_true(rms("u0.png", "u1.png") > 0.05);
}

static void a_script_out_of_frame_order_is_refused(void **unused)
{
    assert_int_equal(view("model=sphere", "5 quit\n2 key a\n"), 2);
}

static void without_a_display_it_cannot_start(void **unused)
{
    char *display = getenv("DISPLAY") ? strdup(getenv("DISPLAY")) : NULL;
    unsetenv("DISPLAY");
    char *argv[] = {"model=sphere", NULL};
    assert_int_equal(npr_view_main(1, argv), 4);
    if (display)
        setenv("DISPLAY", display, 1);
    free(display);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_turns_the_camera_and_changes_the_image),
        cmocka_unit_test(x_leaves_only_lines_and_brings_the_faces_back),
        cmocka_unit_test(z_turns_the_texture_swap_off_and_on),
        cmocka_unit_test(the_crease_slider_changes_the_crease_count),
        cmocka_unit_test(the_ridge_slider_rebuilds_the_ridges_item),
        cmocka_unit_test(a_bad_file_keeps_the_model_and_shows_the_error),
        cmocka_unit_test(a_file_that_failed_opens_once_it_exists),
        cmocka_unit_test(a_held_crease_set_outlives_newer_thresholds),
        cmocka_unit_test(a_space_typed_in_the_file_box_does_not_quit),
        cmocka_unit_test(copy_spec_renders_the_same_first_frame_in_run),
        cmocka_unit_test(a_recorded_flight_replays_frame_for_frame),
        cmocka_unit_test(
            the_free_region_is_beside_the_panel_when_it_is_wide_enough),
        cmocka_unit_test(the_model_is_framed_beside_the_panel_and_without_it),
        cmocka_unit_test(
            an_edited_shader_reloads_and_a_broken_one_keeps_the_last),
        cmocka_unit_test(the_uniforms_box_sets_u_keys),
        cmocka_unit_test(a_script_out_of_frame_order_is_refused),
        cmocka_unit_test(without_a_display_it_cannot_start),
    };
    return cmocka_run_group_tests(tests, make_tmp, NULL);
}
