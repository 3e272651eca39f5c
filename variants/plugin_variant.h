/*
 * A plugin's variant (include/nprbench/plugin.h, the installed public
 * interface) as an npr_variant: the adapter gives it the built-ins'
 * interface (typed parameter table, needs, setup/cpu/draw/teardown on
 * npr_scene and npr_frame), so that the registry, the spec parser, the
 * runner, the capture pass and the viewer handle it as one of their own.
 * The public structs are the plugin's ABI; the internal ones may change
 * freely behind this file. harness/plugin.h loads the libraries.
 */
#ifndef NPR_PLUGIN_VARIANT_H
#define NPR_PLUGIN_VARIANT_H

#include <stddef.h>

#include <nprbench/plugin.h>

#include "variant.h"

/* Checks pv (a name of letters, digits and ".-_", a kind, parameters of
 * the public types whose defaults parse, setup and draw, a family that
 * exists and is of pv's kind) and wraps it into a new npr_variant, which
 * names `file` (copied) as its plugin. The caller keeps the library
 * loaded while it is used; npr_plugin_variant_free releases it. Returns
 * NULL with a message naming the variant when pv is not valid (or on
 * out of memory). */
npr_variant *npr_plugin_variant_wrap(const npr_plugin_variant *pv,
                                     const char *file, char *err,
                                     size_t errlen);
void npr_plugin_variant_free(npr_variant *v);

/* The plugin file of a wrapped variant, NULL for a built-in. */
const char *npr_plugin_variant_file(const npr_variant *v);

#endif
