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
 *             fits are composed (algorithms/pencil_anchor.h). The fit
 *             restarts (the identity: the screen pattern) at frame 0 and
 *             after any jump back along the path; a forward jump fits
 *             across it in one step.
 */
#ifndef NPR_PENCIL_COMMON_H
#define NPR_PENCIL_COMMON_H

#include "gl.h"
#include "lit_program.h"
#include "pencil_tex.h"
#include "variant.h"

/* levels, textures, swap, space, texsize, strokes, jitter, width, tile,
 * show: every pencil variant's parameters. */
extern const npr_param_def npr_pencil_params[];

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
    npr_lit_program lit;
    GLuint texture;
    size_t texture_bytes;
    GLint u_layer, u_anchor, u_inv_tile, u_bin_level;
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
int npr_pencil_setup(npr_pencil_kind kind, const npr_scene *scene,
                     npr_pencil *p, char *err,
                     size_t errlen);

/* The frame's CPU work common to every kind: the texture choice and the
 * anchored fit. */
void npr_pencil_frame(npr_pencil *p, const npr_frame *f);

/* Binds the program and texture and sets the frame's uniforms. */
void npr_pencil_bind(const npr_pencil *p, const npr_frame *f);

/* Texture memory (p: an npr_pencil). */
size_t npr_pencil_gpu_bytes(const void *p);

/* Frees p's GL objects and samples, not p itself. */
void npr_pencil_teardown(npr_pencil *p);

/* The impl of a variant whose setup is npr_pencil_create: its kind. */
typedef struct npr_pencil_impl {
    npr_pencil_kind kind;
} npr_pencil_impl;

/* The hooks of variants whose state is an npr_pencil drawing the
 * harness's GPU mesh in one call (pencil.shader, pencil.tam): create
 * allocates and sets up with the kind of the variant's impl (an
 * npr_pencil_impl), cpu is npr_pencil_frame, draw binds and draws,
 * destroy tears down and frees. */
int npr_pencil_create(const npr_scene *scene, void **state, char *err,
                      size_t errlen);
void npr_pencil_cpu(void *state, const npr_frame *f);
void npr_pencil_draw(void *state, const npr_frame *f);
void npr_pencil_destroy(void *state);

/* Those hooks, table and needs, for such a variant; each adds its name,
 * summary, cite and impl (an npr_pencil_impl). */
#define NPR_PENCIL_ONE_DRAW_VARIANT                                          \
    .kind = NPR_KIND_SHADE, .params = npr_pencil_params,                     \
    .needs = NPR_NEED_NORMALS | NPR_NEED_GPU_MESH,                           \
    .setup = npr_pencil_create, .cpu = npr_pencil_cpu,                       \
    .draw = npr_pencil_draw, .gpu_bytes = npr_pencil_gpu_bytes,              \
    .texture_bytes = npr_pencil_gpu_bytes, /* all of it is strokes */        \
    .teardown = npr_pencil_destroy

#endif
