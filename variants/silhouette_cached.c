/*
 * silhouette.cached: the 2004 program. Borders and creases are found once
 * (the harness's crease set); each frame tests every edge for the
 * silhouette by brute force (Markosian et al. 1997's definition,
 * algorithms/silhouette.h), in single precision.
 *
 * The test is factored per face: for an edge's vertex P on face f,
 * (eye - P) . n_f = n_f . eye - n_f . P_f0, the same for every vertex of f,
 * so one plane evaluation per face and one comparison of two face codes
 * per edge decide every edge. That reads 6 bytes an edge and 16 a face, a
 * stream the compiler vectorises, where the literal per-edge test gathers
 * two normals and a position for each edge. (Normals packed in 16-bit
 * fixed point, 10 bytes a face, were measured no faster on the bunny and
 * cost 2e-4 of sil_recall, so they are not offered.)
 *
 * precision=double tests every edge with npr_sil_test_d instead, as
 * silhouette.exact does. It cannot reuse the face codes: the double test
 * measures from the edge's own v0, and a plane through the face's first
 * vertex rounds differently where the eye grazes the face, which is the
 * only place the two precisions differ.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "silhouette_common.h"

extern const npr_variant npr_variant_silhouette_cached;

typedef struct cached {
    uint32_t faces;     /* face count; face `faces` is a sentinel in front */
    float *nx, *ny, *nz, *d; /* face planes n . x = d */
    uint8_t *code;      /* per face, this frame: 1 front, 2 behind, 0 on */
    /* Per edge, its faces as f0 and f1 - f0 in 16 bits: 6 bytes an edge
     * where two indices take 8, and in a cache-ordered mesh an edge's
     * faces are near each other. Edges that are not tested point at the
     * sentinel twice; the few whose faces are further apart, and the
     * FLIPPED ones, are in `apart` and tested on their own. */
    uint32_t *f0;
    int16_t *delta;
    struct apart {
        uint32_t edge, f0, f1, flipped;
    } *apart;           /* packed together: the frame reads them in order */
    uint32_t apart_count;
} cached;

static void cached_free(void *p)
{
    cached *c = p;
    free(c->nx);
    free(c->ny);
    free(c->nz);
    free(c->d);
    free(c->code);
    free(c->f0);
    free(c->delta);
    free(c->apart);
    free(c);
}

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    npr_sil_state *s;
    if (npr_sil_setup(&npr_variant_silhouette_cached, scene, 1, &s, err,
                      errlen) != 0)
        return -1;
    const npr_mesh *m = s->mesh;
    const npr_sil_mesh *sm = &s->sm;
    size_t nf = m->face_count, ne = s->adj->edge_count;
    cached *c = calloc(1, sizeof *c);
    s->algo = c;
    s->algo_free = cached_free;
    if (c) {
        c->faces = (uint32_t)nf;
        c->nx = malloc((nf + 1) * sizeof(float));
        c->ny = malloc((nf + 1) * sizeof(float));
        c->nz = malloc((nf + 1) * sizeof(float));
        c->d = malloc((nf + 1) * sizeof(float));
        c->code = malloc(nf + 1);
        c->f0 = malloc((ne + 1) * sizeof *c->f0);
        c->delta = malloc((ne + 1) * sizeof *c->delta);
    }
    size_t apart = 0; /* flipped, or faces too far apart for 16 bits */
    for (size_t e = 0; c && e < ne; e++) {
        long gap = (long)sm->faces[2 * e + 1] - (long)sm->faces[2 * e];
        apart += sm->cls[e] == NPR_EDGE_FLIPPED ||
                 (sm->cls[e] == NPR_EDGE_TESTED &&
                  (gap < INT16_MIN || gap > INT16_MAX));
    }
    if (c)
        c->apart = malloc((apart + 1) * sizeof *c->apart);
    if (!c || !c->nx || !c->ny || !c->nz || !c->d || !c->code || !c->f0 ||
        !c->delta || !c->apart) {
        snprintf(err, errlen, "%s: out of memory", s->variant->name);
        npr_sil_teardown(s);
        return -1;
    }
    for (size_t f = 0; f < nf; f++) {
        const float *n = &sm->normals[3 * f];
        const float *p = &m->positions[3 * m->indices[3 * f]];
        c->nx[f] = n[0];
        c->ny[f] = n[1];
        c->nz[f] = n[2];
        c->d[f] = n[0] * p[0] + n[1] * p[1] + n[2] * p[2];
    }
    for (size_t e = 0; e < ne; e++) {
        uint8_t cls = sm->cls[e];
        long f0 = sm->faces[2 * e], gap = (long)sm->faces[2 * e + 1] - f0;
        c->f0[e] = (uint32_t)nf;
        c->delta[e] = 0;
        if (cls == NPR_EDGE_TESTED && gap >= INT16_MIN && gap <= INT16_MAX) {
            c->f0[e] = (uint32_t)f0;
            c->delta[e] = (int16_t)gap;
        } else if (cls == NPR_EDGE_TESTED || cls == NPR_EDGE_FLIPPED) {
            c->apart[c->apart_count++] = (struct apart){
                (uint32_t)e, sm->faces[2 * e], sm->faces[2 * e + 1],
                cls == NPR_EDGE_FLIPPED};
        }
    }
    s->tested = 1.0; /* the loop looks at every edge */
    *state = s;
    return 0;
}

static void cpu(void *state, const npr_frame *f)
{
    npr_sil_state *s = state;
    if (s->precision == NPR_SIL_DOUBLE) {
        npr_sil_view v;
        npr_sil_view_set(&v, f->eye, f->ortho);
        s->found_count = npr_sil_exact(&s->sm, &v, s->found);
        s->dirty = 1;
        return;
    }
    cached *c = s->algo;
    float ex = f->eye[0], ey = f->eye[1], ez = f->eye[2];
    float ortho = f->ortho ? 0.0f : 1.0f; /* ortho: n . dir, no offset */
    /* Each face's side as a bit code: 1 in front, 2 behind, 0 in its
     * plane. Two faces' product is > 0 exactly when their codes share a
     * bit, so an edge is a silhouette when the AND of its codes is 0: one
     * operation where the signs' product takes three. */
    const float *restrict nx = c->nx, *restrict ny = c->ny;
    const float *restrict nz = c->nz, *restrict d = c->d;
    /* Locals and restrict: the byte stores could otherwise alias the
     * floats and the count, which keeps the loop from vectorising. */
    uint8_t *restrict codes = c->code;
    uint32_t faces = c->faces;
    for (uint32_t i = 0; i < faces; i++) {
        float v = nx[i] * ex + ny[i] * ey + nz[i] * ez - ortho * d[i];
        codes[i] = (uint8_t)((v > 0.0f) | (v < 0.0f) << 1);
    }
    c->code[c->faces] = 1;
    const uint8_t *code = c->code;
    const uint32_t *f0 = c->f0;
    const int16_t *delta = c->delta;
    uint32_t *out = s->found, n = 0, ne = s->adj->edge_count;
    for (uint32_t e = 0; e < ne; e++) { /* branch-free append */
        uint32_t a = f0[e];
        out[n] = e;
        n += (code[a] & code[a + (uint32_t)(int32_t)delta[e]]) == 0;
    }
    for (uint32_t i = 0; i < c->apart_count; i++) {
        const struct apart *p = &c->apart[i];
        unsigned c1 = code[p->f1];
        if (p->flipped) /* n1 negated: front and behind swap */
            c1 = (c1 & 1) << 1 | (c1 & 2) >> 1;
        out[n] = p->edge;
        n += (code[p->f0] & c1) == 0;
    }
    s->found_count = n;
    s->dirty = 1;
}

const npr_variant npr_variant_silhouette_cached = {
    .name = "silhouette.cached",
    NPR_SIL_CPU_VARIANT,
    .summary = "borders and creases once, silhouettes by brute force over "
               "all edges each frame (2004)",
    .cite = "Markosian et al. 1997, SIGGRAPH (the silhouette test)",
    .params = npr_sil_precision_params,
    .needs = NPR_SIL_NEEDS | NPR_NEED_CREASES,
    .crease_param = "crease",
    .reference = "silhouette.exact",
    .setup = setup,
    .cpu = cpu,
};
