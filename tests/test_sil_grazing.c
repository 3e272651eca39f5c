/*
 * Grazing views (issue 9, numerical extremes): how often the single-
 * precision silhouette test (npr_sil_test_f) and the double one
 * (npr_sil_test_d) disagree, and that precision=double removes it.
 *
 * Proves: an eye exactly in the planes of axis-aligned faces (a terraced
 * heightfield, the cube) makes every edge of those faces a silhouette in
 * both precisions, and the two agree on every edge of the mesh; over
 * random views of a sphere, a bumpy sphere and the bunny the float test
 * never disagrees with the double; at eyes rounded into a face's plane
 * and 1 ulp either side it disagrees on at least GRAZING_FLOOR of the
 * grazed faces' edges, at each of the three, on every mesh (the rates are
 * printed and asserted). The bunny is glmark2-data's
 * (/usr/share/glmark2/models/bunny.obj, which harness/setup.sh installs):
 * without it the tests fail, naming the file. And silhouette.cached and
 * silhouette.perframe with precision=double find npr_sil_exact's edge set
 * on every one of those views, where with precision=float they do not.
 * The last needs a GL context (the variants' setup uploads line buffers);
 * the rest is GL-free.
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

#include "gl_test.h"
#include "mesh.h"
#include "model.h"
#include "shapes.h"
#include "silhouette.h"

/* The least fraction of the grazed faces' edges on which float and double
 * must disagree, at each kind of grazing eye on each mesh. Measured: 0.29
 * to 0.32 in the plane, 0.15 to 0.20 an ulp either side. */
#define GRAZING_FLOOR 0.05

typedef struct edged {
    npr_mesh m;
    npr_adjacency a;
    float *fn;
    npr_sil_mesh s;
    uint32_t *fe; /* 3 per face: its TESTED or FLIPPED edges, or NO_FACE */
} edged;

static void edged_build(edged *e)
{
    e->fn = malloc(((size_t)e->m.face_count * 3 + 1) * sizeof *e->fn);
    e->fe = malloc(((size_t)e->m.face_count * 3 + 1) * sizeof *e->fe);
    assert_true(e->fn && e->fe);
    npr_mesh_face_normals(&e->m, e->fn);
    assert_int_equal(npr_adjacency_build(&e->m, &e->a), 0);
    assert_int_equal(npr_sil_mesh_build(&e->m, &e->a, e->fn, &e->s), 0);
    for (size_t i = 0; i < (size_t)e->m.face_count * 3; i++)
        e->fe[i] = NPR_NO_FACE;
    for (uint32_t k = 0; k < e->a.edge_count; k++) {
        if (e->s.cls[k] != NPR_EDGE_TESTED && e->s.cls[k] != NPR_EDGE_FLIPPED)
            continue;
        for (int j = 0; j < 2; j++) {
            uint32_t *slot = &e->fe[3 * (size_t)e->s.faces[2 * k + j]];
            int i = 0;
            while (i < 3 && slot[i] != NPR_NO_FACE)
                i++;
            if (i < 3)
                slot[i] = k;
        }
    }
}

static void edged_free(edged *e)
{
    npr_sil_mesh_free(&e->s);
    npr_adjacency_free(&e->a);
    npr_mesh_free(&e->m);
    free(e->fn);
    free(e->fe);
}

static int test_d(const edged *e, uint32_t k, const float eye[3], int ortho)
{
    npr_sil_view v;
    npr_sil_view_set(&v, eye, ortho);
    return npr_sil_test_d(&e->s, k, &v);
}

/* Edges where the two precisions disagree, over the whole mesh. */
static uint32_t disagreements(const edged *e, const float eye[3], int ortho)
{
    npr_sil_view v;
    npr_sil_view_set(&v, eye, ortho);
    uint32_t n = 0;
    for (uint32_t k = 0; k < e->a.edge_count; k++)
        n += npr_sil_test_f(&e->s, k, eye, ortho) !=
             npr_sil_test_d(&e->s, k, &v);
    return n;
}

/* A fixed generator, so that the views are the same on every run. */
static double uniform(uint64_t *state)
{
    *state = *state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*state >> 11) * (1.0 / 9007199254740992.0);
}

/* The test's meshes: a UV sphere, a bumpy sphere of ~10k faces and the
 * bunny. Fails the test when one cannot be made or loaded. */
enum { MESH_COUNT = 3 };
#define BUNNY_FILE "/usr/share/glmark2/models/bunny.obj"
static void mesh_make(int which, npr_mesh *m, const char **name)
{
    char err[512];
    switch (which) {
    case 0:
        *name = "uv-sphere";
        assert_int_equal(npr_shape_uv_sphere(m, 32, 64), 0);
        break;
    case 1:
        *name = "bumpy-10k";
        assert_int_equal(npr_shape_bumpy(m, 10000), 0);
        break;
    default:
        *name = "bunny";
        if (npr_model_load("bunny", m, err, sizeof err) != 0)
            fail_msg("the bunny, " BUNNY_FILE " (Debian's glmark2-data, "
                     "which harness/setup.sh installs), did not load: %s",
                     err);
        break;
    }
}

/* Views that graze faces: for every stride-th face, an eye 3 units from
 * it along the face's plane, rounded to float (in the plane to within
 * rounding), and that eye moved by 1 ulp either way along the axis the
 * plane is steepest to. eyes: 9 floats per face taken (rounded, below,
 * above); returns how many faces were taken and their indices in `faces`.
 */
static uint32_t grazing_eyes(const edged *e, uint32_t stride, float *eyes,
                             uint32_t *faces)
{
    const npr_mesh *m = &e->m;
    uint32_t n = 0;
    for (uint32_t f = 0; f < m->face_count; f += stride) {
        const double *nd = &e->s.normals_d[3 * f];
        if (nd[0] == 0.0 && nd[1] == 0.0 && nd[2] == 0.0)
            continue;
        double p[3][3], g[3], u[3], len = 0.0;
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                p[j][k] = m->positions[3 * m->indices[3 * f + j] + k];
        for (int k = 0; k < 3; k++) {
            g[k] = (p[0][k] + p[1][k] + p[2][k]) / 3.0;
            u[k] = p[1][k] - p[0][k];
            len += u[k] * u[k];
        }
        int axis = 0;
        for (int k = 1; k < 3; k++)
            if (fabs(nd[k]) > fabs(nd[axis]))
                axis = k;
        float *out = &eyes[9 * n];
        for (int k = 0; k < 3; k++)
            out[k] = (float)(g[k] + 3.0 * u[k] / sqrt(len));
        memcpy(out + 3, out, 3 * sizeof *out);
        memcpy(out + 6, out, 3 * sizeof *out);
        out[3 + axis] = nextafterf(out[axis], -INFINITY);
        out[6 + axis] = nextafterf(out[axis], INFINITY);
        faces[n++] = f;
    }
    return n;
}

static void random_eye(uint64_t *rng, float eye[3], int ortho)
{
    double z = 2.0 * uniform(rng) - 1.0, t = 6.283185307179586 * uniform(rng);
    double r = ortho ? 1.0 : 1.5 + 6.5 * uniform(rng);
    double s = sqrt(1.0 - z * z);
    eye[0] = (float)(r * s * cos(t));
    eye[1] = (float)(r * s * sin(t));
    eye[2] = (float)(r * z);
}

static void float_and_double_disagree_only_at_grazing_eyes(void **state)
{
    (void)state;
    for (int which = 0; which < MESH_COUNT; which++) {
        edged e = {0};
        const char *name;
        mesh_make(which, &e.m, &name);
        edged_build(&e);
        /* Random views, perspective and orthographic. */
        uint64_t rng = 9;
        double wrong = 0.0, tried = 0.0;
        for (int i = 0; i < 250; i++) {
            float eye[3];
            int ortho = i >= 200;
            random_eye(&rng, eye, ortho);
            wrong += disagreements(&e, eye, ortho);
            tried += e.s.tested;
        }
        double random_rate = wrong / tried;
        /* Grazing views: the grazed face's own edges, and the mesh's. */
        uint32_t stride = e.m.face_count / 300 + 1;
        float *eyes = malloc(((size_t)e.m.face_count / stride + 1) * 9 *
                             sizeof *eyes);
        uint32_t *faces = malloc(((size_t)e.m.face_count / stride + 1) *
                                 sizeof *faces);
        assert_true(eyes && faces);
        uint32_t nf = grazing_eyes(&e, stride, eyes, faces);
        assert_true(nf >= 100);
        for (int which_eye = 0; which_eye < 3; which_eye++) {
            double own = 0.0, own_tried = 0.0, all = 0.0;
            for (uint32_t i = 0; i < nf; i++) {
                const float *eye = &eyes[9 * i + 3 * which_eye];
                for (int j = 0; j < 3; j++) {
                    uint32_t k = e.fe[3 * (size_t)faces[i] + j];
                    if (k == NPR_NO_FACE)
                        continue;
                    own += npr_sil_test_f(&e.s, k, eye, 0) !=
                           test_d(&e, k, eye, 0);
                    own_tried++;
                }
                all += disagreements(&e, eye, 0);
            }
            static const char *const what[3] = {"in the plane (rounded)",
                                                "1 ulp below", "1 ulp above"};
            print_message("%-9s grazing, %-22s: %.4f of the grazed faces' "
                          "edges disagree, %.2e of all tested edges "
                          "(%u views)\n",
                          name, what[which_eye], own / own_tried,
                          all / ((double)nf * e.s.tested), nf);
            /* The grazed faces' edges are some of the mesh's. */
            assert_true(own_tried > 0.0);
            assert_true(own <= all);
            if (own / own_tried < GRAZING_FLOOR)
                fail_msg("%s, %s: float and double disagree on %.4f of the "
                         "grazed faces' edges, less than %.2f", name,
                         what[which_eye], own / own_tried, GRAZING_FLOOR);
        }
        print_message("%-9s random views: %.2e of tested edges disagree "
                      "(%.0f edge tests)\n", name, random_rate, tried);
        /* Away from grazing the precisions agree on every edge (measured:
         * none in 31 million edge tests over the three meshes). */
        assert_true(tried > 0.0);
        if (wrong != 0.0)
            fail_msg("%s: %.0f float/double disagreements over %.0f edge "
                     "tests at random views", name, wrong, tried);
        free(eyes);
        free(faces);
        edged_free(&e);
    }
}

/* A heightfield on a grid whose heights are on a 1/8 grid: where a
 * triangle's three corners share a height it is flat, with the normal
 * (0, 0, +-1) in float and double alike. */
static void terraces(npr_mesh *m)
{
    assert_int_equal(npr_shape_grid(m, 48, 48), 0);
    for (uint32_t v = 0; v < m->vertex_count; v++) {
        float *p = &m->positions[3 * v];
        double h = 0.4 * sin(3.0 * p[0]) * cos(2.0 * p[1]);
        p[2] = roundf((float)h * 8.0f) / 8.0f;
    }
}

static int flat_at(const npr_mesh *m, uint32_t f, float *z)
{
    const uint32_t *i = &m->indices[3 * f];
    *z = m->positions[3 * i[0] + 2];
    return m->positions[3 * i[1] + 2] == *z && m->positions[3 * i[2] + 2] == *z;
}

static void eye_exactly_in_a_face_plane_agrees_and_draws_its_edges(void **st)
{
    (void)st;
    edged e = {0};
    terraces(&e.m);
    edged_build(&e);
    uint64_t rng = 5;
    uint32_t flat_edges = 0, views = 0;
    for (int level = -3; level <= 3; level++) {
        float z0 = (float)level / 8.0f;
        for (int i = 0; i < 20; i++) {
            int ortho = i >= 15;
            float eye[3];
            double t = 6.283185307179586 * uniform(&rng);
            if (ortho) { /* a direction in the plane z = 0 */
                eye[0] = (float)cos(t);
                eye[1] = (float)sin(t);
                eye[2] = 0.0f;
            } else {
                eye[0] = (float)(3.0 * cos(t));
                eye[1] = (float)(3.0 * sin(t));
                eye[2] = z0;
            }
            views++;
            assert_int_equal(disagreements(&e, eye, ortho), 0);
            for (uint32_t f = 0; f < e.m.face_count; f++) {
                float z;
                if (!flat_at(&e.m, f, &z) || (!ortho && z != z0))
                    continue;
                for (int j = 0; j < 3; j++) {
                    uint32_t k = e.fe[3 * (size_t)f + j];
                    if (k == NPR_NO_FACE)
                        continue;
                    assert_int_equal(npr_sil_test_f(&e.s, k, eye, ortho), 1);
                    assert_int_equal(test_d(&e, k, eye, ortho), 1);
                    flat_edges++;
                }
            }
        }
    }
    /* The terraces exist: thousands of edge-on edges were checked. */
    print_message("terraces: %u edge-on edges over %u views, all drawn in "
                  "both precisions\n", flat_edges, views);
    assert_true(flat_edges > 1000);
    edged_free(&e);
}

/* The variant `line` of spec's cell, set up on e's mesh in the cell's GL
 * context, run at `count` eyes; returns on how many its edge set is not
 * npr_sil_exact's. */
static uint32_t variant_misses(npr_runner *r, const char *spec,
                               const edged *e, const float *eyes,
                               uint32_t count)
{
    npr_cell_list l = gl_test_expand(spec);
    const npr_cell *c = &l.cells[0];
    const npr_variant *v = c->variant[NPR_KIND_LINES];
    npr_cell_result res;
    npr_cell_ctx *x = gl_test_open(r, c, &res);
    npr_scene scene = {.variant = v, .mesh = &e->m, .face_normals = e->fn,
                       .adjacency = &e->a,
                       .params = c->params[NPR_KIND_LINES],
                       .width = 64, .height = 64};
    void *vs;
    char err[512];
    if (v->setup(&scene, &vs, err, sizeof err) != 0)
        fail_msg("%s: %s", spec, err);
    uint32_t *truth = malloc(((size_t)e->a.edge_count + 1) * sizeof *truth);
    uint8_t *mark = calloc((size_t)e->a.edge_count + 1, 1);
    assert_true(truth && mark);
    uint32_t misses = 0;
    for (uint32_t i = 0; i < count; i++) {
        npr_frame f;
        memset(&f, 0, sizeof f);
        f.index = (int)i;
        memcpy(f.eye, &eyes[3 * i], 3 * sizeof(float));
        v->cpu(vs, &f);
        npr_line_report rep;
        memset(&rep, 0, sizeof rep);
        v->report(vs, &rep);
        npr_sil_view view;
        npr_sil_view_set(&view, f.eye, 0);
        uint32_t n = npr_sil_exact(&e->s, &view, truth);
        int same = rep.count == n;
        for (uint32_t k = 0; k < rep.count; k++) {
            assert_true(rep.edges[k] < e->a.edge_count);
            assert_int_equal(mark[rep.edges[k]], 0); /* no repeats */
            mark[rep.edges[k]] = 1;
        }
        for (uint32_t k = 0; k < n; k++)
            same &= mark[truth[k]];
        for (uint32_t k = 0; k < rep.count; k++)
            mark[rep.edges[k]] = 0;
        misses += !same;
    }
    free(truth);
    free(mark);
    v->teardown(vs);
    npr_cell_close(x);
    npr_cell_list_free(&l);
    return misses;
}

static void precision_double_finds_the_exact_edges_at_grazing_eyes(void **st)
{
    static const char *const lines[] = {"silhouette.cached",
                                        "silhouette.perframe"};
    for (int which = 0; which < MESH_COUNT; which++) {
        edged e = {0};
        const char *name;
        mesh_make(which, &e.m, &name);
        edged_build(&e);
        uint32_t stride = e.m.face_count / 300 + 1;
        size_t room = (size_t)e.m.face_count / stride + 1;
        float *eyes = malloc((room * 9 + 3 * 50) * sizeof *eyes);
        uint32_t *faces = malloc(room * sizeof *faces);
        assert_true(eyes && faces);
        uint32_t nf = grazing_eyes(&e, stride, eyes, faces);
        uint64_t rng = 11; /* and some ordinary views after them */
        for (uint32_t i = 0; i < 50; i++)
            random_eye(&rng, &eyes[9 * (size_t)nf + 3 * i], 0);
        uint32_t views = 3 * nf + 50;
        for (int li = 0; li < 2; li++) {
            char spec[256];
            uint32_t miss[2];
            for (int dbl = 0; dbl < 2; dbl++) {
                snprintf(spec, sizeof spec,
                         "model=sphere:size=64x64:shade=none:lines=%s:"
                         "precision=%s:captures=0",
                         lines[li], dbl ? "double" : "float");
                miss[dbl] = variant_misses(*st, spec, &e, eyes, views);
            }
            print_message("%-9s %-19s views whose edge set is not exact's: "
                          "float %u, double %u of %u\n",
                          name, lines[li], miss[0], miss[1], views);
            assert_int_equal(miss[1], 0);
            /* The views graze: float gets some of them wrong. */
            assert_true(miss[0] > 0);
        }
        free(eyes);
        free(faces);
        edged_free(&e);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(float_and_double_disagree_only_at_grazing_eyes),
        cmocka_unit_test(
            eye_exactly_in_a_face_plane_agrees_and_draws_its_edges),
        cmocka_unit_test(
            precision_double_finds_the_exact_edges_at_grazing_eyes),
    };
    return cmocka_run_group_tests(tests, gl_test_group_setup,
                                  gl_test_group_teardown);
}
