/*
 * `nprbench report RUN_DIR`: what a run measured, as a page people can
 * look at. Also run at the end of every `nprbench run`.
 *
 * Reads RUN_DIR/runs.csv (required), frames.csv and env.json (used when
 * there) and the captured frames under RUN_DIR/frames/, and writes
 * RUN_DIR/report/ (or another directory):
 *   index.html   one self-contained page (inline style, no script, no
 *                network; images by relative path): the run, its
 *                problems, the 2004 table when the run holds its cells,
 *                speed against accuracy per family with the Pareto front,
 *                image stability, cost against size with fitted
 *                exponents, frame-time distributions, contact sheets, and
 *                every cell (`<table class="cells">`, one `<tr
 *                data-cell="N">` a runs.csv row, fields as runs.csv has
 *                them);
 *   summary.md   the same tables, for terminals and diffs;
 *   plots/       gnuplot scripts (NAME.gp, data inline, rerunnable) and
 *                what they draw, NAME.svg and NAME.png. Without gnuplot on
 *                PATH the scripts are still written, the page says the
 *                plots were skipped, and the tables are all there;
 *   sheets/      contact sheets through OpenImageIO: one captured frame
 *                per cell, a sheet per model, and a strip of consecutive
 *                frames for each cell that kept several (save=frames).
 * A section with nothing to show (no reference columns, no sizes to fit)
 * is left out; results/README.md tells how to read each one.
 */
#ifndef NPR_REPORT_H
#define NPR_REPORT_H

#include <stdio.h>

/* Writes the report of run_dir into out_dir (NULL: run_dir/report,
 * created; files already there are replaced). Progress and problems go to
 * log. Returns 0, or -1 when runs.csv cannot be read or the report cannot
 * be written (the message, naming the file, went to log). Missing plots or
 * sheets are not failures: the page says what is missing and why. */
int npr_report_write(const char *run_dir, const char *out_dir, FILE *log);

/* `nprbench report`: argv[0..argc-1] are the arguments after the word
 * `report`: RUN_DIR [--out DIR] | --help. Returns 0, 2 for bad arguments
 * or an unreadable run, 3 when the report cannot be written. */
int npr_report_main(int argc, char **argv);

#endif
