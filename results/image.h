/*
 * Images through OpenImageIO, behind a C header (OpenImageIO 2.4 has no C
 * API; image_oiio.cpp is the project's only C++).
 */
#ifndef NPR_IMAGE_H
#define NPR_IMAGE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Writes 8-bit RGBA as a PNG. bottom_up: rows are stored bottom row first,
 * as glReadPixels returns them; the file is written top row first. The
 * bytes are stored as given (alpha not premultiplied). Returns 0, or -1
 * with OpenImageIO's message. */
int npr_image_write_png(const char *path, const unsigned char *rgba, int w,
                        int h, int bottom_up, char *err, size_t errlen);

/* Writes a float image of `channels` channels (depth 1, position 4) as
 * OpenEXR, rows flipped like npr_image_write_png. Returns 0 or -1. */
int npr_image_write_exr(const char *path, const float *pixels, int w, int h,
                        int channels, int bottom_up, char *err,
                        size_t errlen);

/* What OpenImageIO's ImageBufAlgo::compare reports for two 8-bit RGBA
 * images of equal size, on values scaled to [0,1], with `fail` as the
 * per-channel failure threshold. */
typedef struct npr_image_diff {
    double mean_error, rms_error, psnr, max_error;
    long long fail_count; /* pixels with any channel off by more than fail */
} npr_image_diff;

int npr_image_compare(const unsigned char *a, const unsigned char *b, int w,
                      int h, double fail, npr_image_diff *out);

#ifdef __cplusplus
}
#endif

#endif
