/*
 * A cell's variants in specs: lines= values that join several line
 * variants with '+', variant keys plain or qualified with a variant's
 * name, and the params text that names each value's variant where a
 * plain key could be more than one's.
 */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "spec_int.h"

/* "cool, warm" for a variant, or "no parameters". */
static void list_params(const npr_variant *v, char *buf, size_t n)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; v->params && v->params[i].name && used < n; i++)
        used += (size_t)snprintf(buf + used, n - used, "%s%s", i ? ", " : "",
                                 v->params[i].name);
    if (!buf[0])
        snprintf(buf, n, "no parameters");
}

static void list_variants(npr_variant_kind kind, char *buf, size_t n)
{
    size_t used = (size_t)snprintf(buf, n, "none");
    for (int i = 0; npr_variants[i] && used < n; i++)
        if (npr_variants[i]->kind == kind)
            used += (size_t)snprintf(buf + used, n - used, ", %s",
                                     npr_variants[i]->name);
}

int npr_lines_split(const char *text,
                    const npr_variant *out[NPR_MAX_LINE_VARIANTS], char *err,
                    size_t errlen)
{
    if (strcmp(text, "none") == 0)
        return 0;
    int n = 0, joined = strchr(text, '+') != NULL;
    for (const char *p = text;; p++) {
        size_t len = strcspn(p, "+");
        char buf[NPR_VALUE_TEXT_MAX], allowed[1024];
        snprintf(buf, sizeof buf, "%.*s", (int)len, p);
        const char *name = npr_spec_trim(buf);
        const npr_variant *v = npr_variant_find(NPR_KIND_LINES, name);
        if (!v) {
            list_variants(NPR_KIND_LINES, allowed, sizeof allowed);
            if (!*name || strcmp(name, "none") == 0)
                snprintf(err, errlen, "lines=%s: '+' joins line variants, "
                         "and %s (allowed: %s)", text,
                         *name ? "none stands alone" : "a name is empty",
                         allowed);
            else
                snprintf(err, errlen, "lines=%s: no such lines variant%s%s%s "
                         "(allowed: %s)", text, joined ? " '" : "",
                         joined ? name : "", joined ? "'" : "", allowed);
            return -1;
        }
        for (int i = 0; i < n; i++)
            if (out[i] == v) {
                snprintf(err, errlen, "lines=%s names %s twice: a cell "
                         "draws each line variant once", text, v->name);
                return -1;
            }
        if (n == NPR_MAX_LINE_VARIANTS) {
            snprintf(err, errlen, "lines=%s names more than %d line "
                     "variants, the most a cell draws", text,
                     (int)NPR_MAX_LINE_VARIANTS);
            return -1;
        }
        out[n++] = v;
        p += len;
        if (!*p)
            break;
    }
    return n;
}

/* The index of v's parameter called name, or of its UNIFORMS parameter
 * for a name that starts with u_ (params.h: the keys of the uniforms of
 * the user's shaders, which no table can list), or -1. */
static int param_of(const npr_variant *v, const char *name)
{
    int i = npr_param_find(v->params, name);
    size_t p = strlen(NPR_UNIFORM_PREFIX);
    for (int j = 0; i < 0 && strncmp(name, NPR_UNIFORM_PREFIX, p) == 0 &&
                    v->params && v->params[j].name; j++)
        if (v->params[j].type == NPR_PARAM_UNIFORMS)
            i = j;
    return i;
}

int npr_variant_key_param(const npr_variant *v, const char *key)
{
    const char *dot = strrchr(key, '.');
    if (!v || !dot)
        return v ? param_of(v, key) : -1;
    size_t len = (size_t)(dot - key);
    if (strlen(v->name) != len || strncmp(v->name, key, len) != 0)
        return -1;
    return param_of(v, dot + 1);
}

int npr_key_is_path(const char *key)
{
    for (int i = 0; npr_variants[i]; i++) {
        int k = npr_variant_key_param(npr_variants[i], key);
        if (k >= 0 && npr_variants[i]->params[k].type == NPR_PARAM_PATH)
            return 1;
    }
    return 0;
}

const char *const npr_kind_key[NPR_KIND_COUNT] = {"shade", "lines"};

int npr_value_variants(npr_variant_kind kind, const char *value,
                       const npr_variant **out, char *err, size_t errlen)
{
    if (kind == NPR_KIND_LINES)
        return npr_lines_split(value, out, err, errlen);
    if (strcmp(value, "none") == 0)
        return 0;
    if ((out[0] = npr_variant_find(kind, value)) != NULL)
        return 1;
    char allowed[1024];
    list_variants(kind, allowed, sizeof allowed);
    snprintf(err, errlen, "%s=%s: no such %s variant (allowed: %s)",
             npr_kind_key[kind], value, npr_kind_key[kind], allowed);
    return -1;
}

/* Whether a value of the line's shade= or lines= names v. */
static int line_names_variant(const npr_line_names *ln, const npr_variant *v)
{
    const npr_variant *vs[NPR_MAX_LINE_VARIANTS];
    char err[8];
    for (int i = 0; i < ln->counts[v->kind]; i++) {
        int n = npr_value_variants(v->kind, ln->values[v->kind][i], vs, err,
                               sizeof err);
        for (int j = 0; j < n; j++)
            if (vs[j] == v)
                return 1;
    }
    return 0;
}

int npr_check_variant_key(const npr_line_names *ln, const char *key,
                          const char *origin, char *err, size_t errlen)
{
    const char *dot = strrchr(key, '.');
    int qlen = dot ? (int)(dot - key) : 0, declared = 0, named = 0;
    char allowed[1024] = "", plist[512];
    size_t used = 0;
    for (int i = 0; npr_variants[i]; i++) {
        const npr_variant *v = npr_variants[i];
        if (!line_names_variant(ln, v))
            continue;
        declared |= npr_variant_key_param(v, key) >= 0;
        named |= dot && strlen(v->name) == (size_t)qlen &&
                 strncmp(v->name, key, (size_t)qlen) == 0;
        list_params(v, plist, sizeof plist);
        if (used < sizeof allowed)
            used += (size_t)snprintf(allowed + used, sizeof allowed - used,
                                     "; %s takes %s", v->name, plist);
    }
    if (declared)
        return 0;
    const char *also = allowed[0] ? allowed : " (the line names none)";
    if (named)
        snprintf(err, errlen, "%s: unknown key '%s': %.*s has no parameter "
                 "'%s'%s", origin, key, qlen, key, dot + 1, also);
    else if (dot)
        snprintf(err, errlen, "%s: unknown key '%s': it sets parameter "
                 "'%s' of %.*s, which is not a variant of this line%s",
                 origin, key, dot + 1, qlen, key, also);
    else
        snprintf(err, errlen, "%s: unknown key '%s': not a harness key "
                 "(see `nprbench list`) nor a parameter of this line's "
                 "variants%s", origin, key, also);
    return -1;
}

void npr_cell_param_key(const npr_cell *c, int s, const char *param,
                        char *out, size_t n)
{
    NPR_CHECK(s >= 0 && s < npr_cell_slot_count(c) && c->variant[s],
              "npr_cell_param_key: slot %d of a cell of %d holds no variant",
              s, npr_cell_slot_count(c));
    /* Of several line variants, a plain key could be any one's; a cell of
     * one keeps plain keys, as runs.csv's params and spec columns of such
     * cells, compare's cell matching and the suite digest read them. */
    if (c->line_count > 1)
        snprintf(out, n, "%s.%s", c->variant[s]->name, param);
    else
        snprintf(out, n, "%s", param);
}

void npr_cell_params_text(const npr_cell *c, char *buf, size_t n)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int s = 0; s < npr_cell_slot_count(c); s++) {
        const npr_variant *v = c->variant[s];
        for (int i = 0; v && v->params && v->params[i].name; i++) {
            char key[256], item[NPR_VALUE_TEXT_MAX], val[NPR_VALUE_TEXT_MAX];
            size_t at = 0;
            /* UNIFORMS: its items, each as the u_ key that set it */
            while (v->params[i].type == NPR_PARAM_UNIFORMS && used < n &&
                   npr_param_uniform_next(&c->params[s][i], &at, item,
                                          sizeof item, val, sizeof val)) {
                npr_cell_param_key(c, s, item, key, sizeof key);
                used += (size_t)snprintf(buf + used, n - used, "%s%s=%s",
                                         used ? ":" : "", key, val);
            }
            /* an unset file (geom=) is left out: a spec cannot give an
             * empty value, and leaving it out gives the same */
            if (v->params[i].type != NPR_PARAM_UNIFORMS && used < n &&
                c->params[s][i].text[0]) {
                npr_cell_param_key(c, s, v->params[i].name, key, sizeof key);
                used += (size_t)snprintf(buf + used, n - used, "%s%s=%s",
                                         used ? ":" : "", key,
                                         c->params[s][i].text);
            }
        }
    }
}
