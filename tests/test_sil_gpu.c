/*
 * The GPU line variants, silhouette.gpu and silhouette.image.
 *
 * Proves, without GL: the per-face codes give every drawable edge to
 * exactly one face and no face to an edge that is never drawn (zero-area
 * neighbours), on meshes with borders, non-manifold fans, duplicate,
 * flipped and zero-area faces; and that the geometry stage's rule, run in
 * double on the CPU from the same codes and adjacency indices, finds
 * exactly npr_sil_exact's silhouettes (the flipped-face rule included)
 * and npr_creases_build's creases.
 *
 * And on llvmpipe: silhouette.gpu draws the sphere's silhouette as a ring
 * on the analytically projected circle, covering it (EGL and OSMesa);
 * its pixels match silhouette.cached's within a pixel on the sphere, the
 * bunny and the cube, where crease=60 draws all of the visible creases and
 * crease=100 only the outline; silhouette.image draws the same ring; and
 * both leave the framebuffer, viewport, depth test and culling as they
 * found them, with no GL error.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camera.h"
#include "gl.h"
#include "mesh.h"
#include "model.h"
#include "runner.h"
#include "silhouette.h"
#include "silhouette_gpu.h"
#include "spec.h"

#include "gl_test.h"

/* camera.h: every path has a 45 degree vertical field of view. */
static const double fov_y = 45.0 * 3.14159265358979323846 / 180.0;

/* ---- The codes, without GL ------------------------------------------ */

typedef struct coded_mesh {
    npr_mesh mesh;
    npr_adjacency adj;
    float *normals;
    uint32_t *adj6;
    uint8_t *codes;
} coded_mesh;

static void coded_load(coded_mesh *c, const char *model)
{
    char err[512];
    memset(c, 0, sizeof *c);
    if (npr_model_load(model, &c->mesh, err, sizeof err) != 0)
        fail_msg("%s", err);
    size_t nf = c->mesh.face_count;
    c->normals = malloc(3 * nf * sizeof(float) + 1);
    c->adj6 = malloc(6 * nf * sizeof(uint32_t) + 1);
    c->codes = malloc(nf + 1);
    assert_non_null(c->normals);
    assert_non_null(c->adj6);
    assert_non_null(c->codes);
    npr_mesh_face_normals(&c->mesh, c->normals);
    assert_int_equal(npr_adjacency_build(&c->mesh, &c->adj), 0);
    npr_sil_gpu_build(&c->mesh, &c->adj, c->normals, c->adj6, c->codes);
}

static void coded_free(coded_mesh *c)
{
    npr_adjacency_free(&c->adj);
    npr_mesh_free(&c->mesh);
    free(c->normals);
    free(c->adj6);
    free(c->codes);
}

static int cmp_edge(const void *key, const void *elem)
{
    const uint32_t *k = key;
    const npr_edge *e = elem;
    if (k[0] != e->v0)
        return k[0] < e->v0 ? -1 : 1;
    return (k[1] > e->v1) - (k[1] < e->v1);
}

/* The adjacency's index of edge p-q (the edges are sorted by (v0, v1)). */
static uint32_t edge_index(const npr_adjacency *a, uint32_t p, uint32_t q)
{
    uint32_t key[2] = {p < q ? p : q, p < q ? q : p};
    const npr_edge *e = bsearch(key, a->edges, a->edge_count, sizeof *e,
                                cmp_edge);
    assert_non_null(e);
    return (uint32_t)(e - a->edges);
}

static void gpu_codes_give_each_drawn_edge_to_one_face(void **state)
{
    static const char *const models[] = {
        "sphere-16", "cube", "cylinder", "grid", "fan", "duplicates",
        "flipped", "slivers", NULL};
    for (int m = 0; models[m]; m++) {
        coded_mesh c;
        coded_load(&c, models[m]);
        npr_sil_mesh sm;
        assert_int_equal(npr_sil_mesh_build(&c.mesh, &c.adj, c.normals, &sm),
                         0);
        uint32_t *claims = calloc(c.adj.edge_count + 1, sizeof *claims);
        assert_non_null(claims);
        uint32_t counts[NPR_SIL_GPU_CODE_COUNT] = {0};
        for (uint32_t f = 0; f < c.mesh.face_count; f++) {
            const uint32_t *t = &c.mesh.indices[3 * f];
            for (int k = 0; k < 3; k++) {
                npr_sil_gpu_code code = npr_sil_gpu_code_of(c.codes[f], k);
                assert_true(code < NPR_SIL_GPU_CODE_COUNT);
                counts[code]++;
                if (code == NPR_SIL_GPU_SKIP)
                    continue;
                uint32_t e = edge_index(&c.adj, t[k], t[(k + 1) % 3]);
                claims[e]++;
                /* TEST exactly where silhouette.h tests, ALWAYS exactly
                 * where it draws always. */
                uint8_t cls = sm.cls[e];
                if (code == NPR_SIL_GPU_TEST) {
                    assert_true(cls == NPR_EDGE_TESTED ||
                                cls == NPR_EDGE_FLIPPED);
                    const uint32_t *o = &c.mesh.indices[3 * sm.faces[2 * e]];
                    if (o == t)
                        o = &c.mesh.indices[3 * sm.faces[2 * e + 1]];
                    uint32_t across = c.adj6[6 * f + 2 * k + 1];
                    assert_true(across == o[0] || across == o[1] ||
                                across == o[2]);
                    assert_true(across != t[k] && across != t[(k + 1) % 3]);
                } else {
                    assert_int_equal(cls, NPR_EDGE_BORDER);
                }
            }
        }
        uint32_t none = 0;
        for (uint32_t e = 0; e < c.adj.edge_count; e++) {
            none += sm.cls[e] == NPR_EDGE_NONE;
            assert_int_equal(claims[e], sm.cls[e] == NPR_EDGE_NONE ? 0 : 1);
        }
        print_message("%-10s %6u faces, %6u edges: %u test, %u always, %u "
                      "never drawn, %u flipped\n", models[m],
                      c.mesh.face_count, c.adj.edge_count,
                      counts[NPR_SIL_GPU_TEST], counts[NPR_SIL_GPU_ALWAYS],
                      none, sm.misoriented);
        free(claims);
        npr_sil_mesh_free(&sm);
        coded_free(&c);
    }
}

static void cross_d(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot_d(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static int sign_d(double x) { return (x > 0.0) - (x < 0.0); }

/* The geometry stage's normal of triangle (p, q, r): (q - p) x (r - p). */
static void normal_d(const npr_mesh *m, uint32_t p, uint32_t q, uint32_t r,
                     double n[3])
{
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) {
        e1[k] = (double)m->positions[3 * q + k] - m->positions[3 * p + k];
        e2[k] = (double)m->positions[3 * r + k] - m->positions[3 * p + k];
    }
    cross_d(e1, e2, n);
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

/* The TEST edges the geometry stage draws, in double: with
 * want_silhouettes, the silhouettes seen from (eye, ortho); else the
 * creases at `crease` degrees (eye unused). Edge indices into out, sorted.
 * Returns the count. */
static uint32_t gs_rule(const coded_mesh *c, const double eye[3], int ortho,
                        double crease, int want_silhouettes, uint32_t *out)
{
    const npr_mesh *m = &c->mesh;
    uint32_t n = 0;
    for (uint32_t f = 0; f < m->face_count; f++) {
        const uint32_t *t = &m->indices[3 * f];
        double n0[3];
        normal_d(m, t[0], t[1], t[2], n0);
        for (int k = 0; k < 3; k++) {
            if (npr_sil_gpu_code_of(c->codes[f], k) != NPR_SIL_GPU_TEST)
                continue;
            uint32_t a = t[k], b = t[(k + 1) % 3];
            double n1[3], v[3], x[3];
            normal_d(m, b, a, c->adj6[6 * f + 2 * k + 1], n1);
            int hit;
            if (want_silhouettes) {
                for (int i = 0; i < 3; i++)
                    v[i] = ortho ? eye[i] : eye[i] - m->positions[3 * a + i];
                hit = sign_d(dot_d(v, n0)) * sign_d(dot_d(v, n1)) <= 0;
            } else {
                cross_d(n0, n1, x);
                hit = atan2(sqrt(dot_d(x, x)), dot_d(n0, n1)) * 180.0 /
                          3.14159265358979323846 >
                      crease;
            }
            if (hit)
                out[n++] = edge_index(&c->adj, a, b);
        }
    }
    qsort(out, n, sizeof *out, cmp_u32);
    return n;
}

static void gpu_rule_finds_the_exact_silhouettes_and_creases(void **state)
{
    static const char *const models[] = {"flipped", "bunny", "slivers",
                                         "duplicates", NULL};
    for (int mi = 0; models[mi]; mi++) {
        coded_mesh c;
        coded_load(&c, models[mi]);
        npr_sil_mesh sm;
        assert_int_equal(npr_sil_mesh_build(&c.mesh, &c.adj, c.normals, &sm),
                         0);
        size_t ne = c.adj.edge_count;
        uint32_t *want = malloc((ne + 1) * sizeof *want);
        uint32_t *got = malloc((ne + 1) * sizeof *got);
        assert_non_null(want);
        assert_non_null(got);
        /* Eyes around the model, perspective and ortho. */
        for (int i = 0; i < 8; i++) {
            double az = 0.7 + 0.9 * i, el = 0.5 * sin(1.3 * i);
            double eye[3] = {3.0 * cos(el) * sin(az), 3.0 * sin(el),
                             3.0 * cos(el) * cos(az)};
            npr_sil_view v;
            float eyef[3] = {(float)eye[0], (float)eye[1], (float)eye[2]};
            npr_sil_view_set(&v, eyef, i & 1);
            for (int k = 0; k < 3; k++)
                eye[k] = eyef[k];
            uint32_t nw = npr_sil_exact(&sm, &v, want);
            uint32_t ng = gs_rule(&c, eye, i & 1, 0.0, 1, got);
            assert_int_equal(ng, nw);
            assert_memory_equal(got, want, nw * sizeof *got);
        }
        for (double deg = 20.0; deg <= 100.0; deg += 40.0) {
            uint32_t *creases, nc;
            assert_int_equal(npr_creases_build(&c.mesh, &c.adj, c.normals,
                                               deg, &creases, &nc),
                             0);
            uint32_t ng = gs_rule(&c, NULL, 0, deg, 0, got);
            assert_int_equal(ng, nc);
            if (nc)
                assert_memory_equal(got, creases, nc * sizeof *got);
            free(creases);
        }
        print_message("%-10s %u misoriented edges: silhouettes and creases "
                      "agree\n", models[mi], sm.misoriented);
        free(want);
        free(got);
        npr_sil_mesh_free(&sm);
        coded_free(&c);
    }
}

/* ---- On llvmpipe ------------------------------------------------------ */

/* The frame-0 image of spec's first cell, as a mask of line pixels (dark:
 * lines are black on the white clear). Also checks that the line variant
 * left the state the harness set for it, and that no GL error occurred;
 * culling exactly so when restores_cull, else disabled or as it was
 * (algorithms/lines.c leaves it disabled). */
static unsigned char *line_mask(npr_runner *r, const char *spec,
                                int restores_cull, int *w, int *h)
{
    npr_cell_list l = gl_test_expand(spec);
    const npr_cell *c = &l.cells[0];
    npr_cell_result res;
    npr_cell_ctx *x = gl_test_open(r, c, &res);
    *w = npr_cell_width(x);
    *h = npr_cell_height(x);
    size_t n = (size_t)*w * (size_t)*h;
    unsigned char *px = malloc(4 * n);
    unsigned char *mask = malloc(n);
    assert_non_null(px);
    assert_non_null(mask);

    /* What the harness leaves for the line variant: its target bound,
     * the full viewport, depth test on, culling as the mesh allows. */
    npr_cell_bind_target(x);
    npr_cell_apply_state(x);
    GLint fbo_before = 0, vp_before[4];
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &fbo_before);
    gl.GetIntegerv(GL_VIEWPORT, vp_before);
    npr_cell_frame(x, 0);
    GLint fbo_after = 0, vp_after[4];
    gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &fbo_after);
    gl.GetIntegerv(GL_VIEWPORT, vp_after);
    assert_int_equal(fbo_after, fbo_before);
    assert_memory_equal(vp_after, vp_before, sizeof vp_after);
    assert_true(gl.IsEnabled(GL_DEPTH_TEST));
    GLboolean cull = gl.IsEnabled(GL_CULL_FACE);
    if (restores_cull)
        assert_int_equal(cull, res.cull ? GL_TRUE : GL_FALSE);
    else
        assert_true(!cull || res.cull);
    npr_cell_sync(x);
    npr_cell_read_rgba(x, px);
    assert_int_equal(gl.GetError(), GL_NO_ERROR);
    npr_cell_close(x);

    for (size_t i = 0; i < n; i++)
        mask[i] = px[4 * i] < 128 && px[4 * i + 1] < 128 &&
                  px[4 * i + 2] < 128;
    free(px);
    npr_cell_list_free(&l);
    return mask;
}

static long mask_count(const unsigned char *m, int w, int h)
{
    long n = 0;
    for (long i = 0; i < (long)w * h; i++)
        n += m[i];
    return n;
}

/* The share of a's pixels with a pixel of b within one pixel (its 3x3
 * block): precision of a against b, or recall with the roles swapped. */
static double near_share(const unsigned char *a, const unsigned char *b,
                         int w, int h)
{
    long total = 0, hit = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            if (!a[(size_t)y * w + x])
                continue;
            total++;
            int found = 0;
            for (int dy = -1; dy <= 1 && !found; dy++)
                for (int dx = -1; dx <= 1 && !found; dx++) {
                    int u = x + dx, v = y + dy;
                    found = u >= 0 && v >= 0 && u < w && v < h &&
                            b[(size_t)v * w + u];
                }
            hit += found;
        }
    return total ? (double)hit / total : 1.0;
}

/* Checks that the line pixels of `spec` (model=sphere, camera=static,
 * shade=none, faces=off, lines `width` pixels wide) lie on the projected
 * silhouette circle and cover it. */
static void check_ring(npr_runner *r, const char *spec, double width)
{
    int w, h;
    unsigned char *m = line_mask(r, spec, 1, &w, &h);
    npr_view view;
    npr_camera cam = npr_camera_on(NPR_CAMERA_STATIC, 1.0);
    npr_camera_eval(&cam, 0, 1.0, 0, &view);
    /* The unit sphere seen from distance d: angular radius asin(1 / d). */
    double radius = tan(asin(1.0 / view.distance)) / tan(fov_y / 2.0) *
                    (w / 2.0);
    /* A line centred on the silhouette reaches width / 2 either side, a
     * pixel centre adds at most 0.71 and the 64 x 128 sphere's polygon
     * lies within 0.15 px inside the circle: width / 2 + 1 holds every
     * pixel (2 px for the default width, as asked). */
    double tolerance = width / 2.0 + 1.0;
    long n = 0, off = 0;
    double worst = 0.0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            if (!m[(size_t)y * w + x])
                continue;
            n++;
            double dist = fabs(hypot(x + 0.5 - w / 2.0, y + 0.5 - h / 2.0) -
                               radius);
            worst = dist > worst ? dist : worst;
            off += dist > tolerance;
        }
    /* Coverage: the pixels at 720 points along the circle, each with a
     * line pixel in its 3x3 block. */
    int covered = 0;
    for (int i = 0; i < 720; i++) {
        double a = i * 2.0 * 3.14159265358979323846 / 720;
        int x = (int)floor(w / 2.0 + radius * cos(a));
        int y = (int)floor(h / 2.0 + radius * sin(a));
        int found = 0;
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++)
                found |= m[(size_t)(y + dy) * w + (x + dx)];
        covered += found;
    }
    double circumference = 2.0 * 3.14159265358979323846 * radius;
    print_message("%s: %ld line pixels (%.2f per pixel of circumference), "
                  "%ld more than %.1f px off the %.1f px circle (worst %.2f "
                  "px), %d of 720 points covered\n", spec, n,
                  n / circumference, off, tolerance, radius, worst, covered);
    assert_true(n > 0);
    assert_int_equal(off, 0);
    /* A ring about `width` wide: measured 1.47 pixels per pixel of
     * circumference for 2-pixel quads (the surface, bulging towards the
     * viewer inside the silhouette, hides part of their inner half), 1.81
     * for 2-pixel image lines and 5.41 for 6-pixel ones. */
    assert_true(n > 0.6 * width * circumference &&
                n < 1.75 * width * circumference);
    assert_true(covered >= 713); /* 99% */
    free(m);
}

#define RING_SPEC "model=sphere:shade=none:faces=off:size=256x256:" \
                  "camera=static"

static void gpu_draws_the_sphere_silhouette_ring(void **state)
{
    check_ring(*state, RING_SPEC ":lines=silhouette.gpu", 2.0);
}

static void image_draws_the_sphere_silhouette_ring(void **state)
{
    check_ring(*state, RING_SPEC ":lines=silhouette.image", 2.0);
    check_ring(*state, RING_SPEC ":lines=silhouette.image:width=6", 6.0);
}

static void both_draw_the_sphere_silhouette_ring_on_osmesa(void **state)
{
    check_ring(*state, RING_SPEC ":lines=silhouette.gpu:backend=osmesa",
               2.0);
    check_ring(*state, RING_SPEC ":lines=silhouette.image:backend=osmesa",
               2.0);
}

/* Precision and recall of `lines` against silhouette.cached's pixels for
 * the same `base` spec, within a pixel. Returns the line pixel count. */
static long match_cached(npr_runner *r, const char *base, const char *lines,
                         double at_least)
{
    char spec_a[512], spec_b[512];
    snprintf(spec_a, sizeof spec_a, "%s:lines=%s", base, lines);
    snprintf(spec_b, sizeof spec_b, "%s:lines=silhouette.cached", base);
    int w, h;
    unsigned char *a = line_mask(r, spec_a, 1, &w, &h);
    unsigned char *b = line_mask(r, spec_b, 0, &w, &h);
    long na = mask_count(a, w, h), nb = mask_count(b, w, h);
    double precision = near_share(a, b, w, h);
    double recall = near_share(b, a, w, h);
    print_message("%s vs silhouette.cached, %s: %ld vs %ld pixels, "
                  "precision %.4f, recall %.4f\n", lines, base, na, nb,
                  precision, recall);
    assert_true(na > 0 && nb > 0);
    assert_true(precision >= at_least);
    assert_true(recall >= at_least);
    free(a);
    free(b);
    return na;
}

static void gpu_matches_cached_on_the_sphere_and_the_bunny(void **state)
{
    npr_runner *r = *state;
    /* The same edges through the same quad math: the same pixels (within
     * a pixel: 95% asked, all measured). */
    match_cached(r, RING_SPEC, "silhouette.gpu", 0.95);
    match_cached(r, "model=bunny:shade=none:faces=off:size=256x256:"
                    "camera=orbit", "silhouette.gpu", 0.95);
    match_cached(r, "model=bunny:shade=none:faces=off:size=256x256:"
                    "camera=orbit:projection=ortho", "silhouette.gpu", 0.95);
}

static void gpu_draws_the_cube_creases_by_threshold(void **state)
{
    npr_runner *r = *state;
    const char *base = "model=cube:shade=none:faces=off:size=256x256:"
                       "camera=static";
    char spec[256];
    snprintf(spec, sizeof spec, "%s:crease=60", base);
    long all = match_cached(r, spec, "silhouette.gpu", 0.95);
    /* At 100 degrees no cube edge is a crease: the outline alone, without
     * the three edges that meet at the corner facing the camera. */
    snprintf(spec, sizeof spec, "%s:crease=100", base);
    long outline = match_cached(r, spec, "silhouette.gpu", 0.95);
    print_message("cube: %ld pixels at crease=60, %ld at crease=100\n", all,
                  outline);
    assert_true(outline < all);
    /* Three of nine visible edges go, the shortest of them foreshortened:
     * well over a tenth of the pixels. */
    assert_true(outline < 0.9 * all);
}

static void image_matches_cached_on_the_bunny(void **state)
{
    /* Image-space lines differ from edge lines where a silhouette edge
     * lies behind a nearer surface by less than the depth threshold, and
     * by a pixel where the two round differently: measured about 98%
     * both ways. */
    match_cached(*state, "model=bunny:shade=none:faces=off:size=256x256:"
                         "camera=orbit", "silhouette.image", 0.95);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gpu_codes_give_each_drawn_edge_to_one_face),
        cmocka_unit_test(gpu_rule_finds_the_exact_silhouettes_and_creases),
        cmocka_unit_test(gpu_draws_the_sphere_silhouette_ring),
        cmocka_unit_test(gpu_matches_cached_on_the_sphere_and_the_bunny),
        cmocka_unit_test(gpu_draws_the_cube_creases_by_threshold),
        cmocka_unit_test(image_draws_the_sphere_silhouette_ring),
        cmocka_unit_test(image_matches_cached_on_the_bunny),
        /* Last: switching backends recreates the context. */
        cmocka_unit_test(both_draw_the_sphere_silhouette_ring_on_osmesa),
    };
    return cmocka_run_group_tests(tests, gl_test_group_setup,
                                  gl_test_group_teardown);
}
