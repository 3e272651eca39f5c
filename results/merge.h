/*
 * `nprbench merge DIR... --out DIR`: joins the run directories of a
 * suite's shards into one (results/merge.c says what it checks).
 */
#ifndef NPR_MERGE_H
#define NPR_MERGE_H

/* The command, after "merge". Returns the exit status: 0 every cell of the
 * suite has an ok row, 1 some failed or are missing, 2 bad arguments or
 * shards that do not match, 3 the output could not be written. */
int npr_merge_main(int argc, char **argv);

#endif
