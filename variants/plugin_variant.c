#include "plugin_variant.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "family.h"
#include "gl.h"

/* The adapter's own record, behind the npr_variant it hands out (its
 * first member, so that the variant's address is the record's). */
typedef struct wrap {
    npr_variant v;
    const npr_plugin_variant *pv;
    char *file;
    npr_param_def *defs; /* pv's table, internal form, NULL-terminated */
} wrap;

/* A cell's state: the plugin's, and what the adapter hands it. */
typedef struct pstate {
    const wrap *w;
    npr_plugin_scene scene;
    npr_plugin_value *values;
    void *inner;
} pstate;

/* The public types' internal ones: the same order, which keeps the
 * public numbers (the ABI) apart from the internal enum's. */
static const npr_param_type types[] = {
    [NPR_PLUGIN_INT] = NPR_PARAM_INT,
    [NPR_PLUGIN_FLOAT] = NPR_PARAM_FLOAT,
    [NPR_PLUGIN_COLOR] = NPR_PARAM_COLOR,
    [NPR_PLUGIN_ENUM] = NPR_PARAM_ENUM,
};

static void draw_mesh(const npr_plugin_scene *scene)
{
    npr_gpu_mesh_draw(scene->harness);
}

static npr_plugin_glproc gl_proc(const char *name)
{
    return (npr_plugin_glproc)npr_gl_proc_address(name);
}

static int p_setup(const npr_scene *scene, void **out, char *err,
                   size_t errlen)
{
    const wrap *w = scene->variant->impl;
    int n = npr_param_count(w->v.params);
    pstate *s = calloc(1, sizeof *s);
    npr_plugin_value *values = calloc((size_t)n + 1, sizeof *values);
    if (!s || !values) {
        free(s);
        free(values);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (int i = 0; i < n; i++) {
        const npr_value *p = &scene->params[i];
        values[i].text = p->text;
        values[i].i = p->i;
        values[i].f = w->defs[i].type == NPR_PARAM_INT ? (double)p->i : p->f;
        memcpy(values[i].rgb, p->rgb, sizeof values[i].rgb);
    }
    const npr_mesh *m = scene->mesh;
    const npr_gpu_mesh *g = scene->gpu;
    s->w = w;
    s->values = values;
    s->scene = (npr_plugin_scene){
        .model = scene->model,
        .positions = m->positions,
        .normals = m->normals,
        .indices = m->indices,
        .vertex_count = m->vertex_count,
        .face_count = m->face_count,
        .vao = g ? g->vao : 0,
        .index_count = g ? g->index_count : 0,
        .index_type = g ? g->index_type : 0,
        .draw_mesh = draw_mesh,
        .params = values,
        .param_count = n,
        .width = scene->width,
        .height = scene->height,
        .seed = scene->seed,
        .gl_proc = gl_proc,
        .harness = g,
    };
    char msg[1024] = "";
    if (w->pv->setup(&s->scene, &s->inner, msg, sizeof msg) != 0) {
        snprintf(err, errlen, "%s (plugin %s): %s", w->v.name, w->file,
                 msg[0] ? msg : "setup failed and gave no message");
        free(values);
        free(s);
        return -1;
    }
    *out = s;
    return 0;
}

static void frame_of(const npr_frame *f, npr_plugin_frame *pf)
{
    pf->index = f->index;
    memcpy(pf->view, f->view, sizeof pf->view);
    memcpy(pf->proj, f->proj, sizeof pf->proj);
    memcpy(pf->mvp, f->mvp, sizeof pf->mvp);
    memcpy(pf->eye, f->eye, sizeof pf->eye);
    pf->ortho = f->ortho;
    pf->width = f->width;
    pf->height = f->height;
    memcpy(pf->light, f->light, sizeof pf->light);
    pf->unfaded = f->unfaded;
}

static void p_cpu(void *state, const npr_frame *f)
{
    pstate *s = state;
    npr_plugin_frame pf;
    frame_of(f, &pf);
    s->w->pv->cpu(s->inner, &pf);
}

static void p_draw(void *state, const npr_frame *f)
{
    pstate *s = state;
    npr_plugin_frame pf;
    frame_of(f, &pf);
    s->w->pv->draw(s->inner, &pf);
}

static size_t p_gpu_bytes(const void *state)
{
    const pstate *s = state;
    return s->w->pv->gpu_bytes(s->inner);
}

static void p_teardown(void *state)
{
    pstate *s = state;
    if (s->w->pv->teardown)
        s->w->pv->teardown(s->inner);
    free(s->values);
    free(s);
}

/* Whether name is one a spec can hold: letters, digits, '.', '_', '-'
 * (no ':', ',', '=' or '+', which the spec grammar takes). */
static int valid_name(const char *name)
{
    if (!name || !*name || strlen(name) >= 64)
        return 0;
    for (const char *c = name; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') ||
              (*c >= '0' && *c <= '9') || *c == '.' || *c == '_' ||
              *c == '-'))
            return 0;
    return 1;
}

/* pv's parameter table in internal form into w->defs, each checked
 * (name, type, default). Returns 0, or -1 with a message. */
static int convert_params(const npr_plugin_variant *pv, wrap *w, char *err,
                          size_t errlen)
{
    int n = 0;
    while (pv->params && pv->params[n].name)
        n++;
    if (!(w->defs = calloc((size_t)n + 1, sizeof *w->defs))) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (int i = 0; i < n; i++) {
        const npr_plugin_param *p = &pv->params[i];
        npr_param_def *d = &w->defs[i];
        if (!valid_name(p->name) || strchr(p->name, '.')) {
            snprintf(err, errlen, "variant %s: parameter %d's name \"%s\" "
                     "is not letters, digits, '_' and '-'", pv->name, i + 1,
                     p->name);
            return -1;
        }
        if ((unsigned)p->type >= sizeof types / sizeof types[0]) {
            snprintf(err, errlen, "variant %s: parameter %s has type %d, "
                     "not one of the plugin interface's (INT 0, FLOAT 1, "
                     "COLOR 2, ENUM 3)", pv->name, p->name, (int)p->type);
            return -1;
        }
        if (p->type == NPR_PLUGIN_ENUM && (!p->choices || !*p->choices)) {
            snprintf(err, errlen, "variant %s: ENUM parameter %s has no "
                     "choices", pv->name, p->name);
            return -1;
        }
        *d = (npr_param_def){p->name, types[p->type], p->def, p->min, p->max,
                             p->type == NPR_PLUGIN_ENUM ? p->choices : NULL,
                             p->help ? p->help : ""};
        npr_value v;
        char msg[512];
        if (!p->def || npr_param_parse(d, p->def, &v, msg, sizeof msg) != 0) {
            snprintf(err, errlen, "variant %s: parameter %s's default does "
                     "not parse: %s", pv->name, p->name,
                     p->def ? msg : "it is NULL");
            return -1;
        }
        if (npr_param_find(w->defs, p->name) != i) {
            snprintf(err, errlen, "variant %s: parameter %s is declared "
                     "twice", pv->name, p->name);
            return -1;
        }
    }
    return 0;
}

/* What of pv, but its parameters, is not valid, into err; 0 when all is. */
static int check_variant(const npr_plugin_variant *pv, char *err,
                         size_t errlen)
{
    if (!valid_name(pv->name)) {
        snprintf(err, errlen, "variant name \"%s\" is not 1 to 63 letters, "
                 "digits, '.', '_' and '-'", pv->name ? pv->name : "(NULL)");
        return -1;
    }
    if (pv->kind != NPR_PLUGIN_SHADE && pv->kind != NPR_PLUGIN_LINES) {
        snprintf(err, errlen, "variant %s: kind %d is neither "
                 "NPR_PLUGIN_SHADE (0) nor NPR_PLUGIN_LINES (1)", pv->name,
                 (int)pv->kind);
        return -1;
    }
    if (!pv->setup || !pv->draw) {
        snprintf(err, errlen, "variant %s: setup and draw are required",
                 pv->name);
        return -1;
    }
    if (pv->family) {
        const npr_family *f = npr_family_find(pv->family);
        npr_family_kind want = pv->kind == NPR_PLUGIN_SHADE
                                   ? NPR_FAMILY_SHADE
                                   : NPR_FAMILY_LINES;
        if (!f || f->kind != want) {
            snprintf(err, errlen, "variant %s: family %s is not a family "
                     "of %s variants (`nprbench list families`)", pv->name,
                     pv->family,
                     pv->kind == NPR_PLUGIN_SHADE ? "shade=" : "lines=");
            return -1;
        }
    }
    return 0;
}

npr_variant *npr_plugin_variant_wrap(const npr_plugin_variant *pv,
                                     const char *file, char *err,
                                     size_t errlen)
{
    if (check_variant(pv, err, errlen) != 0)
        return NULL;
    wrap *w = calloc(1, sizeof *w);
    if (!w || !(w->file = strdup(file))) {
        free(w);
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    if (convert_params(pv, w, err, errlen) != 0) {
        npr_plugin_variant_free(&w->v);
        return NULL;
    }
    w->pv = pv;
    w->v = (npr_variant){
        .name = pv->name,
        .kind = pv->kind == NPR_PLUGIN_SHADE ? NPR_KIND_SHADE : NPR_KIND_LINES,
        .summary = pv->summary ? pv->summary : "",
        .cite = pv->cite ? pv->cite : "",
        .params = w->defs,
        .needs = NPR_NEED_NORMALS | NPR_NEED_GPU_MESH,
        .impl = w,
        .setup = p_setup,
        .cpu = pv->cpu ? p_cpu : NULL,
        .draw = p_draw,
        .gpu_bytes = pv->gpu_bytes ? p_gpu_bytes : NULL,
        .teardown = p_teardown,
    };
    return &w->v;
}

void npr_plugin_variant_free(npr_variant *v)
{
    wrap *w = (wrap *)v;
    if (!w)
        return;
    free(w->defs);
    free(w->file);
    free(w);
}

const char *npr_plugin_variant_file(const npr_variant *v)
{
    return v && v->setup == p_setup ? ((const wrap *)v)->file : NULL;
}
