/*
 * Plugins: shared libraries of variants built outside the tree against
 * the installed include/nprbench/plugin.h, loaded by `--plugin FILE.so`
 * and from the directories of NPR_PLUGIN_PATH.
 *
 * A file is first opened in a child process (fork, dlopen, the table
 * checked as variants/plugin_variant.h checks it, the verdict back
 * through a pipe), so that a library whose constructors or table crash
 * is refused with a message, not the end of nprbench; only then does
 * this process open it and register its variants
 * (npr_variant_register), each wrapped into an npr_variant. Refused: a
 * file that does not open or crashes, a table of another ABI version
 * (both versions named), an invalid entry, a variant name already
 * taken (by a built-in or an earlier plugin). The libraries stay loaded
 * until exit.
 */
#ifndef NPR_PLUGIN_H
#define NPR_PLUGIN_H

#include <stddef.h>

/* Loads the plugin at path. Returns 0 (also for a file loaded already,
 * as the same real path), or -1 with a message naming the file. */
int npr_plugin_load(const char *path, char *err, size_t errlen);

/* Each `--plugin FILE` (or `--plugin=FILE`) of argv[first..], which
 * are taken out of argv (*argc shrinks), then every *.so of every
 * directory of NPR_PLUGIN_PATH (':'-separated; in name order within a
 * directory): where two give one name, the one named on the command line
 * wins. A refused plugin is reported on stderr and the rest go on:
 * its variants are then unknown to the specs that name them. Returns 0,
 * or -1 after a message when a --plugin lacks its file. */
int npr_plugin_args(int *argc, char **argv, int first);

enum { NPR_PLUGINS_MAX = 64 };

/* The plugins loaded (at most NPR_PLUGINS_MAX), in load order: their real paths and XXH3-64 hashes
 * of their contents (16 hex digits), for env.json. */
int npr_plugin_count(void);
const char *npr_plugin_path(int i);
const char *npr_plugin_hash(int i);

/* "--plugin", path, ... for every plugin loaded, into out (room for
 * 2 * NPR_PLUGINS_MAX): what a child nprbench (`ab`'s builds) needs to
 * know the same variants. Returns the number of entries written. */
int npr_plugin_argv(char **out);

#endif
