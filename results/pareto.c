#include "pareto.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "csv.h"
#include "runs_csv.h"

typedef struct row {
    char **f;
    int n;
} row;

static int column(char **header, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (strcmp(header[i], name) == 0)
            return i;
    return -1;
}

/* The group a cell is compared within: family, model, backend, size. */
static int same_group(const row *a, const row *b, const int *cols)
{
    for (int k = 0; k < 4; k++) {
        const char *x = a->f[cols[k]], *y = b->f[cols[k]];
        if (k == 0) { /* family: up to the dot of the shade variant */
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
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char **header;
    int nh = npr_csv_read_row(f, &header);
    row *rows = NULL;
    size_t count = 0, cap = 0;
    int bad = nh <= 0;
    /* Read every row. */
    for (;;) {
        if (bad)
            break;
        char **fields;
        int n = npr_csv_read_row(f, &fields);
        if (n == 0)
            break;
        if (n != nh) {
            if (n > 0)
                npr_csv_free_row(fields, n);
            bad = 1;
            break;
        }
        if (count == cap) {
            cap = cap ? 2 * cap : 64;
            row *r = realloc(rows, cap * sizeof *r);
            if (!r) {
                npr_csv_free_row(fields, n);
                bad = 1;
                break;
            }
            rows = r;
        }
        rows[count].f = fields;
        rows[count].n = n;
        count++;
    }
    fclose(f);
    int cols[4] = {nh > 0 ? column(header, nh, "shade") : -1,
                   nh > 0 ? column(header, nh, "model") : -1,
                   nh > 0 ? column(header, nh, "backend") : -1,
                   nh > 0 ? column(header, nh, "width") : -1};
    int c_fps = nh > 0 ? column(header, nh, "fps") : -1;
    int c_rmse = nh > 0 ? column(header, nh, "rmse_ref") : -1;
    int c_height = nh > 0 ? column(header, nh, "height") : -1;
    int c_pareto = nh > 0 ? column(header, nh, "pareto") : -1;
    for (int k = 0; k < 4; k++)
        bad |= cols[k] < 0;
    bad |= c_fps < 0 || c_rmse < 0 || c_pareto < 0 || c_height < 0;

    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *out = bad ? NULL : fopen(tmp, "w");
    if (out && npr_csv_write_row(out, (const char *const *)header, nh) != 0)
        bad = 1;
    for (size_t i = 0; out && !bad && i < count; i++) {
        row *a = &rows[i];
        const char *mark = "";
        if (a->f[c_fps][0] && a->f[c_rmse][0]) {
            double fa = atof(a->f[c_fps]), ea = atof(a->f[c_rmse]);
            int dominated = 0;
            for (size_t j = 0; j < count && !dominated; j++) {
                row *b = &rows[j];
                if (j == i || !b->f[c_fps][0] || !b->f[c_rmse][0] ||
                    !same_group(a, b, cols) ||
                    strcmp(a->f[c_height], b->f[c_height]) != 0)
                    continue;
                double fb = atof(b->f[c_fps]), eb = atof(b->f[c_rmse]);
                dominated = fb > fa && eb < ea;
            }
            mark = dominated ? "0" : "1";
        }
        free(a->f[c_pareto]);
        a->f[c_pareto] = strdup(mark);
        if (!a->f[c_pareto] ||
            npr_csv_write_row(out, (const char *const *)a->f, a->n) != 0)
            bad = 1;
    }
    if (out && fclose(out) != 0)
        bad = 1;
    if (!bad && out && rename(tmp, path) != 0)
        bad = 1;
    if (bad && out)
        unlink(tmp);
    for (size_t i = 0; i < count; i++)
        npr_csv_free_row(rows[i].f, rows[i].n);
    free(rows);
    if (nh > 0)
        npr_csv_free_row(header, nh);
    return bad ? -1 : 0;
}
