#include "run_dir.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int npr_run_dir_open(const char *dir, npr_run_dir *d, char *err,
                     size_t errlen)
{
    char path[4400];
    memset(d, 0, sizeof *d);
    d->dir = dir;
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    if (npr_table_read(path, &d->t, err, errlen) != 0)
        return -1;
    for (int c = 0; c < NPR_RUNS_COLUMN_COUNT; c++)
        d->col[c] = npr_table_col(&d->t, npr_runs_column_names[c]);
    snprintf(path, sizeof path, "%s/env.json", dir);
    d->env = npr_file_slurp(path);
    return 0;
}

int npr_run_dir_read_shards(npr_run_dir *d, char *err, size_t errlen)
{
    char path[4400];
    struct stat st;
    snprintf(path, sizeof path, "%s/shards.csv", d->dir);
    if (stat(path, &st) != 0)
        return 0;
    return npr_table_read(path, &d->shards, err, errlen);
}

const char *npr_run_dir_get(const npr_run_dir *d, size_t i,
                            npr_runs_column c)
{
    return npr_table_get(&d->t, i, d->col[c]);
}

void npr_run_dir_metrics(const npr_run_dir *d, size_t i,
                         npr_runs_metrics *m)
{
    const char *field[NPR_RUNS_COLUMN_COUNT];
    for (int c = 0; c < NPR_RUNS_COLUMN_COUNT; c++)
        field[c] = npr_run_dir_get(d, i, (npr_runs_column)c);
    /* Parse column by column so that one bad field unsets only itself. */
    npr_runs_column bad;
    while (npr_runs_metrics_parse(field, m, &bad) != 0)
        field[bad] = "";
}

void npr_run_dir_close(npr_run_dir *d)
{
    npr_table_free(&d->t);
    npr_table_free(&d->shards);
    free(d->env);
    memset(d, 0, sizeof *d);
}
