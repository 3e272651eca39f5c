/*
 * A test binary's scratch directory, made once in main: a fresh
 * parent/name-XXXXXX, so that test runs never share files. Include after
 * <cmocka.h>.
 */
#ifndef NPR_TMP_TEST_H
#define NPR_TMP_TEST_H

#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

/* Makes parent (one level, as NPR_TEST_TMP needs on a fresh build tree)
 * and a new directory in it, whose path goes to dir (n bytes). 0, or -1
 * with the reason on stderr. */
static inline int tmp_test_make(char *dir, size_t n, const char *parent,
                                const char *name)
{
    mkdir(parent, 0777);
    snprintf(dir, n, "%s/%s-XXXXXX", parent, name);
    if (!mkdtemp(dir)) {
        perror(dir);
        return -1;
    }
    return 0;
}

/* main's exit status once cmocka has run its tests: dir is removed when
 * none failed, and kept to be read when one did. */
static inline int tmp_test_done(const char *dir, int failed)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (failed == 0 && system(cmd) != 0)
        return 1;
    return failed;
}

#endif
