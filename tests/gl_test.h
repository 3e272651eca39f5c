/*
 * What the GL tests share: a runner for the whole group (cmocka's group
 * state) and cells made from a spec. Include after <cmocka.h>.
 */
#ifndef NPR_GL_TEST_H
#define NPR_GL_TEST_H

#include <stdlib.h>
#include <string.h>

#include "capture.h"
#include "runner.h"
#include "spec.h"

static inline int gl_test_group_setup(void **state)
{
    *state = npr_runner_create();
    return *state ? 0 : -1;
}

static inline int gl_test_group_teardown(void **state)
{
    npr_runner_destroy(*state);
    return 0;
}

/* The cells of one spec, or the test fails with the parser's message. */
static inline npr_cell_list gl_test_expand(const char *spec)
{
    npr_cell_list l = {0};
    char err[1024] = "";
    if (npr_spec_expand(spec, NULL, "test", &l, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_true(l.count > 0);
    return l;
}

/* Opens cell c into res (zeroed first), or the test fails with its
 * error. */
static inline npr_cell_ctx *gl_test_open(npr_runner *r, const npr_cell *c,
                                         npr_cell_result *res)
{
    memset(res, 0, sizeof *res);
    npr_cell_ctx *x = npr_cell_open(r, c, res);
    if (!x)
        fail_msg("%s: %s", c->origin, res->error);
    return x;
}

/* Runs the first cell of `spec` in this process, one timed repetition
 * first when `timed`, then its capture pass, or the test fails with the
 * cell's error. */
static inline void gl_test_cell(npr_runner *r, const char *spec,
                                npr_cell_result *res, int timed)
{
    npr_cell_list l = gl_test_expand(spec);
    memset(res, 0, sizeof *res);
    assert_int_equal(npr_cell_result_init(res, &l.cells[0]), 0);
    npr_cell_ctx *x = npr_cell_open(r, &l.cells[0], res);
    if (!x)
        fail_msg("%s: %s", spec, res->error);
    if (timed && npr_cell_run_rep(x, 0, res) != 0)
        fail_msg("%s: %s", spec, res->error);
    if (npr_cell_capture(x, "", res) != 0)
        fail_msg("%s: %s", spec, res->error);
    npr_cell_close(x);
    npr_cell_list_free(&l);
    npr_cell_result_free(res);
}

/* The capture pass alone. */
static inline void gl_test_capture(npr_runner *r, const char *spec,
                                   npr_cell_result *res)
{
    gl_test_cell(r, spec, res, 0);
}

/* gl_test_capture after one timed repetition (the spec's frames=), for
 * what is measured on timed frames (cpu_ms, edges_tested). */
static inline void gl_test_time_and_capture(npr_runner *r, const char *spec,
                                            npr_cell_result *res)
{
    gl_test_cell(r, spec, res, 1);
}

/* Opens cell c, draws path frame `frame`, reads it back (width * height *
 * 4 bytes, rows bottom first; the caller frees it) and closes the cell, or
 * the test fails with the cell's error. */
static inline unsigned char *gl_test_render(npr_runner *r, const npr_cell *c,
                                            int frame)
{
    npr_cell_result res;
    npr_cell_ctx *x = gl_test_open(r, c, &res);
    int w = (int)c->key[NPR_KEY_SIZE].i, h = (int)c->key[NPR_KEY_SIZE].j;
    unsigned char *px = malloc((size_t)w * (size_t)h * 4);
    assert_non_null(px);
    npr_cell_frame(x, frame);
    npr_cell_sync(x);
    npr_cell_read_rgba(x, px);
    npr_cell_close(x);
    return px;
}

#endif
