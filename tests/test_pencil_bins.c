/*
 * The 2004 pencil method's face binning and splitting
 * (algorithms/pencil_bins.h), GL-free.
 *
 * Proves: the pieces of a face add up to its area (relative 1e-6); every
 * piece lies in one band; new vertices lie on band boundaries, on the edge
 * they name; a closed mesh stays closed after splitting (no crack, no
 * T-junction: welding bit-identical positions leaves no border edge);
 * vertices exactly on boundaries make no zero-area piece; one band splits
 * nothing; tones follow the shaders' rule, NaN included; the faces of a cut
 * edge share one new vertex per boundary, and the pieces drawn, vertex by
 * vertex and bit for bit, are those of each face's own copies (copy_cuts).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh.h"
#include "pencil_bins.h"
#include "shapes.h"

static double tri_area(const float *a, const float *b, const float *c)
{
    double u[3], v[3];
    for (int i = 0; i < 3; i++) {
        u[i] = (double)b[i] - a[i];
        v[i] = (double)c[i] - a[i];
    }
    double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2],
           z = u[0] * v[1] - u[1] * v[0];
    return 0.5 * sqrt(x * x + y * y + z * z);
}

static const float *pos_of(const npr_bins *b, const npr_mesh *m, uint32_t i)
{
    return i < b->vertex_count ? m->positions + 3 * (size_t)i
                               : b->new_pos + 3 * (size_t)(i - b->vertex_count);
}

static double tone_of(const npr_bins *b, uint32_t i)
{
    return i < b->vertex_count ? b->tone[i] : b->new_tone[i - b->vertex_count];
}

static double total_area(const npr_bins *b, const npr_mesh *m, double *min)
{
    double sum = 0.0;
    *min = INFINITY;
    for (int k = 0; k < b->levels; k++)
        for (size_t i = 0; i < b->bin_len[k]; i += 3) {
            const uint32_t *t = b->bin[k] + i;
            double a = tri_area(pos_of(b, m, t[0]), pos_of(b, m, t[1]),
                                pos_of(b, m, t[2]));
            sum += a;
            *min = a < *min ? a : *min;
        }
    return sum;
}

static uint64_t rng = 0x9e3779b97f4a7c15ull;
static double uniform(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

/* The smallest height of triangle (a, b, c) over the largest coordinate:
 * a new vertex rounded to float moves off its edge by up to 6e-8 of its
 * coordinates, which changes the pieces' total area by that over the
 * height (pencil_bins.h). */
static double fatness(const float *p)
{
    double area = tri_area(p, p + 3, p + 6), longest = 0.0, big = 0.0;
    for (int e = 0; e < 3; e++) {
        double d = 0.0;
        for (int a = 0; a < 3; a++) {
            double u = (double)p[3 * ((e + 1) % 3) + a] - p[3 * e + a];
            d += u * u;
            big = fabs(p[3 * e + a]) > big ? fabs(p[3 * e + a]) : big;
        }
        longest = sqrt(d) > longest ? sqrt(d) : longest;
    }
    return 2.0 * area / longest / big;
}

/* A one-face mesh with tones t0..t2, so a face's pieces can be checked on
 * their own; no thinner than a tenth of its coordinates. */
static void one_face(npr_mesh *m, npr_bins *b, int levels, const double t[3])
{
    memset(m, 0, sizeof *m);
    m->vertex_count = 3;
    m->face_count = 1;
    m->positions = malloc(9 * sizeof *m->positions);
    m->normals = malloc(9 * sizeof *m->normals);
    m->indices = malloc(3 * sizeof *m->indices);
    assert_true(m->positions && m->normals && m->indices);
    do {
        for (int i = 0; i < 9; i++) {
            m->positions[i] = (float)(2.0 * uniform() - 1.0);
            m->normals[i] = i % 3 == 2 ? 1.0f : 0.0f;
        }
    } while (fatness(m->positions) < 0.1);
    for (uint32_t i = 0; i < 3; i++)
        m->indices[i] = i;
    assert_int_equal(npr_bins_init(b, m, levels), 0);
    for (int i = 0; i < 3; i++)
        b->tone[i] = (float)t[i];
}

/* A tone in [0, 1]; one in three exactly on a boundary of `levels`
 * (npr_bins_boundary, which the float cast here reproduces). */
static double random_tone(int levels)
{
    double t = uniform();
    if (uniform() < 1.0 / 3.0)
        t = (double)(int)(t * levels) / levels;
    return (double)(float)t;
}

static void pieces_keep_area_and_lie_in_one_band(void **unused)
{
    static const int levels[] = {2, 3, 4, 7, 16};
    int split = 0;
    for (int li = 0; li < 5; li++) {
        int L = levels[li];
        for (int trial = 0; trial < 2000; trial++) {
            double t[3] = {random_tone(L), random_tone(L), random_tone(L)};
            npr_mesh m;
            npr_bins b;
            one_face(&m, &b, L, t);
            assert_int_equal(npr_bins_build(&b, &m), 0);
            split += (int)b.split_faces;
            double face = tri_area(m.positions, m.positions + 3,
                                   m.positions + 6), min;
            double sum = total_area(&b, &m, &min);
            assert_true(fabs(sum - face) <= 1e-6 * face);
            /* No sliver: every piece holds a real part of the face. */
            /* No zero-area piece. (Tiny ones are right: a corner a hair
             * above a boundary owns a tiny tip of the face.) */
            assert_true(min > 0.0);
            for (int k = 0; k < L; k++)
                for (size_t i = 0; i < b.bin_len[k]; i += 3) {
                    const uint32_t *tri = b.bin[k] + i;
                    double c = 0.0;
                    double lo = npr_bins_boundary(k, L),
                           hi = npr_bins_boundary(k + 1, L);
                    for (int j = 0; j < 3; j++) {
                        double tj = tone_of(&b, tri[j]);
                        assert_true(tj >= lo && tj <= hi);
                        c += tj / 3.0;
                    }
                    assert_int_equal(npr_bins_band((float)c, L), k);
                }
            npr_bins_free(&b);
            npr_mesh_free(&m);
        }
    }
    assert_true(split > 1000); /* the trials did cut faces */
}

static void new_vertices_lie_on_boundaries_of_their_edges(void **unused)
{
    npr_mesh m;
    assert_int_equal(npr_shape_icosphere(&m, 3), 0);
    assert_int_equal(npr_mesh_vertex_normals(&m), 0);
    npr_bins b;
    assert_int_equal(npr_bins_init(&b, &m, 5), 0);
    npr_bins_tones(&b, &m, (const float[3]){0.36f, 0.48f, 0.8f});
    assert_int_equal(npr_bins_build(&b, &m), 0);
    assert_true(b.new_count > 100);
    for (uint32_t i = 0; i < b.new_count; i++) {
        double c = b.new_tone[i] * 5.0;
        assert_true(fabs(c - floor(c + 0.5)) < 1e-6); /* on k/5 */
        uint32_t e0 = b.new_edge[2 * i], e1 = b.new_edge[2 * i + 1];
        assert_true(e0 < e1 && e1 < m.vertex_count);
        const float *p = b.new_pos + 3 * i, *x0 = m.positions + 3 * e0,
                    *x1 = m.positions + 3 * e1;
        double d01 = 0.0, off = 0.0;
        double s_num = 0.0;
        for (int a = 0; a < 3; a++) {
            double u = (double)x1[a] - x0[a], w = (double)p[a] - x0[a];
            d01 += u * u;
            s_num += u * w;
        }
        double s = s_num / d01;
        for (int a = 0; a < 3; a++) {
            double q = x0[a] + s * ((double)x1[a] - x0[a]) - p[a];
            off += q * q;
        }
        assert_true(sqrt(off) < 1e-6 * sqrt(d01)); /* on the edge */
        assert_true(s > 0.0 && s < 1.0);
        double tone = b.tone[e0] + s * ((double)b.tone[e1] - b.tone[e0]);
        assert_true(fabs(tone - b.new_tone[i]) < 1e-6);
    }
    npr_bins_free(&b);
    npr_mesh_free(&m);
}

/* Welds the pieces by bit-identical positions and counts border and
 * non-manifold edges. */
static void assert_still_closed(const npr_bins *b, const npr_mesh *m)
{
    npr_mesh out = {0};
    out.vertex_count = b->vertex_count + b->new_count;
    size_t n = 0;
    for (int k = 0; k < b->levels; k++)
        n += b->bin_len[k];
    out.face_count = (uint32_t)(n / 3);
    out.positions = malloc((size_t)out.vertex_count * 3 * sizeof(float));
    out.indices = malloc(n * sizeof(uint32_t));
    assert_true(out.positions && out.indices);
    memcpy(out.positions, m->positions,
           (size_t)b->vertex_count * 3 * sizeof(float));
    if (b->new_count)
        memcpy(out.positions + 3 * (size_t)b->vertex_count, b->new_pos,
               (size_t)b->new_count * 3 * sizeof(float));
    n = 0;
    for (int k = 0; k < b->levels; k++) {
        memcpy(out.indices + n, b->bin[k], b->bin_len[k] * sizeof(uint32_t));
        n += b->bin_len[k];
    }
    assert_int_equal(npr_mesh_weld_exact(&out), 0);
    assert_int_equal(npr_mesh_topology(&out), 0);
    assert_int_equal(out.stats.border_edges, 0);
    assert_int_equal(out.stats.nonmanifold_edges, 0);
    assert_true(out.stats.closed);
    assert_true(out.stats.oriented);
    npr_mesh_free(&out);
}

static void closed_mesh_stays_closed_after_splitting(void **unused)
{
    npr_mesh m;
    assert_int_equal(npr_shape_bumpy(&m, 20000), 0);
    assert_int_equal(npr_mesh_vertex_normals(&m), 0);
    assert_int_equal(npr_mesh_topology(&m), 0);
    assert_true(m.stats.closed);
    static const int levels[] = {2, 4, 16};
    for (int li = 0; li < 3; li++) {
        npr_bins b;
        assert_int_equal(npr_bins_init(&b, &m, levels[li]), 0);
        npr_bins_tones(&b, &m, (const float[3]){0.0f, 0.6f, 0.8f});
        assert_int_equal(npr_bins_build(&b, &m), 0);
        assert_true(b.split_faces > 100);
        assert_still_closed(&b, &m);
        npr_bins_free(&b);
    }
    npr_mesh_free(&m);
}

static void tones_on_boundaries_keep_the_mesh_closed_without_slivers(
    void **unused)
{
    npr_mesh m;
    assert_int_equal(npr_shape_icosphere(&m, 3), 0);
    assert_int_equal(npr_mesh_vertex_normals(&m), 0);
    npr_bins b;
    assert_int_equal(npr_bins_init(&b, &m, 4), 0);
    /* Tones quantised to eighths: half of the vertices sit exactly on a
     * boundary of the 4 bands. */
    int on = 0;
    for (uint32_t v = 0; v < m.vertex_count; v++) {
        double t = 0.5 * (1.0 + m.positions[3 * v + 1]);
        b.tone[v] = (float)(floor(t * 8.0 + 0.5) / 8.0);
        on += fmod(b.tone[v] * 4.0, 1.0) == 0.0;
    }
    assert_true(on > (int)m.vertex_count / 5);
    assert_int_equal(npr_bins_build(&b, &m), 0);
    double face_min = INFINITY, min;
    for (uint32_t f = 0; f < m.face_count; f++) {
        const uint32_t *v = m.indices + 3 * f;
        double a = tri_area(m.positions + 3 * v[0], m.positions + 3 * v[1],
                            m.positions + 3 * v[2]);
        face_min = a < face_min ? a : face_min;
    }
    total_area(&b, &m, &min);
    assert_true(min > 1e-3 * face_min);
    assert_still_closed(&b, &m);
    npr_bins_free(&b);
    npr_mesh_free(&m);
}

static void one_band_splits_nothing(void **unused)
{
    npr_mesh m;
    assert_int_equal(npr_shape_icosphere(&m, 2), 0);
    assert_int_equal(npr_mesh_vertex_normals(&m), 0);
    npr_bins b;
    assert_int_equal(npr_bins_init(&b, &m, 1), 0);
    npr_bins_tones(&b, &m, (const float[3]){1.0f, 0.0f, 0.0f});
    assert_int_equal(npr_bins_build(&b, &m), 0);
    assert_int_equal(b.split_faces, 0);
    assert_int_equal(b.new_count, 0);
    assert_int_equal(b.bin_len[0], (size_t)m.face_count * 3);
    assert_memory_equal(b.bin[0], m.indices, b.bin_len[0] * sizeof(uint32_t));
    npr_bins_free(&b);
    npr_mesh_free(&m);
}

static void tones_follow_the_shader_rule(void **unused)
{
    npr_mesh m;
    assert_int_equal(npr_shape_icosphere(&m, 1), 0);
    assert_int_equal(npr_mesh_vertex_normals(&m), 0);
    m.normals[0] = m.normals[1] = m.normals[2] = NAN;
    m.normals[3] = 0.0f, m.normals[4] = 1.0f, m.normals[5] = 0.0f;
    m.normals[6] = 0.0f, m.normals[7] = -1.0f, m.normals[8] = 0.0f;
    m.normals[9] = 1.0f, m.normals[10] = 0.0f, m.normals[11] = 0.0f;
    npr_bins b;
    assert_int_equal(npr_bins_init(&b, &m, 4), 0);
    npr_bins_tones(&b, &m, (const float[3]){0.0f, 1.0f, 0.0f});
    assert_true(b.tone[0] == 0.0f); /* NaN: as the shaders, 0 */
    assert_true(b.tone[1] == 1.0f);
    assert_true(b.tone[2] == 0.0f);
    assert_true(b.tone[3] == 0.5f); /* n.l = 0: exactly a boundary */
    npr_bins_free(&b);
    npr_mesh_free(&m);
}

typedef struct cut_key {
    uint32_t e0, e1;
    float tone;
} cut_key;

static int cut_key_cmp(const void *pa, const void *pb)
{
    const cut_key *a = pa, *b = pb;
    if (a->e0 != b->e0)
        return a->e0 < b->e0 ? -1 : 1;
    if (a->e1 != b->e1)
        return a->e1 < b->e1 ? -1 : 1;
    return (a->tone > b->tone) - (a->tone < b->tone);
}

static const float *nrm_of(const npr_bins *b, const npr_mesh *m, uint32_t i)
{
    return i < b->vertex_count ? m->normals + 3 * (size_t)i
                               : b->new_nrm + 3 * (size_t)(i - b->vertex_count);
}

static void cut_edges_share_their_new_vertices_with_the_same_bits(
    void **unused)
{
    npr_mesh m;
    assert_int_equal(npr_shape_bumpy(&m, 20000), 0);
    assert_int_equal(npr_mesh_vertex_normals(&m), 0);
    static const int levels[] = {2, 5, 16};
    for (int li = 0; li < 3; li++) {
        npr_bins sh, cp;
        assert_int_equal(npr_bins_init(&sh, &m, levels[li]), 0);
        assert_int_equal(npr_bins_init(&cp, &m, levels[li]), 0);
        cp.copy_cuts = 1;
        const float l[3] = {0.36f, 0.48f, 0.8f};
        npr_bins_tones(&sh, &m, l);
        npr_bins_tones(&cp, &m, l);
        assert_int_equal(npr_bins_build(&sh, &m), 0);
        assert_int_equal(npr_bins_build(&cp, &m), 0);
        assert_true(sh.split_faces > 100);
        assert_int_equal(sh.split_faces, cp.split_faces);
        /* A closed mesh's cut edge has two faces: half the copies. */
        assert_int_equal(2 * sh.new_count, cp.new_count);
        /* One new vertex per (edge, boundary): sorted, no two alike. */
        cut_key *key = malloc(((size_t)sh.new_count + 1) * sizeof *key);
        assert_non_null(key);
        for (uint32_t i = 0; i < sh.new_count; i++)
            key[i] = (cut_key){sh.new_edge[2 * i], sh.new_edge[2 * i + 1],
                               sh.new_tone[i]};
        qsort(key, sh.new_count, sizeof *key, cut_key_cmp);
        for (uint32_t i = 1; i < sh.new_count; i++)
            assert_int_not_equal(cut_key_cmp(&key[i - 1], &key[i]), 0);
        free(key);
        /* The same triangles in the same order, their corners' positions,
         * normals and tones bit for bit. */
        for (int k = 0; k < levels[li]; k++) {
            assert_int_equal(sh.bin_len[k], cp.bin_len[k]);
            for (size_t i = 0; i < sh.bin_len[k]; i++) {
                uint32_t a = sh.bin[k][i], c = cp.bin[k][i];
                assert_int_equal(a < sh.vertex_count, c < cp.vertex_count);
                assert_memory_equal(pos_of(&sh, &m, a), pos_of(&cp, &m, c),
                                    3 * sizeof(float));
                assert_memory_equal(nrm_of(&sh, &m, a), nrm_of(&cp, &m, c),
                                    3 * sizeof(float));
                double ta = tone_of(&sh, a), tc = tone_of(&cp, c);
                assert_memory_equal(&ta, &tc, sizeof ta);
            }
        }
        npr_bins_free(&sh);
        npr_bins_free(&cp);
    }
    npr_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pieces_keep_area_and_lie_in_one_band),
        cmocka_unit_test(new_vertices_lie_on_boundaries_of_their_edges),
        cmocka_unit_test(closed_mesh_stays_closed_after_splitting),
        cmocka_unit_test(
            tones_on_boundaries_keep_the_mesh_closed_without_slivers),
        cmocka_unit_test(one_band_splits_nothing),
        cmocka_unit_test(tones_follow_the_shader_rule),
        cmocka_unit_test(
            cut_edges_share_their_new_vertices_with_the_same_bits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
