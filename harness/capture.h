/*
 * The capture pass: after the timed repetitions, the cell's camera path is
 * replayed untimed for captures= frames (every capture_stride-th path
 * frame), reading back the variant's colour and, from a pass the harness
 * draws itself, the depth and object-space position of the visible surface
 * and a plain diffuse tone image. Each capture then goes through the
 * scorers that apply to the cell (harness/scorer.h, in the order of
 * harness/scorer_list.h): the family's reference (rmse_ref ...), the
 * target tone (tone_err ...), the lines against their references
 * (line_precision ..., lines.csv), stability over consecutive captures
 * (flicker, shower_door, line_pop ...) and the NaN count.
 */
#ifndef NPR_CAPTURE_H
#define NPR_CAPTURE_H

#include "runner.h"

/* Window-depth tolerance of the stability mask: a reprojected point whose
 * depth under the earlier frame differs from that frame's depth buffer by
 * more is taken as occluded. The cameras keep near and far at distance
 * +-1.05 around the unit sphere, so 2e-3 is about 4e-3 object units. */
#define NPR_CAPTURE_DEPTH_TOLERANCE 2e-3

/* The harness's own surface pass, which the capture pass draws after each
 * variant frame: the object-space position and window depth of the
 * visible surface, and a plain diffuse tone image, into a float target of
 * the cell's size. nprbench view runs it too, for its live stability
 * numbers, so that they come from the same code. */
typedef struct npr_surface_pass {
    GLuint prog;
    GLint u_mvp, u_light, u_mode;
    npr_target target;
} npr_surface_pass;

int npr_surface_pass_open(npr_surface_pass *p, int w, int h, char *err,
                          size_t errlen);
/* Frame f of cell x: position (4 floats a pixel), depth (1) and, when
 * tone is not NULL, the tone image (4 bytes a pixel), bottom row first. */
void npr_surface_pass_run(npr_surface_pass *p, npr_cell_ctx *x,
                          const npr_frame *f, float *position, float *depth,
                          unsigned char *tone);
/* Frame f of cell x: the target tone t = (1 + n.l) / 2 per fragment
 * (the full model's interpolated normal, normalised, under f's light),
 * one float a pixel, bottom row first; rgba holds 4 floats a pixel of
 * working space. The pencil family's reference (results/tone_repro.h). */
void npr_surface_pass_tone(npr_surface_pass *p, npr_cell_ctx *x,
                           const npr_frame *f, float *rgba, float *tone);
void npr_surface_pass_close(npr_surface_pass *p);

/* Runs the capture pass of an open cell into res (the scorers' columns in
 * res->scored, their tidy rows, captures). With
 * save_dir non-empty (any save= but none) captured frames are written
 * there as capture-NNNN.png: the first only with save=first, every one
 * with frames and all, and with all depth-NNNN.exr and position-NNNN.exr
 * too. Returns 0, or -1 with res->error. */
int npr_cell_capture(npr_cell_ctx *x, const char *save_dir,
                     npr_cell_result *res);

#endif
