#include "silhouette_common.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const npr_param_def npr_sil_params[] = {
    NPR_SIL_COMMON_PARAMS,
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

const npr_param_def npr_sil_precision_params[] = {
    NPR_SIL_COMMON_PARAMS,
    NPR_SIL_PRECISION_PARAM,
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

int npr_sil_setup(const npr_scene *scene, int fixed_lines,
                  npr_sil_state **out, char *err, size_t errlen)
{
    const npr_variant *v = scene->variant;
    npr_sil_state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "%s: out of memory", v->name);
        return -1;
    }
    s->variant = v;
    s->last_frame = -1;
    s->mesh = scene->mesh;
    s->adj = scene->adjacency;
    npr_sil_stroke(v, scene->params, &s->width, s->color);
    s->crease = npr_variant_param(v, scene->params, "crease")->f;
    if (npr_param_find(v->params, "precision") >= 0)
        s->precision = (npr_sil_precision)npr_variant_param(
            v, scene->params, "precision")->i;
    npr_lines_create(&s->fixed);
    npr_lines_create(&s->live);
    npr_lines_create(&s->other);
    size_t room = ((size_t)s->adj->edge_count + 1) * sizeof(uint32_t);
    s->found = malloc(room);
    if (!fixed_lines)
        s->others = malloc(room);
    if (!s->found || (!fixed_lines && !s->others) ||
        npr_sil_mesh_build(s->mesh, s->adj, scene->face_normals,
                           &s->sm) != 0) {
        snprintf(err, errlen, "%s: out of memory for the edge data",
                 v->name);
        npr_sil_teardown(s);
        return -1;
    }
    if (npr_line_mesh_create(&s->lm, s->mesh, s->adj, err, errlen) != 0) {
        npr_sil_teardown(s);
        return -1;
    }
    if (fixed_lines) {
        uint32_t nb = s->sm.border_count, nc = scene->crease_count;
        uint32_t *both = malloc(((size_t)nb + nc + 1) * sizeof *both);
        int rc = -1;
        if (both) {
            memcpy(both, s->sm.border, nb * sizeof *both);
            if (nc) /* creases is NULL when there are none */
                memcpy(both + nb, scene->creases, nc * sizeof *both);
            rc = npr_lines_set(&s->fixed, both, nb + nc);
            free(both);
        }
        if (rc != 0) {
            snprintf(err, errlen, "%s: out of memory for the lines", v->name);
            npr_sil_teardown(s);
            return -1;
        }
    }
    *out = s;
    return 0;
}

void npr_sil_stroke(const npr_variant *v, const npr_value *params,
                    float *width, float color[3])
{
    *width = (float)npr_variant_param(v, params, "width")->f;
    memcpy(color, npr_variant_param(v, params, "color")->rgb,
           3 * sizeof *color);
}

void npr_sil_draw(void *state, const npr_frame *frame)
{
    npr_sil_state *s = state;
    if (s->dirty) {
        /* Out of memory leaves a set empty: the frame draws fewer lines
         * rather than stale ones. */
        npr_lines_set(&s->live, s->found, s->found_count);
        if (s->others)
            npr_lines_set(&s->other, s->others, s->others_count);
        s->dirty = 0;
    }
    const npr_lines *sets[3] = {&s->fixed, &s->other, &s->live};
    npr_lines_draw(&s->lm, sets, 3, (const float *)frame->mvp, frame->width,
                   frame->height, s->width, s->color);
}

void npr_sil_report(const void *state, npr_line_report *out)
{
    const npr_sil_state *s = state;
    out->edges = s->found;
    out->count = s->found_count;
    out->tested = s->tested;
}

size_t npr_sil_gpu_bytes(const void *state)
{
    const npr_sil_state *s = state;
    return s->lm.bytes + s->fixed.bytes + s->live.bytes + s->other.bytes;
}

void npr_sil_teardown(void *state)
{
    npr_sil_state *s = state;
    if (s->algo && s->algo_free)
        s->algo_free(s->algo);
    npr_line_mesh_destroy(&s->lm);
    npr_lines_destroy(&s->fixed);
    npr_lines_destroy(&s->live);
    npr_lines_destroy(&s->other);
    npr_sil_mesh_free(&s->sm);
    free(s->found);
    free(s->others);
    free(s);
}
