#include "json.h"

#include <stdlib.h>
#include <string.h>

/* Length of the well-formed UTF-8 sequence at s (RFC 3629: no overlong
 * forms, no surrogates, nothing above U+10FFFF), or 0. */
static int utf8_len(const unsigned char *s)
{
    unsigned c = s[0];
    int n = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 ? 2 : 0;
    if (c >= 0xf5 || n == 0)
        return 0;
    for (int i = 1; i < n; i++)
        if ((s[i] & 0xc0) != 0x80)
            return 0;
    if ((c == 0xe0 && s[1] < 0xa0) || (c == 0xed && s[1] > 0x9f) ||
        (c == 0xf0 && s[1] < 0x90) || (c == 0xf4 && s[1] > 0x8f))
        return 0;
    return n;
}

void npr_json_string(FILE *f, const char *str)
{
    if (!str) {
        fputs("null", f);
        return;
    }
    const unsigned char *s = (const unsigned char *)str;
    fputc('"', f);
    while (*s) {
        unsigned c = *s;
        if (c == '"' || c == '\\') {
            fputc('\\', f);
            fputc((int)c, f);
        } else if (c == '\n') {
            fputs("\\n", f);
        } else if (c == '\t') {
            fputs("\\t", f);
        } else if (c == '\r') {
            fputs("\\r", f);
        } else if (c < 0x20) {
            fprintf(f, "\\u%04x", c);
        } else if (c >= 0x80) {
            int n = utf8_len(s);
            if (n == 0) {
                fputs("\\ufffd", f);
                s++;
                continue;
            }
            fwrite(s, 1, (size_t)n, f);
            s += n;
            continue;
        } else {
            fputc((int)c, f);
        }
        s++;
    }
    fputc('"', f);
}

/* The length of the JSON string at p (just past its opening quote) as
 * written, up to its closing quote or the end of the text. */
static size_t written_len(const char *p)
{
    const char *s = p;
    for (; *s && *s != '"'; s++)
        if (*s == '\\' && s[1])
            s++;
    return (size_t)(s - p);
}

/* The JSON string at *p (just past its opening quote) decoded into out
 * (room for written_len(*p) + 1 bytes: no escape decodes longer than it
 * is written), *p left past its closing quote. Returns 0, or -1 for a
 * string that ends too early or a malformed escape. */
static int read_string(const char **p, char *out)
{
    const char *s = *p;
    for (; *s && *s != '"'; s++) {
        if (*s != '\\') {
            *out++ = *s;
            continue;
        }
        char e = *++s;
        const char *plain = strchr("\"\\/bfnrt", e);
        if (e && plain) {
            *out++ = "\"\\/\b\f\n\r\t"[plain - "\"\\/bfnrt"];
            continue;
        }
        unsigned u = 0;
        for (int k = 1; e == 'u' && k <= 4; k++) {
            char h = s[k];
            int d = h >= '0' && h <= '9'   ? h - '0'
                    : h >= 'a' && h <= 'f' ? h - 'a' + 10
                    : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                           : -1;
            if (d < 0)
                return -1;
            u = u * 16 + (unsigned)d;
        }
        if (e != 'u')
            return -1;
        s += 4;
        if (u >= 0xd800 && u <= 0xdfff)
            u = 0xfffd; /* env.json never writes surrogates */
        if (u < 0x80) {
            *out++ = (char)u;
        } else if (u < 0x800) {
            *out++ = (char)(0xc0 | u >> 6);
            *out++ = (char)(0x80 | (u & 0x3f));
        } else {
            *out++ = (char)(0xe0 | u >> 12);
            *out++ = (char)(0x80 | (u >> 6 & 0x3f));
            *out++ = (char)(0x80 | (u & 0x3f));
        }
    }
    if (*s != '"')
        return -1;
    *out = '\0';
    *p = s + 1;
    return 0;
}

int npr_json_strings(const char *json, const char *key, char ***items)
{
    char pat[128];
    snprintf(pat, sizeof pat, "\"%s\": [", key);
    const char *p = json ? strstr(json, pat) : NULL;
    *items = NULL;
    if (!p)
        return -1;
    p += strlen(pat);
    size_t room = strlen(p) + 1;
    int n = 0;
    char **v = calloc(room / 2 + 2, sizeof *v); /* each item takes >= 2 */
    for (p += strspn(p, " \n"); v && *p == '"'; p += strspn(p, " ,\n")) {
        p++;
        /* each item its own length: room for all of them, each, made
         * thousands of empty items cost thousands of copies of the text */
        if (!(v[n] = malloc(written_len(p) + 1)) ||
            read_string(&p, v[n]) != 0)
            goto bad;
        n++;
    }
    if (v && *p == ']') {
        *items = v;
        return n;
    }
bad:
    for (int i = 0; v && i <= n; i++)
        free(v[i]);
    free(v);
    return -1;
}

/* ---- checking ------------------------------------------------------------ */

typedef struct json_in {
    const unsigned char *p, *end;
    long line;
    const char *why; /* the first fault; NULL while there is none */
} json_in;

static int fault(json_in *in, const char *why)
{
    if (!in->why)
        in->why = why;
    return -1;
}

static void skip_space(json_in *in)
{
    for (; in->p < in->end; in->p++) {
        if (*in->p == '\n')
            in->line++;
        else if (*in->p != ' ' && *in->p != '\t' && *in->p != '\r')
            return;
    }
}

/* Whether the next byte is c; takes it when it is. */
static int take(json_in *in, char c)
{
    if (in->p < in->end && *in->p == (unsigned char)c) {
        in->p++;
        return 1;
    }
    return 0;
}

static int is_digit(json_in *in)
{
    return in->p < in->end && *in->p >= '0' && *in->p <= '9';
}

static int check_string(json_in *in)
{
    in->p++; /* the opening quote */
    while (in->p < in->end) {
        unsigned c = *in->p;
        if (c == '"') {
            in->p++;
            return 0;
        }
        if (c < 0x20)
            return fault(in, c == '\n' ? "a string not closed on its line"
                                        : "a control character in a string");
        if (c == '\\') {
            if (in->end - in->p < 2)
                break;
            unsigned e = in->p[1];
            in->p += 2;
            if (e == 'u') {
                for (int k = 0; k < 4; k++, in->p++)
                    if (in->p >= in->end || !strchr("0123456789abcdefABCDEF",
                                                    *in->p) || !*in->p)
                        return fault(in, "a \\u escape without 4 hex "
                                         "digits");
            } else if (!strchr("\"\\/bfnrt", (int)e) || !e) {
                return fault(in, "an unknown escape in a string");
            }
            continue;
        }
        int n = c < 0x80 ? 1 : 0;
        if (!n && in->end - in->p >= 4)
            n = utf8_len(in->p);
        else if (!n) { /* near the end: utf8_len may look 3 bytes on */
            unsigned char tail[4] = {0};
            memcpy(tail, in->p, (size_t)(in->end - in->p));
            n = utf8_len(tail);
        }
        if (!n)
            return fault(in, "a string that is not UTF-8");
        in->p += n;
    }
    return fault(in, "the file ends inside a string");
}

static int check_number(json_in *in)
{
    take(in, '-');
    if (!is_digit(in))
        return fault(in, "a number without digits");
    if (!take(in, '0'))
        while (is_digit(in))
            in->p++;
    if (take(in, '.')) {
        if (!is_digit(in))
            return fault(in, "a number without digits after its point");
        while (is_digit(in))
            in->p++;
    }
    if (take(in, 'e') || take(in, 'E')) {
        if (!take(in, '+'))
            take(in, '-');
        if (!is_digit(in))
            return fault(in, "a number without digits in its exponent");
        while (is_digit(in))
            in->p++;
    }
    return 0;
}

static int check_value(json_in *in, int depth);

/* An array or object, from its opening bracket; close is ']' or '}'. */
static int check_container(json_in *in, int depth, char close)
{
    if (depth >= NPR_JSON_DEPTH_MAX)
        return fault(in, "arrays or objects nested too deep");
    in->p++;
    skip_space(in);
    if (take(in, close))
        return 0;
    for (;;) {
        if (close == '}') {
            if (in->p >= in->end || *in->p != '"')
                return fault(in, in->p >= in->end
                                     ? "the file ends inside an object"
                                     : "a key that is not a string");
            if (check_string(in) != 0)
                return -1;
            skip_space(in);
            if (!take(in, ':'))
                return fault(in, in->p >= in->end
                                     ? "the file ends inside an object"
                                     : "no ':' after a key");
        }
        if (check_value(in, depth + 1) != 0)
            return -1;
        skip_space(in);
        if (take(in, close))
            return 0;
        if (!take(in, ','))
            return fault(in, in->p >= in->end
                                 ? (close == '}'
                                        ? "the file ends inside an object"
                                        : "the file ends inside an array")
                             : close == '}' ? "no ',' or '}' after a value"
                                            : "no ',' or ']' after a value");
        skip_space(in);
    }
}

static int check_value(json_in *in, int depth)
{
    skip_space(in);
    if (in->p >= in->end)
        return fault(in, "the file ends where a value should be");
    static const char *const words[] = {"true", "false", "null"};
    switch (*in->p) {
    case '{':
        return check_container(in, depth, '}');
    case '[':
        return check_container(in, depth, ']');
    case '"':
        return check_string(in);
    case 't':
    case 'f':
    case 'n':
        for (int k = 0; k < 3; k++) {
            size_t n = strlen(words[k]);
            if ((size_t)(in->end - in->p) >= n &&
                memcmp(in->p, words[k], n) == 0) {
                in->p += n;
                return 0;
            }
        }
        return fault(in, "a word that is not true, false or null");
    default:
        if (*in->p == '-' || (*in->p >= '0' && *in->p <= '9'))
            return check_number(in);
        return fault(in, "no value where one should be");
    }
}

int npr_json_check(const char *text, size_t len, long *line,
                   const char **why)
{
    json_in in = {(const unsigned char *)text,
                  (const unsigned char *)text + len, 1, NULL};
    if (check_value(&in, 0) == 0) {
        skip_space(&in);
        if (in.p < in.end)
            fault(&in, "more after the end of the value");
    }
    *line = in.line;
    *why = in.why;
    return in.why ? -1 : 0;
}
