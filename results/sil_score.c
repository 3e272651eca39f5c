#include "sil_score.h"

#include <math.h>
#include <stdlib.h>

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

void npr_sil_score(const uint32_t *found, uint32_t n_found,
                   const uint32_t *truth, uint32_t n_truth,
                   double *precision, double *recall)
{
    uint32_t hits = 0;
    for (uint32_t i = 0; n_truth && i < n_found; i++)
        hits += bsearch(&found[i], truth, n_truth, sizeof *truth,
                        cmp_u32) != NULL;
    *precision = n_found ? (double)hits / n_found : 1.0;
    *recall = n_truth ? (double)hits / n_truth : 1.0;
}

double npr_line_f1(double precision, double recall)
{
    return precision + recall > 0 ? 2.0 * precision * recall /
                                        (precision + recall)
                                  : NAN;
}
