// The C face of OpenImageIO for nprbench (see image.h).
#include "image.h"

#include <cstdio>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

using namespace OIIO;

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
    if (!img.write(path, TypeDesc::UINT8, "png")) {
        std::snprintf(err, errlen, "%s: %s", path, img.geterror().c_str());
        return -1;
    }
    return 0;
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
    if (!img.write(path, TypeDesc::FLOAT, "openexr")) {
        std::snprintf(err, errlen, "%s: %s", path, img.geterror().c_str());
        return -1;
    }
    return 0;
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
