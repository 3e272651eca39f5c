/*
 * Test-only variants (names test.*): patterns with known stability answers,
 * a variant that crashes or hangs on purpose, and the trivial triangle that
 * measures the harness's own cost, and a frame of a set CPU cost for the
 * harness's statistics. They exist so that the harness can be
 * checked against cases whose answers are known; no research result uses
 * them.
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "clock.h"
#include "gl.h"
#include "variant.h"

/* ---- patterns ------------------------------------------------------- */

static const char pattern_vs[] =
    "in vec3 a_position;\n"
    "uniform mat4 u_mvp;\n"
    "out vec3 v_position;\n"
    "void main() {\n"
    "    v_position = a_position;\n"
    "    gl_Position = u_mvp * vec4(a_position, 1.0);\n"
    "}\n";

/* u_mode 0: fixed on the screen; 1: fixed on the surface; 2: redrawn at
 * random every frame (a hash of pixel, frame and seed); 3: NaN on every
 * even column of the surface (0/0 through a uniform left at 0, so the
 * compiler cannot fold it away), grey on the others. */
static const char pattern_fs[] =
    "in vec3 v_position;\n"
    "uniform int u_mode;\n"
    "uniform int u_frame;\n"
    "uniform int u_seed;\n"
    "uniform float u_zero;\n"
    "out vec4 frag_color;\n"
    "uint hash(uint x) {\n"
    "    x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu;\n"
    "    return x ^ (x >> 16);\n"
    "}\n"
    "void main() {\n"
    "    float g;\n"
    "    if (u_mode == 0) {\n"
    "        g = 0.5 + 0.5 * sin(gl_FragCoord.x * 0.6) * sin(gl_FragCoord.y * 0.6);\n"
    "    } else if (u_mode == 1) {\n"
    "        vec3 p = v_position;\n"
    "        g = 0.5 + 0.5 * sin(7.0 * p.x) * sin(7.0 * p.y) * sin(7.0 * p.z + 1.0);\n"
    "    } else if (u_mode == 3) {\n"
    "        g = (int(gl_FragCoord.x) & 1) == 0 ? u_zero / u_zero : 0.5;\n"
    "    } else {\n"
    "        uvec2 q = uvec2(gl_FragCoord.xy);\n"
    "        uint h = hash(q.x + 4099u * q.y + 16777619u * uint(u_frame)\n"
    "                      + 2166136261u * uint(u_seed));\n"
    "        g = float(h & 255u) / 255.0;\n"
    "    }\n"
    "    frag_color = vec4(vec3(g), 1.0);\n"
    "}\n";

typedef struct pattern {
    const npr_gpu_mesh *gpu;
    GLuint program;
    GLint u_mvp, u_frame;
} pattern;

static int pattern_setup(const npr_scene *scene, void **out, int mode,
                         char *err, size_t errlen)
{
    static const char *const attribs[] = {"a_position", NULL};
    pattern *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    s->gpu = scene->gpu;
    s->program = npr_gl_program("test pattern", pattern_vs, pattern_fs,
                                attribs, err, errlen);
    if (!s->program) {
        free(s);
        return -1;
    }
    gl.UseProgram(s->program);
    s->u_mvp = gl.GetUniformLocation(s->program, "u_mvp");
    s->u_frame = gl.GetUniformLocation(s->program, "u_frame");
    gl.Uniform1i(gl.GetUniformLocation(s->program, "u_mode"), mode);
    gl.Uniform1i(gl.GetUniformLocation(s->program, "u_seed"),
                 (GLint)(scene->seed & 0x7fffffff));
    *out = s;
    return 0;
}

static int screen_setup(const npr_scene *sc, void **st, char *e, size_t n)
{
    return pattern_setup(sc, st, 0, e, n);
}
static int surface_setup(const npr_scene *sc, void **st, char *e, size_t n)
{
    return pattern_setup(sc, st, 1, e, n);
}
static int random_setup(const npr_scene *sc, void **st, char *e, size_t n)
{
    return pattern_setup(sc, st, 2, e, n);
}

static int nan_setup(const npr_scene *sc, void **st, char *e, size_t n)
{
    return pattern_setup(sc, st, 3, e, n);
}

static void pattern_draw(void *p, const npr_frame *f)
{
    pattern *s = p;
    gl.UseProgram(s->program);
    gl.UniformMatrix4fv(s->u_mvp, 1, GL_FALSE, (const GLfloat *)f->mvp);
    gl.Uniform1i(s->u_frame, f->index);
    npr_gpu_mesh_draw(s->gpu);
}

static void pattern_teardown(void *p)
{
    pattern *s = p;
    if (gl.DeleteProgram)
        gl.DeleteProgram(s->program);
    free(s);
}

#define PATTERN(var, nm, sum, setup_fn)                                      \
    const npr_variant var = {                                               \
        .name = nm,                                                          \
        .kind = NPR_KIND_SHADE,                                              \
        .summary = sum,                                                      \
        .cite = "test only",                                                 \
        .needs = NPR_NEED_GPU_MESH,                                          \
        .setup = setup_fn,                                                   \
        .draw = pattern_draw,                                                \
        .teardown = pattern_teardown,                                        \
    };

PATTERN(npr_variant_test_screen, "test.screen",
        "test only: a pattern fixed on the screen (shower door)",
        screen_setup)
PATTERN(npr_variant_test_surface, "test.surface",
        "test only: a pattern fixed on the surface", surface_setup)
PATTERN(npr_variant_test_random, "test.random",
        "test only: a pattern redrawn at random every frame", random_setup)
PATTERN(npr_variant_test_nan, "test.nan",
        "test only: NaN on every even pixel column", nan_setup)
#undef PATTERN

/* ---- a variant that fails on purpose --------------------------------- */

static const npr_param_def crash_params[] = {
    {"mode", NPR_PARAM_ENUM, "segv", 0, 0, "segv|abort|hang",
     "how to fail: a segmentation fault, abort(), or never returning"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

static int crash_setup(const npr_scene *scene, void **out, char *err,
                       size_t errlen)
{
    static long mode;
    mode = npr_scene_param(scene, "mode")->i;
    *out = &mode;
    return 0;
}

static void crash_draw(void *p, const npr_frame *f)
{
    long mode = *(long *)p;
    if (mode == 0)
        raise(SIGSEGV);
    else if (mode == 1)
        abort();
    for (;;)
        pause();
}

static void crash_teardown(void *p) {}

const npr_variant npr_variant_test_crash = {
    .name = "test.crash",
    .kind = NPR_KIND_SHADE,
    .summary = "test only: crashes or hangs in its first frame",
    .cite = "test only",
    .params = crash_params,
    .setup = crash_setup,
    .draw = crash_draw,
    .teardown = crash_teardown,
};

/* ---- the trivial frame: one triangle --------------------------------- */

static const char triangle_vs[] =
    "in vec2 a_position;\n"
    "void main() { gl_Position = vec4(a_position, 0.0, 1.0); }\n";
static const char triangle_fs[] =
    "out vec4 frag_color;\n"
    "void main() { frag_color = vec4(0.2, 0.4, 0.8, 1.0); }\n";

typedef struct triangle {
    GLuint program, vao, vbo;
} triangle;

static int triangle_setup(const npr_scene *scene, void **out, char *err,
                          size_t errlen)
{
    static const char *const attribs[] = {"a_position", NULL};
    static const float v[] = {-0.5f, -0.5f, 0.5f, -0.5f, 0.0f, 0.5f};
    triangle *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    s->program = npr_gl_program("test.triangle", triangle_vs, triangle_fs,
                                attribs, err, errlen);
    if (!s->program) {
        free(s);
        return -1;
    }
    gl.GenVertexArrays(1, &s->vao);
    gl.BindVertexArray(s->vao);
    gl.GenBuffers(1, &s->vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, s->vbo);
    gl.BufferData(GL_ARRAY_BUFFER, sizeof v, v, GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, (void *)0);
    *out = s;
    return 0;
}

static void triangle_draw(void *p, const npr_frame *f)
{
    triangle *s = p;
    gl.UseProgram(s->program);
    gl.BindVertexArray(s->vao);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
}

static void triangle_teardown(void *p)
{
    triangle *s = p;
    if (gl.DeleteProgram) {
        gl.DeleteProgram(s->program);
        gl.DeleteBuffers(1, &s->vbo);
        gl.DeleteVertexArrays(1, &s->vao);
    }
    free(s);
}

const npr_variant npr_variant_test_triangle = {
    .name = "test.triangle",
    .kind = NPR_KIND_SHADE,
    .summary = "test only: one triangle, to measure the harness's own cost",
    .cite = "test only",
    .setup = triangle_setup,
    .draw = triangle_draw,
    .teardown = triangle_teardown,
};

/* ---- a frame of a set cost: busy CPU, then the triangle --------------- */

/* A statistics benchmark inside one run needs cells whose true costs are
 * known in ratio. Rasterising under llvmpipe switches between thread modes
 * from one process to the next; a frame that is almost all single-thread
 * CPU spin makes those modes matter little, so ms=5.5 costs about 10% more
 * than ms=5. The variant reads the clock itself, which real variants never
 * do: the spin has to end at a set time, not after a set count of loop
 * iterations whose speed is what is being measured. */
static const npr_param_def busy_params[] = {
    {"ms", NPR_PARAM_FLOAT, "5", 0, 1000, NULL,
     "milliseconds of CPU busy-waiting per frame, before the triangle"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

typedef struct busy {
    triangle tri; /* first, so the triangle's draw and teardown take it */
    double ms;
} busy;

static int busy_setup(const npr_scene *scene, void **out, char *err,
                      size_t errlen)
{
    busy *s = calloc(1, sizeof *s);
    void *tri;
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (triangle_setup(scene, &tri, err, errlen) != 0) {
        free(s);
        return -1;
    }
    /* triangle_setup allocates its own state: move it into ours so one
     * pointer serves the triangle's draw and teardown */
    s->tri = *(triangle *)tri;
    free(tri);
    s->ms = npr_scene_param(scene, "ms")->f;
    *out = s;
    return 0;
}

/* The CPU stage, so the spin shows in cpu_ms as the frame's CPU work. */
static void busy_cpu(void *p, const npr_frame *f)
{
    (void)f;
    const busy *s = p;
    double end = npr_now_ms() + s->ms;
    while (npr_now_ms() < end)
        ;
}

/* What test.busy is, and test.spin with it. */
#define BUSY_VARIANT                                                         \
    .kind = NPR_KIND_SHADE, .cite = "test only", .params = busy_params,      \
    .setup = busy_setup, .cpu = busy_cpu, .draw = triangle_draw,             \
    .teardown = triangle_teardown

const npr_variant npr_variant_test_busy = {
    .name = "test.busy",
    .summary = "test only: ms= of CPU busy-waiting, then one triangle "
               "(known cost ratios)",
    BUSY_VARIANT,
};

/* test.busy under another name: the base cell of a run whose cells all
 * spin (ratio_base=test.spin), since a cell of the base variant is its own
 * base. npr_variant_param looks parameters up by name in this table, which
 * is test.busy's. */
const npr_variant npr_variant_test_spin = {
    .name = "test.spin",
    .summary = "test only: test.busy under another name, as the base cell "
               "of a run of test.busy cells",
    BUSY_VARIANT,
};
