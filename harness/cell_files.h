/*
 * The files a run's cells read at setup (the PATH parameters of their
 * variants: shade=glsl's vert=, frag=, geom=), each with the XXH3-64 of
 * its contents, for env.json's shader_files and so the report: a run
 * says exactly which shaders it timed.
 */
#ifndef NPR_CELL_FILES_H
#define NPR_CELL_FILES_H

#include <stddef.h>

#include "env.h"
#include "spec.h"

/* XXH3-64 of the file at path as 16 lowercase hex digits into out; 0, or
 * -1 when it cannot be read. */
int npr_file_xxh3(const char *path, char out[17]);

/* Every set PATH parameter of every cell, in cell order: cell i's number
 * is numbers[i] (NULL: i + 1), as runs.csv's cell. The entries and the
 * texts they point at are malloc'd in *out (npr_cell_files_free); a file
 * that cannot be read has hash NULL. Returns their count, or -1 when
 * memory is short. */
long npr_cell_files(const npr_cell_list *cells, const int *numbers,
                    npr_env_file **out);
void npr_cell_files_free(npr_env_file *files, size_t count);

#endif
