/*
 * GL backends: an offscreen OpenGL 3.3+ core context made current on this
 * thread, with the `gl` dispatch table filled from it.
 *
 * One backend per file (backend_egl.c, backend_osmesa.c) behind this small
 * interface. Rendering always goes to an FBO (npr_target), never to a
 * window-system or client buffer.
 *
 * A backend is one file and one line: harness/backend_IMPL.c (CMake picks
 * up every harness/backend_*.c) defining npr_backend_IMPL_open and
 * npr_backend_IMPL_close, and its line in NPR_BACKEND_KINDS below, which
 * yields the enum, the names --backend and backend= accept, the
 * declarations and npr_backend_open's dispatch. Several kinds may share
 * one IMPL and tell themselves apart by b->requested, as the EGL ones do.
 */
#ifndef NPR_BACKEND_H
#define NPR_BACKEND_H

#include <stddef.h>

#include "gl.h"

/* X(ID, name, IMPL, what it is) */
#define NPR_BACKEND_KINDS(X)                                                 \
    X(EGL, "egl", egl, "EGL device if there is one, else EGL surfaceless")  \
    X(EGL_DEVICE, "egl-device", egl,                                         \
      "a hardware GPU via EGL_EXT_platform_device")                         \
    X(EGL_SURFACELESS, "egl-surfaceless", egl,                               \
      "Mesa's EGL_MESA_platform_surfaceless (llvmpipe without a GPU)")       \
    X(OSMESA, "osmesa", osmesa, "Mesa's OSMesa, core profile")             \
    X(WINDOW, "window", window,                                              \
      "the context current on this thread (nprbench view's window)")

typedef enum npr_backend_kind {
#define NPR_BACKEND_ENUM(id, name, impl, help) NPR_BACKEND_##id,
    NPR_BACKEND_KINDS(NPR_BACKEND_ENUM)
#undef NPR_BACKEND_ENUM
    NPR_BACKEND_COUNT
} npr_backend_kind;

typedef struct npr_backend {
    npr_backend_kind requested;
    /* What actually started: "egl-device", "egl-surfaceless" or "osmesa". */
    const char *name;
    char gl_vendor[128], gl_renderer[256], gl_version[128];
    void *impl; /* owned by the backend file */
} npr_backend;

/* Each file's entry points (a kind sharing an IMPL repeats its
 * declaration, which C allows); npr_backend_open dispatches to them. open
 * makes the context current and loads `gl`, filling b->name and b->impl;
 * close undoes it. */
#define NPR_BACKEND_DECLARE(id, name, impl, help)                            \
    int npr_backend_##impl##_open(npr_backend *b, char *err, size_t errlen); \
    void npr_backend_##impl##_close(npr_backend *b);
NPR_BACKEND_KINDS(NPR_BACKEND_DECLARE)
#undef NPR_BACKEND_DECLARE

/* The window backend's loader, set by the program whose context it is
 * (backend_window.c). */
void npr_backend_window_set_loader(npr_gl_getproc getproc);

/* Creates the context, makes it current and loads `gl`. Returns 0, or -1
 * with a message naming what is missing. b is zeroed on failure. */
int npr_backend_open(npr_backend *b, npr_backend_kind kind, char *err,
                     size_t errlen);
void npr_backend_close(npr_backend *b);

const char *npr_backend_kind_name(npr_backend_kind kind);
/* Returns the kind named, or NPR_BACKEND_COUNT if none is. */
npr_backend_kind npr_backend_kind_parse(const char *name);

#endif
