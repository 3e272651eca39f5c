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

/* The JSON string at *p (just past its opening quote) decoded into out
 * (room for strlen(*p) + 1 bytes: no escape decodes longer than it is
 * written), *p left past its closing quote. Returns 0, or -1 for a string
 * that ends too early or a malformed escape. */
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
        if (!(v[n] = malloc(room)) || read_string(&p, v[n]) != 0)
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
