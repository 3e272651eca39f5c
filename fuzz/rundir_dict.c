/*
 * Writes fuzz_rundir's dictionary (libFuzzer's -dict format) to stdout:
 * the framing and tokens as RUNDIR_DICT (rundir.dict) holds them, then
 * runs.csv's columns (results/runs_csv.h) and every variant name, which
 * runs.csv's shade and lines columns hold and ratios look their bases up
 * by. Generated at build time, so that a column or variant added reaches
 * the fuzzer with no edit here.
 *
 *   rundir_dict RUNDIR_DICT > rundir.dict
 */
#include <stdio.h>
#include <string.h>

#include "runs_csv.h"
#include "variant.h"

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: rundir_dict RUNDIR_DICT > DICT\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "r");
    if (!f) {
        perror(argv[1]);
        return 1;
    }
    char line[1024];
    while (fgets(line, sizeof line, f))
        fputs(line, stdout);
    fclose(f);
    printf("# From the build's tables (fuzz/rundir_dict.c):\n");
    for (int c = 0; c < NPR_RUNS_COLUMN_COUNT; c++)
        printf("\"%s\"\n", npr_runs_column_names[c]);
    for (int i = 0; npr_variants[i]; i++)
        if (!strpbrk(npr_variants[i]->name, "\"\\"))
            printf("\"%s\"\n", npr_variants[i]->name);
    return fflush(stdout) == 0 ? 0 : 1;
}
