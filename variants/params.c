#include "params.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const type_words[] = {
#define NPR_PARAM_TYPE_WORD(id, what) what,
    NPR_PARAM_TYPES(NPR_PARAM_TYPE_WORD)
#undef NPR_PARAM_TYPE_WORD
};

int npr_param_find(const npr_param_def *defs, const char *name)
{
    for (int i = 0; defs && defs[i].name; i++)
        if (strcmp(defs[i].name, name) == 0)
            return i;
    return -1;
}

int npr_param_count(const npr_param_def *defs)
{
    int n = 0;
    while (defs && defs[n].name)
        n++;
    return n;
}

void npr_param_describe(const npr_param_def *d, char *buf, size_t n)
{
    switch (d->type) {
    case NPR_PARAM_INT:
        snprintf(buf, n, "an integer in %.0f..%.0f%s%s", d->min, d->max,
                 d->choices ? ", or " : "", d->choices ? d->choices : "");
        break;
    case NPR_PARAM_FLOAT:
        snprintf(buf, n, "a number in %g..%g%s%s", d->min, d->max,
                 d->choices ? ", or " : "", d->choices ? d->choices : "");
        break;
    case NPR_PARAM_SIZE:
        snprintf(buf, n, "WxH with each side in %.0f..%.0f", d->min, d->max);
        break;
    case NPR_PARAM_ENUM:
        snprintf(buf, n, "one of %s", d->choices);
        break;
    default:
        snprintf(buf, n, "%s", type_words[d->type]);
        break;
    }
}

/* Parses a whole-string integer; 0 on success. */
static int parse_long(const char *s, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || isspace((unsigned char)*s))
        return -1;
    *out = v;
    return 0;
}

static int parse_enum(const char *choices, const char *s, long *index)
{
    size_t n = strlen(s);
    long i = 0;
    for (const char *c = choices; *c; i++) {
        const char *bar = strchr(c, '|');
        size_t len = bar ? (size_t)(bar - c) : strlen(c);
        if (len == n && strncmp(c, s, n) == 0) {
            *index = i;
            return 0;
        }
        c += len + (bar != NULL);
    }
    return -1;
}

/* The shortest text that reads back as x: plain decimals where they are
 * short (120, 0.5), exponent form otherwise (1e-09). */
static void canonical_float(double x, char *out, size_t n)
{
    char t[64];
    snprintf(out, n, "%.17g", x);
    if (fabs(x) < 1e15 && (x == 0.0 || fabs(x) >= 1e-4))
        for (int d = 0; d <= 17; d++) {
            snprintf(t, sizeof t, "%.*f", d, x);
            if (strtod(t, NULL) == x) {
                snprintf(out, n, "%s", t);
                return;
            }
        }
    for (int prec = 1; prec < 17; prec++) {
        snprintf(t, sizeof t, "%.*g", prec, x);
        if (strtod(t, NULL) == x) {
            snprintf(out, n, "%s", t);
            return;
        }
    }
}

static int hexval(int c)
{
    return isdigit(c) ? c - '0' : tolower(c) - 'a' + 10;
}

/* Parses one "#rrggbb" (exactly 7 characters at s) into rgb; 0 on success. */
static int parse_color(const char *s, size_t len, float rgb[3])
{
    if (len != 7 || s[0] != '#')
        return -1;
    for (int k = 1; k < 7; k++)
        if (!isxdigit((unsigned char)s[k]))
            return -1;
    for (int k = 0; k < 3; k++)
        rgb[k] = (float)(hexval(s[1 + 2 * k]) * 16 + hexval(s[2 + 2 * k])) /
                 255.0f;
    return 0;
}

/* Counts and checks a COLOR_LIST text; -1 when an item is not #rrggbb. */
static long parse_color_list(const char *text)
{
    float rgb[3];
    long n = 0;
    if (strcmp(text, "none") == 0)
        return 0;
    for (const char *c = text;; n++) {
        const char *plus = strchr(c, '+');
        size_t len = plus ? (size_t)(plus - c) : strlen(c);
        if (parse_color(c, len, rgb) != 0)
            return -1;
        if (!plus)
            return n + 1;
        c = plus + 1;
    }
}

int npr_param_color_list(const npr_value *v, float out[][3], int max)
{
    assert(max >= 0);
    int n = 0;
    if (v->i == 0)
        return 0;
    for (const char *c = v->text; n < max && n < v->i; n++) {
        int ok = parse_color(c, 7, out[n]) == 0;
        assert(ok && "COLOR_LIST value was not parsed by npr_param_parse");
        (void)ok;
        c += 8; /* "#rrggbb+" */
    }
    return n;
}

int npr_param_parse(const npr_param_def *d, const char *text, npr_value *out,
                    char *err, size_t errlen)
{
    char allowed[256];
    int bad = 0;

    memset(out, 0, sizeof *out);
    if (strlen(text) >= sizeof out->text) {
        snprintf(err, errlen, "%s: the value is longer than %d characters",
                 d->name, NPR_VALUE_TEXT_MAX - 1);
        return -1;
    }
    snprintf(out->text, sizeof out->text, "%s", text);

    switch (d->type) {
    case NPR_PARAM_INT:
        /* An INT's choices are words it takes besides numbers (repeat=auto):
         * the k-th word is the value min - 1 - k. */
        if (d->choices && parse_enum(d->choices, text, &out->i) == 0) {
            out->i = (long)d->min - 1 - out->i;
            break;
        }
        bad = parse_long(text, &out->i) || out->i < d->min || out->i > d->max;
        if (!bad) /* canonical: "+010" is written back as "10" */
            snprintf(out->text, sizeof out->text, "%ld", out->i);
        break;
    case NPR_PARAM_FLOAT: {
        /* A FLOAT's choices are words it takes besides numbers (lod=auto):
         * the k-th word is i = k + 1 with f = 0; a number has i = 0. */
        out->i = 0;
        if (d->choices && parse_enum(d->choices, text, &out->i) == 0) {
            out->i += 1;
            out->f = 0.0;
            break;
        }
        char *end;
        errno = 0;
        out->f = strtod(text, &end);
        bad = errno || end == text || *end || !isfinite(out->f) ||
              out->f < d->min || out->f > d->max;
        if (!bad)
            canonical_float(out->f, out->text, sizeof out->text);
        break;
    }
    case NPR_PARAM_COLOR:
        bad = strlen(text) != 7 || text[0] != '#';
        for (int k = 1; !bad && k < 7; k++)
            bad = !isxdigit((unsigned char)text[k]);
        for (int k = 0; !bad && k < 3; k++) {
            int byte = hexval(text[1 + 2 * k]) * 16 + hexval(text[2 + 2 * k]);
            out->rgb[k] = (float)byte / 255.0f;
            out->text[1 + 2 * k] = (char)tolower(text[1 + 2 * k]);
            out->text[2 + 2 * k] = (char)tolower(text[2 + 2 * k]);
        }
        break;
    case NPR_PARAM_ENUM:
        bad = parse_enum(d->choices, text, &out->i) != 0;
        break;
    case NPR_PARAM_SIZE: {
        const char *x = strchr(text, 'x');
        char w[32];
        bad = !x || (size_t)(x - text) >= sizeof w;
        if (!bad) {
            memcpy(w, text, (size_t)(x - text));
            w[x - text] = '\0';
            bad = parse_long(w, &out->i) || parse_long(x + 1, &out->j) ||
                  out->i < d->min || out->i > d->max || out->j < d->min ||
                  out->j > d->max;
        }
        if (!bad)
            snprintf(out->text, sizeof out->text, "%ldx%ld", out->i, out->j);
        break;
    }
    case NPR_PARAM_STRING:
        /* Empty only as a default that means "unset" (flight=): a spec
         * cannot give an empty value. */
        bad = text[0] == '\0' && d->def && d->def[0] != '\0';
        break;
    case NPR_PARAM_COLOR_LIST:
        out->i = parse_color_list(text);
        bad = out->i < 0;
        for (char *c = out->text; !bad && *c; c++)
            *c = (char)tolower((unsigned char)*c);
        break;
    default:
        assert(!"unknown parameter type");
    }
    if (bad) {
        npr_param_describe(d, allowed, sizeof allowed);
        snprintf(err, errlen, "%s=%s: %s must be %s", d->name, text, d->name,
                 allowed);
        return -1;
    }
    return 0;
}
