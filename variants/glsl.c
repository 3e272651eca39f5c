/*
 * shade=glsl: a shading variant made of the user's own shader files
 * (vert=FILE, frag=FILE, optionally geom=FILE), so that a researcher can
 * time and score a shading of their own without writing C or rebuilding.
 *
 * Its inputs are those every built-in shading gets (lit_program.h), and
 * a few more a shader of one's own may want, by name (NPR_GLSL_INPUTS
 * below, the one list `nprbench list` and docs/glsl.md show):
 *   attributes  vec3 a_position (location 0), vec3 a_normal (location 1:
 *               unit, per vertex, object space);
 *   uniforms    the harness sets each frame those the linked program
 *               has, and each must have the type the list gives it.
 * The fragment stage writes its colour to `out vec4 frag_color` (bound to
 * colour 0; a single output of another name gets it too). A file without
 * a #version line of its own is compiled as GLSL 330 core.
 *
 * u_NAME=VALUE keys set the program's other uniforms once, at setup,
 * typed by what the linked program says of them (glGetActiveUniform): a
 * float, int, uint or bool or a vector of them takes one number per
 * component joined by '/', a vec3 or vec4 also #rrggbb (alpha 1), a
 * matrix its columns one after the other. A name the program lacks
 * (never declared, or unused and so removed by the compiler), a value
 * that does not fit, or a key for a uniform the harness sets, fails the
 * row naming the uniform. A uniform no key sets keeps its GLSL
 * initialiser, or 0.
 *
 * It is the one variant that reads files: its shaders, at setup, so that
 * a missing or unreadable file, a compile or a link error fails its
 * cell's row (with the file's name and the driver's log) and the other
 * cells run. Its family is glsl_family= (algorithms/family.h,
 * family_key): glsl_family=gooch is scored against gooch.pixel and placed
 * with the gooch variants.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl.h"
#include "variant.h"

/* X(name, GL type, GLSL type, what): the uniforms the harness sets each
 * frame. */
#define NPR_GLSL_INPUTS(X)                                                   \
    X(u_mvp, GL_FLOAT_MAT4, "mat4", "projection * view (the model matrix " \
      "is the identity)")                                                    \
    X(u_view, GL_FLOAT_MAT4, "mat4", "the view matrix")                      \
    X(u_proj, GL_FLOAT_MAT4, "mat4", "the projection matrix")                \
    X(u_eye, GL_FLOAT_VEC3, "vec3", "the eye's position, object space")      \
    X(u_light, GL_FLOAT_VEC3, "vec3", "unit direction towards the light, "   \
      "object space")                                                        \
    X(u_frame, GL_INT, "int", "the frame's index along the camera path")     \
    X(u_viewport, GL_FLOAT_VEC2, "vec2", "the viewport's width and height, " \
      "pixels")                                                              \
    X(u_seed, GL_UNSIGNED_INT, "uint", "the cell's seed=")                   \
    X(u_ortho, GL_INT, "int", "1 under projection=ortho, else 0")

enum {
#define NPR_GLSL_INPUT_ENUM(name, type, glsl, what) IN_##name,
    NPR_GLSL_INPUTS(NPR_GLSL_INPUT_ENUM)
#undef NPR_GLSL_INPUT_ENUM
    IN_COUNT
};

static const struct input {
    const char *name;
    GLenum type;
    const char *glsl;
} inputs[IN_COUNT] = {
#define NPR_GLSL_INPUT_ROW(name, type, glsl, what) {#name, type, glsl},
    NPR_GLSL_INPUTS(NPR_GLSL_INPUT_ROW)
#undef NPR_GLSL_INPUT_ROW
};

/* "mat4 u_mvp, ..." for the help text, from the same list. */
#define NPR_GLSL_INPUT_TEXT(name, type, glsl, what) glsl " " #name " (" what "); "

static const npr_param_def params[] = {
    {"vert", NPR_PARAM_PATH, "", 0, 0, NULL,
     "the vertex stage's GLSL file. Inputs: in vec3 a_position, a_normal "
     "(attributes 0, 1; object space, normals unit); uniforms set each "
     "frame where declared: " NPR_GLSL_INPUTS(NPR_GLSL_INPUT_TEXT)
     "no #version line: 330 core"},
    {"frag", NPR_PARAM_PATH, "", 0, 0, NULL,
     "the fragment stage's GLSL file; it writes out vec4 frag_color"},
    {"geom", NPR_PARAM_PATH, "", 0, 0, NULL,
     "an optional geometry stage's GLSL file between the two"},
    {"glsl_family", NPR_PARAM_FAMILY, "none", 0, 0, NULL,
     "the family its cells are judged as: scored against that family's "
     "reference (ref=on), placed on its trade-off plot, its base for "
     "ratio_base=auto"},
    {"u_NAME", NPR_PARAM_UNIFORMS, "", 0, 0, NULL,
     "u_NAME=VALUE sets the shaders' uniform u_NAME at setup, typed by the "
     "linked program: a number, one per component joined by '/' "
     "(u_tint=0.2/0.4/0.6), or #rrggbb for a vec3 or vec4; it also sets "
     "the family reference's parameter NAME where it has one"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

enum { P_VERT, P_FRAG, P_GEOM, P_FAMILY, P_UNIFORMS };

typedef struct state {
    const npr_gpu_mesh *gpu;
    GLuint program;
    GLint loc[IN_COUNT]; /* -1: the program does not use it */
    unsigned seed;
} state;

/* The whole of the file at path, NUL-terminated (malloc'd), or NULL with
 * a message naming the key and the file. */
static char *read_source(const char *key, const char *path, char *err,
                         size_t errlen)
{
    FILE *f = fopen(path, "rb");
    char *text = NULL;
    size_t n = 0, cap = 0;
    if (!f) {
        snprintf(err, errlen, "shade=glsl: %s=%s: cannot open it: %s", key,
                 path, strerror(errno));
        return NULL;
    }
    for (;;) {
        if (n + 1 >= cap) {
            size_t ncap = cap ? cap * 2 : 8192;
            char *t = realloc(text, ncap);
            if (!t) {
                snprintf(err, errlen, "shade=glsl: %s=%s: out of memory",
                         key, path);
                free(text);
                fclose(f);
                return NULL;
            }
            text = t;
            cap = ncap;
        }
        size_t got = fread(text + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0)
            break;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        snprintf(err, errlen, "shade=glsl: %s=%s: cannot read it: %s", key,
                 path, strerror(errno));
        free(text);
        return NULL;
    }
    text[n] = '\0';
    if (strlen(text) != n) {
        snprintf(err, errlen, "shade=glsl: %s=%s: the file holds a NUL byte: "
                 "is it a GLSL source?", key, path);
        free(text);
        return NULL;
    }
    return text;
}

/* Compiles the file of parameter p as stage type into *out (0 when the
 * parameter is unset). Returns 0, or -1 with a message. */
static int stage(const npr_scene *scene, int p, GLenum type, GLuint *out,
                 char *err, size_t errlen)
{
    const char *key = params[p].name, *path = scene->params[p].text;
    *out = 0;
    if (!path[0])
        return 0;
    char *src = read_source(key, path, err, errlen);
    if (!src)
        return -1;
    char msg[3072];
    *out = npr_gl_shader(path, type, src, msg, sizeof msg);
    free(src);
    if (!*out) {
        snprintf(err, errlen, "shade=glsl: %s=%s", key, msg);
        return -1;
    }
    return 0;
}

/* What the GL type of a uniform takes: components of a base type. */
typedef struct utype {
    int count;        /* numbers */
    char base;        /* 'f' float, 'i' int, 'u' uint, 'b' bool */
    int matrix;       /* 2, 3, 4, or 0 */
    const char *glsl; /* its name in GLSL */
} utype;

static int utype_of(GLenum t, utype *u)
{
    static const struct {
        GLenum t;
        utype u;
    } table[] = {
        {GL_FLOAT, {1, 'f', 0, "float"}},
        {GL_FLOAT_VEC2, {2, 'f', 0, "vec2"}},
        {GL_FLOAT_VEC3, {3, 'f', 0, "vec3"}},
        {GL_FLOAT_VEC4, {4, 'f', 0, "vec4"}},
        {GL_INT, {1, 'i', 0, "int"}},
        {GL_INT_VEC2, {2, 'i', 0, "ivec2"}},
        {GL_INT_VEC3, {3, 'i', 0, "ivec3"}},
        {GL_INT_VEC4, {4, 'i', 0, "ivec4"}},
        {GL_UNSIGNED_INT, {1, 'u', 0, "uint"}},
        {GL_UNSIGNED_INT_VEC2, {2, 'u', 0, "uvec2"}},
        {GL_UNSIGNED_INT_VEC3, {3, 'u', 0, "uvec3"}},
        {GL_UNSIGNED_INT_VEC4, {4, 'u', 0, "uvec4"}},
        {GL_BOOL, {1, 'b', 0, "bool"}},
        {GL_BOOL_VEC2, {2, 'b', 0, "bvec2"}},
        {GL_BOOL_VEC3, {3, 'b', 0, "bvec3"}},
        {GL_BOOL_VEC4, {4, 'b', 0, "bvec4"}},
        {GL_FLOAT_MAT2, {4, 'f', 2, "mat2"}},
        {GL_FLOAT_MAT3, {9, 'f', 3, "mat3"}},
        {GL_FLOAT_MAT4, {16, 'f', 4, "mat4"}},
    };
    for (size_t i = 0; i < sizeof table / sizeof *table; i++)
        if (table[i].t == t) {
            *u = table[i].u;
            return 0;
        }
    return -1;
}

/* Sets uniform loc of type u from numbers x (u->count of them). */
static void set_uniform(GLint loc, const utype *u, const double *x)
{
    GLfloat f[16];
    GLint i[4];
    GLuint ui[4];
    for (int k = 0; k < u->count; k++) {
        f[k] = (GLfloat)x[k];
        if (k < 4) {
            i[k] = (GLint)x[k];
            ui[k] = (GLuint)x[k];
        }
    }
    if (u->matrix == 2)
        gl.UniformMatrix2fv(loc, 1, GL_FALSE, f);
    else if (u->matrix == 3)
        gl.UniformMatrix3fv(loc, 1, GL_FALSE, f);
    else if (u->matrix == 4)
        gl.UniformMatrix4fv(loc, 1, GL_FALSE, f);
    else if (u->base == 'f') {
        void (*const fv[4])(GLint, GLsizei, const GLfloat *) = {
            gl.Uniform1fv, gl.Uniform2fv, gl.Uniform3fv, gl.Uniform4fv};
        fv[u->count - 1](loc, 1, f);
    } else if (u->base == 'u') {
        void (*const uv[4])(GLint, GLsizei, const GLuint *) = {
            gl.Uniform1uiv, gl.Uniform2uiv, gl.Uniform3uiv, gl.Uniform4uiv};
        uv[u->count - 1](loc, 1, ui);
    } else { /* int and bool are set through the int calls */
        void (*const iv[4])(GLint, GLsizei, const GLint *) = {
            gl.Uniform1iv, gl.Uniform2iv, gl.Uniform3iv, gl.Uniform4iv};
        iv[u->count - 1](loc, 1, i);
    }
}

/* The numbers text gives a uniform of type u (the name key, for
 * messages) into x. Returns 0, or -1 with a message naming both. */
static int uniform_value(const char *key, const char *text, const utype *u,
                         double *x, char *err, size_t errlen)
{
    int is_color, n = npr_param_uniform_numbers(text, x, 16, &is_color);
    const char *why = NULL;
    if (is_color && u->base == 'f' && !u->matrix && u->count == 4) {
        x[3] = 1.0; /* #rrggbb as a vec4: opaque */
        n = 4;
    }
    if (is_color && (u->base != 'f' || u->matrix || u->count < 3))
        why = "#rrggbb is for a vec3 or vec4";
    else if (n != u->count)
        why = "the number of components differs";
    for (int k = 0; !why && k < n; k++) {
        if (u->base != 'f' && x[k] != floor(x[k]))
            why = "a component is not a whole number";
        else if (u->base == 'u' && (x[k] < 0 || x[k] > 4294967295.0))
            why = "a component is out of 0..4294967295";
        else if (u->base == 'i' && fabs(x[k]) > 2147483647.0)
            why = "a component is out of the int range";
        else if (u->base == 'b' && x[k] != 0 && x[k] != 1)
            why = "a bool component is 0 or 1";
    }
    if (!why)
        return 0;
    snprintf(err, errlen, "shade=glsl: %s=%s does not fit uniform %s, a %s "
             "(%s): it takes %d %s%s joined by '/'%s", key, text, key,
             u->glsl, why, u->count,
             u->base == 'f' ? "number" : u->base == 'u' ? "unsigned integer"
             : u->base == 'b' ? "0 or 1" : "integer",
             u->count > 1 ? "s" : "",
             u->base == 'f' && !u->matrix && u->count >= 3 ? ", or #rrggbb"
                                                          : "");
    return -1;
}

/* Active uniform `name` of the program: its GL type and array size into
 * *type and *size; 0 when found, -1 when the program has none. Also
 * lists the active uniforms into names (for the message when it is
 * missing). */
static int active_uniform(GLuint prog, const char *name, GLenum *type,
                          GLint *size, char *names, size_t n)
{
    GLint count = 0;
    size_t used = 0;
    names[0] = '\0';
    gl.GetProgramiv(prog, GL_ACTIVE_UNIFORMS, &count);
    for (GLint k = 0; k < count; k++) {
        char got[256];
        GLsizei len = 0;
        GLint sz = 0;
        GLenum t = 0;
        gl.GetActiveUniform(prog, (GLuint)k, sizeof got, &len, &sz, &t, got);
        char *bracket = strchr(got, '['); /* "u_a[0]" for an array */
        if (bracket)
            *bracket = '\0';
        if (strcmp(got, name) == 0) {
            *type = t;
            *size = sz;
            return 0;
        }
        if (used < n)
            used += (size_t)snprintf(names + used, n - used, "%s%s",
                                     used ? ", " : "", got);
    }
    return -1;
}

/* The harness's own uniforms: each the program has must have its type. */
static int check_inputs(state *s, char *err, size_t errlen)
{
    char names[1024];
    for (int k = 0; k < IN_COUNT; k++) {
        GLenum t;
        GLint size;
        s->loc[k] = gl.GetUniformLocation(s->program, inputs[k].name);
        if (s->loc[k] < 0 || active_uniform(s->program, inputs[k].name, &t,
                                            &size, names, sizeof names) != 0)
            continue;
        utype u;
        if (t != inputs[k].type || size != 1) {
            snprintf(err, errlen, "shade=glsl: uniform %s is declared %s%s; "
                     "the harness sets it each frame as a %s", inputs[k].name,
                     utype_of(t, &u) == 0 ? u.glsl : "another type",
                     size != 1 ? " (an array)" : "", inputs[k].glsl);
            return -1;
        }
    }
    return 0;
}

/* Sets every u_NAME=VALUE of the cell in the program, in use. */
static int set_keys(state *s, const npr_value *uniforms, char *err,
                    size_t errlen)
{
    char key[NPR_VALUE_TEXT_MAX], val[NPR_VALUE_TEXT_MAX], names[1024];
    size_t at = 0;
    while (npr_param_uniform_next(uniforms, &at, key, sizeof key, val,
                                  sizeof val)) {
        for (int k = 0; k < IN_COUNT; k++)
            if (strcmp(key, inputs[k].name) == 0) {
                snprintf(err, errlen, "shade=glsl: %s=%s: the harness sets "
                         "uniform %s each frame (%s); a key cannot", key, val,
                         key, inputs[k].glsl);
                return -1;
            }
        GLenum t;
        GLint size;
        if (active_uniform(s->program, key, &t, &size, names,
                           sizeof names) != 0) {
            snprintf(err, errlen, "shade=glsl: %s=%s: the linked program has "
                     "no uniform %s (not declared, or unused and so removed "
                     "by the compiler); its uniforms: %s", key, val, key,
                     names[0] ? names : "none");
            return -1;
        }
        utype u;
        if (utype_of(t, &u) != 0 || size != 1) {
            snprintf(err, errlen, "shade=glsl: %s=%s: uniform %s is %s; a "
                     "key sets a single number, vector or matrix", key, val,
                     key, size != 1 ? "an array" : "a sampler or image");
            return -1;
        }
        double x[16];
        if (uniform_value(key, val, &u, x, err, errlen) != 0)
            return -1;
        set_uniform(gl.GetUniformLocation(s->program, key), &u, x);
    }
    return 0;
}

/* Links the stages with the harness's attribute and output bindings. */
static int link_program(state *s, const npr_scene *scene, const GLuint sh[3],
                char *err, size_t errlen)
{
    static const char *const attribs[] = {"a_position", "a_normal"};
    s->program = gl.CreateProgram();
    for (int k = 0; k < 3; k++)
        if (sh[k])
            gl.AttachShader(s->program, sh[k]);
    for (GLuint i = 0; i < 2; i++)
        gl.BindAttribLocation(s->program, i, attribs[i]);
    gl.BindFragDataLocation(s->program, 0, "frag_color");
    gl.LinkProgram(s->program);
    GLint ok = 0;
    gl.GetProgramiv(s->program, GL_LINK_STATUS, &ok);
    if (ok)
        return 0;
    char log[2048] = "";
    gl.GetProgramInfoLog(s->program, sizeof log, NULL, log);
    snprintf(err, errlen, "shade=glsl: vert=%s%s%s frag=%s do not link: %s",
             scene->params[P_VERT].text, sh[1] ? " geom=" : "",
             sh[1] ? scene->params[P_GEOM].text : "",
             scene->params[P_FRAG].text, log);
    return -1;
}

static void glsl_teardown(void *p)
{
    state *s = p;
    if (s->program && gl.DeleteProgram)
        gl.DeleteProgram(s->program);
    free(s);
}

static int glsl_setup(const npr_scene *scene, void **out, char *err,
                      size_t errlen)
{
    if (!scene->params[P_VERT].text[0] || !scene->params[P_FRAG].text[0]) {
        snprintf(err, errlen, "shade=glsl needs vert=FILE and frag=FILE, "
                 "the user's GLSL vertex and fragment stages (`nprbench "
                 "list` gives their inputs)");
        return -1;
    }
    state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    s->gpu = scene->gpu;
    s->seed = scene->seed;
    GLuint sh[3] = {0, 0, 0}; /* vertex, geometry, fragment */
    int rc = stage(scene, P_VERT, GL_VERTEX_SHADER, &sh[0], err, errlen);
    if (rc == 0)
        rc = stage(scene, P_GEOM, GL_GEOMETRY_SHADER, &sh[1], err, errlen);
    if (rc == 0)
        rc = stage(scene, P_FRAG, GL_FRAGMENT_SHADER, &sh[2], err, errlen);
    if (rc == 0)
        rc = link_program(s, scene, sh, err, errlen);
    for (int k = 0; k < 3; k++)
        if (sh[k])
            gl.DeleteShader(sh[k]);
    if (rc == 0) {
        gl.UseProgram(s->program);
        rc = check_inputs(s, err, errlen);
    }
    if (rc == 0)
        rc = set_keys(s, &scene->params[P_UNIFORMS], err, errlen);
    if (rc != 0) {
        glsl_teardown(s);
        return -1;
    }
    *out = s;
    return 0;
}

static void glsl_draw(void *p, const npr_frame *f)
{
    state *s = p;
    const GLint *l = s->loc;
    gl.UseProgram(s->program);
    if (l[IN_u_mvp] >= 0)
        gl.UniformMatrix4fv(l[IN_u_mvp], 1, GL_FALSE, (const GLfloat *)f->mvp);
    if (l[IN_u_view] >= 0)
        gl.UniformMatrix4fv(l[IN_u_view], 1, GL_FALSE,
                            (const GLfloat *)f->view);
    if (l[IN_u_proj] >= 0)
        gl.UniformMatrix4fv(l[IN_u_proj], 1, GL_FALSE,
                            (const GLfloat *)f->proj);
    if (l[IN_u_eye] >= 0)
        gl.Uniform3fv(l[IN_u_eye], 1, f->eye);
    if (l[IN_u_light] >= 0)
        gl.Uniform3fv(l[IN_u_light], 1, f->light);
    if (l[IN_u_frame] >= 0)
        gl.Uniform1i(l[IN_u_frame], f->index);
    if (l[IN_u_viewport] >= 0)
        gl.Uniform2f(l[IN_u_viewport], (GLfloat)f->width, (GLfloat)f->height);
    if (l[IN_u_seed] >= 0)
        gl.Uniform1uiv(l[IN_u_seed], 1, &s->seed);
    if (l[IN_u_ortho] >= 0)
        gl.Uniform1i(l[IN_u_ortho], f->ortho != 0);
    npr_gpu_mesh_draw(s->gpu);
}

const npr_variant npr_variant_glsl = {
    .name = "glsl",
    .kind = NPR_KIND_SHADE,
    .summary = "the user's own GLSL files (vert=, frag=, geom=; u_NAME= "
               "uniforms; glsl_family= to be judged as a family)",
    .cite = "the user's shaders",
    .params = params,
    .needs = NPR_NEED_NORMALS | NPR_NEED_GPU_MESH,
    .setup = glsl_setup,
    .draw = glsl_draw,
    .teardown = glsl_teardown,
};
