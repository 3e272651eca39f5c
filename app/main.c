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
    return npr_cli_main(argc, argv);
}
