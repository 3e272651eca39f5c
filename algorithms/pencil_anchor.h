/*
 * The similarity fit of pencil's space=anchored, after Breslav, Szerszen,
 * Markosian, Barla and Thollot, "Dynamic 2D Patterns for Shading 3D
 * Scenes" (SIGGRAPH 2007): the pattern stays flat on the screen, but
 * moves by the 2-D similarity (rotation, uniform scale, translation)
 * that best fits, by least squares, how sample points of the surface
 * moved on the screen since the last frame; the frame-to-frame fits are
 * composed. GL-free.
 *
 * Similarities are complex numbers as pairs: w = a z + b, for a window
 * position z = (x, y) as x + i y. When to restart the composition (frame
 * 0, a jump back along the path) is the caller's (variants/
 * pencil_common.c).
 */
#ifndef NPR_PENCIL_ANCHOR_H
#define NPR_PENCIL_ANCHOR_H

#include <stdint.h>

#include "mesh.h"

/* Sample points of the fit: up to NPR_ANCHOR_SAMPLES vertices, evenly
 * spread through the vertex order (which meshoptimizer keeps spatially
 * coherent, so they spread over the surface too). A fit over fewer than
 * NPR_ANCHOR_MIN_SAMPLES seen points is refused. */
enum { NPR_ANCHOR_SAMPLES = 1024, NPR_ANCHOR_MIN_SAMPLES = 8 };

/* How many samples a mesh of vertex_count vertices gets. */
uint32_t npr_anchor_sample_count(uint32_t vertex_count);

/* The n samples (n from npr_anchor_sample_count) as vertex indices. */
void npr_anchor_samples(uint32_t vertex_count, uint32_t n, uint32_t *out);

/* One frame's view, as the fit sees it. */
typedef struct npr_anchor_view {
    const float *mvp; /* 16, column-major */
    const float *eye; /* 3: object space; with ortho, towards the viewer */
    int ortho;
    int width, height; /* the viewport in pixels */
} npr_anchor_view;

/* The least-squares similarity w = a z + b taking the samples' window
 * positions under `prev` to those under `cur`, over the samples front
 * facing and on the image in both (m->normals needed). Each sample is
 * weighted by how squarely it faces the eye, which is about the screen
 * area its part of the surface covers: so the fit minimises the sliding
 * over pixels, which is what flicker averages over, and points near the
 * silhouette, which an orbit hardly moves on the screen, count as little
 * as the few pixels they cover. Returns 1, or 0 (a and b untouched) when
 * fewer than NPR_ANCHOR_MIN_SAMPLES are seen or they do not spread. */
int npr_anchor_fit(const npr_mesh *m, const uint32_t *samples,
                   uint32_t count, const npr_anchor_view *prev,
                   const npr_anchor_view *cur, double a[2], double b[2]);

/* Composes the fit (a, b) after the similarity so far (acc_a, acc_b):
 * acc = fit o acc. */
void npr_anchor_compose(double acc_a[2], double acc_b[2], const double a[2],
                        const double b[2]);

#endif
