/*
 * Stroke textures for pencil shading (see pencil_tex.h).
 *
 * The 2004 program's textures: one jittered pencil line across each of a
 * band's horizontal sections. Tonal art maps after Praun, Hoppe, Webb and
 * Finkelstein, "Real-Time Hatching", SIGGRAPH 2001, section 3.2: strokes
 * added from the lightest tone to the darkest and from the coarsest mip
 * level to the finest until each level reaches its tone, without the
 * paper's choice among candidate strokes.
 *
 * Ink composites multiplicatively, lum *= 1 - INK * pressure * coverage,
 * so adding a stroke never lightens a texel: that makes the nesting of a
 * tonal art map hold texel by texel, in bytes as in floats. Coverage is the
 * share of a texel-wide box across the stroke that the stroke covers
 * (exact for a straight stroke seen across its length; strokes thinner
 * than a texel keep their ink, spread out).
 */
#include "pencil_tex.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "check.h"
#include "rng.h"

/* One stroke at full pressure leaves 1 - INK of the paper's luminance: the
 * tone floor of npr_tam_target, so one stroke reads as the darkest tone. */
#define INK 0.85

#define TWO_PI 6.28318530717958647692

/* The seed's domains: the same (seed, variant, level) gives unrelated
 * streams for the two kinds of texture. */
enum { DOMAIN_2004 = 1, DOMAIN_TAM = 2 };

/* splitmix64 (rng.h): its hash makes the seed, its stream draws the
 * choices. */
typedef struct rng {
    uint64_t s;
} rng;

static rng rng_for(int domain, unsigned seed, int variant, int a, int b)
{
    uint64_t h = npr_hash64((uint64_t)domain);
    h = npr_hash64(h ^ seed);
    h = npr_hash64(h ^ (uint64_t)(uint32_t)variant);
    h = npr_hash64(h ^ (uint64_t)(uint32_t)a);
    h = npr_hash64(h ^ (uint64_t)(uint32_t)b);
    return (rng){h};
}

/* Uniform in [0, 1), 53 bits. */
static double rng_unit(rng *r)
{
    return npr_splitmix64_unit(&r->s);
}

/* An integer in [lo, hi]. */
static int rng_int(rng *r, int lo, int hi)
{
    return lo + (int)(rng_unit(r) * (hi - lo + 1));
}

/* The share of the texel-wide box [d - 1/2, d + 1/2] across a stroke of
 * width w centred at 0 that the stroke covers. For w >= 1 it is
 * clamp(w/2 + 1/2 - |d|, 0, 1); over a column of texels it sums to w. */
static double coverage(double d, double w)
{
    d = fabs(d);
    double hi = d + 0.5 < 0.5 * w ? d + 0.5 : 0.5 * w;
    double lo = d - 0.5 > -0.5 * w ? d - 0.5 : -0.5 * w;
    return hi > lo ? hi - lo : 0.0;
}

static int wrap(long i, int n)
{
    if (i >= 0 && i < n) /* nearly always: spare the division */
        return (int)i;
    long r = i % n;
    return (int)(r < 0 ? r + n : r);
}

static unsigned char to_byte(double lum)
{
    return (unsigned char)(255.0 * lum + 0.5);
}

/* size bounds the column on the stack and the mip chain, levels the
 * callers' per-level arrays: checked in every build. */
static void check_params(const npr_pencil_tex_params *p)
{
    NPR_CHECK(p, "no pencil texture parameters");
    NPR_CHECK(p->size >= NPR_PENCIL_MIN_SIZE && p->size <= NPR_PENCIL_MAX_SIZE,
              "pencil texture size %d", p->size);
    NPR_CHECK(p->levels >= 1 && p->levels <= NPR_PENCIL_MAX_LEVELS,
              "pencil levels %d", p->levels);
    assert(p->strokes >= p->levels);
    assert(p->jitter >= 0.0f && p->jitter <= 1.0f);
    assert(p->width > 0.0f && isfinite(p->width));
}

int npr_pencil_stroke_count(const npr_pencil_tex_params *p, int k)
{
    NPR_CHECK(p && p->levels >= 1 && p->levels <= NPR_PENCIL_MAX_LEVELS,
              "pencil levels %d", p ? p->levels : 0);
    assert(p->strokes >= p->levels);
    NPR_CHECK(k >= 0 && k < p->levels, "band %d of %d", k, p->levels);
    /* round(strokes * (L - k) / L) in integers. Neighbouring bands'
     * numerators differ by 2 * strokes >= 2L, so the counts fall by at least
     * one a band, and the last is round(strokes / L) >= 1. */
    long long l = p->levels;
    return (int)((2LL * p->strokes * (l - k) + l) / (2 * l));
}

/* ---- The 2004 program's textures ---- */

/* The wobble and pressure of one section's line, periodic over the
 * texture's width (integer frequencies) so that it tiles. */
typedef struct line_shape {
    double freq[3], phase[3];     /* jitter harmonics */
    double pfreq[2], pphase[2];   /* pressure harmonics */
} line_shape;

/* The harmonics' weights: they sum to 1, so |wobble| <= 1 and the line
 * keeps within jitter * h / 2 of its section's centre. */
static const double wobble_weight[3] = {0.5, 0.3, 0.2};
static const double pressure_weight[2] = {0.6, 0.4};

static line_shape line_shape_for(const npr_pencil_tex_params *p, int level,
                                 int variant, int section)
{
    rng r = rng_for(DOMAIN_2004, p->seed, variant, level, section);
    static const int lo[3] = {1, 3, 6}, hi[3] = {2, 5, 10};
    line_shape s;
    for (int j = 0; j < 3; j++) {
        s.freq[j] = rng_int(&r, lo[j], hi[j]);
        s.phase[j] = TWO_PI * rng_unit(&r);
    }
    s.pfreq[0] = rng_int(&r, 1, 3);
    s.pfreq[1] = rng_int(&r, 4, 8);
    for (int j = 0; j < 2; j++)
        s.pphase[j] = TWO_PI * rng_unit(&r);
    return s;
}

void npr_pencil_texture(const npr_pencil_tex_params *p, int level,
                        int variant, unsigned char *out)
{
    check_params(p);
    NPR_CHECK(level >= 0 && level < p->levels, "level %d of %d", level,
              p->levels);
    assert(variant >= 0);
    NPR_CHECK(out, "no output texture");
    const int size = p->size, n = npr_pencil_stroke_count(p, level);
    const double h = (double)size / n, amp = 0.5 * p->jitter * h;
    const double w = p->width, reach = 0.5 * w + 0.5;
    float col[NPR_PENCIL_MAX_SIZE];

    /* Column by column, so that the compositing runs in float on a column
     * on the stack; each section's shape is drawn again from its own
     * stream, which costs less than the trigonometry. */
    for (int x = 0; x < size; x++) {
        const double a = TWO_PI * (x + 0.5) / size;
        for (int y = 0; y < size; y++)
            col[y] = 1.0f;
        for (int i = 0; i < n; i++) {
            line_shape s = line_shape_for(p, level, variant, i);
            double f = 0.0, df = 0.0, g = 0.0;
            for (int j = 0; j < 3; j++) {
                double t = s.freq[j] * a + s.phase[j];
                f += wobble_weight[j] * sin(t);
                df += wobble_weight[j] * s.freq[j] * cos(t);
            }
            for (int j = 0; j < 2; j++)
                g += pressure_weight[j] * sin(s.pfreq[j] * a + s.pphase[j]);
            const double yc = (i + 0.5) * h + amp * f;
            const double slope = amp * df * TWO_PI / size;
            /* The distance across the line to first order: the vertical
             * offset times cos of the line's angle. */
            const double stretch = sqrt(1.0 + slope * slope);
            const double pressure = 0.8 + 0.2 * g; /* in [0.6, 1] */
            long lo = (long)floor(yc - reach * stretch) - 1;
            long hi = (long)ceil(yc + reach * stretch) + 1;
            if (hi - lo + 1 > size) { /* wider than the texture */
                lo = (long)floor(yc) - size / 2;
                hi = lo + size - 1;
            }
            for (long y = lo; y <= hi; y++) {
                double c = coverage((y + 0.5 - yc) / stretch, w);
                if (c > 0.0)
                    col[wrap(y, size)] *= (float)(1.0 - INK * pressure * c);
            }
        }
        for (int y = 0; y < size; y++)
            out[(size_t)y * size + x] = to_byte(col[y]);
    }
}

/* ---- Tonal art maps ---- */

int npr_tam_mip_count(int size)
{
    NPR_CHECK(size >= NPR_PENCIL_MIN_SIZE && size <= NPR_PENCIL_MAX_SIZE,
              "tonal art map size %d", size);
    int m = 0;
    while ((size >> m) >= NPR_PENCIL_MIN_SIZE)
        m++;
    return m;
}

double npr_tam_luminance(double t)
{
    return (1.0 - INK) + INK * t;
}

double npr_tam_tone(double lum)
{
    return 1.0 - (1.0 - lum) / INK;
}

double npr_tam_target(int k, int levels)
{
    NPR_CHECK(levels >= 1 && levels <= NPR_PENCIL_MAX_LEVELS,
              "tonal art map levels %d", levels);
    NPR_CHECK(k >= 0 && k < levels, "band %d of %d", k, levels);
    /* npr_tam_luminance((k + 0.5) / levels), in the order of operations
     * the maps were first built with, so that their bytes stay the same */
    return (1.0 - INK) + INK * (k + 0.5) / levels;
}

/* A straight stroke on the unit torus: from (x, y) along (dx, dy), the
 * major axis first (dx for a horizontal stroke, dy for a vertical one). */
typedef struct tam_stroke {
    int vertical;
    double u, v;     /* start along the major and the minor axis, [0, 1) */
    double len;      /* length, a fraction of the texture's side */
    double cu, cv;   /* direction: cu = cos(angle) > 0, cv = sin(angle) */
    double pressure;
} tam_stroke;

/* Draws st into the level of side s (write != 0) or only measures it, and
 * returns the luminance it takes away, summed over texels. Texel centres
 * nearer than w/2 + 1/2 to the segment take ink; the ends are round. A
 * stroke long enough to meet itself round the torus inks the overlap
 * twice, as two strokes would. */
static double tam_stroke_draw(float *lv, int s, const tam_stroke *st,
                              double w, int write)
{
    const double u0 = st->u * s, v0 = st->v * s, l = st->len * s;
    const double u1 = u0 + l * st->cu, reach = 0.5 * w + 0.5;
    const double slope = st->cv / st->cu;
    const double ink = INK * st->pressure;
    /* A texel centre within reach of the segment lies within rv of vc
     * across: reach / cos(angle) beside the segment, and beyond its ends
     * reach + t |sin(angle)| with t < reach / cos(angle). */
    const double rv = reach * (1.0 + fabs(slope)) + 1e-9;
    double taken = 0.0;
    for (long i = (long)floor(u0 - reach); i <= (long)ceil(u1 + reach);
         i++) {
        double uc = i + 0.5;
        double ua = uc < u0 ? u0 : uc > u1 ? u1 : uc;
        double vc = v0 + (ua - u0) * slope;
        for (long j = (long)floor(vc - rv - 0.5);
             j <= (long)ceil(vc + rv - 0.5); j++) {
            /* The distance from the texel centre to the segment. */
            double du = uc - u0, dv = j + 0.5 - v0;
            double t = du * st->cu + dv * st->cv;
            t = t < 0.0 ? 0.0 : t > l ? l : t;
            double eu = du - t * st->cu, ev = dv - t * st->cv;
            double c = coverage(sqrt(eu * eu + ev * ev), w);
            if (c <= 0.0)
                continue;
            int a = wrap(i, s), b = wrap(j, s);
            float *texel = st->vertical ? &lv[(size_t)a * s + b]
                                        : &lv[(size_t)b * s + a];
            float before = *texel, after = before * (float)(1.0 - ink * c);
            taken += (double)before - after;
            if (write)
                *texel = after;
        }
    }
    return taken;
}

static tam_stroke tam_stroke_random(rng *r, int vertical)
{
    tam_stroke st;
    st.vertical = vertical;
    st.u = rng_unit(r);
    st.v = rng_unit(r);
    st.len = 0.3 + 0.7 * rng_unit(r);
    double angle = 0.05 * (2.0 * rng_unit(r) - 1.0); /* about 3 degrees */
    st.cu = cos(angle);
    st.cv = sin(angle);
    st.pressure = 0.75 + 0.25 * rng_unit(r);
    return st;
}

/* A level stops this close above its target: a quarter of a byte. */
#define TAM_SLACK (0.25 / 255.0)

/* Random strokes are 0.3 to 1 of the side long; a shortened one no less
 * than this, so that it does not shrink to a speck at the finer levels
 * (it is drawn lighter instead). */
#define TAM_SHORTEST 0.15

/* Adds strokes to level m of the chain (and every finer level) until its
 * mean reaches `target`, or until the cap. The stroke that would take the
 * level below its target is shortened (down to TAM_SHORTEST), then
 * lightened, so that the level lands on it rather than up to a whole
 * stroke beyond, which at 8 x 8 is a tenth of the tone range. */
static void tam_fill_level(float *const *chain, int size, int m,
                           double target, int cross, double w, rng *r)
{
    const int s = size >> m;
    const double n = (double)s * s;
    double sum = 0.0;
    for (size_t i = 0; i < (size_t)s * s; i++)
        sum += chain[m][i];
    /* Random strokes (mean length 0.65 s, mean pressure 0.875) take the
     * mean from 1 to the darkest target, 1 - INK + INK / 32, in about
     * 3.6 s / w of them. The cap is 16 s / w, more than four times that,
     * with w taken as at least 1/16 texel so that it stays bounded. */
    const long cap = 64 + (long)(16.0 * s / fmax(w, 1.0 / 16.0));
    for (long count = 0; sum / n > target + TAM_SLACK && count < cap;
         count++) {
        tam_stroke st = tam_stroke_random(r, cross && count % 2 == 0);
        double gap = sum - target * n;
        /* The most it can take: every texel it visits, at full ink and
         * luminance. Only then is it measured before it is drawn. */
        double bound = INK * st.pressure * (st.len * s + w + 4.0) * (w + 6.0);
        if (bound > gap) {
            double full = tam_stroke_draw(chain[m], s, &st, w, 0);
            if (full > gap) {
                tam_stroke brief = st;
                brief.len = TAM_SHORTEST;
                double least = tam_stroke_draw(chain[m], s, &brief, w, 0);
                /* What a stroke takes grows about linearly with length. */
                if (least < gap)
                    st.len = TAM_SHORTEST + (st.len - TAM_SHORTEST) *
                                                (gap - least) / (full - least);
                else
                    st.len = TAM_SHORTEST;
                double part = tam_stroke_draw(chain[m], s, &st, w, 0);
                if (part <= 0.0)
                    continue;
                if (part > gap)
                    st.pressure *= gap / part;
            }
        }
        sum -= tam_stroke_draw(chain[m], s, &st, w, 1);
        for (int f = m - 1; f >= 0; f--)
            tam_stroke_draw(chain[f], size >> f, &st, w, 1);
    }
}

int npr_tam_build(const npr_pencil_tex_params *p, int variant,
                  unsigned char *const *out)
{
    check_params(p);
    assert(variant >= 0);
    NPR_CHECK(out, "no output textures");
    const int size = p->size, levels = p->levels;
    const int mips = npr_tam_mip_count(size);
    float *chain[16]; /* 4096 has 10 levels */
    size_t total = 0;
    for (int m = 0; m < mips; m++)
        total += (size_t)(size >> m) * (size >> m);
    float *work = malloc(total * sizeof *work);
    if (!work)
        return -1;
    for (size_t i = 0; i < total; i++)
        work[i] = 1.0f;
    total = 0;
    for (int m = 0; m < mips; m++) {
        chain[m] = work + total;
        total += (size_t)(size >> m) * (size >> m);
    }

    /* One chain from the lightest band to the darkest: each band starts
     * from the one lighter, which is what nests them. */
    for (int k = levels - 1; k >= 0; k--) {
        /* Cross-hatching in the darker half of the tones, t < 1/2, as in
         * Praun et al.'s figures. */
        int cross = 2 * k + 1 < levels;
        double target = npr_tam_target(k, levels);
        for (int m = mips - 1; m >= 0; m--) {
            rng r = rng_for(DOMAIN_TAM, p->seed, variant, k, m);
            tam_fill_level(chain, size, m, target, cross, p->width, &r);
        }
        for (int m = 0; m < mips; m++) {
            size_t n = (size_t)(size >> m) * (size >> m);
            unsigned char *dst = out[(size_t)k * mips + m];
            NPR_CHECK(dst, "no texture for band %d, mip %d", k, m);
            for (size_t i = 0; i < n; i++)
                dst[i] = to_byte(chain[m][i]);
        }
    }
    free(work);
    return 0;
}

double npr_pencil_mean(const unsigned char *texels, size_t n)
{
    NPR_CHECK(texels || n == 0, "no texels to average (%zu)", n);
    if (n == 0)
        return 1.0; /* no texels, no ink */
    uint64_t sum = 0;
    for (size_t i = 0; i < n; i++)
        sum += texels[i];
    return (double)sum / (255.0 * (double)n);
}
