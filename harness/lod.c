#include "lod.h"

#include <math.h>

double npr_lod_level_error(int k)
{
    if (k >= NPR_LOD_FULL)
        return 0.0;
    return NPR_LOD_COARSEST * pow(2.0, -0.5 * k);
}

int npr_lod_level_for(double relative)
{
    if (!(relative > 0.0))
        return NPR_LOD_FULL;
    int k = (int)ceil(2.0 * log2(NPR_LOD_COARSEST / relative));
    if (k < 0)
        k = 0;
    /* log2 may round either way at a level's exact error: settle on the
     * coarsest level that holds. */
    while (k < NPR_LOD_FULL && npr_lod_level_error(k) > relative)
        k++;
    while (k > 0 && npr_lod_level_error(k - 1) <= relative)
        k--;
    return k;
}

double npr_lod_pixel_units(int ortho, double distance, int height)
{
    const double tan_half = tan(22.5 * 3.14159265358979323846 / 180.0);
    /* The nearest point of the unit sphere lies distance - 1 away; an eye
     * inside it (never, with the paths' distances) is held at a hundredth
     * of a unit, where the near plane would cut anyway. */
    double z = ortho ? distance : fmax(distance - 1.0, 0.01);
    return 2.0 * z * tan_half / height;
}

int npr_lod_level_at(const npr_lod_rule *r, double distance)
{
    double px = npr_lod_pixel_units(r->ortho, distance, r->height);
    return npr_lod_level_for(r->lod_px * px / r->extent);
}

double npr_lod_level_px(const npr_lod_rule *r, int k, double distance)
{
    double px = npr_lod_pixel_units(r->ortho, distance, r->height);
    return npr_lod_level_error(k) * r->extent / px;
}

int npr_lod_path_step(const npr_lod_rule *r, int current, double distance)
{
    int ideal = npr_lod_level_at(r, distance);
    if (current < 0 || ideal > current)
        return ideal;
    npr_lod_rule strict = *r;
    strict.lod_px = r->lod_px / NPR_LOD_HYSTERESIS;
    int coarser = npr_lod_level_at(&strict, distance);
    return coarser < current ? coarser : current;
}
