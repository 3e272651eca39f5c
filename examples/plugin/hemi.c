/*
 * example.hemi: a sample nprbench plugin, hemisphere lighting.
 *
 * The surface is lit by a sky on the light's side and the ground on the
 * other: colour = mix(ground, sky, (1 + n.l) / 2) * exposure, per pixel
 * from the interpolated normal (hemisphere lighting as Akenine-Moller,
 * Haines and Hoffman's "Real-Time Rendering" describes it, with the
 * light's direction as "up"). shading=flat takes one normal per triangle
 * instead (its last vertex's, GLSL's `flat`), for a faceted look.
 *
 * It is built outside nprbench's tree against the installed
 * <nprbench/plugin.h> only (see CMakeLists.txt here, or with pkg-config:
 *   cc -O2 -shared -fPIC $(pkg-config --cflags nprbench) -o example_hemi.so hemi.c
 * ) and links nothing: GL's functions come from nprbench (scene->gl_proc),
 * GL's types and constants from <GL/glcorearb.h>, which is headers only.
 * Run it with
 *   nprbench run --plugin ./example_hemi.so -b 'model=bunny:shade=example.hemi'
 */
#include <stdio.h>
#include <stdlib.h>

#include <GL/glcorearb.h>
#include <nprbench/plugin.h>

/* The GL functions this plugin calls, fetched in setup. Each cell runs
 * in its own process and context, so one table per process is enough. */
#define HEMI_GL(X)                                                           \
    X(PFNGLCREATESHADERPROC, CreateShader)                                   \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                   \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                                 \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                     \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                           \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                   \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                 \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                   \
    X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation)                       \
    X(PFNGLBINDFRAGDATALOCATIONPROC, BindFragDataLocation)                   \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                     \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                   \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                         \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                 \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                       \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                       \
    X(PFNGLUNIFORM1FPROC, Uniform1f)                                         \
    X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                       \
    X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)

static struct {
#define HEMI_MEMBER(type, name) type name;
    HEMI_GL(HEMI_MEMBER)
#undef HEMI_MEMBER
} gl;

static int load_gl(const npr_plugin_scene *scene, char *err, size_t errlen)
{
#define HEMI_LOAD(type, name)                                                \
    if (!(gl.name = (type)scene->gl_proc("gl" #name))) {                     \
        snprintf(err, errlen, "the GL driver has no gl%s", #name);           \
        return -1;                                                           \
    }
    HEMI_GL(HEMI_LOAD)
#undef HEMI_LOAD
    return 0;
}

/* The parameters, in the order scene->params gives their values. */
enum { P_SKY, P_GROUND, P_EXPOSURE, P_SHADING };
static const npr_plugin_param params[] = {
    {"sky", NPR_PLUGIN_COLOR, "#a8d0ff", 0, 0, NULL,
     "colour of the light's side"},
    {"ground", NPR_PLUGIN_COLOR, "#6a4a2a", 0, 0, NULL,
     "colour of the side away from the light"},
    {"exposure", NPR_PLUGIN_FLOAT, "1", 0, 4, NULL,
     "scale of the mixed colour"},
    {"shading", NPR_PLUGIN_ENUM, "pixel", 0, 0, "pixel|flat",
     "pixel: the interpolated normal; flat: one normal per triangle"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

/* %s: "" or "flat " before the normal's varying. */
static const char vs_fmt[] =
    "#version 330 core\n"
    "in vec3 a_position;\n"
    "in vec3 a_normal;\n"
    "uniform mat4 u_mvp;\n"
    "%sout vec3 v_normal;\n"
    "void main() {\n"
    "    v_normal = a_normal;\n"
    "    gl_Position = u_mvp * vec4(a_position, 1.0);\n"
    "}\n";
static const char fs_fmt[] =
    "#version 330 core\n"
    "%sin vec3 v_normal;\n"
    "uniform vec3 u_light, u_sky, u_ground;\n"
    "uniform float u_exposure;\n"
    "out vec4 frag_color;\n"
    "void main() {\n"
    "    float len = length(v_normal);\n"
    "    vec3 n = len > 0.0 ? v_normal / len : vec3(0.0, 0.0, 1.0);\n"
    "    float t = 0.5 * (1.0 + clamp(dot(n, u_light), -1.0, 1.0));\n"
    "    frag_color = vec4(u_exposure * mix(u_ground, u_sky, t), 1.0);\n"
    "}\n";

typedef struct hemi {
    const npr_plugin_scene *scene;
    GLuint program;
    GLint u_mvp, u_light;
} hemi;

static GLuint compile(GLenum type, const char *src, char *err, size_t errlen)
{
    GLuint s = gl.CreateShader(type);
    gl.ShaderSource(s, 1, &src, NULL);
    gl.CompileShader(s);
    GLint ok = 0;
    gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[512] = "";
        gl.GetShaderInfoLog(s, sizeof log, NULL, log);
        snprintf(err, errlen, "%s shader: %s",
                 type == GL_VERTEX_SHADER ? "vertex" : "fragment", log);
        gl.DeleteShader(s);
        return 0;
    }
    return s;
}

static int hemi_setup(const npr_plugin_scene *scene, void **out, char *err,
                      size_t errlen)
{
    if (load_gl(scene, err, errlen) != 0)
        return -1;
    const char *flat = scene->params[P_SHADING].i == 1 ? "flat " : "";
    char vs[1024], fs[1024];
    snprintf(vs, sizeof vs, vs_fmt, flat);
    snprintf(fs, sizeof fs, fs_fmt, flat);
    GLuint v = compile(GL_VERTEX_SHADER, vs, err, errlen);
    GLuint f = v ? compile(GL_FRAGMENT_SHADER, fs, err, errlen) : 0;
    if (!f) {
        if (v)
            gl.DeleteShader(v);
        return -1;
    }
    hemi *h = calloc(1, sizeof *h);
    if (!h) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    h->scene = scene;
    h->program = gl.CreateProgram();
    gl.AttachShader(h->program, v);
    gl.AttachShader(h->program, f);
    /* the harness's vertex array: position at 0, normal at 1 */
    gl.BindAttribLocation(h->program, 0, "a_position");
    gl.BindAttribLocation(h->program, 1, "a_normal");
    gl.BindFragDataLocation(h->program, 0, "frag_color");
    gl.LinkProgram(h->program);
    gl.DeleteShader(v);
    gl.DeleteShader(f);
    GLint ok = 0;
    gl.GetProgramiv(h->program, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[512] = "";
        gl.GetProgramInfoLog(h->program, sizeof log, NULL, log);
        snprintf(err, errlen, "program does not link: %s", log);
        gl.DeleteProgram(h->program);
        free(h);
        return -1;
    }
    h->u_mvp = gl.GetUniformLocation(h->program, "u_mvp");
    h->u_light = gl.GetUniformLocation(h->program, "u_light");
    gl.UseProgram(h->program);
    gl.Uniform3fv(gl.GetUniformLocation(h->program, "u_sky"), 1,
                  scene->params[P_SKY].rgb);
    gl.Uniform3fv(gl.GetUniformLocation(h->program, "u_ground"), 1,
                  scene->params[P_GROUND].rgb);
    gl.Uniform1f(gl.GetUniformLocation(h->program, "u_exposure"),
                 (float)scene->params[P_EXPOSURE].f);
    *out = h;
    return 0;
}

static void hemi_draw(void *state, const npr_plugin_frame *frame)
{
    hemi *h = state;
    gl.UseProgram(h->program);
    gl.UniformMatrix4fv(h->u_mvp, 1, GL_FALSE, frame->mvp);
    gl.Uniform3fv(h->u_light, 1, frame->light);
    h->scene->draw_mesh(h->scene);
}

static void hemi_teardown(void *state)
{
    hemi *h = state;
    gl.DeleteProgram(h->program);
    free(h);
}

static const npr_plugin_variant variants[] = {{
    .name = "example.hemi",
    .kind = NPR_PLUGIN_SHADE,
    .summary = "sample plugin: hemisphere lighting, sky towards the light",
    .cite = "hemisphere lighting (Akenine-Moller, Haines, Hoffman, "
            "Real-Time Rendering)",
    .params = params,
    .setup = hemi_setup,
    .draw = hemi_draw,
    .teardown = hemi_teardown,
}};

NPR_PLUGIN_EXPORT const npr_plugin npr_plugin_entry = {
    NPR_PLUGIN_ABI, sizeof variants / sizeof variants[0], variants};
