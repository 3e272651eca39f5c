/*
 * Camera paths: where the eye is at each frame. A path is a pure function
 * of the frame number, so the capture pass replays exactly the timed views.
 *
 * The model sits at the world origin inside the unit sphere; the camera
 * moves around it, looking at the origin with +y up, 45 degree vertical
 * field of view. `speed` scales every path's angular rate (1 = one degree
 * of azimuth per frame for orbit).
 */
#ifndef NPR_CAMERA_H
#define NPR_CAMERA_H

#include <stddef.h>

#include <cglm/cglm.h>

/* Order matches the `camera` key's choices; orbit, the zero value, is the
 * default. */
typedef enum npr_camera_path {
    NPR_CAMERA_ORBIT,   /* azimuth turns, 10 degrees up (the 2004 a/d keys) */
    NPR_CAMERA_DOLLY,   /* distance swings between 2.2 and 3.8 (w/s) */
    NPR_CAMERA_ELEVATE, /* elevation swings within +-60 degrees (q/r) */
    NPR_CAMERA_STATIC,  /* one fixed view */
    NPR_CAMERA_TOUR,    /* all three at once, at unrelated rates */
    NPR_CAMERA_COUNT
} npr_camera_path;

#define NPR_CAMERA_CHOICES "orbit|dolly|elevate|static|tour"

typedef struct npr_view {
    mat4 view, proj;
    vec3 eye; /* world space, which is also object space here */
    float distance;
    float near, far; /* the planes proj was built with */
} npr_view;

/* Automatic planes: distance -+ NPR_CAMERA_MARGIN, hugging the unit sphere
 * for depth precision; the closest dolly position (2.2) still leaves the
 * whole sphere inside. */
#define NPR_CAMERA_MARGIN 1.05

/* The camera of `frame` on `path` for a target of the given aspect (w/h),
 * with a perspective projection, or with an orthographic one (ortho != 0)
 * whose view height at the origin equals perspective's, and the automatic
 * near and far planes. */
void npr_camera_eval(npr_camera_path path, double speed, int frame,
                     double aspect, int ortho, npr_view *out);

/* npr_camera_eval with the planes given, in world units from the eye (the
 * near= and far= keys): near or far 0 takes the automatic plane of the
 * frame's distance. The caller makes sure the planes it gets are ordered
 * (npr_camera_planes_check). */
void npr_camera_eval_planes(npr_camera_path path, double speed, int frame,
                            double aspect, int ortho, double near,
                            double far, npr_view *out);

/* The least and greatest eye distance `path` reaches, at any speed. */
void npr_camera_distance_range(npr_camera_path path, double *lo,
                               double *hi);

/* Checks near= and far= (0: automatic) against each other and against
 * the automatic planes of the path's distances. Returns 0, or -1 with a
 * message naming both values. */
int npr_camera_planes_check(npr_camera_path path, double near, double far,
                            char *err, size_t errlen);

/* The smallest depth difference, in world units at eye distance z, that a
 * depth buffer of `bits` bits tells apart with planes near and far:
 * z^2 (far - near) / (far near 2^bits) under perspective, whose window
 * depth far (z - near) / ((far - near) z) changes fastest near the eye,
 * and (far - near) / 2^bits everywhere under ortho, whose depth is
 * linear. */
double npr_camera_depth_step(int ortho, double near, double far, double z,
                             int bits);

#endif
