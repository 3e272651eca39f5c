/*
 * The family a runs.csv row is placed in, from its shade= and lines=
 * values and the family table (algorithms/family.h): what the trade-off
 * plot groups it in, what pareto compares it within, the error it is
 * judged by and the variant its speed ratio is taken against
 * (results/README.md, "Families").
 *
 * A cell with lines is placed by its line variants, one without by its
 * shading variant. A composite cell is one whose line variants (lines=
 * of several, joined by '+') come from more than one family:
 *  - its family is a group of its own, named by those families joined by
 *    '+' in the table's order (lines=silhouette.tree+suggestive.cpu and
 *    lines=suggestive.cpu+silhouette.tree are both in
 *    "silhouette+suggestive"): its line_* columns score its whole drawing
 *    against the union of their references, which no cell of one family
 *    is scored against, so it shares a front with no such cell;
 *  - it is judged by 1 - line_f1, as every lines family is;
 *  - its speed is given against the cell of the same shade= without
 *    lines (what the lines cost on top of the shading; no one family's
 *    base draws what it draws).
 * Several line variants of one family are that family's cell: its base
 * is the family's, on lines=, as for one.
 */
#ifndef NPR_CELL_FAMILY_H
#define NPR_CELL_FAMILY_H

#include <stddef.h>

#include "family.h"
#include "runs_metrics.h"

enum { NPR_CELL_FAMILIES_MAX = 8, NPR_CELL_FAMILY_NAME = 128 };

typedef struct npr_cell_family {
    /* the distinct families of its variants, in the table's order; 0 of
     * them when it has none (shade=none without lines, or a variant no
     * family lists) */
    const npr_family *of[NPR_CELL_FAMILIES_MAX];
    int count;
    int lines;     /* placed by its line variants */
    int composite; /* line variants of more than one family */
    npr_accuracy accuracy;
    char name[NPR_CELL_FAMILY_NAME]; /* "gooch", "silhouette+suggestive" */
} npr_cell_family;

/* Places a row by its shade= and lines= values ("none" or "" for none;
 * lines= may join several variants by '+'). Returns out->count. */
int npr_cell_family_of(const char *shade, const char *lines,
                       npr_cell_family *out);

/* The same for a row whose params column is params (NULL: none): a
 * variant whose family is placed by a key (shade=glsl:glsl_family=gooch,
 * algorithms/family.h) is placed in the family it names. */
int npr_cell_family_of_row(const char *shade, const char *lines,
                           const char *params, npr_cell_family *out);

/* ratio_base=auto's base of a row placed as f, whose shade= is shade:
 * the variant to look for in *variant (NULL: none) and whether it is
 * looked for as lines= (*as_lines 1: a cell of that line variant and the
 * same shade=) or as shade= without lines (0). */
void npr_cell_family_base(const npr_cell_family *f, const char *shade,
                          const char **variant, int *as_lines);

/* The row's error as its family judges it (f->accuracy): rmse_ref,
 * tone_err, or 1 - line_f1, taken from the row's line_precision and
 * line_recall to all their digits (line_f1 holds the same to six) and 1
 * where both are 0. Returns 1 with *err set, 0 when the row has no such
 * error or no family. */
int npr_cell_family_error(const npr_cell_family *f,
                          const npr_runs_metrics *m, double *err);

#endif
