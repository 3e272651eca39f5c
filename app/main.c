/*
 * The nprbench binary: `view` goes to the viewer (viewer/, the top layer),
 * every other command to harness/cli.c.
 */
#include <string.h>

#include "cli.h"
#include "view.h"

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "view") == 0)
        return npr_view_main(argc - 2, argv + 2);
    if (argc == 3 && strcmp(argv[1], "help") == 0 &&
        strcmp(argv[2], "view") == 0) {
        char *help[] = {"--help", NULL};
        return npr_view_main(1, help);
    }
    return npr_cli_main(argc, argv);
}
