/*
 * silhouette.randomized: Markosian, Kowalski, Trychin, Bourdev, Goldstein
 * and Hughes 1997, "Real-time nonphotorealistic rendering", section 3, as
 * the jot library does it (algorithms/silhouette_random.h): last frame's
 * silhouettes are tested again, about factor * sqrt(n) random edges are
 * tested, and the silhouette chains are walked from every hit; two
 * additions beyond the paper (on by default, `band=0:descent=0` turns them
 * off) walk from lost edges towards the silhouette and through edges seen
 * nearly edge-on, for the small loops noisy meshes keep making. Fast on
 * large meshes and not exact: loops that nothing reaches are missed, which
 * line_recall measures. Random choices come from (seed, frame), and the
 * search starts afresh at every jump along the path, so the capture pass
 * replays the timed frames' choices. Borders and creases are
 * found once.
 */
#include <stdio.h>

#include "silhouette_common.h"
#include "silhouette_random.h"

static const npr_param_def params[] = {
    NPR_SIL_COMMON_PARAMS,
    {"factor", NPR_PARAM_FLOAT, "2", 0.01, 1000, NULL,
     "random edges tested per frame, as a multiple of the square root of "
     "the testable edges (Markosian et al.: about 2)"},
    {"band", NPR_PARAM_FLOAT, "0.5", 0, 100, NULL,
     "walk on through edges seen nearly edge-on: |cos| below band times "
     "the mesh's mean normal turn (0: off, the paper's walk)"},
    {"descent", NPR_PARAM_INT, "8", 0, 1000, NULL,
     "vertices walked from each of last frame's lost edges towards the "
     "silhouette (0: off)"},
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

static void random_free(void *p) { npr_sil_random_destroy(p); }

static int setup(const npr_scene *scene, void **state, char *err,
                 size_t errlen)
{
    const npr_variant *v = scene->variant;
    npr_sil_state *s;
    if (npr_sil_setup(scene, 1, &s, err, errlen) != 0)
        return -1;
    s->algo = npr_sil_random_create(
        &s->sm, npr_variant_param(v, scene->params, "factor")->f,
        scene->seed);
    s->algo_free = random_free;
    if (!s->algo) {
        snprintf(err, errlen, "%s: out of memory", v->name);
        npr_sil_teardown(s);
        return -1;
    }
    npr_sil_random_set_band(s->algo,
                            npr_variant_param(v, scene->params, "band")->f);
    npr_sil_random_set_descent(
        s->algo, (int)npr_variant_param(v, scene->params, "descent")->i);
    *state = s;
    return 0;
}

static void cpu(void *state, const npr_frame *f)
{
    npr_sil_state *s = state;
    uint32_t tested = 0, ne = s->adj->edge_count;
    /* A jump along the path (each repetition and the capture pass start
     * again at frame 0) makes last frame's edges meaningless: start
     * afresh, so that a replay of frames from 0 makes the timed frames'
     * choices. With capture_stride > 1 every captured frame starts
     * afresh. */
    if (f->index != s->last_frame + 1)
        npr_sil_random_reset(s->algo);
    s->last_frame = f->index;
    s->found_count = npr_sil_random_find(s->algo, f->eye, f->ortho, f->index,
                                         s->found, &tested);
    s->tested = ne ? (double)tested / ne : 0.0;
    s->dirty = 1;
}

const npr_variant npr_variant_silhouette_randomized = {
    .name = "silhouette.randomized",
    NPR_SIL_CPU_VARIANT,
    .summary = "last frame's silhouettes, random samples and chain walks "
               "(fast, not exact)",
    .cite = "Markosian et al. 1997, SIGGRAPH",
    .params = params,
    .needs = NPR_SIL_NEEDS | NPR_NEED_CREASES,
    .setup = setup,
    .cpu = cpu,
};
