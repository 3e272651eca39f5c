#include "backend.h"

#include <stdio.h>
#include <string.h>

#include "gl.h"

static const char *const kind_names[] = {
#define NPR_BACKEND_NAME(id, name, impl, help) name,
    NPR_BACKEND_KINDS(NPR_BACKEND_NAME)
#undef NPR_BACKEND_NAME
};

typedef struct backend_impl {
    int (*open)(npr_backend *b, char *err, size_t errlen);
    void (*close)(npr_backend *b);
} backend_impl;

static const backend_impl impls[] = {
#define NPR_BACKEND_IMPL(id, name, impl, help)                               \
    {npr_backend_##impl##_open, npr_backend_##impl##_close},
    NPR_BACKEND_KINDS(NPR_BACKEND_IMPL)
#undef NPR_BACKEND_IMPL
};

const char *npr_backend_kind_name(npr_backend_kind kind)
{
    return kind < NPR_BACKEND_COUNT ? kind_names[kind] : "?";
}

npr_backend_kind npr_backend_kind_parse(const char *name)
{
    for (int k = 0; k < NPR_BACKEND_COUNT; k++)
        if (strcmp(name, kind_names[k]) == 0)
            return (npr_backend_kind)k;
    return NPR_BACKEND_COUNT;
}

static void copy_string(char *dst, size_t n, GLenum what)
{
    const char *s = (const char *)gl.GetString(what);
    snprintf(dst, n, "%s", s ? s : "unknown");
}

int npr_backend_open(npr_backend *b, npr_backend_kind kind, char *err,
                     size_t errlen)
{
    memset(b, 0, sizeof *b);
    if (kind >= NPR_BACKEND_COUNT) {
        snprintf(err, errlen, "no backend of kind %d", (int)kind);
        return -1;
    }
    b->requested = kind;
    if (impls[kind].open(b, err, errlen) != 0) {
        memset(b, 0, sizeof *b);
        return -1;
    }
    copy_string(b->gl_vendor, sizeof b->gl_vendor, GL_VENDOR);
    copy_string(b->gl_renderer, sizeof b->gl_renderer, GL_RENDERER);
    copy_string(b->gl_version, sizeof b->gl_version, GL_VERSION);
    return 0;
}

void npr_backend_close(npr_backend *b)
{
    if (!b->name)
        return;
    impls[b->requested].close(b);
    npr_gl_unload();
    memset(b, 0, sizeof *b);
}
