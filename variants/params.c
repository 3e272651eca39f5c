#include "params.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "family.h"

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
    case NPR_PARAM_FAMILY: {
        size_t used = (size_t)snprintf(buf, n, "one of none");
        for (const npr_family *f = npr_families; f->name && used < n; f++)
            if (f->kind == NPR_FAMILY_SHADE && !f->hidden && !f->family_key)
                used += (size_t)snprintf(buf + used, n - used, "|%s",
                                         f->name);
        break;
    }
    case NPR_PARAM_UNIFORMS:
        snprintf(buf, n, "u_NAME=VALUE keys, VALUE a number, numbers joined "
                 "by '/' (0.2/0.4/0.6) or #rrggbb");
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

/* The shading family FAMILY takes (not hidden, not one placed by a key). */
static int is_shade_family(const char *name)
{
    const npr_family *f = npr_family_find(name);
    return f && f->kind == NPR_FAMILY_SHADE && !f->hidden && !f->family_key;
}

int npr_param_uniform_numbers(const char *text, double *out, int max,
                              int *is_color)
{
    float rgb[3];
    *is_color = 0;
    if (text[0] == '#') {
        if (parse_color(text, strlen(text), rgb) != 0)
            return -1;
        *is_color = 1;
        for (int k = 0; k < 3 && k < max; k++)
            out[k] = rgb[k];
        return 3;
    }
    int n = 0;
    for (const char *c = text;; n++) {
        char *end;
        errno = 0;
        double x = strtod(c, &end);
        if (errno || end == c || !isfinite(x) || isspace((unsigned char)*c) ||
            (*end && *end != '/'))
            return -1;
        if (n < max)
            out[n] = x;
        if (!*end)
            return n + 1;
        c = end + 1;
    }
}

/* A uniform key: u_ then letters, digits and '_' (a GLSL identifier). */
static int uniform_key_ok(const char *key)
{
    size_t p = strlen(NPR_UNIFORM_PREFIX);
    if (strncmp(key, NPR_UNIFORM_PREFIX, p) != 0 || !key[p])
        return 0;
    for (const char *c = key + p; *c; c++)
        if (!isalnum((unsigned char)*c) && *c != '_')
            return 0;
    return 1;
}

int npr_param_uniform_next(const npr_value *v, size_t *at, char *key,
                           size_t keylen, char *val, size_t vallen)
{
    const char *s = v->text + *at;
    if (!*s)
        return 0;
    size_t len = strcspn(s, ":"), klen = strcspn(s, "=");
    if (klen > len)
        klen = len;
    snprintf(key, keylen, "%.*s", (int)klen, s);
    snprintf(val, vallen, "%.*s", klen < len ? (int)(len - klen - 1) : 0,
             klen < len ? s + klen + 1 : "");
    *at += len + (s[len] == ':');
    return 1;
}

int npr_param_uniform_get(const npr_value *v, const char *key, char *out,
                          size_t n)
{
    char k[NPR_VALUE_TEXT_MAX], val[NPR_VALUE_TEXT_MAX];
    size_t at = 0;
    while (npr_param_uniform_next(v, &at, k, sizeof k, val, sizeof val))
        if (strcmp(k, key) == 0) {
            snprintf(out, n, "%s", val);
            return 0;
        }
    return -1;
}

/* Checks one item of a UNIFORMS value; 0, or -1 with a message. */
static int uniform_item_check(const char *key, const char *text, char *err,
                              size_t errlen)
{
    double x[16];
    int is_color;
    if (!uniform_key_ok(key)) {
        snprintf(err, errlen, "%s: a uniform key is u_ and then the "
                 "uniform's GLSL name (letters, digits, '_'), as the shader "
                 "declares it (u_tint sets uniform u_tint)", key);
        return -1;
    }
    if (npr_param_uniform_numbers(text, x, 16, &is_color) < 0) {
        snprintf(err, errlen, "%s=%s: a uniform's value is a number, "
                 "numbers joined by '/' for a vector or matrix "
                 "(0.2/0.4/0.6; ',' would start a sweep), or #rrggbb",
                 key, text);
        return -1;
    }
    return 0;
}

int npr_param_uniform_set(npr_value *v, const char *key, const char *text,
                          char *err, size_t errlen)
{
    if (uniform_item_check(key, text, err, errlen) != 0)
        return -1;
    if (strlen(key) + strlen(text) + 1 >= NPR_VALUE_TEXT_MAX) {
        snprintf(err, errlen, "%s=%s: the u_ keys of a cell hold at most %d "
                 "characters together", key, text, NPR_VALUE_TEXT_MAX - 1);
        return -1;
    }
    /* Rebuilt in name order, key's item replaced or inserted; a colour
     * in lower case, as COLOR writes it back. */
    char out[NPR_VALUE_TEXT_MAX * 2] = "", k[NPR_VALUE_TEXT_MAX],
         val[NPR_VALUE_TEXT_MAX], low[NPR_VALUE_TEXT_MAX];
    snprintf(low, sizeof low, "%s", text);
    for (char *c = low; low[0] == '#' && *c; c++)
        *c = (char)tolower((unsigned char)*c);
    text = low;
    size_t at = 0, used = 0;
    int put = 0;
    while (npr_param_uniform_next(v, &at, k, sizeof k, val, sizeof val)) {
        int cmp = strcmp(k, key);
        if (cmp >= 0 && !put && used < sizeof out) {
            used += (size_t)snprintf(out + used, sizeof out - used, "%s%s=%s",
                                     used ? ":" : "", key, text);
            put = 1;
        }
        if (cmp != 0 && used < sizeof out)
            used += (size_t)snprintf(out + used, sizeof out - used, "%s%s=%s",
                                     used ? ":" : "", k, val);
    }
    if (!put && used < sizeof out)
        used += (size_t)snprintf(out + used, sizeof out - used, "%s%s=%s",
                                 used ? ":" : "", key, text);
    if (used >= sizeof v->text) {
        snprintf(err, errlen, "%s=%s: the u_ keys of a cell hold at most %d "
                 "characters together", key, text, NPR_VALUE_TEXT_MAX - 1);
        return -1;
    }
    snprintf(v->text, sizeof v->text, "%s", out);
    return 0;
}

/* PATH: checked, and made absolute into out->text; 0 or -1 with err. */
static int parse_path(const npr_param_def *d, const char *text,
                      npr_value *out, char *err, size_t errlen)
{
    if (strpbrk(text, ":,")) {
        snprintf(err, errlen, "%s=%s: a file path in a spec cannot contain "
                 "':' or ',' (the spec grammar separates keys with ':' and "
                 "sweep values with ','): rename the file or link it under "
                 "a name without them", d->name, text);
        return -1;
    }
    if (!text[0] || text[0] == '/')
        return 0;
    char cwd[4096];
    if (!getcwd(cwd, sizeof cwd)) {
        snprintf(err, errlen, "%s=%s: the current directory, against which "
                 "a relative path is taken, is unknown: %s", d->name, text,
                 strerror(errno));
        return -1;
    }
    const char *rel = strncmp(text, "./", 2) == 0 ? text + 2 : text;
    int n = snprintf(out->text, sizeof out->text, "%s/%s",
                     strcmp(cwd, "/") == 0 ? "" : cwd, rel);
    if (n < 0 || (size_t)n >= sizeof out->text) {
        snprintf(err, errlen, "%s=%s: the path made absolute (%s/%s) is "
                 "longer than %d characters", d->name, text, cwd, rel,
                 NPR_VALUE_TEXT_MAX - 1);
        return -1;
    }
    return 0;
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
    case NPR_PARAM_PATH:
        return parse_path(d, text, out, err, errlen);
    case NPR_PARAM_UNIFORMS: {
        /* the gathered text: each item checked, and put in name order */
        npr_value v;
        memset(&v, 0, sizeof v);
        char k[NPR_VALUE_TEXT_MAX], val[NPR_VALUE_TEXT_MAX];
        size_t at = 0;
        while (npr_param_uniform_next(out, &at, k, sizeof k, val, sizeof val))
            if (npr_param_uniform_set(&v, k, val, err, errlen) != 0)
                return -1;
        *out = v;
        break;
    }
    case NPR_PARAM_FAMILY:
        bad = strcmp(text, "none") != 0 && !is_shade_family(text);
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
