/*
 * GLSL shared by the per-fragment shading variants (gooch.pixel,
 * cel.pixel): the vertex stage that hands the object-space normal to the
 * fragment stage, which renormalises it and shades.
 */
#ifndef NPR_SURFACE_H
#define NPR_SURFACE_H

/* Attributes a_position, a_normal; uniform u_mvp; output v_normal (object
 * space, not renormalised). */
extern const char npr_normal_vs[];

#endif
