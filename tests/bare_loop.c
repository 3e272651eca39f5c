/*
 * The harness's own cost, measured: a bare C loop making the same GL calls
 * as a test.triangle cell (bind the framebuffer, clear colour and depth,
 * set the depth and cull state, draw one triangle, glFinish), timed the
 * same way, without specs, cells, processes or a runner. Compare its median
 * frame time with that of
 *   nprbench run -b model=cube:shade=test.triangle:size=512x512:frames=2000
 * run right after it on the same machine (docs/benchmarking.md).
 *
 * usage: npr_bare_loop [frames] [backend]   (default 2000, egl)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "backend.h"
#include "gl.h"
#include "malloc_tuning.h"
#include "stats.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

int main(int argc, char **argv)
{
    int frames = argc > 1 ? atoi(argv[1]) : 2000;
    npr_backend_kind kind =
        npr_backend_kind_parse(argc > 2 ? argv[2] : "egl");
    char err[1024];
    npr_backend b;
    if (frames < 1 || kind == NPR_BACKEND_COUNT) {
        fprintf(stderr, "usage: npr_bare_loop [frames] [backend]\n");
        return 2;
    }
    char tuning[256]; /* the same allocator as the harness's default */
    npr_malloc_tune(1, tuning, sizeof tuning);
    if (npr_backend_open(&b, kind, err, sizeof err) != 0) {
        fprintf(stderr, "npr_bare_loop: %s\n", err);
        return 1;
    }
    npr_target t;
    if (npr_target_create(&t, 512, 512, 0, err, sizeof err) != 0) {
        fprintf(stderr, "npr_bare_loop: %s\n", err);
        return 1;
    }
    static const char *const attribs[] = {"a_position", NULL};
    GLuint prog = npr_gl_program(
        "bare", "in vec2 a_position;\n"
                "void main() { gl_Position = vec4(a_position, 0.0, 1.0); }\n",
        "out vec4 frag_color;\n"
        "void main() { frag_color = vec4(0.2, 0.4, 0.8, 1.0); }\n",
        attribs, err, sizeof err);
    static const float v[] = {-0.5f, -0.5f, 0.5f, -0.5f, 0.0f, 0.5f};
    GLuint vao, vbo;
    gl.GenVertexArrays(1, &vao);
    gl.BindVertexArray(vao);
    gl.GenBuffers(1, &vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    gl.BufferData(GL_ARRAY_BUFFER, sizeof v, v, GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, (void *)0);

    double *ms = malloc((size_t)frames * sizeof *ms);
    if (!prog || !ms)
        return 1;
    for (int i = -30; i < frames; i++) { /* 30 warm-up frames */
        double t0 = now_ms();
        gl.BindFramebuffer(GL_FRAMEBUFFER, t.fbo);
        gl.Viewport(0, 0, 512, 512);
        gl.ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
        gl.ClearDepth(1.0);
        gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        gl.Enable(GL_DEPTH_TEST);
        gl.DepthFunc(GL_LESS);
        gl.Enable(GL_CULL_FACE);
        gl.CullFace(GL_BACK);
        gl.FrontFace(GL_CCW);
        gl.UseProgram(prog);
        gl.BindVertexArray(vao);
        gl.DrawArrays(GL_TRIANGLES, 0, 3);
        gl.Finish();
        if (i >= 0)
            ms[i] = now_ms() - t0;
    }
    npr_ft_stats s;
    npr_ft_stats_compute(ms, (size_t)frames, &s);
    printf("bare loop on %s (%s): %d frames, median %.4f ms, mean %.4f ms\n",
           b.name, b.gl_renderer, frames, s.median, s.mean);
    free(ms);
    npr_target_destroy(&t);
    npr_backend_close(&b);
    return 0;
}
