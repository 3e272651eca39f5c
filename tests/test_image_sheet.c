/*
 * Contact sheets through OpenImageIO (results/image.h): each tile holds its
 * frame's colour at its centre, scaled with its aspect kept and composited
 * over white; a missing frame is a grey tile; a label draws dark pixels in
 * its band and only there; the sheet is written without a font, and an
 * unwritable one fails naming the path. npr_image_read_rgba gives back
 * what npr_image_write_png wrote.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "image.h"
#include "tmp_test.h"

enum { TILE = 64 };

static char tmp[512];

static void path_in(char *out, size_t n, const char *name)
{
    snprintf(out, n, "%s/%s", tmp, name);
}

/* Writes a w x h PNG of one colour. */
static void write_solid(const char *path, int w, int h, int r, int g, int b,
                        int a)
{
    unsigned char *px = malloc((size_t)w * (size_t)h * 4);
    assert_non_null(px);
    for (int i = 0; i < w * h; i++) {
        px[4 * i] = (unsigned char)r;
        px[4 * i + 1] = (unsigned char)g;
        px[4 * i + 2] = (unsigned char)b;
        px[4 * i + 3] = (unsigned char)a;
    }
    char err[512];
    if (npr_image_write_png(path, px, w, h, 0, err, sizeof err) != 0)
        fail_msg("%s", err);
    free(px);
}

typedef struct sheet {
    int w, h;
    unsigned char *px;
} sheet;

static sheet read_sheet(const char *path)
{
    sheet s;
    char err[512];
    if (npr_image_read_rgba(path, &s.w, &s.h, &s.px, err, sizeof err) != 0)
        fail_msg("%s", err);
    return s;
}

static const unsigned char *at(const sheet *s, int x, int y)
{
    assert_true(x >= 0 && x < s->w && y >= 0 && y < s->h);
    return s->px + ((size_t)y * (size_t)s->w + (size_t)x) * 4;
}

static void assert_colour(const sheet *s, int x, int y, int r, int g, int b,
                          int tolerance)
{
    const unsigned char *p = at(s, x, y);
    if (abs(p[0] - r) > tolerance || abs(p[1] - g) > tolerance ||
        abs(p[2] - b) > tolerance || p[3] != 255)
        fail_msg("pixel (%d, %d) is %d %d %d %d, not %d %d %d 255", x, y,
                 p[0], p[1], p[2], p[3], r, g, b);
}

/* Pixels of the rectangle with every colour channel under 128: text. */
static int dark_pixels(const sheet *s, int x0, int y0, int x1, int y1)
{
    int n = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            const unsigned char *p = at(s, x, y);
            n += p[0] < 128 && p[1] < 128 && p[2] < 128;
        }
    return n;
}

/* Pixels of the rectangle that are not pure white. */
static int non_white_pixels(const sheet *s, int x0, int y0, int x1, int y1)
{
    int n = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            const unsigned char *p = at(s, x, y);
            n += p[0] != 255 || p[1] != 255 || p[2] != 255;
        }
    return n;
}

static void tile(int k, int columns, int *x, int *y)
{
    npr_image_sheet_tile(k, columns, TILE, x, y);
}

static void tiles_hold_their_frames_grey_where_none_and_labels_where_given(
    void **state)
{
    char red[600], green[600], wide[600], out[600], err[512] = "";
    path_in(red, sizeof red, "red.png");
    path_in(green, sizeof green, "green.png");
    path_in(wide, sizeof wide, "wide.png");
    path_in(out, sizeof out, "sheet.png");
    write_solid(red, 16, 16, 200, 30, 30, 255);
    write_solid(green, 20, 20, 30, 160, 60, 255);
    write_solid(wide, 32, 16, 40, 60, 200, 255); /* letterboxed */
    const char *paths[] = {red, green, wide, NULL};
    const char *labels[] = {
        "cell 1", "",
        "gooch.vertex on bunny, a label far too long for a 64 px tile",
        "cell 4"};
    assert_int_equal(npr_image_sheet(out, paths, labels, 4, 2, TILE, err,
                                     sizeof err),
                     0);
    sheet s = read_sheet(out);

    /* Two tiles of 64 and three gaps of 8 across; two rows of 64 + a 14 px
     * label band, three gaps down. */
    int label_h = npr_image_sheet_label_height(TILE);
    assert_int_equal(label_h, 14);
    assert_int_equal(s.w, 8 + 2 * (64 + 8));
    assert_int_equal(s.h, 8 + 2 * (64 + 14 + 8));
    int w, h;
    npr_image_sheet_size(4, 2, TILE, &w, &h);
    assert_int_equal(w, s.w);
    assert_int_equal(h, s.h);
    int x[4], y[4];
    for (int k = 0; k < 4; k++)
        tile(k, 2, &x[k], &y[k]);
    assert_int_equal(x[1], 8 + 64 + 8);
    assert_int_equal(y[2], 8 + 64 + 14 + 8);

    /* Each frame fills its tile at the centre, in its own colour. */
    assert_colour(&s, x[0] + 32, y[0] + 32, 200, 30, 30, 2);
    assert_colour(&s, x[0] + 2, y[0] + 2, 200, 30, 30, 2);
    assert_colour(&s, x[1] + 32, y[1] + 32, 30, 160, 60, 2);
    assert_colour(&s, x[2] + 32, y[2] + 32, 40, 60, 200, 2);
    /* The 2:1 frame keeps its aspect: 64x32, centred, white above and
     * below. */
    assert_colour(&s, x[2] + 32, y[2] + 17, 40, 60, 200, 2);
    assert_colour(&s, x[2] + 32, y[2] + 46, 40, 60, 200, 2);
    assert_int_equal(non_white_pixels(&s, x[2], y[2], x[2] + 64, y[2] + 15),
                     0);
    assert_int_equal(
        non_white_pixels(&s, x[2], y[2] + 49, x[2] + 64, y[2] + 64), 0);
    /* No frame: grey, with its note in dark text. */
    assert_colour(&s, x[3] + 2, y[3] + 2, 204, 204, 204, 1);
    assert_colour(&s, x[3] + 61, y[3] + 61, 204, 204, 204, 1);
    assert_true(dark_pixels(&s, x[3], y[3], x[3] + 64, y[3] + 64) > 10);

    /* Labels: dark pixels in the bands of labelled tiles, none in the
     * unlabelled one's; the long one stays inside its tile's width. */
    int band0 = y[0] + TILE, band2 = y[2] + TILE;
    assert_true(dark_pixels(&s, x[0], band0, x[0] + 64, band0 + label_h) >
                10);
    assert_true(dark_pixels(&s, x[3], band2, x[3] + 64, band2 + label_h) >
                10);
    assert_int_equal(
        non_white_pixels(&s, x[1], band0, x[1] + 64, band0 + label_h), 0);
    assert_true(dark_pixels(&s, x[2], band2, x[2] + 64, band2 + label_h) >
                10);
    assert_int_equal(non_white_pixels(&s, 0, band2, x[2], band2 + label_h),
                     0);
    assert_int_equal(
        non_white_pixels(&s, x[2] + 64, band2, x[3], band2 + label_h), 0);
    /* The gaps between and around tiles are white. */
    assert_int_equal(non_white_pixels(&s, 0, 0, s.w, 8), 0);
    assert_int_equal(non_white_pixels(&s, x[0] + 64, 0, x[1], s.h), 0);
    assert_int_equal(non_white_pixels(&s, 0, y[2] - 8, s.w, y[2]), 0);
    free(s.px);
}

static void alpha_is_composited_over_white(void **state)
{
    char clear[600], half[600], out[600], err[512] = "";
    path_in(clear, sizeof clear, "clear.png");
    path_in(half, sizeof half, "half.png");
    path_in(out, sizeof out, "alpha.png");
    write_solid(clear, 8, 8, 255, 0, 0, 0);
    write_solid(half, 8, 8, 255, 0, 0, 128);
    const char *paths[] = {clear, half};
    assert_int_equal(
        npr_image_sheet(out, paths, NULL, 2, 4, TILE, err, sizeof err), 0);
    sheet s = read_sheet(out);
    int w, h, x, y;
    npr_image_sheet_size(2, 4, TILE, &w, &h);
    assert_int_equal(s.w, 8 + 2 * (64 + 8)); /* two columns, not four */
    assert_int_equal(s.h, h);
    tile(0, 4, &x, &y);
    assert_colour(&s, x + 32, y + 32, 255, 255, 255, 1);
    tile(1, 4, &x, &y);
    assert_colour(&s, x + 32, y + 32, 255, 127, 127, 3);
    free(s.px);
}

static void a_missing_file_still_gives_a_sheet(void **state)
{
    char out[600], err[512] = "";
    path_in(out, sizeof out, "missing.png");
    const char *paths[] = {"/nonexistent/capture-0000.png", ""};
    const char *labels[] = {"gone", "empty path"};
    assert_int_equal(
        npr_image_sheet(out, paths, labels, 2, 2, TILE, err, sizeof err), 0);
    sheet s = read_sheet(out);
    for (int k = 0; k < 2; k++) {
        int x, y;
        tile(k, 2, &x, &y);
        assert_colour(&s, x + 2, y + 2, 204, 204, 204, 1);
        assert_true(dark_pixels(&s, x, y, x + 64, y + 64) > 10);
    }
    free(s.px);
}

static void an_unwritable_sheet_fails_naming_its_path(void **state)
{
    char err[512] = "";
    const char *out = "/nonexistent-dir/sheet.png";
    const char *paths[] = {NULL};
    assert_int_equal(
        npr_image_sheet(out, paths, NULL, 1, 1, TILE, err, sizeof err), -1);
    assert_non_null(strstr(err, out));
}

static void a_sheet_too_large_fails_before_allocating(void **state)
{
    char out[600], err[512] = "";
    path_in(out, sizeof out, "huge.png");
    /* 20,000 tiles of 512 px in one row: 10 million pixels wide. */
    static const char *paths[20000];
    assert_int_equal(npr_image_sheet(out, paths, NULL, 20000, 20000, 512,
                                     err, sizeof err),
                     -1);
    assert_non_null(strstr(err, out));
    assert_non_null(strstr(err, "2^28"));
    struct stat st;
    assert_int_not_equal(stat(out, &st), 0);
}

static void without_a_font_the_sheet_is_written_unlabelled(void **state)
{
    char red[600], out[600], err[512] = "";
    path_in(red, sizeof red, "red.png");
    path_in(out, sizeof out, "nofont.png");
    write_solid(red, 16, 16, 200, 30, 30, 255);
    const char *paths[] = {red, NULL};
    const char *labels[] = {"cell 1", "cell 2"};
    setenv("NPR_FONT", "/nonexistent/font.ttf", 1);
    int rc = npr_image_sheet(out, paths, labels, 2, 2, TILE, err, sizeof err);
    unsetenv("NPR_FONT");
    assert_int_equal(rc, 1);
    assert_non_null(strstr(err, out));
    assert_non_null(strstr(err, "/nonexistent/font.ttf"));
    sheet s = read_sheet(out);
    int x, y;
    tile(0, 2, &x, &y);
    assert_colour(&s, x + 32, y + 32, 200, 30, 30, 2);
    assert_int_equal(non_white_pixels(&s, 0, y + TILE, s.w, s.h), 0);
    tile(1, 2, &x, &y);
    assert_colour(&s, x + 32, y + 32, 204, 204, 204, 1);
    free(s.px);
}

static void read_rgba_gives_back_what_write_png_wrote(void **state)
{
    enum { W = 5, H = 3 };
    unsigned char px[W * H * 4];
    for (int i = 0; i < W * H * 4; i++)
        px[i] = (unsigned char)(i * 7 + 1); /* alpha not 255 either */
    char path[600], err[512] = "";
    path_in(path, sizeof path, "roundtrip.png");
    assert_int_equal(npr_image_write_png(path, px, W, H, 1, err, sizeof err),
                     0);
    int w = 0, h = 0;
    unsigned char *back = NULL;
    assert_int_equal(
        npr_image_read_rgba(path, &w, &h, &back, err, sizeof err), 0);
    assert_int_equal(w, W);
    assert_int_equal(h, H);
    /* Written bottom-up, read top row first. */
    for (int y = 0; y < H; y++)
        assert_memory_equal(back + y * W * 4, px + (H - 1 - y) * W * 4, W * 4);
    free(back);

    back = (unsigned char *)"untouched";
    assert_int_equal(npr_image_read_rgba("/nonexistent/frame.png", &w, &h,
                                         &back, err, sizeof err),
                     -1);
    assert_null(back);
    assert_non_null(strstr(err, "/nonexistent/frame.png"));
}

int main(void)
{
    if (tmp_test_make(tmp, sizeof tmp, NPR_TEST_TMP, "sheet"))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(
            tiles_hold_their_frames_grey_where_none_and_labels_where_given),
        cmocka_unit_test(alpha_is_composited_over_white),
        cmocka_unit_test(a_missing_file_still_gives_a_sheet),
        cmocka_unit_test(an_unwritable_sheet_fails_naming_its_path),
        cmocka_unit_test(a_sheet_too_large_fails_before_allocating),
        cmocka_unit_test(without_a_font_the_sheet_is_written_unlabelled),
        cmocka_unit_test(read_rgba_gives_back_what_write_png_wrote),
    };
    return tmp_test_done(tmp, cmocka_run_group_tests(tests, NULL, NULL));
}
