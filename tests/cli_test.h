/*
 * Calling nprbench's command line in this process, as the shell would:
 * CLI("run", "-b", spec, "--out", dir) is `nprbench run -b spec --out dir`,
 * and gives its exit status. Include after <cmocka.h>.
 */
#ifndef NPR_CLI_TEST_H
#define NPR_CLI_TEST_H

#include "cli.h"

static inline int cli_test_main(int argc, const char **argv)
{
    /* npr_cli_main takes argv as main() does; it never writes to it. */
    return npr_cli_main(argc, (char **)argv);
}

#define CLI(...)                                                             \
    cli_test_main(                                                           \
        (int)(sizeof((const char *[]){"nprbench", __VA_ARGS__}) /           \
              sizeof(const char *)),                                         \
        (const char *[]){"nprbench", __VA_ARGS__})

#endif
