/*
 * The report's plots as gnuplot scripts: each plots/NAME.gp holds its data
 * inline (datablocks) and draws NAME.svg and NAME.png, so a reader can
 * edit one and run `gnuplot NAME.gp` in plots/ again.
 */
#ifndef NPR_REPORT_PLOT_H
#define NPR_REPORT_PLOT_H

#include <stddef.h>
#include <stdio.h>

#include "atomic_file.h"

/* Opens dir/name.gp in gp (whole or not at all, atomic_file.h) and
 * writes its preamble: SVG output to name.svg, the title and axis labels
 * (gnuplot-quoted here). The caller writes datablocks and one `plot`
 * command, then calls npr_gp_end. Returns the file (gp->f), or NULL with
 * a message in err. */
FILE *npr_gp_begin(npr_atomic *gp, const char *dir, const char *name,
                   const char *title, const char *xlabel, const char *ylabel,
                   char *err, size_t errlen);

/* Ends the script: draws the plot again as name.png, and closes gp.
 * Returns 0, or -1 with a message naming the file and the error in err. */
int npr_gp_end(npr_atomic *gp, char *err, size_t errlen);

/* A log y axis for speed ratios whose points and error bars span lo..hi
 * (> 0): a range a little beyond them and 1, tics at round ratios (0.5,
 * 0.8, 1, 1.2, 2 ...) rather than only at powers of 10, which a range of
 * ratios rarely holds two of, and a dotted line at 1, the base's speed.
 * The range set goes to *axis_lo, *axis_hi (lo, hi when they are not
 * positive and finite, and gnuplot picks the range). */
void npr_gp_ratio_axis(FILE *f, double lo, double hi, double *axis_lo,
                       double *axis_hi);

/* Writes s as a gnuplot string literal (single quotes, doubled). */
void npr_gp_quote(FILE *f, const char *s);

/* Whether a `gnuplot` executable is on PATH. */
int npr_gp_available(void);

/* Runs gnuplot on dir/name.gp inside dir, its messages into dir/name.log
 * (removed when empty). name.svg and name.png are written whole or not at
 * all. Returns 0 when both came out, or -1 with the reason in err. */
int npr_gp_render(const char *dir, const char *name, char *err,
                  size_t errlen);

#endif
