#include "complete.h"

#include <dirent.h>
#include <stdio.h>
#include <string.h>

#include "exit_codes.h"
#include "family.h"
#include "model.h"
#include "paths.h"
#include "spec.h"

/* As npr_cli_main and app/main.c take them; tests/test_completion.sh
 * checks that each is a command. */
static const char *const commands[] = {
    "run", "list", "compare", "ab", "merge", "report", "view", "help",
    "version", NULL};
/* As cmd_list (cli.c) takes them; checked by the same test. */
static const char *const topics[] = {"keys",   "variants", "families",
                                     "models", "suites",   "--all",
                                     NULL};

enum { MAX_NAMED = 32 };

/* Prints head (its first n bytes), cand and tail, one line, when cand
 * begins with part. */
static void offer(const char *head, size_t n, const char *part,
                  const char *cand, const char *tail)
{
    if (cand && *cand && strncmp(cand, part, strlen(part)) == 0)
        printf("%.*s%s%s\n", (int)n, head, cand, tail);
}

static void offer_list(const char *const *list, const char *part)
{
    for (; *list; list++)
        offer("", 0, part, *list, "");
}

static void offer_suites(const char *part)
{
    DIR *d = opendir(npr_suites_dir());
    for (struct dirent *e; d && (e = readdir(d));) {
        size_t n = strlen(e->d_name);
        char name[256];
        if (n > 6 && n < sizeof name &&
            strcmp(e->d_name + n - 6, ".suite") == 0) {
            snprintf(name, sizeof name, "%.*s", (int)(n - 6), e->d_name);
            offer("", 0, part, name, "");
        }
    }
    if (d)
        closedir(d);
}

/* Hidden from `list` without --all: the harness's own test variants. */
static int hidden(const npr_variant *v)
{
    const npr_family *f = npr_family_of_variant(v->name);
    return f && f->hidden;
}

/* The variants the complete key=value pairs of word[0..n) name in shade=
 * and lines= (every value of a sweep, every part of a '+' list), into
 * out; returns how many. */
static int named_variants(const char *word, size_t n,
                          const npr_variant **out)
{
    int count = 0;
    for (size_t at = 0; at < n;) {
        size_t len = strcspn(word + at, ":");
        if (at + len > n)
            len = n - at;
        const char *pair = word + at;
        npr_variant_kind kind = NPR_KIND_COUNT; /* neither */
        if (strncmp(pair, "shade=", 6) == 0)
            kind = NPR_KIND_SHADE;
        else if (strncmp(pair, "lines=", 6) == 0)
            kind = NPR_KIND_LINES;
        for (size_t i = 6; kind != NPR_KIND_COUNT && i < len;) {
            size_t m = strcspn(pair + i, ",+:");
            char name[128];
            snprintf(name, sizeof name, "%.*s", (int)m, pair + i);
            const npr_variant *v = npr_variant_find(kind, name);
            if (v && count < MAX_NAMED)
                out[count++] = v;
            i += m + 1;
        }
        at += len + 1;
    }
    return count;
}

/* Whether the complete pairs of word[0..n) set key already. */
static int has_key(const char *word, size_t n, const char *key)
{
    size_t k = strlen(key);
    for (size_t at = 0; at < n; at += strcspn(word + at, ":") + 1)
        if (strncmp(word + at, key, k) == 0 && word[at + k] == '=')
            return 1;
    return 0;
}

/* The keys word's last pair may become, head being the pairs before. */
static void offer_keys(const char *head, size_t n, const char *part)
{
    const npr_variant *vs[MAX_NAMED];
    int nv = named_variants(head, n, vs);
    for (const npr_param_def *d = npr_harness_params; d->name; d++)
        if (!has_key(head, n, d->name))
            offer(head, n, part, d->name, "=");
    if (!has_key(head, n, "set"))
        offer(head, n, part, "set", "=");
    for (int i = 0; i < nv; i++)
        for (const npr_param_def *d = vs[i]->params; d && d->name; d++) {
            int seen = has_key(head, n, d->name);
            for (int j = 0; j < i && !seen; j++) /* two variants share it */
                for (const npr_param_def *e = vs[j]->params; e && e->name;
                     e++)
                    seen |= strcmp(e->name, d->name) == 0;
            for (const npr_param_def *e = npr_harness_params; e->name; e++)
                seen |= strcmp(e->name, d->name) == 0;
            if (!seen)
                offer(head, n, part, d->name, "=");
        }
}

/* The parameter called key: the harness's, else that of a variant the
 * spec names, else any variant's. */
static const npr_param_def *find_param(const char *key, const char *word,
                                       size_t n)
{
    for (const npr_param_def *d = npr_harness_params; d->name; d++)
        if (strcmp(d->name, key) == 0)
            return d;
    const npr_variant *vs[MAX_NAMED];
    int nv = named_variants(word, n, vs);
    for (int pass = 0; pass < 2; pass++)
        for (int i = 0; pass ? npr_variants[i] != NULL : i < nv; i++) {
            const npr_variant *v = pass ? npr_variants[i] : vs[i];
            for (const npr_param_def *d = v->params; d && d->name; d++)
                if (strcmp(d->name, key) == 0)
                    return d;
        }
    return NULL;
}

/* A value of key: head (n bytes) is all of the word before it. */
static void offer_values(const char *key, const char *head, size_t n,
                         const char *part)
{
    int shade = strcmp(key, "shade") == 0, lines = strcmp(key, "lines") == 0;
    if (shade || lines) {
        if (!n || head[n - 1] != '+') /* none is not one of several */
            offer(head, n, part, "none", "");
        for (int i = 0; npr_variants[i]; i++) {
            const npr_variant *v = npr_variants[i];
            if (v->kind == (shade ? NPR_KIND_SHADE : NPR_KIND_LINES) &&
                !hidden(v))
                offer(head, n, part, v->name, "");
        }
        return;
    }
    if (strcmp(key, "model") == 0) {
        for (const npr_model_info *m = npr_models; m->name; m++)
            offer(head, n, part, m->name, "");
        return;
    }
    if (strcmp(key, "set") == 0) {
        for (const npr_model_set *s = npr_model_sets; s->name; s++)
            offer(head, n, part, s->name, "");
        return;
    }
    const npr_param_def *d = find_param(key, head, n);
    if (!d)
        return;
    int def_is_choice = 0;
    for (const char *c = d->choices; c && *c;) {
        size_t len = strcspn(c, "|");
        char one[NPR_VALUE_TEXT_MAX];
        snprintf(one, sizeof one, "%.*s", (int)len, c);
        def_is_choice |= d->def && strcmp(one, d->def) == 0;
        offer(head, n, part, one, "");
        c += len + (c[len] == '|');
    }
    if (!def_is_choice)
        offer(head, n, part, d->def, "");
}

static void complete_spec(const char *word)
{
    const char *colon = strrchr(word, ':');
    const char *pair = colon ? colon + 1 : word;
    size_t before = (size_t)(pair - word); /* the complete pairs, and ':' */
    const char *eq = strchr(pair, '=');
    if (!eq) {
        offer_keys(word, before, pair);
        return;
    }
    char key[128];
    snprintf(key, sizeof key, "%.*s", (int)(eq - pair), pair);
    /* the value being typed: after the sweep's last ',' (and, in lines=,
     * the last '+') */
    const char *item = eq + 1;
    for (const char *c = item; *c; c++)
        if (*c == ',' || (*c == '+' && strcmp(key, "lines") == 0))
            item = c + 1;
    offer_values(key, word, (size_t)(item - word), item);
}

int npr_complete_main(int argc, char **argv)
{
    const char *what = argc > 0 ? argv[0] : "";
    const char *word = argc > 1 ? argv[1] : "";
    if (strcmp(what, "commands") == 0) {
        offer_list(commands, word);
    } else if (strcmp(what, "topics") == 0) {
        offer_list(topics, word);
    } else if (strcmp(what, "help") == 0) {
        offer_list(commands, word);
        offer("", 0, word, "paths", "");
    } else if (strcmp(what, "suites") == 0) {
        offer_suites(word);
    } else if (strcmp(what, "spec") == 0) {
        complete_spec(word);
    } else {
        fprintf(stderr, "nprbench list --complete: give commands, topics, "
                "help, suites or spec, not '%s'\n", what);
        return NPR_EXIT_USAGE;
    }
    return NPR_EXIT_OK;
}
