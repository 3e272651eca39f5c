#include "camera.h"

#include <math.h>
#include <stdio.h>

void npr_camera_eval(npr_camera_path path, double speed, int frame,
                     double aspect, int ortho, npr_view *out)
{
    npr_camera_eval_planes(path, speed, frame, aspect, ortho, 0.0, 0.0, out);
}

void npr_camera_eval_planes(npr_camera_path path, double speed, int frame,
                            double aspect, int ortho, double near_key,
                            double far_key, npr_view *out)
{
    const double deg = 3.14159265358979323846 / 180.0;
    double t = speed * frame; /* degrees of the path's main motion */
    double azimuth = 30.0, elevation = 10.0, distance = 3.0;

    switch (path) {
    case NPR_CAMERA_ORBIT:
        azimuth = t;
        break;
    case NPR_CAMERA_DOLLY:
        distance = 3.0 + 0.8 * sin(2.0 * t * deg);
        break;
    case NPR_CAMERA_ELEVATE:
        elevation = 60.0 * sin(t * deg);
        break;
    case NPR_CAMERA_STATIC:
        break;
    case NPR_CAMERA_TOUR:
        azimuth = t;
        elevation = 30.0 * sin(0.37 * t * deg);
        distance = 3.0 + 0.5 * sin(0.23 * t * deg);
        break;
    default:
        break;
    }
    double ce = cos(elevation * deg), se = sin(elevation * deg);
    vec3 eye = {(float)(distance * ce * sin(azimuth * deg)),
                (float)(distance * se),
                (float)(distance * ce * cos(azimuth * deg))};
    glm_lookat(eye, (vec3){0.0f, 0.0f, 0.0f}, (vec3){0.0f, 1.0f, 0.0f},
               out->view);
    float near = (float)(near_key > 0.0 ? near_key
                                        : distance - NPR_CAMERA_MARGIN);
    float far = (float)(far_key > 0.0 ? far_key
                                      : distance + NPR_CAMERA_MARGIN);
    if (ortho) {
        float half = (float)(distance * tan(22.5 * deg));
        glm_ortho(-half * (float)aspect, half * (float)aspect, -half, half,
                  near, far, out->proj);
    } else {
        glm_perspective(45.0f * (float)deg, (float)aspect, near, far,
                        out->proj);
    }
    glm_vec3_copy(eye, out->eye);
    out->distance = (float)distance;
    out->near = near;
    out->far = far;
}

/* The bounds of the swings in npr_camera_eval_planes. */
void npr_camera_distance_range(npr_camera_path path, double *lo, double *hi)
{
    switch (path) {
    case NPR_CAMERA_DOLLY:
        *lo = 3.0 - 0.8;
        *hi = 3.0 + 0.8;
        break;
    case NPR_CAMERA_TOUR:
        *lo = 3.0 - 0.5;
        *hi = 3.0 + 0.5;
        break;
    default:
        *lo = *hi = 3.0;
        break;
    }
}

int npr_camera_planes_check(npr_camera_path path, double near, double far,
                            char *err, size_t errlen)
{
    double lo, hi;
    npr_camera_distance_range(path, &lo, &hi);
    /* With one plane automatic, the other must clear it at every distance
     * of the path: the automatic far is nearest at the path's least
     * distance, the automatic near farthest at its greatest. */
    double n = near > 0.0 ? near : hi - NPR_CAMERA_MARGIN;
    double f = far > 0.0 ? far : lo + NPR_CAMERA_MARGIN;
    if (f > n && (float)f > (float)n)
        return 0;
    char nt[48], ft[48];
    if (near > 0.0)
        snprintf(nt, sizeof nt, "%g", near);
    else
        snprintf(nt, sizeof nt, "0 (automatic, up to %g)", n);
    if (far > 0.0)
        snprintf(ft, sizeof ft, "%g", far);
    else
        snprintf(ft, sizeof ft, "0 (automatic, from %g)", f);
    snprintf(err, errlen, "near=%s and far=%s: the far plane must lie beyond "
             "the near one (set far= greater than near=, or 0 for automatic)",
             nt, ft);
    return -1;
}

double npr_camera_depth_step(int ortho, double near, double far, double z,
                             int bits)
{
    double units = ldexp(1.0, bits);
    if (ortho)
        return (far - near) / units;
    return z * z * (far - near) / (far * near * units);
}
