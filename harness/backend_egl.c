/*
 * EGL backends: a hardware device through EGL_EXT_platform_device, or
 * Mesa's EGL_MESA_platform_surfaceless (llvmpipe on the CPU). Either way the
 * context is made current with no surface (EGL_KHR_surfaceless_context)
 * and the harness renders into FBOs.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "backend.h"
#include "gl.h"

#ifndef EGL_PLATFORM_SURFACELESS_MESA
#define EGL_PLATFORM_SURFACELESS_MESA 0x31DD
#endif

typedef struct egl_state {
    EGLDisplay dpy;
    EGLContext ctx;
} egl_state;

static int has_ext(const char *list, const char *ext)
{
    size_t n = strlen(ext);
    for (const char *p = list; p && (p = strstr(p, ext)); p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
            return 1;
    return 0;
}

static npr_gl_proc egl_getproc(const char *name)
{
    return (npr_gl_proc)eglGetProcAddress(name);
}

/* Initialises dpy and creates a current 3.3 core context on it. */
static int start(egl_state *s, const char *what, char *err, size_t errlen)
{
    EGLint major, minor;
    if (!eglInitialize(s->dpy, &major, &minor)) {
        snprintf(err, errlen, "%s: eglInitialize failed (EGL error 0x%x)",
                 what, eglGetError());
        s->dpy = EGL_NO_DISPLAY;
        return -1;
    }
    const char *exts = eglQueryString(s->dpy, EGL_EXTENSIONS);
    if (!has_ext(exts, "EGL_KHR_surfaceless_context")) {
        snprintf(err, errlen,
                 "%s: the display lacks EGL_KHR_surfaceless_context", what);
        return -1;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        snprintf(err, errlen, "%s: the display has no desktop OpenGL API",
                 what);
        return -1;
    }
    EGLConfig cfg = EGL_NO_CONFIG_KHR;
    if (!has_ext(exts, "EGL_KHR_no_config_context")) {
        static const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                      EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                      EGL_NONE};
        EGLint n = 0;
        if (!eglChooseConfig(s->dpy, want, &cfg, 1, &n) || n < 1) {
            snprintf(err, errlen, "%s: no EGL config renders desktop OpenGL",
                     what);
            return -1;
        }
    }
    static const EGLint attribs[] = {
        EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
        EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
        EGL_NONE};
    s->ctx = eglCreateContext(s->dpy, cfg, EGL_NO_CONTEXT, attribs);
    if (s->ctx == EGL_NO_CONTEXT) {
        snprintf(err, errlen,
                 "%s: no OpenGL 3.3 core context (EGL error 0x%x)", what,
                 eglGetError());
        return -1;
    }
    if (!eglMakeCurrent(s->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, s->ctx)) {
        snprintf(err, errlen, "%s: eglMakeCurrent failed (EGL error 0x%x)",
                 what, eglGetError());
        return -1;
    }
    char glerr[128];
    if (npr_gl_load(egl_getproc, glerr, sizeof glerr) != 0) {
        snprintf(err, errlen, "%s: %s", what, glerr);
        return -1;
    }
    return 0;
}

static void stop(egl_state *s)
{
    if (s->dpy == EGL_NO_DISPLAY)
        return;
    eglMakeCurrent(s->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (s->ctx != EGL_NO_CONTEXT)
        eglDestroyContext(s->dpy, s->ctx);
    eglTerminate(s->dpy);
    s->dpy = EGL_NO_DISPLAY;
    s->ctx = EGL_NO_CONTEXT;
}

static int open_device(egl_state *s, const char *client, char *err,
                       size_t errlen)
{
    if (!has_ext(client, "EGL_EXT_platform_device") ||
        !has_ext(client, "EGL_EXT_device_enumeration")) {
        snprintf(err, errlen, "no EGL device: libEGL lacks "
                 "EGL_EXT_platform_device or EGL_EXT_device_enumeration");
        return -1;
    }
    PFNEGLQUERYDEVICESEXTPROC query_devices =
        (PFNEGLQUERYDEVICESEXTPROC)eglGetProcAddress("eglQueryDevicesEXT");
    PFNEGLQUERYDEVICESTRINGEXTPROC device_string =
        (PFNEGLQUERYDEVICESTRINGEXTPROC)eglGetProcAddress(
            "eglQueryDeviceStringEXT");
    PFNEGLGETPLATFORMDISPLAYEXTPROC platform_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress(
            "eglGetPlatformDisplayEXT");
    EGLDeviceEXT devs[16];
    EGLint n = 0;
    if (!query_devices || !device_string || !platform_display ||
        !query_devices(16, devs, &n)) {
        snprintf(err, errlen, "no EGL device: eglQueryDevicesEXT failed");
        return -1;
    }
    int software = 0;
    char last[256] = "";
    for (EGLint i = 0; i < n; i++) {
        const char *dext = device_string(devs[i], EGL_EXTENSIONS);
        if (has_ext(dext, "EGL_MESA_device_software")) {
            software++;
            continue;
        }
        s->dpy = platform_display(EGL_PLATFORM_DEVICE_EXT, devs[i], NULL);
        if (s->dpy != EGL_NO_DISPLAY && start(s, "egl-device", last,
                                              sizeof last) == 0)
            return 0;
        stop(s);
    }
    if (last[0])
        snprintf(err, errlen, "no usable EGL device: %s", last);
    else
        snprintf(err, errlen, "no EGL device: EGL lists %d device(s), %d of "
                 "them software (no hardware GPU is visible)", n, software);
    return -1;
}

static int open_surfaceless(egl_state *s, const char *client, char *err,
                            size_t errlen)
{
    if (!has_ext(client, "EGL_MESA_platform_surfaceless")) {
        snprintf(err, errlen, "no surfaceless platform: libEGL lacks "
                 "EGL_MESA_platform_surfaceless (is Mesa's libegl-mesa0 "
                 "installed?)");
        return -1;
    }
    PFNEGLGETPLATFORMDISPLAYEXTPROC platform_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress(
            "eglGetPlatformDisplayEXT");
    s->dpy = platform_display
                 ? platform_display(EGL_PLATFORM_SURFACELESS_MESA,
                                    EGL_DEFAULT_DISPLAY, NULL)
                 : EGL_NO_DISPLAY;
    if (s->dpy == EGL_NO_DISPLAY) {
        snprintf(err, errlen, "no surfaceless platform: "
                 "eglGetPlatformDisplayEXT returned no display");
        return -1;
    }
    if (start(s, "egl-surfaceless", err, errlen) != 0) {
        stop(s);
        return -1;
    }
    return 0;
}

int npr_backend_egl_open(npr_backend *b, char *err, size_t errlen)
{
    const char *client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    egl_state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    s->dpy = EGL_NO_DISPLAY;
    char dev_err[512] = "";
    int rc = -1;
    if (b->requested != NPR_BACKEND_EGL_SURFACELESS) {
        rc = open_device(s, client, dev_err, sizeof dev_err);
        if (rc == 0)
            b->name = "egl-device";
        else if (b->requested == NPR_BACKEND_EGL_DEVICE)
            snprintf(err, errlen, "%s", dev_err);
    }
    if (rc != 0 && b->requested != NPR_BACKEND_EGL_DEVICE) {
        char sl_err[512];
        rc = open_surfaceless(s, client, sl_err, sizeof sl_err);
        if (rc == 0)
            b->name = "egl-surfaceless";
        else if (dev_err[0])
            snprintf(err, errlen, "%s; %s", dev_err, sl_err);
        else
            snprintf(err, errlen, "%s", sl_err);
    }
    if (rc != 0) {
        free(s);
        return -1;
    }
    b->impl = s;
    return 0;
}

void npr_backend_egl_close(npr_backend *b)
{
    egl_state *s = b->impl;
    if (!s)
        return;
    stop(s);
    free(s);
    b->impl = NULL;
}
