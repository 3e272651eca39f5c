/*
 * Writes fuzz_spec's dictionary (libFuzzer's -dict format) to stdout: the
 * grammar's tokens and odd values as GRAMMAR (spec.dict) holds them, then
 * every name the build's tables give a spec: the harness keys
 * (NPR_HARNESS_KEYS) and set=, the variants and their parameters, the
 * words those keys and parameters take (their choices), and the model
 * sets with their models. Generated at build time, so that a key, a
 * parameter or a variant added to its table reaches the fuzzer with no
 * edit here.
 *
 *   spec_dict GRAMMAR > spec.dict
 */
#include <stdio.h>
#include <string.h>

#include "model.h"
#include "spec.h"

enum { MAX_NAMES = 1024, NAME_MAX_LEN = 128 };

static char names[MAX_NAMES][NAME_MAX_LEN];
static size_t nnames;

/* Prints "prefix" name suffix once per name, however many tables give it;
 * a name libFuzzer's quoting would need escapes for is left out. */
static void entry(const char *name, size_t len, const char *suffix)
{
    char e[NAME_MAX_LEN];
    if (len + strlen(suffix) >= sizeof e || strcspn(name, "\"\\") < len)
        return;
    snprintf(e, sizeof e, "%.*s%s", (int)len, name, suffix);
    for (size_t i = 0; i < nnames; i++)
        if (strcmp(names[i], e) == 0)
            return;
    if (nnames < MAX_NAMES)
        memcpy(names[nnames++], e, sizeof e);
    printf("\"%s\"\n", e);
}

static void word(const char *name)
{
    entry(name, strlen(name), "");
}

/* A key= and the words it takes. */
static void key(const npr_param_def *d)
{
    entry(d->name, strlen(d->name), "=");
    for (const char *c = d->choices; c && *c;) {
        size_t len = strcspn(c, "|");
        entry(c, len, "");
        c += len;
        if (*c == '|')
            c++;
    }
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: spec_dict GRAMMAR > DICT\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "r");
    if (!f) {
        perror(argv[1]);
        return 1;
    }
    char line[1024];
    while (fgets(line, sizeof line, f)) {
        fputs(line, stdout);
        /* its entries count as printed, so that no table repeats one */
        size_t len = strlen(line);
        while (len && (line[len - 1] == '\n' || line[len - 1] == '\r'))
            len--;
        if (len >= 2 && line[0] == '"' && line[len - 1] == '"' &&
            len - 2 < NAME_MAX_LEN && nnames < MAX_NAMES) {
            memcpy(names[nnames], line + 1, len - 2);
            names[nnames++][len - 2] = '\0';
        }
    }
    fclose(f);

    printf("# From the build's tables (fuzz/spec_dict.c):\n");
    word("set=");
    for (const npr_param_def *d = npr_harness_params; d->name; d++)
        key(d);
    for (int i = 0; npr_variants[i]; i++) {
        word(npr_variants[i]->name);
        for (const npr_param_def *d = npr_variants[i]->params; d && d->name;
             d++)
            key(d);
    }
    for (const npr_model_set *s = npr_model_sets; s->name; s++) {
        word(s->name);
        for (int i = 0; s->models[i]; i++)
            word(s->models[i]);
    }
    return fflush(stdout) == 0 ? 0 : 1;
}
