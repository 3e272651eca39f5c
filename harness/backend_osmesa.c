/*
 * OSMesa backend: OSMesaCreateContextAttribs with a 3.3 core profile.
 *
 * OSMesa needs a client buffer to be made current, and at every glFinish
 * it copies the whole frame into that buffer and flips it, so a loop that
 * draws to the client buffer times that copy in every frame. The harness
 * renders into its own FBO and reads back outside the timed region, so the
 * client buffer is kept tiny: the copy then costs nothing measurable.
 *
 * Built only when CMake found libOSMesa (NPR_HAVE_OSMESA); otherwise the
 * backend says so when asked for.
 */
#include <stdio.h>
#include <stdlib.h>

#include "backend.h"
#include "gl.h"

#ifdef NPR_HAVE_OSMESA
#include <GL/osmesa.h>

enum { CLIENT_SIZE = 4 };

typedef struct osmesa_state {
    OSMesaContext ctx;
    unsigned char client[CLIENT_SIZE * CLIENT_SIZE * 4];
} osmesa_state;

static npr_gl_proc osmesa_getproc(const char *name)
{
    return (npr_gl_proc)OSMesaGetProcAddress(name);
}

int npr_backend_osmesa_open(npr_backend *b, char *err, size_t errlen)
{
    static const int attribs[] = {
        OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
        OSMESA_PROFILE, OSMESA_CORE_PROFILE,
        OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    osmesa_state *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    s->ctx = OSMesaCreateContextAttribs(attribs, NULL);
    if (!s->ctx) {
        snprintf(err, errlen, "osmesa: OSMesaCreateContextAttribs gave no "
                 "OpenGL 3.3 core context");
        free(s);
        return -1;
    }
    if (!OSMesaMakeCurrent(s->ctx, s->client, GL_UNSIGNED_BYTE, CLIENT_SIZE,
                           CLIENT_SIZE)) {
        snprintf(err, errlen, "osmesa: OSMesaMakeCurrent failed");
        OSMesaDestroyContext(s->ctx);
        free(s);
        return -1;
    }
    char glerr[128];
    if (npr_gl_load(osmesa_getproc, glerr, sizeof glerr) != 0) {
        snprintf(err, errlen, "osmesa: %s", glerr);
        OSMesaDestroyContext(s->ctx);
        free(s);
        return -1;
    }
    b->name = "osmesa";
    b->impl = s;
    return 0;
}

void npr_backend_osmesa_close(npr_backend *b)
{
    osmesa_state *s = b->impl;
    if (!s)
        return;
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(s->ctx);
    free(s);
    b->impl = NULL;
}

#else

int npr_backend_osmesa_open(npr_backend *b, char *err, size_t errlen)
{
    (void)b;
    snprintf(err, errlen, "osmesa: this nprbench was built without OSMesa "
             "(install libosmesa6-dev and re-run harness/setup.sh)");
    return -1;
}

void npr_backend_osmesa_close(npr_backend *b)
{
    (void)b;
}

#endif
