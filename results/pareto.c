#include "pareto.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "cell_family.h"
#include "csv.h"

/* What a row is compared by: its group (family, then these columns) and
 * where it stands. */
static const npr_runs_column group[] = {NPR_RUNS_COL_model,
                                        NPR_RUNS_COL_backend,
                                        NPR_RUNS_COL_width,
                                        NPR_RUNS_COL_height};
enum { GROUP_COLS = sizeof group / sizeof *group };

typedef struct point {
    npr_cell_family fam;
    int in;          /* has fps and its family's error */
    double fps, err;
} point;

static int same_group(const npr_run_dir *d, const point *p, size_t i,
                      size_t j)
{
    if (strcmp(p[i].fam.name, p[j].fam.name) != 0)
        return 0;
    for (int k = 0; k < GROUP_COLS; k++)
        if (strcmp(npr_run_dir_get(d, i, group[k]),
                   npr_run_dir_get(d, j, group[k])) != 0)
            return 0;
    return 1;
}

int npr_pareto_front(const npr_run_dir *d, signed char *front)
{
    size_t n = d->t.nrows;
    memset(front, -1, n);
    point *p = calloc(n + 1, sizeof *p);
    if (!p)
        return -1;
    for (size_t i = 0; i < n; i++) {
        npr_runs_metrics m;
        npr_run_dir_metrics(d, i, &m);
        npr_cell_family_of_row(npr_run_dir_get(d, i, NPR_RUNS_COL_shade),
                               npr_run_dir_get(d, i, NPR_RUNS_COL_lines),
                               npr_run_dir_get(d, i, NPR_RUNS_COL_params),
                               &p[i].fam);
        p[i].fps = m.fps;
        p[i].in = m.has_fps &&
                  npr_cell_family_error(&p[i].fam, &m, &p[i].err);
    }
    for (size_t i = 0; i < n; i++) {
        if (!p[i].in)
            continue;
        int dominated = 0;
        for (size_t j = 0; j < n && !dominated; j++)
            dominated = j != i && p[j].in && same_group(d, p, i, j) &&
                        p[j].fps >= p[i].fps && p[j].err <= p[i].err &&
                        (p[j].fps > p[i].fps || p[j].err < p[i].err);
        front[i] = (signed char)!dominated;
    }
    free(p);
    return 0;
}

int npr_pareto_fill(const char *dir)
{
    npr_run_dir d;
    char err[4400];
    if (npr_run_dir_open(dir, &d, err, sizeof err) != 0)
        return -1;
    npr_table *t = &d.t;
    int bad = d.col[NPR_RUNS_COL_shade] < 0 || d.col[NPR_RUNS_COL_fps] < 0 ||
              d.col[NPR_RUNS_COL_pareto] < 0;
    for (int k = 0; k < GROUP_COLS; k++)
        bad |= d.col[group[k]] < 0;
    if (bad)
        errno = EINVAL;
    int c_pareto = d.col[NPR_RUNS_COL_pareto];
    signed char *front = malloc(t->nrows + 1);
    bad = bad || !front || npr_pareto_front(&d, front) != 0;

    char path[4200];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    npr_atomic out;
    int opened = !bad && npr_atomic_open(&out, path) == 0;
    bad = !opened || npr_csv_write_row(out.f, (const char *const *)t->header,
                                       t->ncols) != 0;
    for (size_t i = 0; !bad && i < t->nrows; i++) {
        char **a = t->rows[i];
        free(a[c_pareto]);
        a[c_pareto] = strdup(front[i] < 0 ? "" : front[i] ? "1" : "0");
        bad = !a[c_pareto] ||
              npr_csv_write_row(out.f, (const char *const *)a, t->ncols) != 0;
    }
    if (opened && bad && !out.err)
        npr_atomic_discard(&out);
    else if (opened)
        bad = npr_atomic_close(&out) != 0 || bad; /* errno: out.err */
    int e = errno;
    free(front);
    npr_run_dir_close(&d);
    errno = e;
    return bad ? -1 : 0;
}
