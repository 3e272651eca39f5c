/*
 * The window backend: the GL context some caller already made current on
 * this thread (nprbench view's GLFW window), with its own function loader.
 * It creates and destroys nothing: the window and its context stay the
 * caller's. A cell still renders into its own FBO (npr_target), exactly as
 * under the offscreen backends; the viewer then copies that FBO to the
 * window. Specs cannot ask for it (backend= does not list it).
 */
#include <stdio.h>

#include "backend.h"
#include "gl.h"

static npr_gl_getproc window_getproc;

void npr_backend_window_set_loader(npr_gl_getproc getproc)
{
    window_getproc = getproc;
}

int npr_backend_window_open(npr_backend *b, char *err, size_t errlen)
{
    if (!window_getproc) {
        snprintf(err, errlen, "window backend: no window context (only "
                 "nprbench view has one; use backend=egl or osmesa)");
        return -1;
    }
    char glerr[128];
    if (npr_gl_load(window_getproc, glerr, sizeof glerr) != 0) {
        snprintf(err, errlen, "window backend: %s", glerr);
        return -1;
    }
    b->name = "window";
    return 0;
}

void npr_backend_window_close(npr_backend *b)
{
    (void)b; /* the context is the window's */
}
