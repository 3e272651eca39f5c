/*
 * Test plugins that nprbench must refuse (test_plugin.c), one source
 * built three ways:
 *   PLUGIN_BAD_ABI: a table of the next ABI version;
 *   PLUGIN_DUP: a variant named gooch.vertex, a built-in's name;
 *   PLUGIN_CTOR: a constructor that aborts as the library opens.
 */
#include <stdlib.h>

#include <nprbench/plugin.h>

static int setup(const npr_plugin_scene *scene, void **out, char *err,
                 size_t errlen)
{
    return -1;
}

static void draw(void *state, const npr_plugin_frame *frame) {}

#ifdef PLUGIN_CTOR
__attribute__((constructor)) static void crash_on_open(void)
{
    abort();
}
#endif

static const npr_plugin_variant variants[] = {{
#ifdef PLUGIN_DUP
    .name = "gooch.vertex",
#else
    .name = "test.plugin_refused",
#endif
    .kind = NPR_PLUGIN_SHADE,
    .summary = "test plugin: must be refused",
    .setup = setup,
    .draw = draw,
}};

NPR_PLUGIN_EXPORT const npr_plugin npr_plugin_entry = {
#ifdef PLUGIN_BAD_ABI
    NPR_PLUGIN_ABI + 1,
#else
    NPR_PLUGIN_ABI,
#endif
    1, variants};
