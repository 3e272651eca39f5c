#include "spec.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "analytic.h"
#include "check.h"
#include "model.h"
#include "paths.h"
#include "spec_int.h"

const npr_param_def npr_harness_params[] = {
#define NPR_KEY_DEF(id, name, type, def, min, max, choices, attrs, implied,  \
                    tol, help)                                               \
    {name, NPR_PARAM_##type, def, min, max, choices, help},
    NPR_HARNESS_KEYS(NPR_KEY_DEF)
#undef NPR_KEY_DEF
    {NULL, 0, NULL, 0, 0, NULL, NULL},
};

enum { MAX_KEYS = 64, MAX_SWEEP = 1024, MAX_LINE = 65536 };

/* A spec split into keys, each with its sweep values. Strings point into
 * `buf`, a private copy of the text. */
typedef struct pair {
    const char *key;
    const char *values[MAX_SWEEP];
    int nvalues;
    int text; /* the split() that set it last, counting from 1 */
} pair;

typedef struct parsed {
    pair pairs[MAX_KEYS];
    int n;
    char *bufs[2]; /* the defaults' text and the spec's */
    int nbufs;
    int spec_text; /* the `text` of pairs the spec itself set */
} parsed;

char *npr_spec_trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

static pair *find_pair(parsed *p, const char *key)
{
    for (int i = 0; i < p->n; i++)
        if (strcmp(p->pairs[i].key, key) == 0)
            return &p->pairs[i];
    return NULL;
}

/* Splits text into p; keys already in p (from defaults) are replaced in
 * place. A key twice in the same text is an error, unless later_wins: the
 * defaults are a suite's ':'-lines merged in order over the caller's base,
 * and a later one overrides an earlier one. */
static int split(const char *text, parsed *p, int later_wins,
                 const char *origin, char *err, size_t errlen)
{
    char *buf = strdup(text);
    if (!buf) {
        snprintf(err, errlen, "%s: out of memory", origin);
        return -1;
    }
    p->bufs[p->nbufs++] = buf;
    int text_id = p->nbufs;

    char *save = NULL;
    const char *prev = NULL; /* the key before, for a path cut by ':' */
    for (char *tok = strtok_r(buf, ":", &save); tok;
         tok = strtok_r(NULL, ":", &save)) {
        tok = npr_spec_trim(tok);
        if (!*tok)
            continue;
        char *eq = strchr(tok, '=');
        if (!eq && prev && npr_key_is_path(prev)) {
            snprintf(err, errlen, "%s: '%s' is not key=value: if it is the "
                     "rest of %s='s file, a file path in a spec cannot "
                     "contain ':' or ',' (the spec grammar separates keys "
                     "with ':' and sweep values with ','): rename the file "
                     "or link it under a name without them", origin, tok,
                     prev);
            return -1;
        }
        if (!eq) {
            snprintf(err, errlen, "%s: '%s' is not key=value", origin, tok);
            return -1;
        }
        *eq = '\0';
        char *key = npr_spec_trim(tok), *val = npr_spec_trim(eq + 1);
        if (!*key) {
            snprintf(err, errlen, "%s: '=%s' has no key", origin, val);
            return -1;
        }
        pair *pr = find_pair(p, key);
        if (pr && pr->text == text_id && !later_wins) {
            snprintf(err, errlen, "%s: key '%s' is given twice", origin, key);
            return -1;
        }
        if (!pr) {
            if (p->n == MAX_KEYS) {
                snprintf(err, errlen, "%s: more than %d keys", origin,
                         MAX_KEYS);
                return -1;
            }
            pr = &p->pairs[p->n++];
        }
        pr->key = key;
        pr->nvalues = 0;
        pr->text = text_id;
        prev = key;
        struct stat st;
        if (strchr(val, ',') && npr_key_is_path(key) && stat(val, &st) == 0) {
            snprintf(err, errlen, "%s: %s=%s: a file path in a spec cannot "
                     "contain ',' (it separates sweep values) nor ':': rename "
                     "the file or link it under a name without them", origin,
                     key, val);
            return -1;
        }
        /* A sweep: split on commas; every item must be non-empty. */
        char *item = val;
        for (;;) {
            char *comma = strchr(item, ',');
            if (comma)
                *comma = '\0';
            item = npr_spec_trim(item);
            if (!*item) {
                snprintf(err, errlen, "%s: %s= has an empty value%s", origin,
                         key, comma || pr->nvalues ? " in its sweep" : "");
                return -1;
            }
            if (pr->nvalues == MAX_SWEEP) {
                snprintf(err, errlen, "%s: %s= sweeps more than %d values",
                         origin, key, MAX_SWEEP);
                return -1;
            }
            pr->values[pr->nvalues++] = item;
            if (!comma)
                break;
            item = comma + 1;
        }
    }
    return 0;
}

static void free_parsed(parsed *p)
{
    for (int i = 0; i < p->nbufs; i++)
        free(p->bufs[i]);
    p->nbufs = 0;
}

typedef struct expansion {
    const parsed *p;
    const char *origin;
    const npr_variant *variant[NPR_CELL_SLOTS]; /* the cell's slots */
    int line_count;
    int active[MAX_KEYS]; /* pair indices that apply to these variants */
    int nactive;
    int choice[MAX_KEYS]; /* chosen value per pair index */
    npr_cell_list *out;
    char *err;
    size_t errlen;
} expansion;

static int is_harness_key(const char *key)
{
    return npr_param_find(npr_harness_params, key) >= 0;
}

static int is_qualified(const char *key)
{
    return strchr(key, '.') != NULL;
}

/* Sets the variant key pr to val in every slot of c it applies to. */
static int set_variant_key(expansion *x, npr_cell *c, const pair *pr,
                           const char *val)
{
    char msg[1024];
    for (int s = 0; s < npr_cell_slot_count(c); s++) {
        const npr_variant *v = c->variant[s];
        int i = npr_variant_key_param(v, pr->key);
        const char *dot = strrchr(pr->key, '.');
        if (i >= 0 && v->params[i].type == NPR_PARAM_UNIFORMS) {
            /* a u_NAME key: added to the uniforms the cell sets */
            if (npr_param_uniform_set(&c->params[s][i],
                                      dot ? dot + 1 : pr->key, val, msg,
                                      sizeof msg) != 0) {
                snprintf(x->err, x->errlen, "%s: %s (a uniform of %s)",
                         x->origin, msg, v->name);
                return -1;
            }
        } else if (i >= 0 &&
                   npr_param_parse(&v->params[i], val, &c->params[s][i], msg,
                                   sizeof msg) != 0) {
            snprintf(x->err, x->errlen, "%s: %s (a parameter of %s)",
                     x->origin, msg, v->name);
            return -1;
        }
    }
    return 0;
}

static int emit(expansion *x)
{
    npr_cell_list *out = x->out;
    if (out->count == NPR_MAX_CELLS) {
        snprintf(x->err, x->errlen, "%s: the sweeps make more than %d cells",
                 x->origin, NPR_MAX_CELLS);
        return -1;
    }
    if (out->count == out->cap) {
        size_t cap = out->cap ? out->cap * 2 : 16;
        npr_cell *c = realloc(out->cells, cap * sizeof *c);
        if (!c) {
            snprintf(x->err, x->errlen, "%s: out of memory", x->origin);
            return -1;
        }
        out->cells = c;
        out->cap = cap;
    }
    npr_cell *c = &out->cells[out->count];
    memset(c, 0, sizeof *c);
    snprintf(c->origin, sizeof c->origin, "%s", x->origin);
    char msg[1024];
    for (int k = 0; k < NPR_KEY_COUNT; k++)
        if (npr_param_parse(&npr_harness_params[k], npr_harness_params[k].def,
                            &c->key[k], msg, sizeof msg) != 0)
            abort(); /* a default that does not parse is a programmer error */
    c->line_count = x->line_count;
    snprintf(c->key[NPR_KEY_SHADE].text, NPR_VALUE_TEXT_MAX, "%s",
             x->variant[0] ? x->variant[0]->name : "none");
    snprintf(c->key[NPR_KEY_LINES].text, NPR_VALUE_TEXT_MAX, "none");
    for (int s = 0; s < npr_cell_slot_count(c); s++) {
        const npr_variant *v = x->variant[s];
        /* c->params[s] holds NPR_MAX_PARAMS values, one per entry of the
         * variant's table (tests/test_registry.c checks every table). */
        NPR_CHECK(!v || npr_param_count(v->params) <= NPR_MAX_PARAMS,
                  "variant %s declares %d parameters, more than "
                  "NPR_MAX_PARAMS (%d) in harness/spec.h", v->name,
                  npr_param_count(v->params), (int)NPR_MAX_PARAMS);
        c->variant[s] = v;
        if (s > 0) { /* the line variants' names joined by '+' */
            size_t used = s == 1 ? 0 : strlen(c->key[NPR_KEY_LINES].text);
            snprintf(c->key[NPR_KEY_LINES].text + used,
                     NPR_VALUE_TEXT_MAX - used, "%s%s", s > 1 ? "+" : "",
                     v->name);
        }
        for (int i = 0; v && v->params && v->params[i].name; i++)
            if (npr_param_parse(&v->params[i], v->params[i].def,
                                &c->params[s][i], msg, sizeof msg) != 0)
                abort();
    }
    /* Level by level (the defaults, then the spec itself), the plain keys
     * and then the qualified ones, which thus win over a plain one. */
    int ntexts = (int)(sizeof x->p->bufs / sizeof *x->p->bufs);
    for (int pass = 0; pass < 2 * ntexts; pass++)
        for (int a = 0; a < x->nactive; a++) {
            const pair *pr = &x->p->pairs[x->active[a]];
            const char *val = pr->values[x->choice[x->active[a]]];
            if (pr->text != pass / 2 + 1 || is_qualified(pr->key) != pass % 2)
                continue;
            int k = npr_param_find(npr_harness_params, pr->key);
            if (k < 0) {
                if (set_variant_key(x, c, pr, val) != 0)
                    return -1;
            } else if (npr_param_parse(&npr_harness_params[k], val,
                                       &c->key[k], msg, sizeof msg) != 0) {
                snprintf(x->err, x->errlen, "%s: %s", x->origin, msg);
                return -1;
            }
        }
    npr_cell_opts_decode(c);
    if (c->opts.faces == NPR_FACES_OFF &&
        (!c->variant[NPR_KIND_LINES] || c->variant[NPR_KIND_SHADE])) {
        snprintf(x->err, x->errlen, "%s: faces=off draws lines and no "
                 "shading: it needs lines= and shade=none (this cell has "
                 "shade=%s, lines=%s)", x->origin, c->key[NPR_KEY_SHADE].text,
                 c->key[NPR_KEY_LINES].text);
        return -1;
    }
    if (c->opts.ref == NPR_REF_ANALYTIC &&
        !npr_analytic_find(c->key[NPR_KEY_MODEL].text)) {
        char names[512];
        npr_analytic_list(names, sizeof names);
        snprintf(x->err, x->errlen, "%s: ref=analytic: model %s has no "
                 "closed form to score against; these have one: %s",
                 x->origin, c->key[NPR_KEY_MODEL].text, names);
        return -1;
    }
    if (c->opts.ref == NPR_REF_ANALYTIC &&
        strcmp(c->key[NPR_KEY_LINE_REF].text, "family") != 0) {
        snprintf(x->err, x->errlen, "%s: line_ref=%s with ref=analytic: "
                 "score against the closed-form truth or against one "
                 "variant, not both (drop one of the two keys)", x->origin,
                 c->key[NPR_KEY_LINE_REF].text);
        return -1;
    }
    if (npr_cell_camera_resolve(c, msg, sizeof msg) != 0 ||
        npr_cell_truths_check(c, msg, sizeof msg) != 0) {
        snprintf(x->err, x->errlen, "%s: %s", x->origin, msg);
        return -1;
    }
    out->count++;
    return 0;
}

static int product(expansion *x, int a)
{
    if (a == x->nactive)
        return emit(x);
    int idx = x->active[a];
    for (int v = 0; v < x->p->pairs[idx].nvalues; v++) {
        x->choice[idx] = v;
        if (product(x, a + 1) != 0)
            return -1;
    }
    return 0;
}

/* Parses every value of every harness key in p (shade and lines are
 * checked against the registry elsewhere). */
static int check_harness_values(const parsed *p, const char *origin,
                                char *err, size_t errlen)
{
    for (int i = 0; i < p->n; i++) {
        const pair *pr = &p->pairs[i];
        int k = npr_param_find(npr_harness_params, pr->key);
        if (k < 0 || k == NPR_KEY_SHADE || k == NPR_KEY_LINES)
            continue;
        for (int v = 0; v < pr->nvalues; v++) {
            npr_value tmp;
            char msg[512];
            if (npr_param_parse(&npr_harness_params[k], pr->values[v], &tmp,
                                msg, sizeof msg) != 0) {
                snprintf(err, errlen, "%s: %s", origin, msg);
                return -1;
            }
            if (k == NPR_KEY_RATIO_BASE && strcmp(tmp.text, "auto") != 0 &&
                strcmp(tmp.text, "full") != 0 &&
                !npr_variant_find(NPR_KIND_SHADE, tmp.text) &&
                !npr_variant_find(NPR_KIND_LINES, tmp.text)) {
                snprintf(err, errlen, "%s: ratio_base=%s: no such variant "
                         "(auto, full, or a shade= or lines= variant: `nprbench "
                         "list variants`)", origin, tmp.text);
                return -1;
            }
            if (k == NPR_KEY_LINE_REF && strcmp(tmp.text, "family") != 0 &&
                !npr_variant_find(NPR_KIND_LINES, tmp.text)) {
                snprintf(err, errlen, "%s: line_ref=%s: no such lines= "
                         "variant (family, or one of `nprbench list "
                         "variants`' line variants)", origin, tmp.text);
                return -1;
            }
        }
    }
    return 0;
}

/* Fills ln from p's shade= and lines=, each value checked. */
static int line_names_check(const parsed *p, npr_line_names *ln,
                            const char *origin, char *err, size_t errlen)
{
    static const char *const none[1] = {"none"};
    for (int kind = 0; kind < NPR_KIND_COUNT; kind++) {
        const pair *pr = find_pair((parsed *)p, npr_kind_key[kind]);
        ln->values[kind] = pr ? pr->values : none;
        ln->counts[kind] = pr ? pr->nvalues : 1;
        for (int i = 0; i < ln->counts[kind]; i++) {
            const npr_variant *vs[NPR_MAX_LINE_VARIANTS];
            char msg[2048];
            if (npr_value_variants((npr_variant_kind)kind,
                                   ln->values[kind][i], vs, msg,
                                   sizeof msg) < 0) {
                snprintf(err, errlen, "%s: %s", origin, msg);
                return -1;
            }
        }
    }
    return 0;
}

static int expand(const parsed *p, const char *origin, npr_cell_list *out,
                  char *err, size_t errlen)
{
    npr_line_names ln;
    char msg[8];

    /* Variant names first: everything else is checked against them. */
    if (line_names_check(p, &ln, origin, err, errlen) != 0)
        return -1;
    /* Every key of the spec itself must be the harness's or declared by
     * some variant of the line; a default that no variant of this line
     * declares simply does not apply to it. Harness values are checked
     * here so errors come before any cell runs. */
    if (check_harness_values(p, origin, err, errlen) != 0)
        return -1;
    for (int i = 0; i < p->n; i++) {
        const pair *pr = &p->pairs[i];
        if (!is_harness_key(pr->key) && pr->text == p->spec_text &&
            npr_check_variant_key(&ln, pr->key, origin, err, errlen) != 0)
            return -1;
    }

    expansion x = {.p = p, .origin = origin, .out = out, .err = err,
                   .errlen = errlen};
    for (int s = 0; s < ln.counts[NPR_KIND_SHADE]; s++)
        for (int l = 0; l < ln.counts[NPR_KIND_LINES]; l++) {
            memset(x.variant, 0, sizeof x.variant);
            npr_value_variants(NPR_KIND_SHADE, ln.values[NPR_KIND_SHADE][s],
                               x.variant, msg, sizeof msg);
            x.line_count = npr_value_variants(
                NPR_KIND_LINES, ln.values[NPR_KIND_LINES][l], x.variant + 1,
                msg, sizeof msg);
            x.nactive = 0;
            for (int i = 0; i < p->n; i++) {
                const char *key = p->pairs[i].key;
                int applies = is_harness_key(key) &&
                              strcmp(key, "shade") != 0 &&
                              strcmp(key, "lines") != 0;
                for (int v = 0; v <= x.line_count; v++)
                    applies |= npr_variant_key_param(x.variant[v], key) >= 0;
                if (applies)
                    x.active[x.nactive++] = i;
            }
            if (product(&x, 0) != 0)
                return -1;
        }
    return 0;
}

/* set=NAME,...: one expansion per set, with model= swept over the set's
 * models; a line without set= expands as it is. */
static int expand_sets(parsed *p, const char *origin, npr_cell_list *out,
                       char *err, size_t errlen)
{
    pair *sp = find_pair(p, "set");
    if (!sp)
        return expand(p, origin, out, err, errlen);
    pair *mp = find_pair(p, "model");
    if (mp && mp->text == sp->text) {
        snprintf(err, errlen, "%s: give model= or set=, not both", origin);
        return -1;
    }
    parsed *q = malloc(sizeof *q);
    if (!q) {
        snprintf(err, errlen, "%s: out of memory", origin);
        return -1;
    }
    int rc = 0;
    for (int v = 0; rc == 0 && v < sp->nvalues; v++) {
        const npr_model_set *set = npr_model_set_find(sp->values[v]);
        if (!set) {
            char names[256];
            size_t used = 0;
            names[0] = '\0';
            for (const npr_model_set *t = npr_model_sets; t->name; t++)
                used += (size_t)snprintf(names + used, sizeof names - used,
                                         "%s%s", used ? ", " : "", t->name);
            snprintf(err, errlen, "%s: set=%s: no such model set (sets: %s)",
                     origin, sp->values[v], names);
            rc = -1;
            break;
        }
        /* The line as if it named the set's models; the copy shares p's
         * strings and frees nothing. */
        memcpy(q, p, sizeof *q);
        q->nbufs = 0;
        pair *qs = find_pair(q, "set");
        pair *qm = find_pair(q, "model");
        if (!qm) {
            qm = qs; /* reuse the set's slot for model= */
        } else {   /* drop set=, then find model= where it now is */
            *qs = q->pairs[--q->n];
            qm = find_pair(q, "model");
        }
        qm->key = "model";
        qm->text = sp->text;
        qm->nvalues = 0;
        for (int i = 0; set->models[i] && qm->nvalues < MAX_SWEEP; i++)
            qm->values[qm->nvalues++] = set->models[i];
        size_t before = out->count;
        rc = expand(q, origin, out, err, errlen);
        for (size_t i = before; rc == 0 && i < out->count; i++)
            snprintf(out->cells[i].set, sizeof out->cells[i].set, "%s",
                     set->name);
    }
    free(q);
    return rc;
}

int npr_spec_expand(const char *spec, const char *defaults,
                    const char *origin, npr_cell_list *out, char *err,
                    size_t errlen)
{
    parsed *p = calloc(1, sizeof *p);
    if (!p) {
        snprintf(err, errlen, "%s: out of memory", origin);
        return -1;
    }
    size_t before = out->count;
    int rc = 0;
    if (defaults && *defaults)
        rc = split(defaults, p, 1, origin, err, errlen);
    if (rc == 0)
        rc = split(spec, p, 0, origin, err, errlen);
    p->spec_text = p->nbufs;
    if (rc == 0)
        rc = expand_sets(p, origin, out, err, errlen);
    if (rc != 0)
        out->count = before;
    free_parsed(p);
    free(p);
    return rc;
}

/* Checks a suite's ':'-line on its own, so that its errors name its line:
 * its syntax and the values of the harness keys it sets. Its variant keys
 * apply to the lines under it whose variants declare them. */
static int check_defaults(const char *text, const char *origin, char *err,
                          size_t errlen)
{
    parsed *p = calloc(1, sizeof *p);
    if (!p) {
        snprintf(err, errlen, "%s: out of memory", origin);
        return -1;
    }
    int rc = split(text, p, 0, origin, err, errlen);
    if (rc == 0)
        rc = check_harness_values(p, origin, err, errlen);
    /* A key no variant declares at all is a typo, not a default that merely
     * does not apply to some line. */
    for (int i = 0; rc == 0 && i < p->n; i++) {
        const char *key = p->pairs[i].key;
        int known = is_harness_key(key) || strcmp(key, "set") == 0;
        for (int v = 0; !known && npr_variants[v]; v++)
            known = npr_variant_key_param(npr_variants[v], key) >= 0;
        if (!known && is_qualified(key)) {
            int qlen = (int)(strrchr(key, '.') - key);
            snprintf(err, errlen, "%s: unknown key '%s': no variant named "
                     "%.*s has a parameter '%s' (see `nprbench list`)",
                     origin, key, qlen, key, key + qlen + 1);
            rc = -1;
        } else if (!known) {
            snprintf(err, errlen, "%s: unknown key '%s': neither a harness "
                     "key nor a parameter of any variant (see `nprbench "
                     "list`)", origin, key);
            rc = -1;
        }
    }
    free_parsed(p);
    free(p);
    return rc;
}

/* Cuts a comment: '#' at the start or after white space. */
static void strip_comment(char *line)
{
    for (char *c = line; *c; c++)
        if (*c == '#' && (c == line || isspace((unsigned char)c[-1]))) {
            *c = '\0';
            return;
        }
}

int npr_suite_parse(const char *text, size_t n, const char *name,
                    const char *base, npr_cell_list *out, char *err,
                    size_t errlen)
{
    size_t before = out->count;
    char *line = NULL, *defaults = strdup(base ? base : "");
    int lineno = 0, rc = defaults ? 0 : -1;
    if (!defaults)
        snprintf(err, errlen, "%s: out of memory", name);
    for (size_t at = 0; rc == 0 && at < n;) {
        const char *nl = memchr(text + at, '\n', n - at);
        size_t len = nl ? (size_t)(nl - (text + at)) + 1 : n - at;
        char origin[300];
        lineno++;
        snprintf(origin, sizeof origin, "%s:%d", name, lineno);
        if (len > MAX_LINE) {
            snprintf(err, errlen, "%s: the line is longer than %d bytes",
                     origin, MAX_LINE);
            rc = -1;
            break;
        }
        if (memchr(text + at, '\0', len)) {
            snprintf(err, errlen, "%s: the line holds a NUL byte", origin);
            rc = -1;
            break;
        }
        /* A private copy: comments are cut and the spec trimmed in place. */
        free(line);
        line = malloc(len + 1);
        if (!line) {
            snprintf(err, errlen, "%s: out of memory", origin);
            rc = -1;
            break;
        }
        memcpy(line, text + at, len);
        line[len] = '\0';
        at += len;
        strip_comment(line);
        char *s = npr_spec_trim(line);
        if (!*s)
            continue;
        if (*s == ':') {
            /* Defaults: merge into the running defaults, checked as a spec
             * of their own so a bad default is reported at its line. */
            rc = check_defaults(s + 1, origin, err, errlen);
            if (rc != 0)
                break;
            size_t dn = strlen(defaults) + strlen(s) + 2;
            char *d = malloc(dn);
            if (!d) {
                snprintf(err, errlen, "%s: out of memory", origin);
                rc = -1;
                break;
            }
            snprintf(d, dn, "%s:%s", defaults, s + 1);
            free(defaults);
            defaults = d;
            continue;
        }
        rc = npr_spec_expand(s, defaults, origin, out, err, errlen);
    }
    if (rc == 0 && out->count == before) {
        snprintf(err, errlen, "%s: the suite holds no spec", name);
        rc = -1;
    }
    if (rc != 0)
        out->count = before;
    free(line);
    free(defaults);
    return rc;
}

int npr_suite_load(const char *path, const char *base, npr_cell_list *out,
                   char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    /* The whole file, read in chunks (it may be a pipe). */
    char *text = NULL;
    size_t n = 0, cap = 0;
    int rc = 0;
    for (;;) {
        if (n == cap) {
            size_t ncap = cap ? cap * 2 : 4096;
            char *t = realloc(text, ncap);
            if (!t) {
                snprintf(err, errlen, "%s: out of memory", path);
                rc = -1;
                break;
            }
            text = t;
            cap = ncap;
        }
        size_t got = fread(text + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    if (rc == 0 && ferror(f)) {
        snprintf(err, errlen, "%s: read error: %s", path, strerror(errno));
        rc = -1;
    }
    fclose(f);
    if (rc == 0)
        rc = npr_suite_parse(text, n, path, base, out, err, errlen);
    free(text);
    return rc;
}

void npr_cell_opts_decode(npr_cell *c)
{
    const npr_value *k = c->key;
    npr_cell_opts *o = &c->opts;
    o->faces = (npr_faces)k[NPR_KEY_FACES].i;
    o->backend = (npr_backend_kind)k[NPR_KEY_BACKEND].i;
    o->width = (int)k[NPR_KEY_SIZE].i;
    o->height = (int)k[NPR_KEY_SIZE].j;
    o->samples = (int)k[NPR_KEY_SAMPLES].i;
    o->frames = (int)k[NPR_KEY_FRAMES].i;
    o->warmup = (int)k[NPR_KEY_WARMUP].i;
    o->repeat = (int)k[NPR_KEY_REPEAT].i;
    o->target = k[NPR_KEY_TARGET].f / 100.0;
    o->repeat_max = (int)k[NPR_KEY_REPEAT_MAX].i;
    o->camera = (npr_camera_path)k[NPR_KEY_CAMERA].i;
    o->azimuth = k[NPR_KEY_AZIMUTH].f;
    o->elevation = k[NPR_KEY_ELEVATION].f;
    o->distance = k[NPR_KEY_DISTANCE].f;
    o->projection = (npr_projection)k[NPR_KEY_PROJECTION].i;
    o->near = k[NPR_KEY_NEAR].f;
    o->far = k[NPR_KEY_FAR].f;
    o->speed = k[NPR_KEY_SPEED].f;
    o->light = (npr_light)k[NPR_KEY_LIGHT].i;
    o->light_azimuth = k[NPR_KEY_LIGHT_AZIMUTH].f;
    o->light_elevation = k[NPR_KEY_LIGHT_ELEVATION].f;
    o->seed = (unsigned)k[NPR_KEY_SEED].i;
    o->sync = (npr_sync)k[NPR_KEY_SYNC].i;
    o->opt = (npr_opt)k[NPR_KEY_OPT].i;
    o->lod_mode = (npr_lod_mode)k[NPR_KEY_LOD].i;
    o->lod = o->lod_mode == NPR_LOD_FRACTION ? k[NPR_KEY_LOD].f : 1.0;
    o->lod_px = k[NPR_KEY_LOD_PX].f;
    o->duration = k[NPR_KEY_DURATION].f;
    o->captures = (int)k[NPR_KEY_CAPTURES].i;
    o->capture_stride = (int)k[NPR_KEY_CAPTURE_STRIDE].i;
    o->save = (npr_save)k[NPR_KEY_SAVE].i;
    o->ref = (int)k[NPR_KEY_REF].i;
    o->line_tol_px = (int)k[NPR_KEY_LINE_TOL_PX].i;
    o->cell_timeout = k[NPR_KEY_CELL_TIMEOUT].f;
    o->split = (int)k[NPR_KEY_SPLIT].i;
}

int npr_cell_max_reps(const npr_cell *c)
{
    return c->opts.repeat == NPR_REPEAT_AUTO ? c->opts.repeat_max
                                             : c->opts.repeat;
}

void npr_cell_list_free(npr_cell_list *l)
{
    free(l->cells);
    memset(l, 0, sizeof *l);
}

/* text parsed as key k's value; the table's own texts (defaults, implied
 * values) must parse. */
static npr_value table_value(npr_key k, const char *text)
{
    npr_value v;
    char err[256];
    if (npr_param_parse(&npr_harness_params[k], text, &v, err, sizeof err))
        abort(); /* a bad text in NPR_HARNESS_KEYS is a programmer error */
    return v;
}

/* Whether v is the value builds without late key k implied: numbers
 * within k's tolerance, the rest as parsed. */
static int value_is_implied(npr_key k, const npr_value *v)
{
    const npr_spec_key *a = &npr_spec_keys[k];
    if (!(a->attrs & NPR_ATTR_LATE))
        return 0;
    npr_value imp = table_value(k, a->implied);
    switch (npr_harness_params[k].type) {
    case NPR_PARAM_INT:
        return fabs((double)(v->i - imp.i)) <= a->tol;
    case NPR_PARAM_FLOAT:
        return v->i == imp.i && fabs(v->f - imp.f) <= a->tol;
    case NPR_PARAM_ENUM:
        return v->i == imp.i;
    case NPR_PARAM_SIZE:
        return v->i == imp.i && v->j == imp.j;
    default:
        return strcmp(v->text, imp.text) == 0;
    }
}

int npr_key_default_is_implied(npr_key k)
{
    npr_value def = table_value(k, npr_harness_params[k].def);
    return value_is_implied(k, &def);
}

int npr_cell_key_is_implied(const npr_cell *c, npr_key k)
{
    return value_is_implied(k, &c->key[k]);
}

int npr_cell_key_at_default(const npr_cell *c, npr_key k)
{
    const npr_param_def *d = &npr_harness_params[k];
    const npr_value *v = &c->key[k];
    npr_value def = table_value(k, d->def);
    switch (d->type) {
    case NPR_PARAM_INT:
    case NPR_PARAM_ENUM:
        return v->i == def.i;
    case NPR_PARAM_FLOAT:
        return v->f == def.f && v->i == def.i;
    case NPR_PARAM_SIZE:
        return v->i == def.i && v->j == def.j;
    default:
        return strcmp(v->text, def.text) == 0;
    }
}

/* Whether npr_cell_spec_text leaves key k out of c's spec. */
static int spec_text_omits(const npr_cell *c, npr_key k)
{
    return !(npr_spec_keys[k].attrs & NPR_ATTR_WRITTEN) &&
           npr_key_default_is_implied(k) && npr_cell_key_at_default(c, k);
}

void npr_cell_spec_text(const npr_cell *c, char *buf, size_t n)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int k = 0; k < NPR_KEY_COUNT && used < n; k++)
        if (!spec_text_omits(c, (npr_key)k))
            used += (size_t)snprintf(buf + used, n - used, "%s%s=%s",
                                     used ? ":" : "",
                                     npr_harness_params[k].name,
                                     c->key[k].text);
    if (used < n) {
        char params[4096];
        npr_cell_params_text(c, params, sizeof params);
        if (params[0])
            snprintf(buf + used, n - used, ":%s", params);
    }
}

/* ---- the camera ---------------------------------------------------------- */

npr_camera npr_cell_camera(const npr_cell *c)
{
    npr_camera cam = {.path = c->opts.camera, .speed = c->opts.speed,
                      .flight = c->opts.flight};
    cam.pose.azimuth = c->opts.azimuth;
    cam.pose.elevation = c->opts.elevation;
    cam.pose.distance = c->opts.distance;
    return cam;
}

int npr_cell_camera_resolve(npr_cell *c, char *err, size_t errlen)
{
    static const npr_key pose_keys[] = {NPR_KEY_AZIMUTH, NPR_KEY_ELEVATION,
                                        NPR_KEY_DISTANCE};
    const char *camera = c->key[NPR_KEY_CAMERA].text;
    const char *flight = c->key[NPR_KEY_FLIGHT].text;
    c->opts.flight = NULL;
    for (size_t i = 0; i < sizeof pose_keys / sizeof *pose_keys; i++) {
        npr_key k = pose_keys[i];
        if (c->opts.camera == NPR_CAMERA_STATIC ||
            npr_cell_key_at_default(c, k))
            continue;
        snprintf(err, errlen, "%s=%s applies to camera=static, and this "
                 "cell has camera=%s%s: set camera=static, or leave %s= "
                 "out", npr_harness_params[k].name, c->key[k].text, camera,
                 c->opts.camera == NPR_CAMERA_FLIGHT
                     ? " (camera=flight's poses come from its flight= file)"
                     : "",
                 npr_harness_params[k].name);
        return -1;
    }
    if (c->opts.camera != NPR_CAMERA_FLIGHT && flight[0]) {
        snprintf(err, errlen, "flight=%s applies to camera=flight, and this "
                 "cell has camera=%s: set camera=flight, or leave flight= "
                 "out", flight, camera);
        return -1;
    }
    if (c->opts.camera == NPR_CAMERA_FLIGHT) {
        if (!flight[0]) {
            snprintf(err, errlen, "camera=flight replays a recorded flight "
                     "and needs flight=FILE: a file whose first line is '"
                     NPR_FLIGHT_HEADER "', then one 'AZIMUTH ELEVATION "
                     "DISTANCE' line a frame, as the viewer records it");
            return -1;
        }
        char msg[1024];
        c->opts.flight = npr_flight_load(flight, msg, sizeof msg);
        if (!c->opts.flight) {
            snprintf(err, errlen, "camera=flight: %s", msg);
            return -1;
        }
    }
    npr_camera cam = npr_cell_camera(c);
    return npr_camera_planes_check(&cam, c->opts.near, c->opts.far, err,
                                   errlen);
}

void npr_suite_path(const char *arg, char *out, size_t n)
{
    struct stat st;
    if (stat(arg, &st) == 0 || strchr(arg, '/'))
        snprintf(out, n, "%s", arg);
    else
        snprintf(out, n, "%s/%s.suite", npr_suites_dir(), arg);
}
