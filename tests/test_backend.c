/*
 * The GL backends, on whatever this machine has (llvmpipe without a GPU).
 *
 * Proves: egl (auto) starts as egl-device or egl-surfaceless with a GL of at
 * least 3.3 and real vendor/renderer/version strings; egl-surfaceless and
 * osmesa start and render; egl-device either starts or fails with its
 * documented message and a zeroed backend; backends can be closed and
 * reopened in turn in one process; render targets with MSAA work and
 * impossible sizes fail with a message; kind names round-trip.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "gl.h"

/* Opens kind or fails the test with the backend's message. */
static void open_or_fail(npr_backend *b, npr_backend_kind kind)
{
    char err[1024] = "";
    if (npr_backend_open(b, kind, err, sizeof err) != 0)
        fail_msg("%s: %s", npr_backend_kind_name(kind), err);
    assert_non_null(b->name);
    print_message("%s -> %s: %s | %s | %s\n", npr_backend_kind_name(kind),
                  b->name, b->gl_vendor, b->gl_renderer, b->gl_version);
}

/* GL_VERSION starts "major.minor" (e.g. "4.5 (Core Profile) Mesa 22.3.6"). */
static void assert_gl_at_least_33(const npr_backend *b)
{
    int major = 0, minor = 0;
    assert_int_equal(sscanf(b->gl_version, "%d.%d", &major, &minor), 2);
    assert_true(major > 3 || (major == 3 && minor >= 3));
}

static void assert_strings_filled(const npr_backend *b)
{
    assert_true(b->gl_vendor[0] != '\0');
    assert_true(b->gl_renderer[0] != '\0');
    assert_true(b->gl_version[0] != '\0');
    assert_string_not_equal(b->gl_vendor, "unknown");
    assert_string_not_equal(b->gl_renderer, "unknown");
    assert_string_not_equal(b->gl_version, "unknown");
}

/* Clears a small target to a known colour and reads it back: the context is
 * current and the dispatch table reaches a working driver. */
static void assert_renders(void)
{
    npr_target t;
    char err[256];
    unsigned char px[8 * 8 * 4];
    if (npr_target_create(&t, 8, 8, 0, err, sizeof err) != 0)
        fail_msg("%s", err);
    gl.ClearColor(1.0f, 0.0f, 0.0f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    memset(px, 0, sizeof px);
    npr_target_read_rgba(&t, px);
    for (int i = 0; i < 8 * 8; i++) {
        assert_int_equal(px[4 * i + 0], 255);
        assert_int_equal(px[4 * i + 1], 0);
        assert_int_equal(px[4 * i + 2], 0);
        assert_int_equal(px[4 * i + 3], 255);
    }
    assert_int_equal(gl.GetError(), GL_NO_ERROR);
    npr_target_destroy(&t);
}

static void egl_auto_starts_device_or_surfaceless_with_gl_33(void **st)
{
    (void)st;
    npr_backend b;
    open_or_fail(&b, NPR_BACKEND_EGL);
    assert_true(strcmp(b.name, "egl-device") == 0 ||
                strcmp(b.name, "egl-surfaceless") == 0);
    assert_int_equal(b.requested, NPR_BACKEND_EGL);
    assert_strings_filled(&b);
    assert_gl_at_least_33(&b);
    assert_renders();
    npr_backend_close(&b);
    assert_null(b.name);
    assert_null(gl.Clear); /* unloaded: a stray call would crash loudly */
}

static void egl_surfaceless_starts(void **st)
{
    (void)st;
    npr_backend b;
    open_or_fail(&b, NPR_BACKEND_EGL_SURFACELESS);
    assert_string_equal(b.name, "egl-surfaceless");
    assert_strings_filled(&b);
    assert_gl_at_least_33(&b);
    assert_renders();
    npr_backend_close(&b);
}

static void osmesa_starts(void **st)
{
    (void)st;
    npr_backend b;
    open_or_fail(&b, NPR_BACKEND_OSMESA);
    assert_string_equal(b.name, "osmesa");
    assert_strings_filled(&b);
    assert_gl_at_least_33(&b);
    assert_renders();
    npr_backend_close(&b);
}

static void egl_device_starts_or_fails_cleanly(void **st)
{
    (void)st;
    npr_backend b, zero;
    char err[1024] = "";
    memset(&b, 0xa5, sizeof b); /* so "zeroed" is something it did */
    memset(&zero, 0, sizeof zero);
    if (npr_backend_open(&b, NPR_BACKEND_EGL_DEVICE, err, sizeof err) == 0) {
        print_message("egl-device started: %s\n", b.gl_renderer);
        assert_string_equal(b.name, "egl-device");
        assert_gl_at_least_33(&b);
        assert_renders();
        npr_backend_close(&b);
        return;
    }
    print_message("egl-device: %s\n", err);
    assert_true(strncmp(err, "no EGL device", 13) == 0 ||
                strncmp(err, "no usable EGL device", 20) == 0);
    assert_memory_equal(&b, &zero, sizeof b);
    /* Closing a backend that never opened is harmless. */
    npr_backend_close(&b);
}

static void backends_reopen_in_turn_in_one_process(void **st)
{
    (void)st;
    static const npr_backend_kind order[] = {
        NPR_BACKEND_EGL, NPR_BACKEND_OSMESA, NPR_BACKEND_EGL,
        NPR_BACKEND_EGL_SURFACELESS, NPR_BACKEND_OSMESA};
    for (size_t i = 0; i < sizeof order / sizeof order[0]; i++) {
        npr_backend b;
        open_or_fail(&b, order[i]);
        assert_gl_at_least_33(&b);
        assert_renders();
        npr_backend_close(&b);
    }
}

/* Draws the lower-left half of the target (the triangle below the
 * diagonal x + y = 0 in NDC) in white over black, and counts the pixels
 * whose red is strictly between 0 and 255: only a multisample resolve
 * averaging covered and uncovered samples can make them. */
static int half_target_partial_pixels(const npr_target *t,
                                      unsigned char *px)
{
    static const char vs[] =
        "in vec2 a_position;\n"
        "void main() { gl_Position = vec4(a_position, 0.0, 1.0); }\n";
    static const char fs[] =
        "out vec4 frag_color;\n"
        "void main() { frag_color = vec4(1.0); }\n";
    static const char *const attribs[] = {"a_position", NULL};
    static const float tri[] = {-1, -1, 1, -1, -1, 1};
    char err[1024] = "";
    GLuint prog = npr_gl_program("half", vs, fs, attribs, err, sizeof err);
    if (!prog)
        fail_msg("%s", err);
    GLuint vao, vbo;
    gl.GenVertexArrays(1, &vao);
    gl.BindVertexArray(vao);
    gl.GenBuffers(1, &vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    gl.BufferData(GL_ARRAY_BUFFER, sizeof tri, tri, GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, (void *)0);
    npr_target_bind(t);
    gl.ClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    gl.UseProgram(prog);
    static const GLuint idx[] = {0, 1, 2};
    GLuint ibo;
    gl.GenBuffers(1, &ibo);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof idx, idx, GL_STATIC_DRAW);
    gl.DrawElements(GL_TRIANGLES, 3, GL_UNSIGNED_INT, (void *)0);
    npr_target_read_rgba(t, px);
    gl.BindVertexArray(0);
    GLuint bufs[2] = {vbo, ibo};
    gl.DeleteBuffers(2, bufs);
    gl.DeleteVertexArrays(1, &vao);
    gl.DeleteProgram(prog);
    assert_int_equal(gl.GetError(), GL_NO_ERROR);

    int partial = 0;
    for (int y = 0; y < t->height; y++)
        for (int x = 0; x < t->width; x++) {
            unsigned char r = px[4 * (y * t->width + x)];
            /* Signed distance of the pixel centre from the diagonal, in
             * pixels (the target is square: one NDC unit is width/2).
             * Beyond a pixel from it the colour is pure. */
            double u = (x + 0.5) / t->width * 2 - 1;
            double v = (y + 0.5) / t->height * 2 - 1;
            double dist = (u + v) / sqrt(2.0) * t->width / 2;
            if (dist < -1.0)
                assert_int_equal(r, 255);
            else if (dist > 1.0)
                assert_int_equal(r, 0);
            partial += r > 0 && r < 255;
        }
    return partial;
}

static void target_with_4_samples_resolves_on_readback(void **st)
{
    (void)st;
    npr_backend b;
    open_or_fail(&b, NPR_BACKEND_EGL);
    enum { W = 32 };
    unsigned char *px = calloc(W * W * 4, 1);
    assert_non_null(px);
    char err[256] = "";
    npr_target t;

    if (npr_target_create(&t, W, W, 4, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(t.width, W);
    assert_int_equal(t.height, W);
    assert_int_equal(t.samples, 4);
    assert_true(t.fbo != 0 && t.resolve_fbo != 0);
    int msaa = half_target_partial_pixels(&t, px);
    npr_target_destroy(&t);
    assert_int_equal(t.fbo, 0);

    if (npr_target_create(&t, W, W, 0, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(t.resolve_fbo, 0);
    int single = half_target_partial_pixels(&t, px);
    npr_target_destroy(&t);

    print_message("pixels between the colours on the diagonal: %d with "
                  "samples=4, %d with samples=0\n", msaa, single);
    /* Every one of the W pixels the diagonal crosses is partly covered. */
    assert_true(msaa >= W / 2);
    assert_int_equal(single, 0);
    free(px);
    npr_backend_close(&b);
}

static void target_of_absurd_size_fails_with_message(void **st)
{
    (void)st;
    npr_backend b;
    open_or_fail(&b, NPR_BACKEND_EGL);
    npr_target t;
    char err[256] = "";
    assert_int_equal(npr_target_create(&t, 1 << 20, 1 << 20, 0, err,
                                       sizeof err), -1);
    print_message("%s\n", err);
    assert_non_null(strstr(err, "1048576x1048576"));
    assert_int_equal(t.fbo, 0);
    err[0] = '\0';
    assert_int_equal(npr_target_create(&t, 16, 16, 1 << 16, err, sizeof err),
                     -1);
    print_message("%s\n", err);
    assert_non_null(strstr(err, "samples=65536"));
    assert_int_equal(gl.GetError(), GL_NO_ERROR);
    npr_backend_close(&b);
}

static void backend_kind_names_round_trip(void **st)
{
    (void)st;
    static const char *const names[] = {"egl", "egl-device",
                                        "egl-surfaceless", "osmesa",
                                        "window"};
    assert_int_equal(NPR_BACKEND_COUNT, 5);
    for (int k = 0; k < NPR_BACKEND_COUNT; k++) {
        const char *n = npr_backend_kind_name((npr_backend_kind)k);
        assert_string_equal(n, names[k]);
        assert_int_equal(npr_backend_kind_parse(n), k);
    }
    assert_int_equal(npr_backend_kind_parse("vulkan"), NPR_BACKEND_COUNT);
    assert_int_equal(npr_backend_kind_parse(""), NPR_BACKEND_COUNT);
    assert_int_equal(npr_backend_kind_parse("EGL"), NPR_BACKEND_COUNT);
    assert_string_equal(npr_backend_kind_name(NPR_BACKEND_COUNT), "?");
}

/* The window backend is the caller's context: without a loader (no
 * nprbench view) it says so and leaves b as it was. */
static void the_window_backend_needs_a_window(void **st)
{
    (void)st;
    npr_backend b;
    char err[256];
    npr_backend_window_set_loader(NULL);
    assert_int_equal(npr_backend_open(&b, NPR_BACKEND_WINDOW, err,
                                      sizeof err), -1);
    assert_non_null(strstr(err, "nprbench view"));
    assert_null(b.name);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(egl_auto_starts_device_or_surfaceless_with_gl_33),
        cmocka_unit_test(egl_surfaceless_starts),
        cmocka_unit_test(osmesa_starts),
        cmocka_unit_test(egl_device_starts_or_fails_cleanly),
        cmocka_unit_test(backends_reopen_in_turn_in_one_process),
        cmocka_unit_test(target_with_4_samples_resolves_on_readback),
        cmocka_unit_test(target_of_absurd_size_fails_with_message),
        cmocka_unit_test(backend_kind_names_round_trip),
        cmocka_unit_test(the_window_backend_needs_a_window),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
