/*
 * What `nprbench ab` gives each binary: a cell's spec with one repetition
 * and no captures (CELL_SPEC), and, for a binary older than this build,
 * the keys it knows, read from its `list keys`, and each cell's spec
 * without the late keys it lacks where the cell holds the value builds
 * without them implied (results/spec_keys.h), and likewise the variants'
 * parameters its `list` does not show (a variant's late list), or the
 * reason it cannot run the cell as this build would. ab.h states the
 * contracts.
 */
#include "ab.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "params.h"
#include "plugin.h"
#include "spec_text.h"
#include "variant.h"

enum { SPEC_MAX = 8192 };

/* The line at p, up to its newline, as a length. */
static size_t line_len(const char *p)
{
    return strcspn(p, "\n");
}

int npr_ab_parse_keys(const char *text, unsigned char known[NPR_KEY_COUNT])
{
    memset(known, 0, NPR_KEY_COUNT);
    const char *p = text;
    /* the section's first line */
    while (*p && strncmp(p, "harness keys", 12) != 0) {
        p += line_len(p);
        if (*p)
            p++;
    }
    if (!*p)
        return -1;
    p += line_len(p);
    while (*p == '\n') {
        p++;
        size_t len = line_len(p);
        if (len == 0 || p[0] != ' ')
            break; /* the section ends at a blank or unindented line */
        if (len > 2 && p[1] == ' ' && p[2] != ' ') {
            size_t w = strcspn(p + 2, " \t\n");
            for (int k = 0; k < NPR_KEY_COUNT; k++) {
                const char *name = npr_harness_params[k].name;
                if (strlen(name) == w && strncmp(p + 2, name, w) == 0)
                    known[k] = 1;
            }
        }
        p += len;
    }
    return 0;
}

/* spec less the keys drop[0..ndrop) into out (n bytes), through scratch
 * (SPEC_MAX bytes). Returns 0, or -1 when it does not fit. */
static int without_keys(const char *spec, const char *const *drop,
                        size_t ndrop, char *scratch, char *out, size_t n)
{
    npr_spec_without_keys(spec, drop, ndrop, scratch, SPEC_MAX);
    if (strlen(scratch) + 1 > n)
        return -1;
    memcpy(out, scratch, strlen(scratch) + 1);
    return 0;
}

char *npr_ab_parse_params(const char *text)
{
    size_t cap = 4096, len = 0;
    char *set = malloc(cap), variant[128] = "";
    if (!set)
        return NULL;
    set[0] = '\0';
    for (const char *p = text; *p;) {
        size_t n = line_len(p);
        /* "  NAME: summary" opens a variant (a name with a dot, or one
         * this build registers without: glsl); any other line indented by
         * two spaces, or by none, closes it */
        if (n > 2 && p[0] == ' ' && p[1] == ' ' && p[2] != ' ') {
            size_t w = strcspn(p + 2, " \t\n");
            variant[0] = '\0';
            if (w > 1 && w < sizeof variant && p[2 + w - 1] == ':') {
                memcpy(variant, p + 2, w - 1);
                variant[w - 1] = '\0';
                if (!memchr(p + 2, '.', w) &&
                    !npr_variant_find(NPR_KIND_SHADE, variant) &&
                    !npr_variant_find(NPR_KIND_LINES, variant))
                    variant[0] = '\0';
            }
        } else if (n > 4 && strncmp(p, "    ", 4) == 0 && p[4] != ' ' &&
                   variant[0]) {
            /* "    PARAM  what is allowed": one of its parameters */
            size_t w = strcspn(p + 4, " \t\n");
            size_t need = strlen(variant) + 1 + w + 2;
            if (len + need >= cap) {
                char *more = realloc(set, cap * 2 + need);
                if (!more) {
                    free(set);
                    return NULL;
                }
                set = more;
                cap = cap * 2 + need;
            }
            len += (size_t)sprintf(set + len, "%s.%.*s\n", variant, (int)w,
                                   p + 4);
        } else if (n > 0 && p[0] != ' ') {
            variant[0] = '\0';
        }
        p += n;
        if (*p)
            p++;
    }
    if (len == 0) { /* no variant shows its parameters: not a list */
        free(set);
        return NULL;
    }
    return set;
}

/* 1 when params (npr_ab_parse_params) names variant's param. */
static int param_known(const char *params, const char *variant,
                       const char *param)
{
    char want[300];
    snprintf(want, sizeof want, "%s.%s\n", variant, param);
    size_t w = strlen(want);
    for (const char *p = params; (p = strstr(p, want)) != NULL; p += w)
        if (p == params || p[-1] == '\n')
            return 1;
    return 0;
}

/* The value v->late gives param (what builds before it implied) into out,
 * or 0 when param is not one of v's late parameters. */
static int late_value(const npr_variant *v, const char *param, char *out,
                      size_t n)
{
    size_t w = strlen(param);
    for (const char *p = v->late; p && *p;) {
        size_t len = strcspn(p, ":");
        if (len > w && strncmp(p, param, w) == 0 && p[w] == '=') {
            snprintf(out, n, "%.*s", (int)(len - w - 1), p + w + 1);
            return 1;
        }
        p += len;
        if (*p)
            p++;
    }
    return 0;
}

int npr_ab_cell_spec(const npr_cell *c, char *out, size_t n)
{
    char *a = malloc(SPEC_MAX), *b = malloc(SPEC_MAX);
    int rc = -1;
    if (!a || !b)
        goto done;
    npr_cell_spec_text(c, a, SPEC_MAX);
    /* Substituted, not appended: the parser rejects a key given twice. */
    if (npr_spec_with(a, "repeat", "1", b, SPEC_MAX) != 0 ||
        npr_spec_with(b, "captures", "0", a, SPEC_MAX) != 0)
        goto done;
    /* The late keys at a default older builds implied too: left out, so
     * that a build without them accepts the spec and runs it as this one
     * does (npr_cell_spec_text leaves out all but the NPR_ATTR_WRITTEN
     * ones already). */
    const char *late[NPR_KEY_COUNT];
    size_t nlate = 0;
    for (int k = 0; k < NPR_KEY_COUNT; k++)
        if (npr_key_default_is_implied((npr_key)k) &&
            npr_cell_key_at_default(c, (npr_key)k))
            late[nlate++] = npr_harness_params[k].name;
    rc = without_keys(a, late, nlate, b, out, n);
done:
    free(a);
    free(b);
    return rc;
}

int npr_ab_binary_spec(const npr_cell *c, const unsigned char *known,
                       const char *params, const char *binary, char *out,
                       size_t n, char *why, size_t nwhy)
{
    char *a = malloc(SPEC_MAX), *b = malloc(SPEC_MAX);
    int rc = -1;
    why[0] = '\0';
    if (!a || !b || npr_ab_cell_spec(c, a, SPEC_MAX) != 0)
        goto done;
    /* room for the harness keys and every variant parameter */
    const char *drop[NPR_KEY_COUNT + NPR_CELL_SLOTS * NPR_MAX_PARAMS];
    char pkeys[NPR_CELL_SLOTS * NPR_MAX_PARAMS][160];
    size_t ndrop = 0, used = 0, npkeys = 0;
    int refused = 0;
    /* Every key that stops the binary, in one message, so that one change
     * of the spec can answer them all. */
    for (int k = 0; known && k < NPR_KEY_COUNT; k++) {
        if (known[k])
            continue;
        const npr_spec_key *sk = &npr_spec_keys[k];
        const char *name = npr_harness_params[k].name;
        if (npr_cell_key_is_implied(c, (npr_key)k)) {
            drop[ndrop++] = name;
            continue;
        }
        if (!refused++)
            used = (size_t)snprintf(why, nwhy, "%s does not know", binary);
        if (used >= nwhy)
            continue;
        if (sk->attrs & NPR_ATTR_LATE)
            used += (size_t)snprintf(why + used, nwhy - used,
                                     "%s %s (the cell's %s=%s; builds without "
                                     "it implied %s, within %g)",
                                     refused > 1 ? "," : "", name, name,
                                     c->key[k].text, sk->implied, sk->tol);
        else
            used += (size_t)snprintf(why + used, nwhy - used,
                                     "%s %s (the cell's %s=%s; not a late key "
                                     "in results/spec_keys.h, so no value is "
                                     "known that builds without it implied)",
                                     refused > 1 ? "," : "", name, name,
                                     c->key[k].text);
    }
    /* The variants' parameters the binary's `list` does not show: late
     * ones at what older builds implied are left out, as late keys are. */
    for (int sl = 0; params && sl < npr_cell_slot_count(c); sl++) {
        const npr_variant *v = c->variant[sl];
        for (int i = 0; v && v->params && v->params[i].name; i++) {
            const npr_param_def *d = &v->params[i];
            if (param_known(params, v->name, d->name))
                continue;
            char key[160], implied[NPR_VALUE_TEXT_MAX], err[256];
            npr_value want;
            npr_cell_param_key(c, sl, d->name, key, sizeof key);
            int late = late_value(v, d->name, implied, sizeof implied);
            if (late && npr_param_parse(d, implied, &want, err,
                                        sizeof err) == 0 &&
                strcmp(want.text, c->params[sl][i].text) == 0) {
                snprintf(pkeys[npkeys], sizeof pkeys[npkeys], "%s", key);
                drop[ndrop++] = pkeys[npkeys++];
                continue;
            }
            if (!refused++)
                used = (size_t)snprintf(why, nwhy, "%s does not know",
                                        binary);
            if (used >= nwhy)
                continue;
            if (late)
                used += (size_t)snprintf(
                    why + used, nwhy - used,
                    "%s %s's parameter %s (the cell's %s=%s; builds without "
                    "it implied %s)",
                    refused > 1 ? "," : "", v->name, d->name, key,
                    c->params[sl][i].text, implied);
            else
                used += (size_t)snprintf(
                    why + used, nwhy - used,
                    "%s %s's parameter %s (the cell's %s=%s; not in the "
                    "variant's late list, so no value is known that builds "
                    "without it implied)",
                    refused > 1 ? "," : "", v->name, d->name, key,
                    c->params[sl][i].text);
        }
    }
    if (refused) {
        if (used < nwhy)
            snprintf(why + used, nwhy - used, ": it cannot run the cell as "
                     "this build does; give the cell the implied values to "
                     "time both builds alike");
        rc = 1;
        goto done;
    }
    rc = without_keys(a, drop, ndrop, b, out, n);
done:
    free(a);
    free(b);
    return rc;
}

/* The stdout of `path list TOPIC` (`path list` where topic is NULL; no
 * shell, stderr and stdin on /dev/null) as a malloc'd string, or NULL
 * when it could not run or exited otherwise than with 0. */
static char *list_output(const char *path, const char *topic)
{
    int fd[2];
    if (pipe(fd) != 0)
        return NULL;
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        close(fd[0]);
        close(fd[1]);
        return NULL;
    }
    if (pid == 0) {
        int nul = open("/dev/null", O_RDWR);
        dup2(fd[1], 1);
        if (nul >= 0) {
            dup2(nul, 0);
            dup2(nul, 2);
        }
        close(fd[0]);
        close(fd[1]);
        char *argv[4 + 2 * NPR_PLUGINS_MAX] = {(char *)path, "list"};
        int k = 2 + npr_plugin_argv(argv + 2); /* as ab.c's runs have */
        argv[k++] = (char *)topic;
        argv[k] = NULL;
        execvp(path, argv);
        _exit(127);
    }
    close(fd[1]);
    size_t len = 0, cap = 65536;
    char *buf = malloc(cap);
    for (ssize_t got; buf;) {
        if (len + 1 == cap) {
            char *more = realloc(buf, cap * 2);
            if (!more) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = more;
            cap *= 2;
        }
        got = read(fd[0], buf + len, cap - 1 - len);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0)
            break;
        len += (size_t)got;
    }
    close(fd[0]);
    int st = 0;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
        ;
    if (buf && !(WIFEXITED(st) && WEXITSTATUS(st) == 0)) {
        free(buf);
        buf = NULL;
    }
    if (buf)
        buf[len] = '\0';
    return buf;
}

char *npr_ab_query_params(const char *path)
{
    char *text = list_output(path, NULL);
    char *set = text ? npr_ab_parse_params(text) : NULL;
    free(text);
    return set;
}

int npr_ab_query_keys(const char *path, unsigned char known[NPR_KEY_COUNT])
{
    static const char *const topics[] = {"keys", NULL};
    for (int t = 0; t < 2; t++) {
        char *text = list_output(path, topics[t]);
        int rc = text ? npr_ab_parse_keys(text, known) : -1;
        free(text);
        if (rc == 0)
            return 0;
    }
    memset(known, 1, NPR_KEY_COUNT);
    return -1;
}
