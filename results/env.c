#include "env.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <unistd.h>

#include "atomic_file.h"
#include "check.h"
#include "json.h"
#include "tone_repro.h"

void npr_env_format_time(time_t t, char out[NPR_ENV_TIME_LEN])
{
    struct tm tm;
    if (!gmtime_r(&t, &tm) ||
        strftime(out, NPR_ENV_TIME_LEN, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0)
        snprintf(out, NPR_ENV_TIME_LEN, "unknown");
}

static void json_key(FILE *f, const char *key, int first)
{
    fputs(first ? "\n  " : ",\n  ", f);
    npr_json_string(f, key);
    fputs(": ", f);
}

static void json_field(FILE *f, const char *key, const char *value)
{
    json_key(f, key, 0);
    npr_json_string(f, value);
}

int npr_env_cpu_model(char *out, size_t n)
{
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f)
        return -1;
    char *line = NULL;
    size_t cap = 0;
    int found = -1;
    while (found != 0 && getline(&line, &cap, f) > 0) {
        char *colon = strchr(line, ':');
        if (strncmp(line, "model name", 10) != 0 || !colon)
            continue;
        char *v = colon + 1;
        v += strspn(v, " \t");
        v[strcspn(v, "\r\n")] = '\0';
        snprintf(out, n, "%s", v);
        found = 0;
    }
    free(line);
    fclose(f);
    return found;
}

unsigned long long npr_env_digest_add(unsigned long long h, const char *s)
{
    for (const unsigned char *c = (const unsigned char *)s;; c++) {
        h = (h ^ *c) * 0x100000001b3ull;
        if (!*c)
            return h;
    }
}

void npr_env_digest_format(unsigned long long h, char out[17])
{
    snprintf(out, 17, "%016llx", h);
}

/* Defined in the build tree's generated/npr_revision.c (cmake/
 * revision.cmake). */
extern const char npr_binary_revision[];

const char *npr_env_binary_revision(void) { return npr_binary_revision; }

/* git_revision and git_dirty, from the compiled-in binary_revision
 * ("COMMIT", "COMMIT-dirty-HASH" or "unknown"), not from a source tree
 * read at run time, which an installed binary has not got: the commit
 * into rev, and -1 unknown, 0 clean, 1 built with uncommitted changes. */
static int built_commit(char *rev, size_t n)
{
    const char *dirty = strstr(npr_binary_revision, "-dirty-");
    if (!npr_binary_revision[0] ||
        strcmp(npr_binary_revision, "unknown") == 0) {
        snprintf(rev, n, "unknown");
        return -1;
    }
    size_t len = dirty ? (size_t)(dirty - npr_binary_revision)
                       : strlen(npr_binary_revision);
    snprintf(rev, n, "%.*s", (int)len, npr_binary_revision);
    return dirty != NULL;
}

int npr_env_write(const char *path, const npr_env_info *info)
{
    NPR_CHECK(path, "no path for env.json");
    static const npr_env_info none;
    if (!info)
        info = &none;
    char now[NPR_ENV_TIME_LEN], cpu[256], rev[128], host[256];
    npr_env_format_time(time(NULL), now);
    int have_cpu = npr_env_cpu_model(cpu, sizeof cpu) == 0;
    int dirty = built_commit(rev, sizeof rev);
    int have_host = gethostname(host, sizeof host) == 0;
    host[sizeof host - 1] = '\0';
    struct utsname un;
    char os[3 * sizeof un.release + 8];
    int have_os = uname(&un) == 0;
    if (have_os)
        snprintf(os, sizeof os, "%s %s %s", un.sysname, un.release,
                 un.machine);

    npr_atomic out;
    if (npr_atomic_open(&out, path) != 0)
        return -1;
    FILE *f = out.f;
    fputc('{', f);
    json_key(f, "start_time", 1);
    npr_json_string(f, info->start_time ? info->start_time : now);
    json_key(f, "command_line", 0);
    fputc('[', f);
    for (int i = 0; i < info->argc; i++) {
        if (i)
            fputs(", ", f);
        npr_json_string(f, info->argv[i]);
    }
    fputc(']', f);
    json_field(f, "backend", info->backend);
    json_field(f, "gl_vendor", info->gl_vendor);
    json_field(f, "gl_renderer", info->gl_renderer);
    json_field(f, "gl_version", info->gl_version);
    json_field(f, "malloc_tuning", info->malloc_tuning);
    json_field(f, "cpu_model", have_cpu ? cpu : NULL);
    json_key(f, "cpu_count", 0);
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    if (ncpu > 0)
        fprintf(f, "%ld", ncpu);
    else
        fputs("null", f);
    json_key(f, "environment", 0);
    fputs("{\"LP_NUM_THREADS\": ", f);
    npr_json_string(f, getenv("LP_NUM_THREADS"));
    fputs(", \"GALLIUM_DRIVER\": ", f);
    npr_json_string(f, getenv("GALLIUM_DRIVER"));
    fputc('}', f);
    json_field(f, "build_type", NPR_BUILD_TYPE);
    json_field(f, "compiler", NPR_COMPILER);
    json_field(f, "git_revision", rev);
    json_field(f, "binary_revision", npr_binary_revision);
    json_key(f, "git_dirty", 0);
    fputs(dirty < 0 ? "null" : dirty > 0 ? "true" : "false", f);
    json_field(f, "hostname", have_host ? host : NULL);
    json_field(f, "os", have_os ? os : NULL);
    json_field(f, "shard", info->shard);
    json_key(f, "cells_total", 0);
    if (info->cells_total >= 0 && (info->cells_total || info->suite_digest))
        fprintf(f, "%ld", info->cells_total);
    else
        fputs("null", f);
    json_field(f, "suite_digest", info->suite_digest);
    /* the one low-pass every cell's tone_err is taken through */
    json_key(f, "tone_sigma_px", 0);
    fprintf(f, "%g", NPR_TONE_SIGMA_PX);
    json_field(f, "schedule", info->schedule);
    json_key(f, "schedule_seed", 0);
    if (info->schedule)
        fprintf(f, "%lu", info->schedule_seed);
    else
        fputs("null", f);
    json_key(f, "resumes", 0);
    fprintf(f, "%ld", info->resumes);
    json_field(f, "resume_time", info->resume_time);
    json_field(f, "resume_forced", info->resume_forced);
    json_key(f, "plugins", 0);
    fputc('[', f);
    for (int i = 0; i < info->plugins; i++) {
        fputs(i ? ", {\"path\": " : "{\"path\": ", f);
        npr_json_string(f, info->plugin_paths[i]);
        fputs(", \"xxh3\": ", f);
        npr_json_string(f, info->plugin_hashes[i]);
        fputc('}', f);
    }
    fputc(']', f);
    /* one object a line, so that a reader of lines finds each */
    json_key(f, "shader_files", 0);
    fputc('[', f);
    for (size_t i = 0; i < info->file_count; i++) {
        const npr_env_file *e = &info->files[i];
        fprintf(f, "%s\n  {\"cell\": %ld, \"key\": ", i ? "," : "", e->cell);
        npr_json_string(f, e->key);
        fputs(", \"file\": ", f);
        npr_json_string(f, e->path);
        fputs(", \"hash\": ", f);
        npr_json_string(f, e->hash);
        fputc('}', f);
    }
    fputs(info->file_count ? "\n]" : "]", f);
    fputs("\n}\n", f);
    return npr_atomic_close(&out);
}
