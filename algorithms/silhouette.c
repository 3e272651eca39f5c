/*
 * Feature edges and the exact silhouette reference (silhouette.h).
 *
 * The test is the 2004 program's, as in Markosian et al. 1997 ("Real-time
 * nonphotorealistic rendering", SIGGRAPH '97, section 3): an edge is on the
 * silhouette when its two faces lie on opposite sides of the eye, i.e. the
 * dot products of v = eye - P with their normals differ in sign.
 */
#include "silhouette.h"

#include <stdlib.h>
#include <string.h>

void npr_sil_mesh_free(npr_sil_mesh *s)
{
    free(s->cls);
    free(s->faces);
    free(s->normals);
    free(s->normals_d);
    free(s->border);
    memset(s, 0, sizeof *s);
}

static int is_zero3f(const float *n)
{
    return n[0] == 0.0f && n[1] == 0.0f && n[2] == 0.0f;
}

int npr_sil_mesh_build(const npr_mesh *m, const npr_adjacency *a,
                       const float *face_normals, npr_sil_mesh *s)
{
    memset(s, 0, sizeof *s);
    s->mesh = m;
    s->adj = a;
    size_t ne = a->edge_count, nf = m->face_count;
    s->cls = malloc(ne + 1);
    s->faces = malloc((2 * ne + 1) * sizeof *s->faces);
    s->normals = malloc((3 * nf + 1) * sizeof *s->normals);
    s->normals_d = malloc((3 * nf + 1) * sizeof *s->normals_d);
    s->border = malloc((ne + 1) * sizeof *s->border);
    if (!s->cls || !s->faces || !s->normals || !s->normals_d || !s->border) {
        npr_sil_mesh_free(s);
        return -1;
    }
    memcpy(s->normals, face_normals, 3 * nf * sizeof *s->normals);
    for (size_t f = 0; f < nf; f++) {
        double *n = &s->normals_d[3 * f];
        npr_face_cross_d(m, (uint32_t)f, n);
        if (is_zero3f(&face_normals[3 * f])) /* one degeneracy rule */
            n[0] = n[1] = n[2] = 0.0;
    }
    for (uint32_t e = 0; e < a->edge_count; e++) {
        const npr_edge *ed = &a->edges[e];
        uint8_t cls = NPR_EDGE_BORDER;
        s->faces[2 * e] = s->faces[2 * e + 1] = NPR_NO_FACE;
        if (ed->count == 2) {
            uint32_t f0 = a->faces[ed->first], f1 = a->faces[ed->first + 1];
            if (is_zero3f(&face_normals[3 * f0]) ||
                is_zero3f(&face_normals[3 * f1])) {
                cls = NPR_EDGE_NONE;
            } else {
                cls = npr_edge_misoriented(m, a, e) ? NPR_EDGE_FLIPPED
                                                    : NPR_EDGE_TESTED;
                s->faces[2 * e] = f0;
                s->faces[2 * e + 1] = f1;
                s->tested++;
                s->misoriented += cls == NPR_EDGE_FLIPPED;
            }
        }
        if (cls == NPR_EDGE_BORDER)
            s->border[s->border_count++] = e;
        s->cls[e] = cls;
    }
    return 0;
}

void npr_sil_view_set(npr_sil_view *v, const float eye[3], int ortho)
{
    for (int k = 0; k < 3; k++)
        v->eye[k] = eye[k];
    v->ortho = ortho;
}

static int sign_d(double x) { return (x > 0.0) - (x < 0.0); }
static int sign_f(float x) { return (x > 0.0f) - (x < 0.0f); }

int npr_sil_test_d(const npr_sil_mesh *s, uint32_t edge,
                   const npr_sil_view *v)
{
    uint8_t cls = s->cls[edge];
    if (cls != NPR_EDGE_TESTED && cls != NPR_EDGE_FLIPPED)
        return 0;
    const float *p = &s->mesh->positions[3 * s->adj->edges[edge].v0];
    double d[3];
    for (int k = 0; k < 3; k++)
        d[k] = v->ortho ? v->eye[k] : v->eye[k] - (double)p[k];
    const double *n0 = &s->normals_d[3 * s->faces[2 * edge]];
    const double *n1 = &s->normals_d[3 * s->faces[2 * edge + 1]];
    int s0 = sign_d(d[0] * n0[0] + d[1] * n0[1] + d[2] * n0[2]);
    int s1 = sign_d(d[0] * n1[0] + d[1] * n1[1] + d[2] * n1[2]);
    if (cls == NPR_EDGE_FLIPPED)
        s1 = -s1;
    return s0 * s1 <= 0;
}

int npr_sil_test_f(const npr_sil_mesh *s, uint32_t edge, const float eye[3],
                   int ortho)
{
    uint8_t cls = s->cls[edge];
    if (cls != NPR_EDGE_TESTED && cls != NPR_EDGE_FLIPPED)
        return 0;
    const float *p = &s->mesh->positions[3 * s->adj->edges[edge].v0];
    float d[3];
    for (int k = 0; k < 3; k++)
        d[k] = ortho ? eye[k] : eye[k] - p[k];
    const float *n0 = &s->normals[3 * s->faces[2 * edge]];
    const float *n1 = &s->normals[3 * s->faces[2 * edge + 1]];
    int s0 = sign_f(d[0] * n0[0] + d[1] * n0[1] + d[2] * n0[2]);
    int s1 = sign_f(d[0] * n1[0] + d[1] * n1[1] + d[2] * n1[2]);
    if (cls == NPR_EDGE_FLIPPED)
        s1 = -s1;
    return s0 * s1 <= 0;
}

uint32_t npr_sil_exact(const npr_sil_mesh *s, const npr_sil_view *v,
                       uint32_t *out)
{
    uint32_t n = 0;
    for (uint32_t e = 0; e < s->adj->edge_count; e++)
        if (npr_sil_test_d(s, e, v))
            out[n++] = e;
    return n;
}
