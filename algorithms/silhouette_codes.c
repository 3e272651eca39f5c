/*
 * The face-code silhouette search (silhouette_codes.h), after Markosian
 * et al. 1997 ("Real-time nonphotorealistic rendering", SIGGRAPH 97,
 * section 3), as the 2004 program ran it.
 */
#include "silhouette_codes.h"

#include <stdint.h>
#include <stdlib.h>

struct npr_sil_codes {
    uint32_t faces;     /* face count; face `faces` is a sentinel in front */
    uint32_t edges;     /* adjacency edge count */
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
};

void npr_sil_codes_free(npr_sil_codes *c)
{
    if (!c)
        return;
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

npr_sil_codes *npr_sil_codes_create(const npr_sil_mesh *sm)
{
    const npr_mesh *m = sm->mesh;
    size_t nf = m->face_count, ne = sm->adj->edge_count;
    npr_sil_codes *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->faces = (uint32_t)nf;
    c->edges = (uint32_t)ne;
    c->nx = malloc((nf + 1) * sizeof(float));
    c->ny = malloc((nf + 1) * sizeof(float));
    c->nz = malloc((nf + 1) * sizeof(float));
    c->d = malloc((nf + 1) * sizeof(float));
    c->code = malloc(nf + 1);
    c->f0 = malloc((ne + 1) * sizeof *c->f0);
    c->delta = malloc((ne + 1) * sizeof *c->delta);
    size_t apart = 0; /* flipped, or faces too far apart for 16 bits */
    for (size_t e = 0; e < ne; e++) {
        long gap = (long)sm->faces[2 * e + 1] - (long)sm->faces[2 * e];
        apart += sm->cls[e] == NPR_EDGE_FLIPPED ||
                 (sm->cls[e] == NPR_EDGE_TESTED &&
                  (gap < INT16_MIN || gap > INT16_MAX));
    }
    c->apart = malloc((apart + 1) * sizeof *c->apart);
    if (!c->nx || !c->ny || !c->nz || !c->d || !c->code || !c->f0 ||
        !c->delta || !c->apart) {
        npr_sil_codes_free(c);
        return NULL;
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
    return c;
}

uint32_t npr_sil_codes_find(npr_sil_codes *c, const float eye[3], int ortho,
                            uint32_t *out)
{
    float ex = eye[0], ey = eye[1], ez = eye[2];
    float ortho_f = ortho ? 0.0f : 1.0f; /* ortho: n . dir, no offset */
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
        float v = nx[i] * ex + ny[i] * ey + nz[i] * ez - ortho_f * d[i];
        codes[i] = (uint8_t)((v > 0.0f) | (v < 0.0f) << 1);
    }
    c->code[c->faces] = 1;
    const uint8_t *code = c->code;
    const uint32_t *f0 = c->f0;
    const int16_t *delta = c->delta;
    uint32_t n = 0, ne = c->edges;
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
    return n;
}
