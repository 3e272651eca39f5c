/*
 * nprbench view in a build without GLFW or Dear ImGui: says so.
 */
#include <stdio.h>

#include "exit_codes.h"
#include "view.h"

int npr_view_main(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "nprbench view: this build has no viewer: CMake found "
            "no GLFW 3 or Dear ImGui (install them with harness/setup.sh, "
            "or apt-get install libglfw3-dev libimgui-dev libstb-dev, and "
            "rebuild); time a spec without a window with nprbench run -b\n");
    return NPR_EXIT_START;
}
