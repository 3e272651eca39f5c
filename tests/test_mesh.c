/*
 * The CPU mesh passes and model loading, without GL.
 *
 * Proves: the UV sphere's counts, closure, orientation and volume (against
 * the closed-form volume of the inscribed polyhedron); npr_mesh_topology's
 * edge, border, non-manifold, orientation and degenerate-face counts on
 * hand-built meshes; unit, finite vertex normals (also for a vertex only a
 * degenerate face uses); normalisation into the unit sphere; exact welding;
 * that cache optimisation keeps the triangle set; and that npr_model_load
 * reads the bunny with its known counts and fails with the path named on a
 * missing, an empty and a garbage file; and that npr_model_load_memory reads
 * a cube from OBJ text and refuses garbage in every format fuzz/ feeds it.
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
#include <unistd.h>

#include "mesh.h"
#include "model.h"
#include "mesh_test.h"

static const double pi = 3.14159265358979323846;

/* The unit tetrahedron, faces counter-clockwise seen from outside. */
static const float tet_pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
static const uint32_t tet_idx[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

/* Volume of the polyhedron whose vertices are the UV sphere's: each band
 * between two rings is a frustum of a regular S-gon pyramid (its side
 * quads are isosceles trapezoids, hence planar), so by the prismatoid
 * formula its volume is A_S/3 * h * (s1^2 + s1 s2 + s2^2), where A_S =
 * S/2 sin(2 pi/S) is the area of the S-gon of unit circumradius and s1, s2
 * the rings' radii. Derived independently of the mesh's own faces. */
static double uv_polyhedron_volume(int rings, int segments)
{
    double a = 0.5 * segments * sin(2.0 * pi / segments), v = 0.0;
    for (int r = 0; r < rings; r++) {
        double t1 = pi * r / rings, t2 = pi * (r + 1) / rings;
        double s1 = sin(t1), s2 = sin(t2), h = cos(t1) - cos(t2);
        v += a / 3.0 * h * (s1 * s1 + s1 * s2 + s2 * s2);
    }
    return v;
}

static void sphere_has_expected_counts_and_is_closed_oriented(void **st)
{
    (void)st;
    static const int sizes[][2] = {{2, 3}, {8, 16}, {64, 128}};
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        int R = sizes[i][0], S = sizes[i][1];
        npr_mesh m;
        assert_int_equal(npr_mesh_sphere(&m, R, S), 0);
        assert_int_equal(m.vertex_count, (uint32_t)((R - 1) * S + 2));
        assert_int_equal(m.face_count, (uint32_t)(2 * S * (R - 1)));
        assert_int_equal(npr_mesh_topology(&m), 0);
        assert_true(m.stats.closed);
        assert_true(m.stats.oriented);
        assert_int_equal(m.stats.border_edges, 0);
        assert_int_equal(m.stats.nonmanifold_edges, 0);
        assert_int_equal(m.stats.degenerate_faces, 0);
        /* Euler: V - E + F = 2 for a sphere. */
        assert_int_equal((long)m.vertex_count - (long)m.stats.edges +
                             (long)m.face_count, 2);
        for (uint32_t v = 0; v < m.vertex_count; v++) {
            const float *p = &m.positions[3 * v];
            assert_float_equal(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]),
                               1.0, 1e-6);
        }
        npr_mesh_free(&m);
    }
}

static void sphere_volume_is_the_inscribed_polyhedrons(void **st)
{
    (void)st;
    npr_mesh m;
    assert_int_equal(npr_mesh_sphere(&m, 64, 128), 0);
    assert_int_equal(npr_mesh_topology(&m), 0);
    double want = uv_polyhedron_volume(64, 128);
    /* Inscribed in the unit sphere: strictly below its volume, and with
     * this many bands within 0.2% of it. */
    assert_true(m.stats.signed_volume > 0.0);
    assert_true(m.stats.signed_volume < 4.0 / 3.0 * pi);
    assert_true(want > 0.998 * 4.0 / 3.0 * pi);
    /* Float positions, double sum: agreement to 1e-5 relative. */
    assert_float_equal(m.stats.signed_volume, want, 1e-5 * want);
    npr_mesh_free(&m);

    /* Coarse enough for the polyhedron to be far from the sphere. */
    assert_int_equal(npr_mesh_sphere(&m, 4, 6), 0);
    assert_int_equal(npr_mesh_topology(&m), 0);
    want = uv_polyhedron_volume(4, 6);
    assert_float_equal(m.stats.signed_volume, want, 1e-5 * want);
    assert_true(m.stats.signed_volume < 0.8 * 4.0 / 3.0 * pi);
    npr_mesh_free(&m);
}

static void tetrahedron_has_six_edges_closed_oriented(void **st)
{
    (void)st;
    npr_mesh m;
    mesh_from(&m, tet_pos, 4, tet_idx, 4);
    assert_int_equal(npr_mesh_topology(&m), 0);
    assert_int_equal(m.stats.edges, 6);
    assert_int_equal(m.stats.border_edges, 0);
    assert_int_equal(m.stats.nonmanifold_edges, 0);
    assert_int_equal(m.stats.degenerate_faces, 0);
    assert_true(m.stats.closed);
    assert_true(m.stats.oriented);
    assert_float_equal(m.stats.signed_volume, 1.0 / 6.0, 1e-7);
    npr_mesh_free(&m);
}

static void single_triangle_has_three_border_edges_not_closed(void **st)
{
    (void)st;
    npr_mesh m;
    static const uint32_t idx[] = {0, 1, 2};
    mesh_from(&m, tet_pos, 3, idx, 1);
    assert_int_equal(npr_mesh_topology(&m), 0);
    assert_int_equal(m.stats.edges, 3);
    assert_int_equal(m.stats.border_edges, 3);
    assert_int_equal(m.stats.nonmanifold_edges, 0);
    assert_false(m.stats.closed);
    /* No two-face edge disagrees. */
    assert_true(m.stats.oriented);
    npr_mesh_free(&m);
}

static void flipped_face_makes_tetrahedron_not_oriented(void **st)
{
    (void)st;
    uint32_t idx[12];
    memcpy(idx, tet_idx, sizeof idx);
    uint32_t tmp = idx[10]; /* flip face 3: 1,2,3 -> 1,3,2 */
    idx[10] = idx[11];
    idx[11] = tmp;
    npr_mesh m;
    mesh_from(&m, tet_pos, 4, idx, 4);
    assert_int_equal(npr_mesh_topology(&m), 0);
    assert_int_equal(m.stats.edges, 6);
    assert_true(m.stats.closed); /* closure ignores direction */
    assert_false(m.stats.oriented);
    npr_mesh_free(&m);
}

static void three_faces_on_one_edge_count_as_nonmanifold(void **st)
{
    (void)st;
    static const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0,
                                0, -1, 0, 0, 0, 1};
    static const uint32_t idx[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    npr_mesh m;
    mesh_from(&m, pos, 5, idx, 3);
    assert_int_equal(npr_mesh_topology(&m), 0);
    /* Edge 0-1 shared by all three, plus two more edges per face. */
    assert_int_equal(m.stats.edges, 7);
    assert_int_equal(m.stats.nonmanifold_edges, 1);
    assert_int_equal(m.stats.border_edges, 6);
    assert_false(m.stats.closed);
    npr_mesh_free(&m);
}

static void degenerate_faces_are_counted(void **st)
{
    (void)st;
    static const float pos[] = {
        0, 0, 0, 1, 0, 0, 0, 1, 0, /* a proper triangle */
        5, 0, 0, 6, 0, 0,          /* 3, 4: a repeated-index face */
        0, 0, 5, 1, 1, 5, 2, 2, 5, /* 5, 6, 7: collinear, zero area */
    };
    static const uint32_t idx[] = {0, 1, 2, 3, 3, 4, 5, 6, 7};
    npr_mesh m;
    mesh_from(&m, pos, 8, idx, 3);
    assert_int_equal(npr_mesh_topology(&m), 0);
    assert_int_equal(m.stats.degenerate_faces, 2);
    /* The repeated index's zero-length edge is not an edge: 3 + 1 + 3. */
    assert_int_equal(m.stats.edges, 7);
    npr_mesh_free(&m);
}

/* Area-weighted normals of a UV sphere are not exactly radial: the faces
 * around a vertex are not symmetric about it. With band angle D = pi/R,
 * the quads' diagonals tilt every normal by about D^2/6 (3.9e-4 rad at the
 * equator for R = 64), and the unequal areas of the bands above and below
 * (their radii sin(theta -+ D/2)) by about D^2 |cot theta| / 6 more, which
 * reaches 8.2e-3 rad on the rings next to the poles. So: unit everywhere,
 * within 1e-3 of the position at latitudes up to 45 degrees, and within
 * D^2 (1 + |cot theta|) / 4 (the estimate with margin) everywhere; exact at
 * the poles by symmetry. */
static void sphere_vertex_normals_are_unit_and_radial(void **st)
{
    (void)st;
    enum { R = 64, S = 128 };
    const double d = pi / R;
    npr_mesh m;
    assert_int_equal(npr_mesh_sphere(&m, R, S), 0);
    assert_int_equal(npr_mesh_vertex_normals(&m), 0);
    assert_non_null(m.normals);
    double worst_band = 0.0, worst_all = 0.0;
    for (uint32_t v = 0; v < m.vertex_count; v++) {
        const float *n = &m.normals[3 * v], *p = &m.positions[3 * v];
        double len = sqrt((double)n[0] * n[0] + (double)n[1] * n[1] +
                          (double)n[2] * n[2]);
        assert_float_equal(len, 1.0, 1e-6);
        double dot = 0.0, comp = 0.0;
        for (int k = 0; k < 3; k++) {
            dot += (double)n[k] * p[k];
            double e = fabs((double)n[k] - p[k]);
            comp = e > comp ? e : comp;
        }
        double angle = acos(dot < 1.0 ? dot : 1.0);
        double theta = acos(p[1] < 1.0f ? (p[1] > -1.0f ? p[1] : -1.0) : 1.0);
        if (v == 0 || v == m.vertex_count - 1) {
            assert_true(comp < 1e-6); /* the poles */
            continue;
        }
        assert_true(angle <= d * d * (1.0 + fabs(1.0 / tan(theta))) / 4.0);
        worst_all = comp > worst_all ? comp : worst_all;
        if (fabs(p[1]) <= sqrt(0.5) + 1e-6)
            worst_band = comp > worst_band ? comp : worst_band;
    }
    print_message("sphere 64x128: largest |normal - position| component "
                  "%.2e within 45 degrees of the equator, %.2e overall\n",
                  worst_band, worst_all);
    assert_true(worst_band < 1e-3);
    assert_true(worst_all < 1e-2);
    npr_mesh_free(&m);
}

static void vertex_of_only_degenerate_faces_gets_a_finite_unit_normal(
    void **st)
{
    (void)st;
    /* 3 and 4 appear only in the repeated-index face (3, 3, 4); 4 sits at
     * the origin, where no direction from the origin exists. */
    static const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0,
                                2, 0, 0, 0, 0, 0};
    static const uint32_t idx[] = {0, 1, 2, 3, 3, 4};
    npr_mesh m;
    mesh_from(&m, pos, 5, idx, 2);
    assert_int_equal(npr_mesh_vertex_normals(&m), 0);
    for (uint32_t v = 0; v < m.vertex_count; v++) {
        const float *n = &m.normals[3 * v];
        for (int k = 0; k < 3; k++)
            assert_true(isfinite(n[k]));
        assert_float_equal(sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]),
                           1.0, 1e-6);
    }
    /* The proper triangle faces +z; 3 points away from the origin; 4 gets
     * the documented +z. */
    for (uint32_t v = 0; v < 3; v++)
        assert_float_equal(m.normals[3 * v + 2], 1.0, 1e-6);
    assert_float_equal(m.normals[3 * 3 + 0], 1.0, 1e-6);
    assert_float_equal(m.normals[3 * 4 + 2], 1.0, 1e-6);
    npr_mesh_free(&m);
}

static void normalise_maps_box_into_unit_sphere(void **st)
{
    (void)st;
    float pos[8 * 3];
    for (int c = 0; c < 8; c++) {
        pos[3 * c + 0] = (c & 1) ? 12.0f : 10.0f;
        pos[3 * c + 1] = (c & 2) ? 14.0f : 10.0f;
        pos[3 * c + 2] = (c & 4) ? 16.0f : 10.0f;
    }
    static const uint32_t idx[] = {0, 1, 2};
    npr_mesh m;
    mesh_from(&m, pos, 8, idx, 1);
    npr_mesh_normalise(&m);
    /* Centre (11, 12, 13); half-diagonal (1, 2, 3), radius sqrt(14). */
    double r = sqrt(14.0);
    assert_float_equal(m.model_scale, r, 1e-12);
    assert_float_equal(m.model_center[0], 11.0, 1e-12);
    assert_float_equal(m.model_center[1], 12.0, 1e-12);
    assert_float_equal(m.model_center[2], 13.0, 1e-12);
    for (int c = 0; c < 8; c++) {
        const float *p = &m.positions[3 * c];
        /* Every corner is a farthest vertex: all land on the sphere. */
        assert_float_equal(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]),
                           1.0, 1e-6);
        assert_float_equal(p[0], ((c & 1) ? 1.0 : -1.0) / r, 1e-6);
        assert_float_equal(p[1], ((c & 2) ? 2.0 : -2.0) / r, 1e-6);
        assert_float_equal(p[2], ((c & 4) ? 3.0 : -3.0) / r, 1e-6);
    }
    npr_mesh_free(&m);
}

static void weld_exact_merges_duplicated_positions(void **st)
{
    (void)st;
    /* Two triangles sharing the edge (1,0,0)-(0,1,0), each with its own
     * copies of the shared vertices. */
    static const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0,
                                0, 1, 0, 1, 0, 0, 1, 1, 0};
    static const uint32_t idx[] = {0, 1, 2, 3, 4, 5};
    npr_mesh m;
    mesh_from(&m, pos, 6, idx, 2);
    assert_int_equal(npr_mesh_topology(&m), 0);
    assert_int_equal(m.stats.edges, 6); /* unwelded: two separate faces */
    assert_int_equal(npr_mesh_weld_exact(&m), 0);
    assert_int_equal(m.vertex_count, 4);
    assert_int_equal(m.face_count, 2);
    /* The faces now share the edge's two vertices. */
    assert_int_equal(m.indices[1], m.indices[4]);
    assert_int_equal(m.indices[2], m.indices[3]);
    for (int i = 0; i < 6; i++) {
        const float *p = &m.positions[3 * m.indices[i]];
        for (int k = 0; k < 3; k++)
            assert_true(p[k] == pos[3 * idx[i] + k]);
    }
    assert_int_equal(npr_mesh_topology(&m), 0);
    assert_int_equal(m.stats.edges, 5);
    assert_int_equal(m.stats.border_edges, 4);
    assert_true(m.stats.oriented);
    npr_mesh_free(&m);
}

/* A face as its three positions, rotated (keeping the winding) so that the
 * lexicographically smallest comes first. */
typedef struct face_key {
    float p[9];
} face_key;

static int vec_cmp(const float *a, const float *b)
{
    for (int k = 0; k < 3; k++)
        if (a[k] != b[k])
            return a[k] < b[k] ? -1 : 1;
    return 0;
}

static int face_key_cmp(const void *a, const void *b)
{
    const face_key *x = a, *y = b;
    for (int k = 0; k < 9; k++)
        if (x->p[k] != y->p[k])
            return x->p[k] < y->p[k] ? -1 : 1;
    return 0;
}

static face_key *face_keys(const npr_mesh *m)
{
    face_key *keys = malloc(m->face_count * sizeof *keys);
    assert_non_null(keys);
    for (uint32_t f = 0; f < m->face_count; f++) {
        const float *v[3];
        for (int k = 0; k < 3; k++)
            v[k] = &m->positions[3 * m->indices[3 * f + k]];
        int first = 0;
        for (int k = 1; k < 3; k++)
            if (vec_cmp(v[k], v[first]) < 0)
                first = k;
        for (int k = 0; k < 3; k++)
            memcpy(&keys[f].p[3 * k], v[(first + k) % 3], 3 * sizeof(float));
    }
    qsort(keys, m->face_count, sizeof *keys, face_key_cmp);
    return keys;
}

static void optimise_keeps_triangle_set_and_vertex_count(void **st)
{
    (void)st;
    npr_mesh m;
    assert_int_equal(npr_mesh_sphere(&m, 24, 48), 0);
    assert_int_equal(npr_mesh_vertex_normals(&m), 0);
    uint32_t nv = m.vertex_count, nf = m.face_count;
    size_t vbytes = (size_t)nv * 3 * sizeof(float);
    size_t ibytes = (size_t)nf * 3 * sizeof(uint32_t);
    face_key *before = face_keys(&m);
    float *pos0 = malloc(vbytes), *nrm0 = malloc(vbytes);
    uint32_t *idx0 = malloc(ibytes);
    assert_non_null(pos0);
    assert_non_null(nrm0);
    assert_non_null(idx0);
    memcpy(pos0, m.positions, vbytes);
    memcpy(nrm0, m.normals, vbytes);
    memcpy(idx0, m.indices, ibytes);

    assert_int_equal(npr_mesh_optimise(&m), 0);
    assert_int_equal(m.vertex_count, nv);
    assert_int_equal(m.face_count, nf);
    /* It did reorder (else the comparison below proves nothing). */
    assert_true(memcmp(idx0, m.indices, ibytes) != 0);
    assert_true(memcmp(pos0, m.positions, vbytes) != 0);
    face_key *after = face_keys(&m);
    for (uint32_t f = 0; f < nf; f++)
        assert_int_equal(face_key_cmp(&before[f], &after[f]), 0);
    /* Normals travelled with their positions (the sphere's positions are
     * distinct, so each identifies its old vertex). */
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t u = 0;
        while (u < nv && vec_cmp(&pos0[3 * u], &m.positions[3 * v]) != 0)
            u++;
        assert_true(u < nv);
        assert_int_equal(vec_cmp(&nrm0[3 * u], &m.normals[3 * v]), 0);
    }
    assert_int_equal(npr_mesh_topology(&m), 0);
    assert_true(m.stats.closed);
    assert_true(m.stats.oriented);
    free(before);
    free(after);
    free(pos0);
    free(nrm0);
    free(idx0);
    npr_mesh_free(&m);
}

static void optimise_overdraw_keeps_triangle_set_and_reorders(void **st)
{
    (void)st;
    npr_mesh a, b;
    assert_int_equal(npr_mesh_sphere(&a, 24, 48), 0);
    assert_int_equal(npr_mesh_sphere(&b, 24, 48), 0);
    face_key *before = face_keys(&a);
    assert_int_equal(npr_mesh_optimise(&a), 0);
    /* threshold 3: let the overdraw pass move clusters freely */
    assert_int_equal(npr_mesh_optimise_overdraw(&b, 3.0f), 0);
    assert_int_equal(b.vertex_count, a.vertex_count);
    assert_int_equal(b.face_count, a.face_count);
    size_t ibytes = (size_t)a.face_count * 3 * sizeof(uint32_t);
    /* Not the cache order (else the check below proves nothing new). */
    assert_true(memcmp(a.indices, b.indices, ibytes) != 0);
    face_key *after = face_keys(&b);
    for (uint32_t f = 0; f < b.face_count; f++)
        assert_int_equal(face_key_cmp(&before[f], &after[f]), 0);
    assert_int_equal(npr_mesh_topology(&b), 0);
    assert_true(b.stats.closed);
    assert_true(b.stats.oriented);
    /* Empty input is a no-op. */
    npr_mesh e;
    memset(&e, 0, sizeof e);
    assert_int_equal(npr_mesh_optimise_overdraw(&e, 1.05f), 0);
    free(before);
    free(after);
    npr_mesh_free(&a);
    npr_mesh_free(&b);
}

static void model_load_bunny_has_known_counts_closed_oriented(void **st)
{
    (void)st;
    npr_mesh m;
    char err[1024];
    int rc = npr_model_load("bunny", &m, err, sizeof err);
    if (rc != 0)
        fail_msg("%s", err);
    assert_int_equal(npr_mesh_topology(&m), 0);
    assert_int_equal(m.vertex_count, 34835);
    assert_int_equal(m.face_count, 69666);
    assert_int_equal(m.stats.components, 1);
    assert_int_equal(m.stats.degenerate_faces, 0);
    assert_true(m.stats.closed);
    assert_true(m.stats.oriented);
    assert_int_equal(m.stats.border_edges, 0);
    assert_int_equal(m.stats.nonmanifold_edges, 0);
    /* Closed genus-0 surface: E = 3F/2 and V - E + F = 2. */
    assert_int_equal(m.stats.edges, 69666 / 2 * 3);
    assert_true(m.stats.signed_volume > 0.0);
    /* Normalised: inside the unit sphere, touching it. */
    double rmax = 0.0;
    for (uint32_t v = 0; v < m.vertex_count; v++) {
        const float *p = &m.positions[3 * v];
        double r = sqrt((double)p[0] * p[0] + (double)p[1] * p[1] +
                        (double)p[2] * p[2]);
        rmax = r > rmax ? r : rmax;
    }
    assert_float_equal(rmax, 1.0, 1e-6);
    assert_true(m.model_scale > 0.0);
    npr_mesh_free(&m);
}

/* A fresh directory under /tmp, removed (with the files the test wrote) by
 * remove_tmp. */
static void make_tmp(char *dir, size_t n)
{
    snprintf(dir, n, "/tmp/npr_test_mesh_XXXXXX");
    assert_non_null(mkdtemp(dir));
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static void expect_load_fails_naming(const char *path)
{
    npr_mesh m;
    char err[1024] = "";
    assert_int_equal(npr_model_load(path, &m, err, sizeof err), -1);
    print_message("%s\n", err);
    assert_non_null(strstr(err, path));
    /* Nothing leaks: the mesh is left empty. */
    assert_null(m.positions);
    assert_null(m.indices);
    assert_int_equal(m.vertex_count, 0);
}

static void model_load_missing_empty_garbage_fail_naming_the_path(void **st)
{
    (void)st;
    char dir[64], missing[128], empty[128], garbage[128];
    make_tmp(dir, sizeof dir);
    snprintf(missing, sizeof missing, "%s/missing.obj", dir);
    snprintf(empty, sizeof empty, "%s/empty.obj", dir);
    snprintf(garbage, sizeof garbage, "%s/garbage.obj", dir);
    write_file(empty, "");
    write_file(garbage, "\x7f\x01\x02 this is not a mesh }{ ##\n\xff\xfe\n"
                        "f 1 2 x\nqq 9 9 9\n");

    expect_load_fails_naming(missing);
    expect_load_fails_naming(empty);
    expect_load_fails_naming(garbage);

    unlink(empty);
    unlink(garbage);
    assert_int_equal(rmdir(dir), 0);
}

/* The unit cube as OBJ text: 8 corners, 6 quads wound counter-clockwise
 * seen from outside (assimp triangulates them). */
static const char cube_obj[] =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";

static void model_load_memory_reads_cube_obj_and_rejects_garbage(void **st)
{
    (void)st;
    npr_mesh m;
    char err[1024] = "";
    if (npr_model_load_memory(cube_obj, sizeof cube_obj - 1, "obj", &m, err,
                              sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(npr_mesh_topology(&m), 0);
    assert_int_equal(m.vertex_count, 8);
    assert_int_equal(m.face_count, 12);
    assert_int_equal(m.stats.edges, 18);
    assert_true(m.stats.closed);
    assert_true(m.stats.oriented);
    assert_true(m.stats.signed_volume > 0.0);
    assert_float_equal(m.model_scale, sqrt(3.0) / 2.0, 1e-6);
    assert_float_equal(m.model_center[0], 0.5, 1e-6);
    assert_string_equal(m.source, "memory");
    npr_mesh_free(&m);

    static const char garbage[] = "\x7f\x01 not a mesh }{\nf 1 2 x\n";
    const char *hints[] = {"obj", "ply", "off", "stl"};
    for (int i = 0; i < 4; i++) {
        err[0] = '\0';
        assert_int_equal(npr_model_load_memory(garbage, sizeof garbage - 1,
                                               hints[i], &m, err, sizeof err),
                         -1);
        print_message("%s\n", err);
        assert_non_null(strstr(err, "bytes of"));
        assert_non_null(strstr(err, hints[i]));
        assert_null(m.positions);
        assert_null(m.indices);
    }
    assert_int_equal(npr_model_load_memory(cube_obj, 0, "obj", &m, err,
                                           sizeof err),
                     -1);
    assert_non_null(strstr(err, "empty"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sphere_has_expected_counts_and_is_closed_oriented),
        cmocka_unit_test(sphere_volume_is_the_inscribed_polyhedrons),
        cmocka_unit_test(tetrahedron_has_six_edges_closed_oriented),
        cmocka_unit_test(single_triangle_has_three_border_edges_not_closed),
        cmocka_unit_test(flipped_face_makes_tetrahedron_not_oriented),
        cmocka_unit_test(three_faces_on_one_edge_count_as_nonmanifold),
        cmocka_unit_test(degenerate_faces_are_counted),
        cmocka_unit_test(sphere_vertex_normals_are_unit_and_radial),
        cmocka_unit_test(
            vertex_of_only_degenerate_faces_gets_a_finite_unit_normal),
        cmocka_unit_test(normalise_maps_box_into_unit_sphere),
        cmocka_unit_test(weld_exact_merges_duplicated_positions),
        cmocka_unit_test(optimise_keeps_triangle_set_and_vertex_count),
        cmocka_unit_test(optimise_overdraw_keeps_triangle_set_and_reorders),
        cmocka_unit_test(model_load_bunny_has_known_counts_closed_oriented),
        cmocka_unit_test(
            model_load_missing_empty_garbage_fail_naming_the_path),
        cmocka_unit_test(model_load_memory_reads_cube_obj_and_rejects_garbage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
