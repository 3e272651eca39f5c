/*
 * What the pencil.* variants share: the parameter table, the stroke
 * textures in one texture array, the per-frame texture choice of
 * swap=random, the texture-coordinate spaces, and the GLSL that samples
 * them.
 *
 * Texture layer of band k is k * textures + choice[k]. The choice is
 * texture 0 under swap=none. Under swap=random, the 2004 program's remedy
 * for the shower door, each band takes, every frame, one of the textures
 * it did not use in the frame before, at random from (seed, band, frame):
 * a chain from frame 0, which the state follows one frame at a time and
 * recomputes from 0 after a jump, so the capture pass sees the timed
 * frames' choices. With textures=1 there is no other texture to take and
 * the band keeps its one.
 *
 * Texture coordinates (space=):
 *   screen:   the fragment's window position, one texel a pixel (2004);
 *   object:   tri-planar mapping of the object-space position, weights
 *             |n|^4, one tile every `tile` units;
 *   anchored: Breslav, Szerszen, Markosian, Barla and Thollot, "Dynamic
 *             2D Patterns for Shading 3D Scenes", SIGGRAPH 2007: the
 *             pattern stays flat on the screen, but moves by the 2-D
 *             similarity (rotation, uniform scale, translation) that best
 *             fits, by least squares, how sample points of the surface
 *             moved on the screen since the last frame; the frame-to-frame
 *             fits are composed. The fit restarts (the identity: the
 *             screen pattern) at frame 0 and after any jump back along
 *             the path; a forward jump fits across it in one step.
 */
#ifndef NPR_PENCIL_COMMON_H
#define NPR_PENCIL_COMMON_H

#include "gl.h"
#include "pencil_tex.h"
#include "variant.h"

/* levels, textures, swap, space, texsize, strokes, jitter, width, tile,
 * show. */
#define NPR_PENCIL_PARAMS                                                    \
    {"levels", NPR_PARAM_INT, "4", 1, NPR_PENCIL_MAX_LEVELS, NULL,           \
     "tone bands; band k of L holds t = (1+n.l)/2 in [k/L, (k+1)/L), band "  \
     "0 the darkest"},                                                       \
    {"textures", NPR_PARAM_INT, "5", 1, 16, NULL,                            \
     "stroke textures per band, each from its own seed (2004: 5)"},          \
    {"swap", NPR_PARAM_ENUM, "random", 0, 0, "none|random",                  \
     "random: each frame each band takes a texture it did not use the "      \
     "frame before (2004); none: texture 0 always"},                         \
    {"space", NPR_PARAM_ENUM, "screen", 0, 0, "screen|object|anchored",      \
     "texture coordinates: screen position (2004), tri-planar object "       \
     "position, or screen patterns moved with the model (Breslav 2007)"},    \
    {"texsize", NPR_PARAM_INT, "256", NPR_PENCIL_MIN_SIZE,                   \
     NPR_PENCIL_MAX_SIZE, NULL, "texels a side of each stroke texture"},     \
    {"strokes", NPR_PARAM_INT, "96", 1, 4096, NULL,                          \
     "strokes in the darkest band's texture (at least levels)"},             \
    {"jitter", NPR_PARAM_FLOAT, "0.3", 0, 1, NULL,                           \
     "up-and-down wander of a stroke, fraction of its section's height"},    \
    {"width", NPR_PARAM_FLOAT, "2", 0.25, 16, NULL,                          \
     "stroke width in texels"},                                              \
    {"tile", NPR_PARAM_FLOAT, "0", 0, 1000, NULL,                            \
     "space=object: object-space units per texture tile (0: texels the "     \
     "size of pixels at the orbit's distance)"},                             \
    {"show", NPR_PARAM_ENUM, "strokes", 0, 0, "strokes|level",               \
     "level: each band in a flat grey (k+0.5)/L instead of its strokes, to "\
     "see the bands"}

enum { NPR_PENCIL_SCREEN, NPR_PENCIL_OBJECT, NPR_PENCIL_ANCHORED };

/* Setup refuses stroke textures (all layers, full mip chains) beyond
 * this: 2 GiB. */
#define NPR_PENCIL_MAX_TEXTURE_BYTES 2147483648.0

/* How a variant's fragment stage picks its texture layer. */
typedef enum npr_pencil_kind {
    NPR_PENCIL_KIND_BINS,   /* one band per draw, from u_bin_level */
    NPR_PENCIL_KIND_SHADER, /* the band of the interpolated tone */
    NPR_PENCIL_KIND_TAM,    /* the two nearest tones, blended */
} npr_pencil_kind;

typedef struct npr_pencil {
    const npr_variant *variant;
    npr_pencil_kind kind;
    const npr_gpu_mesh *gpu;
    int levels, textures, swap, space, show, texsize;
    float tile;                 /* object-space units per tile */
    GLuint texture, program;
    size_t texture_bytes;
    GLint u_mvp, u_light, u_layer, u_anchor, u_inv_tile, u_bin_level;
    /* swap=random: the chain's state */
    unsigned seed;
    int last_frame;            /* -1: none yet */
    int choice[NPR_PENCIL_MAX_LEVELS];
    /* space=anchored */
    const npr_mesh *mesh;
    uint32_t *samples;
    uint32_t sample_count;
    float prev_mvp[16], prev_eye[3];
    int prev_ortho, prev_width, prev_height;
    double anchor_a[2], anchor_b[2]; /* screen = a * u + b, complex */
    int anchor_frame;          /* -1: none yet */
} npr_pencil;

/* Reads v's parameters from scene, makes the stroke textures (the TAM for
 * kind TAM) and the program. Returns 0, or -1 with a message. */
int npr_pencil_setup(const npr_variant *v, npr_pencil_kind kind,
                     const npr_scene *scene, npr_pencil *p, char *err,
                     size_t errlen);

/* The frame's CPU work common to every kind: the texture choice and the
 * anchored fit. */
void npr_pencil_frame(npr_pencil *p, const npr_frame *f);

/* Binds the program and texture and sets the frame's uniforms. */
void npr_pencil_bind(const npr_pencil *p, const npr_frame *f);

/* Texture memory. */
size_t npr_pencil_gpu_bytes(const npr_pencil *p);

void npr_pencil_teardown(npr_pencil *p);

#endif
