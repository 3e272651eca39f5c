#include "pareto.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "csv.h"
#include "run_dir.h"

/* The group a cell is compared within: family (up to the dot of the shade
 * variant), model, backend, size. */
static const npr_runs_column group[] = {NPR_RUNS_COL_shade, NPR_RUNS_COL_model,
                                        NPR_RUNS_COL_backend,
                                        NPR_RUNS_COL_width,
                                        NPR_RUNS_COL_height};

static int same_group(const npr_run_dir *d, size_t i, size_t j)
{
    for (int k = 0; k < 5; k++) {
        const char *x = npr_run_dir_get(d, i, group[k]);
        const char *y = npr_run_dir_get(d, j, group[k]);
        if (k == 0) {
            size_t lx = strcspn(x, "."), ly = strcspn(y, ".");
            if (lx != ly || strncmp(x, y, lx) != 0)
                return 0;
        } else if (strcmp(x, y) != 0) {
            return 0;
        }
    }
    return 1;
}

int npr_pareto_fill(const char *dir)
{
    npr_run_dir d;
    char err[4400];
    if (npr_run_dir_open(dir, &d, err, sizeof err) != 0)
        return -1;
    npr_table *t = &d.t;
    int bad = 0;
    for (int k = 0; k < 5; k++)
        bad |= d.col[group[k]] < 0;
    int c_pareto = d.col[NPR_RUNS_COL_pareto];
    bad |= d.col[NPR_RUNS_COL_fps] < 0 || d.col[NPR_RUNS_COL_rmse_ref] < 0 ||
           c_pareto < 0;
    npr_runs_metrics *m = calloc(t->nrows + 1, sizeof *m);
    bad |= !m;
    for (size_t i = 0; !bad && i < t->nrows; i++)
        npr_run_dir_metrics(&d, i, &m[i]);

    char path[4200], tmp[4300];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *out = bad ? NULL : fopen(tmp, "w");
    if (out && npr_csv_write_row(out, (const char *const *)t->header,
                                 t->ncols) != 0)
        bad = 1;
    for (size_t i = 0; out && !bad && i < t->nrows; i++) {
        const char *mark = "";
        double ei, ej;
        if (m[i].has_fps && npr_runs_ref_error(&m[i], &ei)) {
            int dominated = 0;
            for (size_t j = 0; j < t->nrows && !dominated; j++)
                dominated = j != i && m[j].has_fps &&
                            npr_runs_ref_error(&m[j], &ej) &&
                            same_group(&d, i, j) && m[j].fps > m[i].fps &&
                            ej < ei;
            mark = dominated ? "0" : "1";
        }
        char **a = t->rows[i];
        free(a[c_pareto]);
        a[c_pareto] = strdup(mark);
        if (!a[c_pareto] ||
            npr_csv_write_row(out, (const char *const *)a, t->ncols) != 0)
            bad = 1;
    }
    if (out && fclose(out) != 0)
        bad = 1;
    if (!bad && out && rename(tmp, path) != 0)
        bad = 1;
    if (bad && out)
        unlink(tmp);
    free(m);
    npr_run_dir_close(&d);
    return bad ? -1 : 0;
}
