#include "cell_family.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sil_score.h"

static int is_none(const char *v)
{
    return !v || !v[0] || strcmp(v, "none") == 0;
}

/* Adds family f to out's set (kept in the table's order), once. */
static void add_family(npr_cell_family *out, const npr_family *f)
{
    for (int k = 0; k < out->count; k++)
        if (out->of[k] == f)
            return;
    if (out->count == NPR_CELL_FAMILIES_MAX)
        return;
    int k = out->count++;
    for (; k > 0 && out->of[k - 1] > f; k--) /* the table is an array */
        out->of[k] = out->of[k - 1];
    out->of[k] = f;
}

int npr_cell_family_of(const char *shade, const char *lines,
                       npr_cell_family *out)
{
    return npr_cell_family_of_row(shade, lines, NULL, out);
}

int npr_cell_family_of_row(const char *shade, const char *lines,
                           const char *params, npr_cell_family *out)
{
    memset(out, 0, sizeof *out);
    out->lines = !is_none(lines);
    const char *v = out->lines ? lines : shade;
    if (is_none(v))
        return 0;
    for (const char *p = v; *p;) {
        char name[128];
        size_t len = strcspn(p, "+");
        snprintf(name, sizeof name, "%.*s", (int)len, p);
        const npr_family *f = npr_family_of_cell(name, params);
        if (!f) { /* a variant no family lists: no family at all */
            memset(out, 0, sizeof *out);
            return 0;
        }
        add_family(out, f);
        p += len + (p[len] == '+');
    }
    out->composite = out->count > 1;
    out->accuracy = out->composite ? NPR_ACCURACY_LINE_F1
                                   : out->of[0]->accuracy;
    size_t used = 0;
    for (int k = 0; k < out->count && used < sizeof out->name; k++)
        used += (size_t)snprintf(out->name + used, sizeof out->name - used,
                                 "%s%s", k ? "+" : "", out->of[k]->name);
    return out->count;
}

void npr_cell_family_base(const npr_cell_family *f, const char *shade,
                          const char **variant, int *as_lines)
{
    *variant = NULL;
    *as_lines = 0;
    if (f->composite) {
        *variant = is_none(shade) ? NULL : shade;
        return;
    }
    if (f->count == 1) {
        *variant = f->of[0]->base;
        *as_lines = f->lines;
    }
}

int npr_cell_family_error(const npr_cell_family *f,
                          const npr_runs_metrics *m, double *err)
{
    switch (f->count ? f->accuracy : NPR_ACCURACY_NONE) {
    case NPR_ACCURACY_RMSE_REF:
        *err = m->rmse_ref;
        return m->has_rmse_ref;
    case NPR_ACCURACY_TONE_ERR:
        *err = m->tone_err;
        return m->has_tone_err;
    case NPR_ACCURACY_LINE_F1: {
        double f1 = npr_line_f1(m->line_precision, m->line_recall);
        *err = isnan(f1) ? 1.0 : 1.0 - f1;
        return m->has_line_precision && m->has_line_recall;
    }
    default:
        return 0;
    }
}
