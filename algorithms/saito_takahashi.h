/*
 * The image-space line filter of Saito and Takahashi 1990
 * ("Comprehensible rendering of 3-D shapes", SIGGRAPH 90), as
 * silhouette.image runs it: the surface is rendered into a G-buffer of
 * depth and normal, and a pixel is a line where either is discontinuous.
 * No edge is examined, so the cost beyond the G-buffer pass is one
 * full-screen pass, whatever the mesh. This file is the filter (GLSL
 * sources, as text) and its constants; variants/silhouette_image.c owns
 * the GL objects and the passes.
 *
 * The G-buffer (RGBA32F, the frame's size) holds the visible face's unit
 * normal, from the derivatives of the view-space position, so that it is
 * the face's own and not the smoothed vertex normal, and a depth value q
 * that is affine in screen space on every plane: 1 / z under perspective
 * (z the view-space depth), z under ortho. A depth discontinuity is then
 * a second difference of q, the discrete second derivative Saito and
 * Takahashi threshold, that is large relative to q:
 *
 *     |q(p - d) + q(p + d) - 2 q(p)| > depth_threshold * max of the three
 *
 * for d one pixel along x or y. On a plane, however steep, it is zero
 * (where a second difference of z itself is not under perspective); at a
 * step from depth z to z (1 + t) it is about t / (1 + t). The background
 * has q = 0 (infinitely far) under perspective and 1e4 under ortho. A
 * normal discontinuity is an angle above `normal_threshold` degrees between
 * the normal at p and at one of its four neighbours (the background has
 * none). A step between two pixels marks both, so lines are 2 pixels wide
 * at least; a pixel within width / 2 - 1 pixels of a marked one is drawn,
 * so that lines are `width` wide as the edge variants' quads are.
 *
 * The G-buffer pass (npr_st_gbuffer_vs, npr_st_gbuffer_fs) takes the
 * attribute a_position and the uniforms u_mvp, u_view and u_ortho; the
 * composite (npr_st_composite_vs, npr_st_composite_fs: one triangle over
 * the viewport from gl_VertexID, no attributes) takes u_gbuffer,
 * u_depth_threshold, u_cos_normal, u_reach and u_color. Each source is
 * without #version, for npr_gl_program.
 */
#ifndef NPR_SAITO_TAKAHASHI_H
#define NPR_SAITO_TAKAHASHI_H

/* q of the background under ortho: far beyond any depth of a model inside
 * the unit sphere, and finite, so that differences stay defined. */
#define NPR_ST_ORTHO_BACKGROUND 1.0e4f

extern const char npr_st_gbuffer_vs[];
extern const char npr_st_gbuffer_fs[];
extern const char npr_st_composite_vs[];
extern const char npr_st_composite_fs[];

/* u_cos_normal for a normal_threshold in degrees. */
float npr_st_cos_normal(double degrees);

/* u_reach for a line width in pixels: how far from a marked pixel a pixel
 * is drawn (width / 2 - 1, at least 0). */
float npr_st_reach(float width);

#endif
