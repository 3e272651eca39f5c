/*
 * Short labels for cells: what sets each cell apart from the cells shown
 * beside it. Every table a user reads (the run's terminal table, compare's,
 * the report's) labels cells this way; the full specs stay in the CSVs.
 */
#ifndef NPR_LABELS_H
#define NPR_LABELS_H

#include <stddef.h>

enum { NPR_LABEL_LEN = 160 };

/* What joins a cell's shading and its lines in a label: "gooch.vertex /
 * silhouette.tree+silhouette.image". Readers of labels split on it. */
#define NPR_LABEL_JOIN " / "

/* The variants part of a label, from a cell's shade=, lines= and faces=
 * values: "shade", "shade / lines", or for lines with shade=none the line
 * variants alone (lines= as given, several joined by '+'), with
 * " faces=off" when the surface only hides the lines (so that it never
 * reads like plain shade=none). */
void npr_label_variants(const char *shade, const char *lines,
                        const char *faces, char *out, size_t n);

/* Labels for n cells given by their full specs (key=value joined by ':',
 * as runs.csv's spec column): each cell's variants, then every key=value
 * of its spec that some other of these cells with the same variants has
 * otherwise (the hidden keys of spec_keys.h aside, and model= unless
 * show_model): "pencil.shader space=object textures=1". out holds n
 * labels. */
void npr_label_cells(const char *const *specs, size_t n, int show_model,
                     char (*out)[NPR_LABEL_LEN]);

#endif
