/*
 * gooch.vertex: the 2004 program's cool-to-warm shading, per vertex and
 * Gouraud-interpolated (Gooch et al. 1998; algorithms/gooch.h).
 */
#include "gooch.h"
#include "gooch_common.h"

static const npr_gooch_impl impl = {npr_gooch_vertex_vs,
                                    npr_gooch_vertex_fs};

const npr_variant npr_variant_gooch_vertex = {
    NPR_GOOCH_VARIANT,
    .name = "gooch.vertex",
    .summary = "cool-to-warm per vertex, Gouraud-interpolated (2004)",
    .impl = &impl,
};
