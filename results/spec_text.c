#include "spec_text.h"

#include <stdio.h>
#include <string.h>

const npr_spec_key npr_spec_keys[] = {
#define NPR_SPEC_KEY(id, name, type, def, min, max, choices, attrs, implied, \
                     tol, help)                                              \
    {name, attrs, implied, tol},
    NPR_HARNESS_KEYS(NPR_SPEC_KEY)
#undef NPR_SPEC_KEY
    {NULL, 0, NULL, 0},
};

const npr_spec_key *npr_spec_key_find(const char *name)
{
    for (const npr_spec_key *k = npr_spec_keys; k->name; k++)
        if (strcmp(k->name, name) == 0)
            return k;
    return NULL;
}

static int token_is(const char *p, size_t len, const char *key, size_t k)
{
    return len > k && strncmp(p, key, k) == 0 && p[k] == '=';
}

void npr_spec_value(const char *spec, const char *key, char *out, size_t n)
{
    size_t k = strlen(key);
    out[0] = '\0';
    for (const char *p = spec; *p;) {
        size_t len = strcspn(p, ":");
        if (token_is(p, len, key, k)) {
            snprintf(out, n, "%.*s", (int)(len - k - 1), p + k + 1);
            return;
        }
        p += len;
        if (*p == ':')
            p++;
    }
}

void npr_spec_without(const char *spec, const char *key, char *out,
                      size_t n)
{
    npr_spec_without_keys(spec, &key, 1, out, n);
}

/* Whether the token p (len bytes) is key= of one of keys. */
static int token_in(const char *p, size_t len, const char *const *keys,
                    size_t nkeys)
{
    for (size_t i = 0; i < nkeys; i++)
        if (token_is(p, len, keys[i], strlen(keys[i])))
            return 1;
    return 0;
}

void npr_spec_without_keys(const char *spec, const char *const *keys,
                           size_t nkeys, char *out, size_t n)
{
    size_t o = 0;
    out[0] = '\0';
    for (const char *p = spec; *p;) {
        size_t len = strcspn(p, ":"), sep = o ? 1 : 0;
        if (!token_in(p, len, keys, nkeys) && o + sep + len < n) {
            snprintf(out + o, n - o, "%s%.*s", sep ? ":" : "", (int)len, p);
            o += sep + len;
        }
        p += len;
        if (*p == ':')
            p++;
    }
}

void npr_spec_without_attrs(const char *spec, unsigned attrs, char *out,
                            size_t n)
{
    const char *keys[sizeof npr_spec_keys / sizeof *npr_spec_keys];
    size_t nkeys = 0;
    for (const npr_spec_key *k = npr_spec_keys; k->name; k++)
        if (k->attrs & attrs)
            keys[nkeys++] = k->name;
    npr_spec_without_keys(spec, keys, nkeys, out, n);
}

int npr_spec_with(const char *spec, const char *key, const char *value,
                  char *out, size_t n)
{
    size_t k = strlen(key), o = 0;
    int done = 0;
    out[0] = '\0';
    for (const char *p = spec; *p;) {
        size_t len = strcspn(p, ":");
        int w;
        if (token_is(p, len, key, k)) {
            w = snprintf(out + o, n - o, "%s%s=%s", o ? ":" : "", key, value);
            done = 1;
        } else {
            w = snprintf(out + o, n - o, "%s%.*s", o ? ":" : "", (int)len, p);
        }
        if (w < 0 || (size_t)w >= n - o)
            return -1;
        o += (size_t)w;
        p += len;
        if (*p == ':')
            p++;
    }
    if (!done) {
        int w = snprintf(out + o, n - o, "%s%s=%s", o ? ":" : "", key, value);
        if (w < 0 || (size_t)w >= n - o)
            return -1;
    }
    return 0;
}
