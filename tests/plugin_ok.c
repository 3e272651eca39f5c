/*
 * A test plugin (test_plugin.c), built as a plugin author builds one:
 * against <nprbench/plugin.h> alone, linking nothing. Two variants:
 *
 *   test.plugin_gooch: gooch.pixel's cool-to-warm shading (t = (1 + n.l)/2,
 *     mix(cool, warm, t) per fragment from the renormalised normal), as
 *     a member of the gooch family: its cells are scored against
 *     gooch.pixel, which must find it equal (rmse_ref 0);
 *   test.plugin_setup_crash: writes through a NULL pointer in setup, so
 *     that its row fails and the run's other cells do not.
 */
#include <stdio.h>
#include <stdlib.h>

#include <GL/glcorearb.h>
#include <nprbench/plugin.h>

#define T_GL(X)                                                              \
    X(PFNGLCREATESHADERPROC, CreateShader)                                   \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                   \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                                 \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                   \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                 \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                   \
    X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation)                       \
    X(PFNGLBINDFRAGDATALOCATIONPROC, BindFragDataLocation)                   \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                     \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                   \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                 \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                       \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                       \
    X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                       \
    X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)

static struct {
#define T_MEMBER(type, name) type name;
    T_GL(T_MEMBER)
#undef T_MEMBER
} gl;

static const char vs[] =
    "#version 330 core\n"
    "in vec3 a_position;\n"
    "in vec3 a_normal;\n"
    "uniform mat4 u_mvp;\n"
    "out vec3 v_normal;\n"
    "void main() {\n"
    "    v_normal = a_normal;\n"
    "    gl_Position = u_mvp * vec4(a_position, 1.0);\n"
    "}\n";
static const char fs[] =
    "#version 330 core\n"
    "in vec3 v_normal;\n"
    "uniform vec3 u_light;\n"
    "uniform vec3 u_cool;\n"
    "uniform vec3 u_warm;\n"
    "out vec4 frag_color;\n"
    "void main() {\n"
    "    float len = length(v_normal);\n"
    "    vec3 n = len > 0.0 ? v_normal / len : vec3(0.0, 0.0, 1.0);\n"
    "    float t = 0.5 * (1.0 + clamp(dot(n, u_light), -1.0, 1.0));\n"
    "    frag_color = vec4(mix(u_cool, u_warm, t), 1.0);\n"
    "}\n";

/* gooch.*'s own names and defaults, which the reference takes over */
static const npr_plugin_param params[] = {
    {"cool", NPR_PLUGIN_COLOR, "#3045b5", 0, 0, NULL, "cool colour"},
    {"warm", NPR_PLUGIN_COLOR, "#f2c84b", 0, 0, NULL, "warm colour"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

typedef struct state {
    const npr_plugin_scene *scene;
    GLuint program;
    GLint u_mvp, u_light;
} state;

static GLuint shader(GLenum type, const char *src)
{
    GLuint s = gl.CreateShader(type);
    gl.ShaderSource(s, 1, &src, NULL);
    gl.CompileShader(s);
    return s;
}

static int gooch_setup(const npr_plugin_scene *scene, void **out, char *err,
                       size_t errlen)
{
#define T_LOAD(type, name)                                                   \
    if (!(gl.name = (type)scene->gl_proc("gl" #name))) {                     \
        snprintf(err, errlen, "no gl%s", #name);                             \
        return -1;                                                           \
    }
    T_GL(T_LOAD)
#undef T_LOAD
    state *s = calloc(1, sizeof *s);
    if (!s)
        return -1;
    s->scene = scene;
    GLuint v = shader(GL_VERTEX_SHADER, vs), f = shader(GL_FRAGMENT_SHADER, fs);
    s->program = gl.CreateProgram();
    gl.AttachShader(s->program, v);
    gl.AttachShader(s->program, f);
    gl.BindAttribLocation(s->program, 0, "a_position");
    gl.BindAttribLocation(s->program, 1, "a_normal");
    gl.BindFragDataLocation(s->program, 0, "frag_color");
    gl.LinkProgram(s->program);
    gl.DeleteShader(v);
    gl.DeleteShader(f);
    GLint ok = 0;
    gl.GetProgramiv(s->program, GL_LINK_STATUS, &ok);
    if (!ok) {
        snprintf(err, errlen, "the program does not link");
        gl.DeleteProgram(s->program);
        free(s);
        return -1;
    }
    s->u_mvp = gl.GetUniformLocation(s->program, "u_mvp");
    s->u_light = gl.GetUniformLocation(s->program, "u_light");
    gl.UseProgram(s->program);
    gl.Uniform3fv(gl.GetUniformLocation(s->program, "u_cool"), 1,
                  scene->params[0].rgb);
    gl.Uniform3fv(gl.GetUniformLocation(s->program, "u_warm"), 1,
                  scene->params[1].rgb);
    *out = s;
    return 0;
}

static void gooch_draw(void *p, const npr_plugin_frame *frame)
{
    state *s = p;
    gl.UseProgram(s->program);
    gl.UniformMatrix4fv(s->u_mvp, 1, GL_FALSE, frame->mvp);
    gl.Uniform3fv(s->u_light, 1, frame->light);
    s->scene->draw_mesh(s->scene);
}

static void gooch_teardown(void *p)
{
    state *s = p;
    gl.DeleteProgram(s->program);
    free(s);
}

static int crash_setup(const npr_plugin_scene *scene, void **out, char *err,
                       size_t errlen)
{
    volatile int *volatile nowhere = NULL;
    *nowhere = scene->width; /* SIGSEGV, on purpose */
    return -1;
}

static void crash_draw(void *p, const npr_plugin_frame *frame) {}

static const npr_plugin_variant variants[] = {
    {.name = "test.plugin_gooch",
     .kind = NPR_PLUGIN_SHADE,
     .summary = "test plugin: gooch.pixel's shading, in the gooch family",
     .cite = "Gooch et al. 1998, SIGGRAPH",
     .family = "gooch",
     .params = params,
     .setup = gooch_setup,
     .draw = gooch_draw,
     .teardown = gooch_teardown},
    {.name = "test.plugin_setup_crash",
     .kind = NPR_PLUGIN_SHADE,
     .summary = "test plugin: crashes in setup",
     .cite = "test only",
     .setup = crash_setup,
     .draw = crash_draw},
};

NPR_PLUGIN_EXPORT const npr_plugin npr_plugin_entry = {
    NPR_PLUGIN_ABI, sizeof variants / sizeof variants[0], variants};
