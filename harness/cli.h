/*
 * The command line: `nprbench run`, `nprbench list`, --help. main() only
 * calls npr_cli_main, so the tests drive the same code as users do.
 */
#ifndef NPR_CLI_H
#define NPR_CLI_H

/* Exit statuses. */
enum {
    NPR_EXIT_OK = 0,      /* every cell ran */
    NPR_EXIT_CELLS = 1,   /* the run finished, some cells failed */
    NPR_EXIT_USAGE = 2,   /* bad command line, suite or spec: nothing ran */
    NPR_EXIT_OUTPUT = 3,  /* the output directory or a file could not be
                             written */
};

int npr_cli_main(int argc, char **argv);

#endif
