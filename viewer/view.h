/*
 * nprbench view: the interactive viewer (viewer/view.c). Built when GLFW
 * and Dear ImGui are installed (harness/setup.sh installs them); otherwise
 * view_missing.c says that this build has no viewer.
 */
#ifndef NPR_VIEW_H
#define NPR_VIEW_H

/* `nprbench view ARGS...`, argv without the command name. Returns an
 * exit status (results/exit_codes.h). */
int npr_view_main(int argc, char **argv);

#endif
