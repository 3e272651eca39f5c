/* realpath() is an XSI extension. */
#define _XOPEN_SOURCE 700

#include "paths.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Compiled in for this file alone (CMakeLists.txt), so that a new build
 * or install directory recompiles only it: */
#ifndef NPR_BINARY_DIR /* the build directory */
#error "compile with -DNPR_BINARY_DIR=\"...\" (CMakeLists.txt)"
#endif
#ifndef NPR_INSTALL_DATA_REL /* share/nprbench from bin/ ("../share/...") */
#error "compile with -DNPR_INSTALL_DATA_REL=\"...\" (CMakeLists.txt)"
#endif

enum { PATH_ROOM = PATH_MAX + 64 };

static char self[PATH_MAX];
static int in_build = -1; /* -1: not looked at yet */

static void look(void)
{
    if (in_build >= 0)
        return;
    char build[PATH_MAX];
    if (!realpath("/proc/self/exe", self))
        self[0] = '\0';
    size_t n = 0;
    /* The real paths of both, so that a build directory reached through a
     * symbolic link still counts. */
    in_build = self[0] && realpath(NPR_BINARY_DIR, build) &&
               (n = strlen(build)) > 1 && strncmp(self, build, n) == 0 &&
               self[n] == '/';
}

int npr_build_tree(void)
{
    look();
    return in_build;
}

const char *npr_self_path(void)
{
    look();
    return self;
}

/* The installed data folder, share/nprbench beside bin/, into out. The
 * binary's path is real (no links), so each leading "../" of the relative
 * path may drop a folder of it as text. */
static void install_data_dir(char *out, size_t n)
{
    const char *rel = NPR_INSTALL_DATA_REL;
    if (rel[0] == '/' || !self[0]) { /* a data folder given absolute */
        snprintf(out, n, "%s", rel);
        return;
    }
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%s", self);
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = '\0'; /* the binary's folder */
    while (strncmp(rel, "../", 3) == 0 && (slash = strrchr(dir, '/'))) {
        *slash = '\0';
        rel += 3;
    }
    snprintf(out, n, "%s/%s", dir, rel);
}

const char *npr_suites_dir(void)
{
    static char dir[PATH_ROOM];
    if (dir[0])
        return dir;
    const char *env = getenv("NPR_SUITES_DIR");
    if (env && *env) {
        snprintf(dir, sizeof dir, "%s", env);
    } else if (npr_build_tree()) {
        snprintf(dir, sizeof dir, "%s/harness/suites", NPR_SOURCE_DIR);
    } else {
        char data[PATH_ROOM];
        install_data_dir(data, sizeof data);
        snprintf(dir, sizeof dir, "%.*s/suites", PATH_MAX, data);
    }
    return dir;
}

const char *npr_runs_dir(void)
{
    static char dir[PATH_ROOM];
    if (dir[0])
        return dir;
    char cwd[PATH_MAX];
    if (npr_build_tree())
        snprintf(dir, sizeof dir, "%s/results/runs", NPR_SOURCE_DIR);
    else if (getcwd(cwd, sizeof cwd))
        snprintf(dir, sizeof dir, "%s/results/runs", cwd);
    else /* a current folder deleted under us: said by mkdir's error */
        snprintf(dir, sizeof dir, "results/runs");
    return dir;
}
