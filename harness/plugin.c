/* realpath() is an XSI extension. */
#define _XOPEN_SOURCE 700
#include "plugin.h"

#include <dirent.h>
#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nprbench/plugin.h>

#include "cell_files.h"
#include "clock.h"
#include "family.h"
#include "plugin_variant.h"
#include "spec.h"
#include "variant.h"

/* How long the checking child may take to open a plugin (its
 * constructors included) before it is killed and the plugin refused. */
#define PROBE_SECONDS 30.0

static struct {
    char *path;    /* real path */
    char hash[17]; /* XXH3-64 of the file, hex */
} loaded[NPR_PLUGINS_MAX];
static int nloaded;

int npr_plugin_count(void) { return nloaded; }
const char *npr_plugin_path(int i) { return loaded[i].path; }
const char *npr_plugin_hash(int i) { return loaded[i].hash; }

/* Opens path and checks its table as the registry stands: the ABI, then
 * every entry (wrapped and, with `keep`, registered; else freed again).
 * Returns 0, or -1 with a message naming the file. */
static int open_table(const char *path, int keep, char *err, size_t errlen)
{
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *why = dlerror();
        snprintf(err, errlen, "plugin %s does not open: %s", path,
                 why ? why : "dlopen failed");
        return -1;
    }
    const npr_plugin *t = dlsym(h, NPR_PLUGIN_ENTRY_NAME);
    if (!t) {
        snprintf(err, errlen, "plugin %s exports no %s (see "
                 "include/nprbench/plugin.h)", path, NPR_PLUGIN_ENTRY_NAME);
        goto fail;
    }
    if (t->abi != NPR_PLUGIN_ABI) {
        snprintf(err, errlen, "plugin %s was built for plugin ABI %u, but "
                 "this nprbench loads ABI %d; rebuild it against this "
                 "nprbench's include/nprbench/plugin.h", path, t->abi,
                 NPR_PLUGIN_ABI);
        goto fail;
    }
    if (t->count == 0 || t->count > 1024 || !t->variants) {
        snprintf(err, errlen, "plugin %s: its table holds %u variants%s; "
                 "give 1 to 1024", path, t->count,
                 t->variants ? "" : " and no array");
        goto fail;
    }
    for (unsigned i = 0; i < t->count; i++) {
        char msg[1024];
        npr_variant *v = npr_plugin_variant_wrap(&t->variants[i], path, msg,
                                                 sizeof msg);
        if (!v) {
            snprintf(err, errlen, "plugin %s: %s", path, msg);
            goto fail;
        }
        if (npr_param_count(v->params) > NPR_MAX_PARAMS) {
            snprintf(err, errlen, "plugin %s: variant %s declares %d "
                     "parameters, more than a cell holds (%d)", path,
                     v->name, npr_param_count(v->params), NPR_MAX_PARAMS);
            npr_plugin_variant_free(v);
            goto fail;
        }
        for (const npr_param_def *d = v->params; d->name; d++)
            if (npr_param_find(npr_harness_params, d->name) >= 0 ||
                strcmp(d->name, "set") == 0) {
                snprintf(err, errlen, "plugin %s: variant %s's parameter "
                         "%s is a harness key (`nprbench list keys`); "
                         "rename it", path, v->name, d->name);
                npr_plugin_variant_free(v);
                goto fail;
            }
        /* Registered even when only checking (the child's registry is
         * its own), so that two entries of one table with one name are
         * refused too. */
        if (npr_variant_register(v, msg, sizeof msg) != 0) {
            snprintf(err, errlen, "plugin %s: %s", path, msg);
            npr_plugin_variant_free(v);
            goto fail;
        }
        if (keep && t->variants[i].family)
            npr_family_join(v->name, t->variants[i].family);
    }
    /* When keeping, the library and its wrapped variants stay until exit:
     * the registry and the cells point into them. */
    return 0;
fail:
    /* Variants of this table registered before the failure cannot be
     * taken out of the registry; the parent registers only after the
     * child's check passed, which already met every such failure. */
    if (!keep)
        dlclose(h);
    return -1;
}

/* Reads the child's message until it closes the pipe or the deadline
 * passes. Returns 1 when it timed out. */
static int read_reply(int fd, char *msg, size_t n)
{
    double deadline = npr_now_s() + PROBE_SECONDS;
    size_t got = 0;
    for (;;) {
        double left = deadline - npr_now_s();
        struct pollfd pfd = {fd, POLLIN, 0};
        int rc = left > 0 ? poll(&pfd, 1, (int)(left * 1000) + 1) : 0;
        if (rc < 0 && errno == EINTR)
            continue;
        if (rc == 0) {
            msg[got] = '\0';
            return 1;
        }
        ssize_t r = read(fd, msg + got, n - 1 - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0 || (got += (size_t)r) == n - 1)
            break;
    }
    msg[got] = '\0';
    return 0;
}

/* Opens and checks path in a child process. Returns 0 when it passed,
 * or -1 with the child's message, or what ended it. */
static int probe(const char *path, char *err, size_t errlen)
{
    int fds[2];
    if (pipe(fds) != 0) {
        snprintf(err, errlen, "plugin %s: pipe: %s", path, strerror(errno));
        return -1;
    }
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        snprintf(err, errlen, "plugin %s: fork: %s", path, strerror(errno));
        close(fds[0]);
        close(fds[1]);
        return -1;
    }
    if (pid == 0) {
        close(fds[0]);
        static const int faults[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL,
                                     SIGABRT};
        for (size_t i = 0; i < sizeof faults / sizeof faults[0]; i++)
            signal(faults[i], SIG_DFL);
        struct rlimit no_core = {0, 0};
        setrlimit(RLIMIT_CORE, &no_core);
        char msg[2048] = "";
        int rc = open_table(path, 0, msg, sizeof msg);
        if (rc != 0 && write(fds[1], msg, strlen(msg)) < 0)
            rc = -1;
        _exit(rc == 0 ? 0 : 1);
    }
    close(fds[1]);
    char msg[2048];
    int timed_out = read_reply(fds[0], msg, sizeof msg);
    close(fds[0]);
    if (timed_out)
        kill(pid, SIGKILL);
    int wstatus = 0;
    while (waitpid(pid, &wstatus, 0) < 0 && errno == EINTR)
        ;
    if (timed_out) {
        snprintf(err, errlen, "plugin %s did not finish opening within "
                 "%.0f s (its constructors hang?); it was not loaded", path,
                 PROBE_SECONDS);
        return -1;
    }
    if (WIFSIGNALED(wstatus)) {
        int sig = WTERMSIG(wstatus);
        snprintf(err, errlen, "plugin %s crashed while being opened and "
                 "checked (signal %d, %s: in its constructors or its "
                 "table); it was not loaded", path, sig, strsignal(sig));
        return -1;
    }
    if (WEXITSTATUS(wstatus) != 0) {
        snprintf(err, errlen, "%s", msg[0] ? msg : "plugin check failed");
        return -1;
    }
    return 0;
}

int npr_plugin_load(const char *path, char *err, size_t errlen)
{
    char real[PATH_MAX];
    if (!realpath(path, real)) {
        snprintf(err, errlen, "plugin %s: %s", path, strerror(errno));
        return -1;
    }
    for (int i = 0; i < nloaded; i++)
        if (strcmp(loaded[i].path, real) == 0)
            return 0;
    if (nloaded == NPR_PLUGINS_MAX) {
        snprintf(err, errlen, "plugin %s: at most %d plugins load at once",
                 real, NPR_PLUGINS_MAX);
        return -1;
    }
    char hash[17];
    if (npr_file_xxh3(real, hash) != 0) {
        snprintf(err, errlen, "plugin %s cannot be read: %s", real,
                 strerror(errno));
        return -1;
    }
    if (probe(real, err, errlen) != 0)
        return -1;
    if (!(loaded[nloaded].path = strdup(real))) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (open_table(real, 1, err, errlen) != 0) {
        free(loaded[nloaded].path);
        return -1;
    }
    memcpy(loaded[nloaded++].hash, hash, sizeof hash);
    return 0;
}

int npr_plugin_argv(char **out)
{
    for (int i = 0; i < nloaded; i++) {
        out[2 * i] = "--plugin";
        out[2 * i + 1] = loaded[i].path;
    }
    return 2 * nloaded;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void report(const char *path)
{
    char err[4096];
    if (npr_plugin_load(path, err, sizeof err) != 0)
        fprintf(stderr, "nprbench: refused: %s\n", err);
}

/* Every *.so in dir, in name order. */
static void load_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return; /* as PATH skips a missing directory */
    char *names[256];
    size_t count = 0;
    for (struct dirent *e; (e = readdir(d)) && count < 256;) {
        size_t n = strlen(e->d_name);
        if (n > 3 && strcmp(e->d_name + n - 3, ".so") == 0 &&
            (names[count] = strdup(e->d_name)) != NULL)
            count++;
    }
    closedir(d);
    qsort(names, count, sizeof *names, by_name);
    for (size_t i = 0; i < count; i++) {
        char path[PATH_MAX + 256];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        report(path);
        free(names[i]);
    }
}

int npr_plugin_args(int *argc, char **argv, int first)
{
    int out = first;
    for (int i = first; i < *argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--plugin") == 0) {
            if (i + 1 >= *argc) {
                fprintf(stderr, "nprbench: --plugin needs a file (a shared "
                        "library built against include/nprbench/plugin.h)"
                        "\n");
                return -1;
            }
            report(argv[++i]);
        } else if (strncmp(a, "--plugin=", 9) == 0) {
            report(a + 9);
        } else {
            argv[out++] = argv[i];
        }
    }
    *argc = out;
    argv[out] = NULL;
    const char *env = getenv("NPR_PLUGIN_PATH");
    char *dirs = env ? strdup(env) : NULL;
    for (char *save = NULL, *dir = dirs ? strtok_r(dirs, ":", &save) : NULL;
         dir; dir = strtok_r(NULL, ":", &save))
        load_dir(dir);
    free(dirs);
    return 0;
}
