/*
 * The Fisher-Yates shuffle (Knuth, TAOCP vol. 2, Algorithm P) over the
 * splitmix64 stream (rng.h).
 */
#include "rng.h"

void npr_shuffle(size_t *a, size_t n, uint64_t *state)
{
    for (size_t k = n; k > 1; k--) {
        size_t j = (size_t)(npr_splitmix64(state) % k);
        size_t t = a[k - 1];
        a[k - 1] = a[j];
        a[j] = t;
    }
}
