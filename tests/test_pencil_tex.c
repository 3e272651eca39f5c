/*
 * Stroke textures for pencil shading (algorithms/pencil_tex.h), GL-free.
 *
 * Proves: stroke counts start at `strokes`, fall strictly and end at 1 or
 * more; with no jitter each section of a 2004 texture holds one straight
 * stroke, and jitter moves a line by at most jitter * h / 2 (and does move
 * it); darker bands have more ink, band by band, for 1 to 16 bands, in the
 * 2004 textures and at every mip level of the tonal art map; every level
 * of the map lands within 1/255 of its target tone, at sizes 8 to 4096
 * and one that is not a power of two; the map's bands nest texel by texel
 * at every level; the same seed gives the same bytes and another seed or
 * variant others; both kinds tile with no seam; the extremes (8 and 4096
 * texels, 1 and 16 bands, jitter 0 and 1) give sane textures; hairline
 * strokes stop at the stroke cap, lighter than the target, and still nest.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pencil_tex.h"

/* The pencil variant's defaults. */
static npr_pencil_tex_params defaults(int levels)
{
    return (npr_pencil_tex_params){.size = 256, .levels = levels,
                                   .strokes = 48, .jitter = 0.3f,
                                   .width = 1.5f, .seed = 1};
}

static const int band_counts[] = {1, 2, 4, 8, 16};

/* A tonal art map's storage: levels * mips buffers. */
typedef struct tam {
    int levels, mips, size;
    unsigned char **lv;
} tam;

static int side(const tam *t, int m) { return t->size >> m; }

static size_t texels(const tam *t, int m)
{
    return (size_t)side(t, m) * side(t, m);
}

static const unsigned char *level_of(const tam *t, int k, int m)
{
    return t->lv[k * t->mips + m];
}

static tam tam_build(const npr_pencil_tex_params *p, int variant)
{
    tam t = {p->levels, npr_tam_mip_count(p->size), p->size, NULL};
    t.lv = calloc((size_t)t.levels * t.mips, sizeof *t.lv);
    assert_non_null(t.lv);
    for (int k = 0; k < t.levels; k++)
        for (int m = 0; m < t.mips; m++) {
            t.lv[k * t.mips + m] = malloc(texels(&t, m));
            assert_non_null(t.lv[k * t.mips + m]);
        }
    assert_int_equal(npr_tam_build(p, variant, t.lv), 0);
    return t;
}

static void tam_free(tam *t)
{
    for (int i = 0; i < t->levels * t->mips; i++)
        free(t->lv[i]);
    free(t->lv);
}

static double tam_mean(const tam *t, int k, int m)
{
    return npr_pencil_mean(level_of(t, k, m), texels(t, m));
}

static unsigned char *texture(const npr_pencil_tex_params *p, int k,
                              int variant)
{
    unsigned char *out = malloc((size_t)p->size * p->size);
    assert_non_null(out);
    npr_pencil_texture(p, k, variant, out);
    return out;
}

static double texture_mean(const npr_pencil_tex_params *p, int k,
                           int variant)
{
    unsigned char *t = texture(p, k, variant);
    double mean = npr_pencil_mean(t, (size_t)p->size * p->size);
    free(t);
    return mean;
}

static void stroke_counts_fall_strictly_from_strokes_to_at_least_one(
    void **state)
{
    static const int strokes[] = {0, 48, 100, 4096}; /* 0: = levels */
    for (int levels = 1; levels <= NPR_PENCIL_MAX_LEVELS; levels++)
        for (int i = 0; i < 4; i++) {
            npr_pencil_tex_params p = defaults(levels);
            p.strokes = strokes[i] ? strokes[i] : levels;
            if (p.strokes < levels)
                continue;
            assert_int_equal(npr_pencil_stroke_count(&p, 0), p.strokes);
            for (int k = 1; k < levels; k++)
                assert_true(npr_pencil_stroke_count(&p, k) <
                            npr_pencil_stroke_count(&p, k - 1));
            assert_true(npr_pencil_stroke_count(&p, levels - 1) >= 1);
        }
    npr_pencil_tex_params p = defaults(4);
    const int expect[] = {48, 36, 24, 12};
    for (int k = 0; k < 4; k++)
        assert_int_equal(npr_pencil_stroke_count(&p, k), expect[k]);
    p = defaults(16);
    assert_int_equal(npr_pencil_stroke_count(&p, 15), 3);
}

/* The runs of ink (bytes below 255) round column x, counted where they
 * start. */
static int ink_runs(const unsigned char *t, int size, int x)
{
    int runs = 0;
    for (int y = 0; y < size; y++) {
        int above = (y + size - 1) % size;
        runs += t[(size_t)y * size + x] < 255 &&
                t[(size_t)above * size + x] == 255;
    }
    return runs;
}

/* The darkest row of column x among rows [lo, hi), the first of a tie. */
static int darkest_row(const unsigned char *t, int size, int x, int lo,
                       int hi)
{
    int best = lo;
    for (int y = lo; y < hi; y++)
        if (t[(size_t)y * size + x] < t[(size_t)best * size + x])
            best = y;
    return best;
}

static void without_jitter_each_section_holds_one_straight_stroke(
    void **state)
{
    npr_pencil_tex_params p = defaults(4);
    p.jitter = 0.0f;
    for (int k = 0; k < p.levels; k++) {
        int n = npr_pencil_stroke_count(&p, k);
        double h = (double)p.size / n;
        unsigned char *t = texture(&p, k, 0);
        for (int x = 0; x < p.size; x++) {
            assert_int_equal(ink_runs(t, p.size, x), n);
            for (int i = 0; i < n; i++) {
                int lo = (int)ceil(i * h), hi = (int)ceil((i + 1) * h);
                assert_int_equal(darkest_row(t, p.size, x, lo, hi),
                                 darkest_row(t, p.size, 0, lo, hi));
            }
        }
        free(t);
    }
}

static void jitter_moves_a_line_by_at_most_jitter_times_half_a_section(
    void **state)
{
    /* Four sections of 64 rows: lines far enough apart to tell. */
    npr_pencil_tex_params p = defaults(1);
    p.strokes = 4;
    const double h = 64.0;
    const float jitters[] = {0.0f, 0.5f, 1.0f};
    for (int j = 0; j < 3; j++) {
        p.jitter = jitters[j];
        for (int variant = 0; variant < 3; variant++) {
            unsigned char *t = texture(&p, 0, variant);
            for (int i = 0; i < 4; i++) {
                double centre = (i + 0.5) * h, most = 0.0;
                for (int x = 0; x < p.size; x++) {
                    int y = darkest_row(t, p.size, x, (int)(i * h),
                                        (int)((i + 1) * h));
                    double off = fabs(y + 0.5 - centre);
                    /* A texel of slack: the darkest row is the one nearest
                     * the line's centre. */
                    assert_true(off <= p.jitter * h / 2 + 1.0);
                    most = fmax(most, off);
                }
                /* The wobble's three sines, weighted 0.5, 0.3 and 0.2, have
                 * an rms of 0.44, so its peak is at least that. */
                assert_true(most >= 0.4 * p.jitter * h / 2 - 1.0);
            }
            free(t);
        }
    }
}

static void darker_bands_have_more_ink_in_the_2004_textures(void **state)
{
    for (size_t i = 0; i < sizeof band_counts / sizeof *band_counts; i++) {
        npr_pencil_tex_params p = defaults(band_counts[i]);
        for (int variant = 0; variant < 3; variant++) {
            double prev = 0.0;
            for (int k = 0; k < p.levels; k++) {
                double mean = texture_mean(&p, k, variant);
                if (!(mean > prev && mean < 1.0))
                    fail_msg("%d bands, variant %d: band %d mean %g after "
                             "%g", p.levels, variant, k, mean, prev);
                prev = mean;
            }
        }
    }
}

static void darker_bands_have_more_ink_at_every_level_of_the_tam(void **st)
{
    for (size_t i = 0; i < sizeof band_counts / sizeof *band_counts; i++) {
        npr_pencil_tex_params p = defaults(band_counts[i]);
        for (int variant = 0; variant < 3; variant++) {
            tam t = tam_build(&p, variant);
            for (int m = 0; m < t.mips; m++)
                for (int k = 1; k < t.levels; k++)
                    if (!(tam_mean(&t, k, m) > tam_mean(&t, k - 1, m)))
                        fail_msg("%d bands, variant %d, level %d: band %d "
                                 "mean %g, band %d %g", p.levels, variant, m,
                                 k, tam_mean(&t, k, m), k - 1,
                                 tam_mean(&t, k - 1, m));
            tam_free(&t);
        }
    }
}

static void tam_targets_are_band_middles_between_ink_and_paper(void **st)
{
    assert_float_equal(npr_tam_target(0, 1), 0.575, 1e-12);
    assert_float_equal(npr_tam_target(0, 4), 0.15 + 0.85 / 8, 1e-12);
    assert_float_equal(npr_tam_target(3, 4), 0.15 + 0.85 * 7 / 8, 1e-12);
    assert_float_equal(npr_tam_target(15, 16), 1 - 0.85 / 32, 1e-12);
    assert_int_equal(npr_tam_mip_count(8), 1);
    assert_int_equal(npr_tam_mip_count(15), 1);
    assert_int_equal(npr_tam_mip_count(16), 2);
    assert_int_equal(npr_tam_mip_count(256), 6);
    assert_int_equal(npr_tam_mip_count(300), 6); /* 300 .. 9 */
    assert_int_equal(npr_tam_mip_count(4096), 10);
}

/* Every level of t within tol of its target, unless the cap stopped it. */
static void assert_on_target(const tam *t, double tol, const char *what)
{
    for (int k = 0; k < t->levels; k++)
        for (int m = 0; m < t->mips; m++) {
            double mean = tam_mean(t, k, m);
            double target = npr_tam_target(k, t->levels);
            if (fabs(mean - target) > tol)
                fail_msg("%s, size %d, %d bands: band %d level %d mean %g, "
                         "target %g", what, t->size, t->levels, k, m, mean,
                         target);
        }
}

static void every_tam_level_lands_within_a_byte_of_its_target(void **st)
{
    static const int sizes[] = {8, 64, 256, 300};
    for (int s = 0; s < 4; s++)
        for (size_t i = 0; i < sizeof band_counts / sizeof *band_counts;
             i++) {
            npr_pencil_tex_params p = defaults(band_counts[i]);
            p.size = sizes[s];
            tam t = tam_build(&p, 2);
            assert_on_target(&t, 1.0 / 255, "defaults");
            tam_free(&t);
        }
    /* Thin and thick strokes land too. */
    const float widths[] = {0.25f, 4.0f};
    for (int i = 0; i < 2; i++) {
        npr_pencil_tex_params p = defaults(8);
        p.width = widths[i];
        tam t = tam_build(&p, 0);
        assert_on_target(&t, 1.0 / 255, "width");
        tam_free(&t);
    }
}

/* Band k has all the ink of band k + 1: no texel lighter, at any level. */
static void assert_nested(const tam *t)
{
    for (int k = 0; k + 1 < t->levels; k++)
        for (int m = 0; m < t->mips; m++) {
            const unsigned char *dark = level_of(t, k, m);
            const unsigned char *light = level_of(t, k + 1, m);
            for (size_t i = 0; i < texels(t, m); i++)
                if (dark[i] > light[i])
                    fail_msg("size %d: band %d level %d texel %zu is %d, "
                             "band %d's %d", t->size, k, m, i, dark[i],
                             k + 1, light[i]);
        }
}

static void tam_bands_nest_texel_by_texel_at_every_level(void **state)
{
    static const int sizes[] = {64, 256, 300};
    for (int s = 0; s < 3; s++)
        for (int levels = 2; levels <= 16; levels *= 2) {
            npr_pencil_tex_params p = defaults(levels);
            p.size = sizes[s];
            tam t = tam_build(&p, 1);
            assert_nested(&t);
            tam_free(&t);
        }
}

static void the_same_seed_gives_the_same_bytes_and_others_differ(void **st)
{
    npr_pencil_tex_params p = defaults(4), q = p;
    q.seed = 2;
    size_t n = (size_t)p.size * p.size;
    for (int k = 0; k < p.levels; k++) {
        unsigned char *a = texture(&p, k, 0), *b = texture(&p, k, 0);
        unsigned char *c = texture(&q, k, 0), *d = texture(&p, k, 1);
        assert_memory_equal(a, b, n);
        assert_memory_not_equal(a, c, n);
        assert_memory_not_equal(a, d, n);
        free(a);
        free(b);
        free(c);
        free(d);
    }
    tam a = tam_build(&p, 0), b = tam_build(&p, 0);
    tam c = tam_build(&q, 0), d = tam_build(&p, 1);
    for (int k = 0; k < a.levels; k++)
        for (int m = 0; m < a.mips; m++) {
            size_t len = texels(&a, m);
            assert_memory_equal(level_of(&a, k, m), level_of(&b, k, m), len);
            assert_memory_not_equal(level_of(&a, k, m), level_of(&c, k, m),
                                    len);
            assert_memory_not_equal(level_of(&a, k, m), level_of(&d, k, m),
                                    len);
        }
    tam_free(&a);
    tam_free(&b);
    tam_free(&c);
    tam_free(&d);
}

/* Mean absolute difference between columns (rows where `rows`) a and b. */
static double line_diff(const unsigned char *t, int size, int rows, int a,
                        int b)
{
    double sum = 0.0;
    for (int i = 0; i < size; i++) {
        size_t ia = rows ? (size_t)a * size + i : (size_t)i * size + a;
        size_t ib = rows ? (size_t)b * size + i : (size_t)i * size + b;
        sum += abs(t[ia] - t[ib]);
    }
    return sum / size;
}

/* The seam, last line against the first, is no outlier among neighbouring
 * lines inside: within 1.25 times the most they differ, both ways. Along
 * the strokes (columns of horizontal hatching, `smooth`) neighbours
 * differ little, so a stroke cut or shifted at the seam stands out: there
 * it must also be within twice their mean. Across the strokes a single
 * pair of lines varies too much for that (a stroke's edge between them or
 * not), so that way only the outlier test holds. */
static void assert_tiles(const unsigned char *t, int size, int smooth,
                         const char *what)
{
    for (int rows = 0; rows < 2; rows++) {
        double mean = 0.0, most = 0.0;
        for (int a = 0; a + 1 < size; a++) {
            double d = line_diff(t, size, rows, a, a + 1);
            mean += d;
            most = fmax(most, d);
        }
        mean /= size - 1;
        double seam = line_diff(t, size, rows, size - 1, 0);
        if (!(seam <= 1.25 * most) || (smooth && !rows && !(seam <= 2 * mean)))
            fail_msg("%s, size %d, %s: seam %g, neighbours inside %g on "
                     "average, %g at most", what, size,
                     rows ? "rows" : "columns", seam, mean, most);
    }
}

static void both_kinds_of_texture_tile_without_a_seam(void **state)
{
    const float jitters[] = {0.3f, 1.0f};
    for (int j = 0; j < 2; j++) {
        npr_pencil_tex_params p = defaults(4);
        p.jitter = jitters[j];
        for (int k = 0; k < p.levels; k++) {
            unsigned char *t = texture(&p, k, 3);
            assert_tiles(t, p.size, 1, "2004 texture");
            free(t);
        }
    }
    npr_pencil_tex_params p = defaults(4);
    tam t = tam_build(&p, 3);
    for (int k = 0; k < t.levels; k++) /* bands 2 and 3: no cross-hatching */
        for (int m = 0; m + 2 < t.mips; m++) /* 32 lines and more */
            assert_tiles(level_of(&t, k, m), side(&t, m), k >= 2, "tam");
    tam_free(&t);
}

/* Means in [0, 1], some ink in every band of a 2004 texture, none lighter
 * than a lighter band's (dense strokes on few texels saturate to 0). */
static void assert_sane_textures(const npr_pencil_tex_params *p)
{
    double prev = 0.0;
    for (int k = 0; k < p->levels; k++) {
        double mean = texture_mean(p, k, 0);
        assert_true(mean >= prev && mean < 1.0);
        prev = mean;
    }
    tam t = tam_build(p, 0);
    assert_on_target(&t, 1.0 / 255, "extreme");
    assert_nested(&t);
    tam_free(&t);
}

static void extreme_sizes_bands_and_jitters_give_sane_textures(void **st)
{
    const int sizes[] = {8, 256}, levels[] = {1, 16};
    const float jitters[] = {0.0f, 1.0f};
    for (int s = 0; s < 2; s++)
        for (int l = 0; l < 2; l++)
            for (int j = 0; j < 2; j++) {
                npr_pencil_tex_params p = defaults(levels[l]);
                p.size = sizes[s];
                p.jitter = jitters[j];
                assert_sane_textures(&p);
            }
    npr_pencil_tex_params p = defaults(1); /* one band, to keep it fast */
    p.size = NPR_PENCIL_MAX_SIZE;
    p.jitter = 1.0f;
    assert_sane_textures(&p);
}

static void hairline_strokes_stop_at_the_cap_lighter_and_nested(void **st)
{
    /* 1/200 texel: the darkest tone would take about 3.6 s / w = 11500
     * strokes at 16 texels, the cap is 64 + 16 s * 16 = 4160. */
    npr_pencil_tex_params p = defaults(2);
    p.size = 16;
    p.width = 0.005f;
    tam t = tam_build(&p, 0);
    int short_of_target = 0;
    for (int k = 0; k < t.levels; k++)
        for (int m = 0; m < t.mips; m++) {
            double mean = tam_mean(&t, k, m);
            double target = npr_tam_target(k, t.levels);
            assert_true(mean >= target - 1.0 / 255 && mean <= 1.0);
            short_of_target += mean > target + 0.01;
        }
    assert_true(short_of_target > 0);
    assert_nested(&t);
    tam_free(&t);
}

static void mean_counts_bytes_and_nothing_is_bare_paper(void **state)
{
    const unsigned char t[4] = {0, 255, 255, 0};
    assert_float_equal(npr_pencil_mean(t, 4), 0.5, 1e-12);
    assert_float_equal(npr_pencil_mean(t, 1), 0.0, 1e-12);
    assert_float_equal(npr_pencil_mean(t + 1, 2), 1.0, 1e-12);
    assert_float_equal(npr_pencil_mean(NULL, 0), 1.0, 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(
            stroke_counts_fall_strictly_from_strokes_to_at_least_one),
        cmocka_unit_test(without_jitter_each_section_holds_one_straight_stroke),
        cmocka_unit_test(
            jitter_moves_a_line_by_at_most_jitter_times_half_a_section),
        cmocka_unit_test(darker_bands_have_more_ink_in_the_2004_textures),
        cmocka_unit_test(darker_bands_have_more_ink_at_every_level_of_the_tam),
        cmocka_unit_test(tam_targets_are_band_middles_between_ink_and_paper),
        cmocka_unit_test(every_tam_level_lands_within_a_byte_of_its_target),
        cmocka_unit_test(tam_bands_nest_texel_by_texel_at_every_level),
        cmocka_unit_test(the_same_seed_gives_the_same_bytes_and_others_differ),
        cmocka_unit_test(both_kinds_of_texture_tile_without_a_seam),
        cmocka_unit_test(extreme_sizes_bands_and_jitters_give_sane_textures),
        cmocka_unit_test(hairline_strokes_stop_at_the_cap_lighter_and_nested),
        cmocka_unit_test(mean_counts_bytes_and_nothing_is_bare_paper),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
