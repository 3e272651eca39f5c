/*
 * The nprbench binary: `view` goes to the viewer (viewer/, the top layer),
 * every other command to harness/cli.c, once the plugins are loaded
 * (harness/plugin.h).
 */
#include <string.h>

#include "cli.h"
#include "exit_codes.h"
#include "plugin.h"
#include "view.h"

int main(int argc, char **argv)
{
    /* Plugins first, on every command, so that whatever consults the
     * variant registry (specs, list, view, the report's families) sees
     * theirs as it sees the built-ins. */
    if (argc >= 2 && npr_plugin_args(&argc, argv, 1) != 0)
        return NPR_EXIT_USAGE;
    if (argc >= 2 && strcmp(argv[1], "view") == 0)
        return npr_view_main(argc - 2, argv + 2);
    if (argc == 3 && strcmp(argv[1], "help") == 0 &&
        strcmp(argv[2], "view") == 0) {
        char *help[] = {"--help", NULL};
        return npr_view_main(1, help);
    }
    return npr_cli_main(argc, argv);
}
