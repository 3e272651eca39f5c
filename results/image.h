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

/* Reads an image file as 8-bit RGBA, top row first, into *rgba (malloc'd,
 * w * h * 4 bytes; the caller frees it). Alpha is as stored (not
 * premultiplied), 255 where the file has none; a grey file gives R = G =
 * B. Returns 0, or -1 with a message naming the file (*rgba NULL). */
int npr_image_read_rgba(const char *path, int *w, int *h,
                        unsigned char **rgba, char *err, size_t errlen);

/* Contact sheets (npr_image_sheet). Tiles stand NPR_SHEET_GAP pixels from
 * each other and from the sheet's edges; each is a tile_w square for the
 * image over a label band npr_image_sheet_label_height(tile_w) high. */
enum { NPR_SHEET_GAP = 8, NPR_SHEET_MIN_TILE = 16 };

/* Height in pixels of a tile's label band: tile_w / 8, from 14 to 28. */
int npr_image_sheet_label_height(int tile_w);

/* Size in pixels of the sheet of n tiles in rows of `columns` (fewer
 * columns when n is smaller): GAP + c * (tile_w + GAP) wide and
 * GAP + rows * (tile_w + label height + GAP) high; n 0 gives GAP x GAP.
 * For an HTML image map over a sheet, with npr_image_sheet_tile. */
void npr_image_sheet_size(int n, int columns, int tile_w, int *width,
                          int *height);

/* Top left corner (x, y) of tile k's image square, tile_w on a side; its
 * label band is the rectangle under it, y + tile_w to y + tile_w + label
 * height. Tiles fill rows left to right, top row first. */
void npr_image_sheet_tile(int k, int columns, int tile_w, int *x, int *y);

/* Writes a contact sheet PNG (8-bit RGB, white background): n tiles in rows
 * of `columns`, tile i the image at paths[i] scaled (aspect kept, filtered,
 * centred) into its tile_w square, composited over white where it has
 * alpha, with labels[i] (labels may be NULL, labels[i] NULL or "") in dark
 * DejaVu Sans on one line in its label band. Labels share one size, shrunk
 * down to three quarters for the longest, and one still too wide for its
 * tile is cut short with "..."; control characters show as spaces and
 * non-ASCII ones as '?' (OpenImageIO 2.4 draws wrong glyphs for those). A
 * NULL, empty or unreadable path gives a light grey (204) tile saying "no
 * frame"; the sheet is still written.
 * The font is $NPR_FONT when set (a TrueType file or a name OpenImageIO
 * finds), else DejaVu Sans (fonts-dejavu-core). columns >= 1 and tile_w >=
 * NPR_SHEET_MIN_TILE. Returns 0; 1 when the sheet was written but no font
 * could be loaded, so its labels and "no frame" notes are missing (err
 * says which font); -1 with a message naming out_path in err when the
 * sheet could not be written (or would exceed 2^28 pixels). */
int npr_image_sheet(const char *out_path, const char *const *paths,
                    const char *const *labels, int n, int columns, int tile_w,
                    char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
