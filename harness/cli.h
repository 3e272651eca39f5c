/*
 * The command line: `nprbench run`, `nprbench list`, --help. main() only
 * calls npr_cli_main, so the tests drive the same code as users do.
 */
#ifndef NPR_CLI_H
#define NPR_CLI_H

#include <stddef.h>

/* Exit statuses: NPR_EXIT_ of results/exit_codes.h. */
#include "exit_codes.h"

int npr_cli_main(int argc, char **argv);


#endif
