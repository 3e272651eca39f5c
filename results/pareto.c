#include "pareto.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "csv.h"
#include "table.h"

/* The group a cell is compared within: family (up to the dot of the shade
 * variant), model, backend, size. cols: shade, model, backend, width,
 * height. */
static int same_group(char *const *a, char *const *b, const int *cols)
{
    for (int k = 0; k < 5; k++) {
        const char *x = a[cols[k]], *y = b[cols[k]];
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

int npr_pareto_fill(const char *path)
{
    npr_table t;
    char err[4400];
    if (npr_table_read(path, &t, err, sizeof err) != 0)
        return -1;
    static const char *const names[] = {"shade", "model", "backend", "width",
                                        "height"};
    int cols[5], bad = 0;
    for (int k = 0; k < 5; k++)
        bad |= (cols[k] = npr_table_col(&t, names[k])) < 0;
    int c_fps = npr_table_col(&t, "fps");
    int c_rmse = npr_table_col(&t, "rmse_ref");
    int c_pareto = npr_table_col(&t, "pareto");
    bad |= c_fps < 0 || c_rmse < 0 || c_pareto < 0;

    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *out = bad ? NULL : fopen(tmp, "w");
    if (out && npr_csv_write_row(out, (const char *const *)t.header,
                                 t.ncols) != 0)
        bad = 1;
    for (size_t i = 0; out && !bad && i < t.nrows; i++) {
        char **a = t.rows[i];
        const char *mark = "";
        if (a[c_fps][0] && a[c_rmse][0]) {
            double fa = atof(a[c_fps]), ea = atof(a[c_rmse]);
            int dominated = 0;
            for (size_t j = 0; j < t.nrows && !dominated; j++) {
                char **b = t.rows[j];
                if (j == i || !b[c_fps][0] || !b[c_rmse][0] ||
                    !same_group(a, b, cols))
                    continue;
                dominated = atof(b[c_fps]) > fa && atof(b[c_rmse]) < ea;
            }
            mark = dominated ? "0" : "1";
        }
        free(a[c_pareto]);
        a[c_pareto] = strdup(mark);
        if (!a[c_pareto] ||
            npr_csv_write_row(out, (const char *const *)a, t.ncols) != 0)
            bad = 1;
    }
    if (out && fclose(out) != 0)
        bad = 1;
    if (!bad && out && rename(tmp, path) != 0)
        bad = 1;
    if (bad && out)
        unlink(tmp);
    npr_table_free(&t);
    return bad ? -1 : 0;
}
