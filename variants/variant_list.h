/*
 * Every variant, one line each, in the order `nprbench list` shows them:
 * X(id) for the const npr_variant npr_variant_<id> that variants/<id>.c
 * defines (the test.* variants share variants/test_variants.c, but for
 * test.pencil_2004, in its own file). No include
 * guard: variants/registry.c and tests/test_registry.c include it with
 * their own X.
 */
X(gooch_vertex)
X(gooch_pixel)
X(cel_texture)
X(cel_pixel)
X(pencil_bins)
X(pencil_shader)
X(pencil_tam)
X(glsl)
X(silhouette_perframe)
X(silhouette_cached)
X(silhouette_randomized)
X(silhouette_tree)
X(silhouette_exact)
X(silhouette_gpu)
X(silhouette_image)
X(suggestive_cpu)
X(suggestive_exact)
X(suggestive_coherent)
X(suggestive_gpu)
X(suggestive_image)
X(ridges_cached)
X(ridges_perframe)
X(ridges_exact)
X(ridges_gpu)
X(apparent_cpu)
X(apparent_exact)
X(apparent_gpu)
/* The closed-form truths that ref=analytic scores line families by. */
X(suggestive_truth)
X(ridges_truth)
X(apparent_truth)
/* For the harness's own tests (variants/test_variants.c). */
X(test_screen)
X(test_surface)
X(test_random)
X(test_nan)
X(test_crash)
X(test_triangle)
X(test_busy)
X(test_spin)
X(test_segments)
X(test_pencil_2004)
