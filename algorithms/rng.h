/*
 * splitmix64 (Steele, Lea & Flood, "Fast Splittable Pseudorandom Number
 * Generators", OOPSLA 2014): a small generator whose stream is fixed by
 * its seed on every platform and in every build, so that a seeded order,
 * texture or sample set is the same wherever it is made. Its finaliser,
 * on its own, hashes a key.
 *
 * The generator is inline here: silhouette.randomized draws from it in
 * the timed frame.
 */
#ifndef NPR_RNG_H
#define NPR_RNG_H

#include <stddef.h>
#include <stdint.h>

/* The step of the stream's counter: 2^64 / phi, odd. */
#define NPR_SPLITMIX64_GAMMA UINT64_C(0x9e3779b97f4a7c15)

/* splitmix64's finaliser: a bijection on 64 bits whose outputs for
 * consecutive inputs are uncorrelated, so a counter run through it is a
 * random stream addressable by the counter. */
static inline uint64_t npr_mix64(uint64_t x)
{
    x = (x ^ (x >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
    x = (x ^ (x >> 27)) * UINT64_C(0x94d049bb133111eb);
    return x ^ (x >> 31);
}

/* The next value of the stream whose state is *state; advances it. */
static inline uint64_t npr_splitmix64(uint64_t *state)
{
    *state += NPR_SPLITMIX64_GAMMA;
    return npr_mix64(*state);
}

/* The value the stream would draw next from state x: a hash of x for
 * seeds made of several parts. */
static inline uint64_t npr_hash64(uint64_t x)
{
    return npr_mix64(x + NPR_SPLITMIX64_GAMMA);
}

/* The next value of the stream as a double uniform in [0, 1), from its
 * top 53 bits. */
static inline double npr_splitmix64_unit(uint64_t *state)
{
    return (double)(npr_splitmix64(state) >> 11) * 0x1.0p-53;
}

/* Fisher-Yates: permutes a[0..n-1] in place, drawing n - 1 values from
 * the stream *state (so the same state gives the same permutation). The
 * draw is taken modulo the range; the bias is below 2^-40 for n < 2^24.
 * n = 0 or 1 draws nothing. */
void npr_shuffle(size_t *a, size_t n, uint64_t *state);

#endif
