// The C face of OpenImageIO for nprbench (see image.h).
#include "image.h"
#include "atomic_file.h"
#include "check.h"

#include <cassert>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

using namespace OIIO;

// Encodes img as `format` in memory and writes the bytes to path whole or
// not at all (atomic_file.h), so a full disk leaves no part of an image
// and its message names the error.
static bool write_whole(ImageBuf &img, const char *path, TypeDesc type,
                        const char *format, char *err, size_t errlen)
{
    std::vector<unsigned char> bytes;
    Filesystem::IOVecOutput mem(bytes);
    img.set_write_ioproxy(&mem); // path then only names the image
    if (!img.write(path, type, format)) {
        std::snprintf(err, errlen, "%s: %s", path, img.geterror().c_str());
        return false;
    }
    if (npr_atomic_write(path, bytes.data(), bytes.size()) != 0) {
        std::snprintf(err, errlen, "cannot write %s: %s", path,
                      std::strerror(errno));
        return false;
    }
    return true;
}

extern "C" int npr_image_write_png(const char *path, const unsigned char *rgba,
                                   int w, int h, int bottom_up, char *err,
                                   size_t errlen)
{
    ImageSpec spec(w, h, 4, TypeDesc::UINT8);
    // The bytes as given: without this OpenImageIO takes them for
    // premultiplied and divides colour by alpha on the way out.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    ImageBuf img(spec);
    stride_t row = (stride_t)w * 4;
    const unsigned char *first = bottom_up ? rgba + (size_t)(h - 1) * row : rgba;
    img.set_pixels(ROI(0, w, 0, h), TypeDesc::UINT8, first, AutoStride,
                   bottom_up ? -row : row);
    return write_whole(img, path, TypeDesc::UINT8, "png", err, errlen) ? 0
                                                                       : -1;
}

extern "C" int npr_image_write_exr(const char *path, const float *pixels,
                                   int w, int h, int channels, int bottom_up,
                                   char *err, size_t errlen)
{
    ImageSpec spec(w, h, channels, TypeDesc::FLOAT);
    ImageBuf img(spec);
    stride_t row = (stride_t)w * channels * (stride_t)sizeof(float);
    const char *first = (const char *)pixels;
    if (bottom_up)
        first += (size_t)(h - 1) * (size_t)row;
    img.set_pixels(ROI(0, w, 0, h), TypeDesc::FLOAT, first, AutoStride,
                   bottom_up ? -row : row);
    return write_whole(img, path, TypeDesc::FLOAT, "openexr", err, errlen)
               ? 0
               : -1;
}

extern "C" int npr_image_compare(const unsigned char *a, const unsigned char *b,
                                 int w, int h, double fail, npr_image_diff *out)
{
    ImageSpec spec(w, h, 4, TypeDesc::UINT8);
    ImageBuf ia(spec, (void *)a), ib(spec, (void *)b);
    if (w <= 0 || h <= 0)
        return -1;
    // OpenImageIO 2.4 sets r.error whenever a pixel fails the threshold, not
    // only when the comparison itself failed; equal specs cannot mismatch, so
    // its figures are always usable here.
    auto r = ImageBufAlgo::compare(ia, ib, (float)fail, (float)fail);
    out->mean_error = r.meanerror;
    out->rms_error = r.rms_error;
    out->psnr = r.PSNR;
    out->max_error = r.maxerror;
    out->fail_count = (long long)r.nfail;
    return 0;
}

// Reads the first subimage of `path` as four channels R, G, B, A of `type`:
// a grey file gives R = G = B, one without alpha an opaque A. premultiplied:
// colour times alpha, as compositing wants it (OpenImageIO's default);
// else alpha as stored. Reads through ImageInput, not the shared
// ImageCache, so a file written again since is read anew.
static bool read_rgba(const char *path, TypeDesc type, bool premultiplied,
                      ImageBuf &out, std::string &why)
{
    ImageSpec config;
    if (!premultiplied)
        config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = ImageInput::open(path, &config);
    if (!in) {
        why = OIIO::geterror();
        return false;
    }
    const ImageSpec &fs = in->spec();
    if (fs.width <= 0 || fs.height <= 0 || fs.depth != 1 ||
        fs.nchannels < 1) {
        why = "not a two-dimensional image";
        return false;
    }
    ImageSpec spec(fs.width, fs.height, fs.nchannels, type);
    spec.channelnames = fs.channelnames;
    spec.alpha_channel = fs.alpha_channel;
    ImageBuf file(spec);
    if (!in->read_image(0, 0, 0, fs.nchannels, type, file.localpixels())) {
        why = in->geterror();
        return false;
    }
    int colour = fs.nchannels >= 3, a = fs.alpha_channel;
    const int order[4] = {0, colour ? 1 : 0, colour ? 2 : 0,
                          a >= 0 && a < fs.nchannels ? a : -1};
    const float values[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    const std::string names[4] = {"R", "G", "B", "A"};
    out = ImageBufAlgo::channels(file, 4, order, values, names);
    if (out.has_error()) {
        why = out.geterror();
        return false;
    }
    return true;
}

extern "C" int npr_image_read_rgba(const char *path, int *w, int *h,
                                   unsigned char **rgba, char *err,
                                   size_t errlen)
{
    NPR_CHECK(path && w && h && rgba, "npr_image_read_rgba needs a path and "
              "room for the size and pixels");
    *rgba = nullptr;
    try {
        ImageBuf img;
        std::string why;
        if (!read_rgba(path, TypeDesc::UINT8, false, img, why)) {
            std::snprintf(err, errlen, "%s: %s", path, why.c_str());
            return -1;
        }
        const ImageSpec &s = img.spec();
        size_t bytes = (size_t)s.width * (size_t)s.height * 4;
        unsigned char *px = (unsigned char *)std::malloc(bytes);
        if (!px) {
            std::snprintf(err, errlen, "%s: out of memory for %dx%d pixels",
                          path, s.width, s.height);
            return -1;
        }
        if (!img.get_pixels(img.roi(), TypeDesc::UINT8, px)) {
            std::snprintf(err, errlen, "%s: %s", path,
                          img.geterror().c_str());
            std::free(px);
            return -1;
        }
        *w = s.width;
        *h = s.height;
        *rgba = px;
        return 0;
    } catch (const std::exception &e) {
        std::snprintf(err, errlen, "%s: %s", path, e.what());
        return -1;
    }
}

extern "C" int npr_image_sheet_label_height(int tile_w)
{
    int h = tile_w / 8;
    return h < 14 ? 14 : h > 28 ? 28 : h;
}

extern "C" void npr_image_sheet_size(int n, int columns, int tile_w,
                                     int *width, int *height)
{
    NPR_CHECK(n >= 0 && columns >= 1, "sheet of %d tiles in %d columns", n,
              columns);
    assert(tile_w >= NPR_SHEET_MIN_TILE);
    int cols = n < columns ? n : columns;
    int rows = (n + columns - 1) / columns;
    *width = NPR_SHEET_GAP + cols * (tile_w + NPR_SHEET_GAP);
    *height = NPR_SHEET_GAP +
              rows * (tile_w + npr_image_sheet_label_height(tile_w) +
                      NPR_SHEET_GAP);
}

extern "C" void npr_image_sheet_tile(int k, int columns, int tile_w, int *x,
                                     int *y)
{
    NPR_CHECK(k >= 0 && columns >= 1, "tile %d in %d columns", k, columns);
    assert(tile_w >= NPR_SHEET_MIN_TILE);
    *x = NPR_SHEET_GAP + (k % columns) * (tile_w + NPR_SHEET_GAP);
    *y = NPR_SHEET_GAP + (k / columns) * (tile_w +
                                          npr_image_sheet_label_height(tile_w) +
                                          NPR_SHEET_GAP);
}

namespace {

enum { MIN_FONT = 8 };
const float TEXT[3] = {0.1f, 0.1f, 0.1f};
const float NO_FRAME[3] = {0.8f, 0.8f, 0.8f};

// The labels' font: $NPR_FONT alone when set, else DejaVu Sans by its
// Debian path, by name, then OpenImageIO's default (which finds nothing on
// Debian 12). false, with what was tried, when none loads.
bool find_font(std::string &font, std::string &tried)
{
    const char *env = std::getenv("NPR_FONT");
    const char *const dejavu[] = {
        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "DejaVuSans", ""};
    const char *const mine[] = {env};
    const char *const *names = env && env[0] ? mine : dejavu;
    int count = env && env[0] ? 1 : 3;
    for (int i = 0; i < count; i++)
        if (ImageBufAlgo::text_size("Ag", 12, names[i]).defined()) {
            font = names[i];
            return true;
        }
    tried = env && env[0] ? env : dejavu[0];
    return false;
}

int text_width(const std::string &text, int size, const std::string &font)
{
    ROI r = ImageBufAlgo::text_size(text, size, font);
    return r.defined() ? r.width() : 1 << 30;
}

// A label as one line of ASCII: control characters become spaces, other
// characters '?' (OpenImageIO 2.4's render_text draws a wrong glyph for
// every character past ASCII: U+00E9 as ')').
std::string printable(const char *label)
{
    std::string text;
    for (const unsigned char *p = (const unsigned char *)label; *p; p++)
        if (*p < 0x20)
            text += ' ';
        else if (*p < 0x80)
            text += (char)*p;
        else if ((*p & 0xC0) != 0x80)
            text += '?'; // one for each character, none for its tail bytes
    return text;
}

// The labels' size: the largest from `size` down to three quarters of it
// (at least MIN_FONT) at which every label fits `width` pixels, one size
// for the whole sheet. Labels still too wide are cut short (cut_to_fit).
int sheet_font_size(const char *const *labels, int n, int size, int width,
                    const std::string &font)
{
    int least = size * 3 / 4 < MIN_FONT ? MIN_FONT : size * 3 / 4;
    for (int i = 0; labels && i < n && size > least; i++) {
        if (!labels[i] || !labels[i][0])
            continue;
        std::string text = printable(labels[i]);
        while (size > least && text_width(text, size, font) > width)
            size--;
    }
    return size;
}

// Cuts text short with "..." until it is at most `width` pixels wide (""
// when not even that fits). Binary search over the kept length: labels
// can be whole cell specs, thousands of characters.
void cut_to_fit(std::string &text, int size, int width,
                const std::string &font)
{
    if (text_width(text, size, font) <= width)
        return;
    size_t lo = 0, hi = text.size(); // text[0, lo) + "..." fits; [0, hi) not
    if (text_width("...", size, font) > width) {
        text.clear();
        return;
    }
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (text_width(text.substr(0, mid) + "...", size, font) <= width)
            lo = mid;
        else
            hi = mid;
    }
    while (lo > 0 && text[lo - 1] == ' ')
        lo--;
    text = text.substr(0, lo) + "...";
}

// Draws one line of text centred in roi at `size`, cut short to fit its
// width. Returns false when OpenImageIO could not draw it.
bool draw_text(ImageBuf &sheet, const char *label, int size, ROI roi,
               const std::string &font)
{
    std::string text = printable(label);
    cut_to_fit(text, size, roi.width() - 4, font);
    if (text.empty())
        return true;
    int cx = (roi.xbegin + roi.xend) / 2, cy = (roi.ybegin + roi.yend) / 2;
    bool ok = ImageBufAlgo::render_text(sheet, cx, cy, text, size, font, TEXT,
                                        ImageBufAlgo::TextAlignX::Center,
                                        ImageBufAlgo::TextAlignY::Center, 0,
                                        roi);
    if (!ok)
        sheet.geterror(); // clears it: the sheet is written without
    return ok;
}

bool paste_frame_or_throw(ImageBuf &sheet, const char *path, int x, int y,
                          int tile_w)
{
    ImageBuf img;
    std::string why;
    // 8-bit throughout: a 16384x16384 frame is 1 GiB a copy, not 4.
    if (!path || !path[0] || !read_rgba(path, TypeDesc::UINT8, true, img, why))
        return false;
    ImageBuf white = ImageBufAlgo::fill({1.0f, 1.0f, 1.0f, 1.0f}, img.roi());
    ImageBuf flat = ImageBufAlgo::over(img, white);
    int iw = img.spec().width, ih = img.spec().height;
    int sw = tile_w, sh = tile_w;
    if (iw >= ih)
        sh = (int)((double)tile_w * ih / iw + 0.5);
    else
        sw = (int)((double)tile_w * iw / ih + 0.5);
    sw = sw < 1 ? 1 : sw;
    sh = sh < 1 ? 1 : sh;
    ImageBuf scaled;
    if (flat.has_error() ||
        !ImageBufAlgo::resize(scaled, flat, "", 0.0f,
                              ROI(0, sw, 0, sh, 0, 1, 0, 4)))
        return false;
    return ImageBufAlgo::paste(sheet, x + (tile_w - sw) / 2,
                               y + (tile_w - sh) / 2, 0, 0, scaled,
                               ROI(0, sw, 0, sh, 0, 1, 0, 3));
}

// Pastes the image at `path` scaled into the tile_w square at (x, y),
// composited over white. Returns false (the tile untouched) when it cannot
// be read or scaled.
bool paste_frame(ImageBuf &sheet, const char *path, int x, int y, int tile_w)
{
    try {
        return paste_frame_or_throw(sheet, path, x, y, tile_w);
    } catch (const std::exception &) {
        return false; // too large to hold, say: one tile says "no frame"
    }
}

int write_sheet(const char *out_path, const char *const *paths,
                const char *const *labels, int n, int columns, int tile_w,
                char *err, size_t errlen)
{
    int label_h = npr_image_sheet_label_height(tile_w);
    long long rows = ((long long)n + columns - 1) / columns;
    long long cols = n < columns ? n : columns;
    long long w = NPR_SHEET_GAP + cols * (tile_w + NPR_SHEET_GAP);
    long long h = NPR_SHEET_GAP + rows * (tile_w + label_h + NPR_SHEET_GAP);
    if (w * h > 1LL << 28) {
        std::snprintf(err, errlen,
                      "%s: a contact sheet of %d tiles of %d px in rows of %d "
                      "would be %lldx%lld pixels, over 2^28: make fewer "
                      "tiles a sheet or smaller ones",
                      out_path, n, tile_w, columns, w, h);
        return -1;
    }
    ImageBuf sheet(ImageSpec((int)w, (int)h, 3, TypeDesc::UINT8));
    ImageBufAlgo::fill(sheet, {1.0f, 1.0f, 1.0f});

    std::string font, tried;
    bool have_font = find_font(font, tried), text_failed = !have_font;
    int size = have_font ? sheet_font_size(labels, n, label_h - 4,
                                           tile_w - 4, font)
                         : 0;
    for (int i = 0; i < n; i++) {
        int x, y;
        npr_image_sheet_tile(i, columns, tile_w, &x, &y);
        ROI tile(x, x + tile_w, y, y + tile_w);
        if (!paste_frame(sheet, paths[i], x, y, tile_w)) {
            ImageBufAlgo::fill(sheet, NO_FRAME, tile);
            if (have_font && !draw_text(sheet, "no frame", size, tile, font))
                text_failed = true;
        }
        const char *label = labels ? labels[i] : nullptr;
        ROI band(x, x + tile_w, y + tile_w, y + tile_w + label_h);
        if (have_font && label && label[0] &&
            !draw_text(sheet, label, size, band, font))
            text_failed = true;
    }
    if (!write_whole(sheet, out_path, TypeDesc::UINT8, "png", err, errlen))
        return -1;
    if (!text_failed)
        return 0;
    if (have_font)
        std::snprintf(err, errlen, "%s: written, but OpenImageIO could not "
                      "draw some labels in font %s", out_path, font.c_str());
    else
        std::snprintf(err, errlen, "%s: written without labels: no font "
                      "loads (tried %s; install fonts-dejavu-core or set "
                      "NPR_FONT to a TrueType file)", out_path, tried.c_str());
    return 1;
}

} // namespace

extern "C" int npr_image_sheet(const char *out_path, const char *const *paths,
                               const char *const *labels, int n, int columns,
                               int tile_w, char *err, size_t errlen)
{
    NPR_CHECK(out_path && n >= 0 && (paths || n == 0) && columns >= 1,
              "sheet of %d tiles in %d columns", n, columns);
    assert(tile_w >= NPR_SHEET_MIN_TILE);
    try {
        return write_sheet(out_path, paths, labels, n, columns, tile_w, err,
                           errlen);
    } catch (const std::exception &e) {
        std::snprintf(err, errlen, "%s: %s", out_path, e.what());
        return -1;
    }
}
