#include "run_table.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "labels.h"
#include "ratios.h"

/* A ratio as the table shows it, "0.58 [0.55, 0.61]", into out; returns
 * what it says: "within noise" when the interval includes 1, "faster" or
 * "slower" when it excludes it, "no interval" when the cell has too few
 * repetitions or rounds for one, "" for the base itself or no ratio. */
static const char *ratio_text(const npr_ratio *q, char *out, size_t n)
{
    out[0] = '\0';
    if (!q || !q->has_ratio)
        return "";
    if (q->base_cell == q->cell) {
        snprintf(out, n, "1 (base)");
        return "";
    }
    if (!q->has_ci) {
        snprintf(out, n, "%.2f", q->ratio);
        return "no interval";
    }
    snprintf(out, n, "%.2f [%.2f, %.2f]", q->ratio, q->lo, q->hi);
    return npr_ratio_within_noise(q) ? "within noise"
           : q->lo > 1.0             ? "faster"
                                     : "slower";
}

/* The cells as run, each labelled by what sets it apart (npr_label_cells),
 * with fps and its interval, the ratio to its base cell with that
 * interval (results/ratios.h, paired by round), the same for cpu_ms
 * (the CPU stage alone), and the accuracy: the
 * error against the family's reference (rmse_ref, tone_err for pencil)
 * of shading cells, line_recall of line cells, shower_door where a capture
 * pass measured it. */
void npr_run_table(const npr_cell_list *cells, char *const *row_spec,
                   const npr_run_summary *summaries, const char *dir)
{
    size_t n = 0, count = cells->count;
    const char **specs = calloc(count + 1, sizeof *specs);
    size_t *at = malloc((count + 1) * sizeof *at);
    char(*lab)[NPR_LABEL_LEN] = malloc((count + 1) * sizeof *lab);
    npr_ratio *ratios = NULL;
    size_t nratios = 0;
    char err[512];
    if (!specs || !at || !lab)
        goto done;
    for (size_t i = 0; i < count; i++)
        if (row_spec[i]) {
            specs[n] = row_spec[i];
            at[n++] = i;
        }
    npr_label_cells(specs, n, 0, lab);
    if (npr_ratios_compute(dir, &ratios, &nratios, err, sizeof err) !=
        0)
        fprintf(stderr, "nprbench: no ratios to base cells: %s\n", err);
    printf("%-4s %-12s %-44s %8s %-16s %-4s %-18s %-12s %-18s %8s %6s %6s  "
           "%s\n",
           "cell", "model", "cell's variants and settings", "fps",
           "fps 95%", "base", "speed ratio [95%]", "", "cpu ratio [95%]",
           "error", "recall", "shower", "status");
    for (size_t j = 0; j < n; j++) {
        const npr_run_summary *r = &summaries[at[j]];
        const npr_cell *c = &cells->cells[at[j]];
        if (r->status == NPR_CELL_NONE || !r->number)
            continue;
        if (!(r->status == NPR_CELL_OK ||
              r->status == NPR_CELL_INTERRUPTED)) {
            printf("%-4d %-12.12s %-44.44s %8s %-16s %-4s %-18s %-12s %-18s "
                   "%8s %6s %6s  %s: %s\n", r->number,
                   c->key[NPR_KEY_MODEL].text, lab[j], "-", "", "", "", "",
                   "", "", "", "",
                   npr_cell_status_name(r->status),
                   r->error);
            continue;
        }
        char ci[40] = "(too few reps)", ratio[48] = "";
        const npr_ratio *q = NULL;
        for (size_t k = 0; k < nratios && !q; k++)
            if (ratios[k].cell == r->number)
                q = &ratios[k];
        const char *says = ratio_text(q, ratio, sizeof ratio);
        char cpu[48] = "";
        if (q && q->base_cell != q->cell)
            npr_ratio_cpu_text(q, cpu, sizeof cpu);
        if (!isnan(r->fps_lo))
            snprintf(ci, sizeof ci, "[%.1f, %.1f]", r->fps_lo, r->fps_hi);
        char base[16] = "";
        if (q && q->base_cell > 0 && q->base_cell != r->number)
            snprintf(base, sizeof base, "%ld", q->base_cell);
        printf("%-4d %-12.12s %-44.44s %8.1f %-16s %-4s %-18s %-12s %-18s "
               "%8s %6s %6s  %s\n", r->number, c->key[NPR_KEY_MODEL].text,
               lab[j], r->fps, ci, base, ratio, says, cpu, r->rmse, r->recall,
               r->shower_door, npr_cell_status_name(r->status));
    }
done:
    free(ratios);
    free(specs);
    free(at);
    free(lab);
}

