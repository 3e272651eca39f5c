/*
 * The similarity fit of space=anchored (pencil_anchor.h), after Breslav,
 * Szerszen, Markosian, Barla and Thollot, "Dynamic 2D Patterns for
 * Shading 3D Scenes" (SIGGRAPH 2007). The closed form is that of the 2-D
 * Procrustes fit.
 */
#include "pencil_anchor.h"

#include <math.h>
#include <stddef.h>

uint32_t npr_anchor_sample_count(uint32_t vertex_count)
{
    return vertex_count < NPR_ANCHOR_SAMPLES ? vertex_count
                                             : NPR_ANCHOR_SAMPLES;
}

void npr_anchor_samples(uint32_t vertex_count, uint32_t n, uint32_t *out)
{
    for (uint32_t i = 0; i < n; i++)
        out[i] = (uint32_t)((uint64_t)i * vertex_count / n);
}

/* Window position of object point x under mvp, or 0 when it is behind
 * the eye or off the image. */
static int project(const float m[16], const float *x, int w, int h,
                   double out[2])
{
    double c[4];
    for (int r = 0; r < 4; r++)
        c[r] = (double)m[r] * x[0] + (double)m[4 + r] * x[1] +
               (double)m[8 + r] * x[2] + m[12 + r];
    if (!(c[3] > 0.0))
        return 0;
    double nx = c[0] / c[3], ny = c[1] / c[3];
    if (fabs(nx) > 1.0 || fabs(ny) > 1.0)
        return 0;
    out[0] = (0.5 * nx + 0.5) * w;
    out[1] = (0.5 * ny + 0.5) * h;
    return 1;
}

/* How squarely the surface at x faces the eye: the cosine of the angle
 * between its normal and the direction to the eye (> 0: front facing). */
static double facing(const float *x, const float *n, const float eye[3],
                     int ortho)
{
    double d = 0.0, len = 0.0;
    for (int a = 0; a < 3; a++) {
        double v = ortho ? eye[a] : (double)eye[a] - x[a];
        d += (double)n[a] * v;
        len += v * v;
    }
    return len > 0.0 ? d / sqrt(len) : 0.0;
}

int npr_anchor_fit(const npr_mesh *m, const uint32_t *samples,
                   uint32_t count, const npr_anchor_view *prev,
                   const npr_anchor_view *cur, double a[2], double b[2])
{
    double sw = 0.0, sz[2] = {0, 0}, sv[2] = {0, 0};
    double zz = 0.0, vz[2] = {0, 0};
    uint32_t n = 0;
    /* Sums about the first point seen keep the one pass well
     * conditioned. */
    double z0[2] = {0, 0}, v0[2] = {0, 0};
    for (uint32_t i = 0; i < count; i++) {
        const float *x = m->positions + 3 * (size_t)samples[i];
        const float *nr = m->normals + 3 * (size_t)samples[i];
        double z[2], v[2];
        double c = facing(x, nr, cur->eye, cur->ortho);
        if (!(c > 0.0) || !(facing(x, nr, prev->eye, prev->ortho) > 0.0) ||
            !project(prev->mvp, x, prev->width, prev->height, z) ||
            !project(cur->mvp, x, cur->width, cur->height, v))
            continue;
        if (n == 0) {
            z0[0] = z[0], z0[1] = z[1];
            v0[0] = v[0], v0[1] = v[1];
        }
        z[0] -= z0[0], z[1] -= z0[1];
        v[0] -= v0[0], v[1] -= v0[1];
        sw += c;
        sz[0] += c * z[0], sz[1] += c * z[1];
        sv[0] += c * v[0], sv[1] += c * v[1];
        zz += c * (z[0] * z[0] + z[1] * z[1]);
        /* v * conj(z) */
        vz[0] += c * (v[0] * z[0] + v[1] * z[1]);
        vz[1] += c * (v[1] * z[0] - v[0] * z[1]);
        n++;
    }
    if (n < NPR_ANCHOR_MIN_SAMPLES)
        return 0;
    double mz[2] = {sz[0] / sw, sz[1] / sw}, mv[2] = {sv[0] / sw, sv[1] / sw};
    double var = zz - sw * (mz[0] * mz[0] + mz[1] * mz[1]);
    double cov[2] = {vz[0] - sw * (mv[0] * mz[0] + mv[1] * mz[1]),
                     vz[1] - sw * (mv[1] * mz[0] - mv[0] * mz[1])};
    if (!(var > 0.0))
        return 0;
    a[0] = cov[0] / var;
    a[1] = cov[1] / var;
    /* b = mean(v) - a mean(z), back in window coordinates. */
    double cz[2] = {mz[0] + z0[0], mz[1] + z0[1]};
    double cv[2] = {mv[0] + v0[0], mv[1] + v0[1]};
    b[0] = cv[0] - (a[0] * cz[0] - a[1] * cz[1]);
    b[1] = cv[1] - (a[0] * cz[1] + a[1] * cz[0]);
    return 1;
}

void npr_anchor_compose(double acc_a[2], double acc_b[2], const double a[2],
                        const double b[2])
{
    double A[2] = {acc_a[0], acc_a[1]};
    double B[2] = {acc_b[0], acc_b[1]};
    acc_a[0] = a[0] * A[0] - a[1] * A[1];
    acc_a[1] = a[0] * A[1] + a[1] * A[0];
    acc_b[0] = a[0] * B[0] - a[1] * B[1] + b[0];
    acc_b[1] = a[0] * B[1] + a[1] * B[0] + b[1];
}
