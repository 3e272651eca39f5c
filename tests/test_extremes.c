/*
 * Numerical extremes through the variants (issue 9), on llvmpipe.
 *
 * Proves: the icosphere scaled by 1e-6 or 1e6 renders as the unit one
 * does, through every shading family and with lines, to within a stated
 * handful of pixels; moved 1e5 away (where floats are 0.0078 apart, so the
 * vertices themselves move by up to 0.4% of the radius before anything is
 * drawn) it stays within a stated tolerance; no variant makes a NaN pixel
 * on any model of the extremes set that loads; levels= and textures= of
 * the pencil variants work at their minimum and maximum.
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

enum { SIZE = 192 };

/* Fraction of pixels where a and b differ by more than 0.1 in a channel
 * (the fail_pct_ref threshold), and the largest difference in bytes. */
static double differing(const unsigned char *a, const unsigned char *b,
                        int *maxdiff)
{
    long bad = 0;
    *maxdiff = 0;
    for (size_t i = 0; i < (size_t)SIZE * SIZE; i++) {
        int worst = 0;
        for (int c = 0; c < 3; c++) {
            int d = abs((int)a[4 * i + c] - (int)b[4 * i + c]);
            worst = d > worst ? d : worst;
        }
        bad += worst > 25;
        *maxdiff = worst > *maxdiff ? worst : *maxdiff;
    }
    return (double)bad / ((double)SIZE * SIZE);
}

static unsigned char *render(npr_runner *r, const char *model,
                             const char *rest)
{
    char spec[512];
    snprintf(spec, sizeof spec, "model=%s:size=%dx%d:camera=orbit:%s", model,
             SIZE, SIZE, rest);
    npr_cell_list l = gl_test_expand(spec);
    unsigned char *px = gl_test_render(r, &l.cells[0], 25);
    npr_cell_list_free(&l);
    return px;
}

/* Each look, and the fraction of its pixels that may differ for `far`:
 * 0.4% of the radius moves band edges and silhouettes by about a pixel;
 * strokes fixed to the surface (space=object) move with the vertices, by
 * a third of a texel here, and thin strokes shifted that much differ by
 * more than 0.1 on many of their pixels. */
static const struct { const char *spec; double far; } looks[] = {
    {"shade=gooch.vertex", 0.03},
    {"shade=cel.pixel", 0.03},
    {"shade=pencil.shader:swap=none", 0.03},
    {"shade=pencil.tam:space=object:swap=none", 0.10},
    {"shade=gooch.vertex:lines=silhouette.cached:color=#ff00ff", 0.03},
    {"faces=off:lines=silhouette.tree:color=#ff00ff", 0.03},
};

static void scaled_and_moved_spheres_look_like_the_unit_one(void **state)
{
    /* Scaling by a power of ten and normalising back leaves the vertices
     * within an ulp: 0.2% of the pixels may differ. */
    static const char *const models[] = {"tiny", "huge", "far"};
    for (size_t li = 0; li < sizeof looks / sizeof looks[0]; li++) {
        unsigned char *unit = render(*state, "icosphere-3", looks[li].spec);
        for (size_t ci = 0; ci < 3; ci++) {
            unsigned char *px = render(*state, models[ci], looks[li].spec);
            int maxdiff;
            double frac = differing(unit, px, &maxdiff);
            print_message("%-5s %-52s %.4f%% of pixels differ by > 0.1, "
                          "max %d\n", models[ci], looks[li].spec,
                          100.0 * frac, maxdiff);
            assert_true(frac <= (ci == 2 ? looks[li].far : 0.002));
            free(px);
        }
        free(unit);
    }
}

static void no_variant_makes_a_nan_pixel_on_the_extremes_set(void **state)
{
    static const char *const models[] = {"slivers", "duplicates", "fan",
                                         "flipped", "tiny", "huge", "far"};
    for (size_t li = 0; li < sizeof looks / sizeof looks[0]; li++)
        for (size_t m = 0; m < sizeof models / sizeof models[0]; m++) {
            char spec[512];
            snprintf(spec, sizeof spec, "model=%s:size=64x64:captures=2:%s",
                     models[m], looks[li].spec);
            npr_cell_result r;
            gl_test_capture(*state, spec, &r);
            assert_true(r.scored.has_nan_pixels);
            if (r.scored.nan_pixels != 0)
                fail_msg("%s: %ld NaN pixels", spec, r.scored.nan_pixels);
        }
}

static void pencil_levels_and_textures_work_at_their_ends(void **state)
{
    static const char *const ends[] = {
        "levels=1:textures=1", "levels=16:textures=1",
        "levels=1:textures=16", "levels=16:textures=16:strokes=64",
    };
    static const char *const variants[] = {"pencil.bins", "pencil.shader",
                                           "pencil.tam"};
    for (size_t v = 0; v < 3; v++)
        for (size_t e = 0; e < 4; e++) {
            char spec[512];
            snprintf(spec, sizeof spec, "model=bunny:size=64x64:captures=2:"
                     "texsize=64:shade=%s:%s", variants[v], ends[e]);
            npr_cell_result r;
            gl_test_capture(*state, spec, &r);
            /* The count ran, over both captures, before its 0 means
             * anything. */
            if (!r.scored.has_nan_pixels || r.captures != 2)
                fail_msg("%s: NaN count %s over %d captures", spec,
                         r.scored.has_nan_pixels ? "ran" : "did not run", r.captures);
            if (r.scored.nan_pixels != 0)
                fail_msg("%s: %ld NaN pixels", spec, r.scored.nan_pixels);
            assert_true(r.scored.has_flicker);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(scaled_and_moved_spheres_look_like_the_unit_one),
        cmocka_unit_test(no_variant_makes_a_nan_pixel_on_the_extremes_set),
        cmocka_unit_test(pencil_levels_and_textures_work_at_their_ends),
    };
    return cmocka_run_group_tests(tests, gl_test_group_setup,
                                  gl_test_group_teardown);
}
