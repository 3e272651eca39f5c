/*
 * Speed ratios between the cells of one run directory: how much faster a
 * cell is than its base cell (the spec's ratio_base=, the family's base
 * variant by default), with a 95% interval, from runs.csv and reps.csv.
 *
 * A ratio is fps(cell) / fps(base), estimated as exp(-shift), where shift
 * is the shift of the log of the repetitions' median frame times
 * (reps.csv's median_ms) of the cell against the base's: the repetition is
 * the statistical unit, never the frame (results/stats.h says why).
 *  - rounds: both cells ran in interleave rounds (reps.csv's round filled)
 *    and, in a merged run, in the same shard: the differences d_r = log
 *    m_cell,r - log m_base,r of the rounds both have are paired
 *    (npr_shift_paired: median of the Walsh averages, interval from the
 *    exact signed-rank distribution). A drift of the machine's speed from
 *    round to round moves both cells of a round alike and cancels in d_r.
 *  - unpaired: otherwise (a --sequential run, or cells of different
 *    shards): Hodges-Lehmann shift and Mann-Whitney interval
 *    (npr_shift_unpaired).
 * Too few rounds (npr_paired_min_n: 6) or repetitions (npr_unpaired_min_n:
 * 4 a side) give the ratio without an interval, and a note saying how many
 * are needed. A run without reps.csv (made before it) gives runs.csv's
 * fps over the base's fps, without an interval.
 *
 * The base cell of cell C: an ok cell of C's model, width, height, backend
 * and samples whose variant is C's base variant (shade= for a shading
 * cell, in a cell without lines; lines= for a line cell, which must also
 * share C's shade= and faces=); ratio_base=auto (or no ratio_base=) is
 * the base of C's family (algorithms/family.h: the family's 2004
 * variant), and for a composite cell, whose line variants come from
 * several families, C's own shade= in a cell without lines
 * (results/cell_family.h); ratio_base=full is C's own variant in a cell
 * at lod=1 (what level of detail buys). A ratio_base= that names a
 * shade= variant is a cell of that shading without lines, also for a
 * line cell (what its lines cost); one that names a lines= variant is a
 * line cell as above.
 * Among several, the one whose spec shares the most key=value tokens with
 * C's, then the lowest cell number; so a cell of the base variant is its
 * own base, with a ratio of exactly 1.
 */
#ifndef NPR_RATIOS_H
#define NPR_RATIOS_H

#include <stddef.h>

enum { NPR_RATIO_NOTE_LEN = 160 };

typedef enum npr_pairing {
    NPR_PAIRING_NONE = 0,  /* no ratio from reps.csv (none, or no reps) */
    NPR_PAIRING_ROUNDS,    /* paired by interleave round */
    NPR_PAIRING_UNPAIRED,  /* the two cells' repetitions as two samples */
} npr_pairing;

typedef struct npr_ratio {
    long cell;                 /* runs.csv's cell number */
    long base_cell;            /* the base's cell number; 0 when none */
    char base_variant[64];     /* the variant the base was looked for as;
                                  "" when the cell has none (no family
                                  default, or the cell did not run) */
    npr_pairing pairing;
    size_t n;                  /* rounds paired, or for unpaired the
                                  smaller of the two repetition counts */
    int has_ratio;             /* ratio is set */
    int has_ci;                /* lo, hi are set (95%, NPR_LEVEL) */
    double ratio, lo, hi;      /* NaN when not set */
    double p;                  /* two-sided p of "same speed"; NaN when
                                  there is no test */
    char note[NPR_RATIO_NOTE_LEN]; /* why no ratio or interval, why
                                      unpaired; "" otherwise */
    /* The cpu ratio (above), paired as `pairing` says: */
    size_t cpu_n;              /* rounds (repetitions) it is over */
    int has_cpu;               /* cpu_ratio is set */
    int has_cpu_ci;            /* cpu_lo, cpu_hi are set (95%) */
    double cpu_ratio, cpu_lo, cpu_hi; /* NaN when not set */
} npr_ratio;

/* 1 when the ratio has an interval and it includes 1: the two cells'
 * speeds do not tell apart at 95%. */
int npr_ratio_within_noise(const npr_ratio *r);

/* The cpu ratio as the tables show it, into out: "2.71 [2.60, 2.83]"
 * with its interval, "2.71" without one, "" without a cpu ratio. */
void npr_ratio_cpu_text(const npr_ratio *r, char *out, size_t n);

/* "rounds", "unpaired" or "" (ratios.csv's pairing column). */
const char *npr_pairing_name(npr_pairing p);

/* A run directory read for ratios: runs.csv (required) and reps.csv
 * (when there). */
typedef struct npr_ratio_run npr_ratio_run;

/* Reads run_dir. Returns 0, or -1 with a message naming the file in err
 * (no runs.csv, a malformed reps.csv, memory). Free with
 * npr_ratio_run_free. */
int npr_ratio_run_read(const char *run_dir, npr_ratio_run **out, char *err,
                       size_t errlen);
void npr_ratio_run_free(npr_ratio_run *run);

/* Whether the run has a reps.csv (without one, no ratio has an interval). */
int npr_ratio_run_has_reps(const npr_ratio_run *run);

/* The base cell of `cell` (see above), with the variant it was looked for
 * as in variant (may be NULL). Returns its cell number, or 0 when the run
 * has none (or `cell` is no ok cell of the run). */
long npr_ratio_base_of(const npr_ratio_run *run, long cell, char *variant,
                       size_t n);

/* The ratio of cell `cell` to cell `base` (any two cells of the run; the
 * same cell gives exactly 1, without an interval). out->base_variant is
 * left "". Returns 0, or -1 when memory is short. A cell that is no ok
 * cell of the run gives has_ratio 0 and a note. */
int npr_ratio_between(const npr_ratio_run *run, long cell, long base,
                      npr_ratio *out);

/* The ratio of `cell` to its base cell (npr_ratio_base_of). Returns 0 or
 * -1 (memory). */
int npr_ratio_of(const npr_ratio_run *run, long cell, npr_ratio *out);

/* Every runs.csv row's ratio to its base, in row order: *out is malloc'd
 * (free it), *n its length (runs.csv's row count). Returns 0, or -1 with a
 * message in err. */
int npr_ratios_compute(const char *run_dir, npr_ratio **out, size_t *n,
                       char *err, size_t errlen);

/* Writes run_dir/ratios.csv from r[0..n-1]: cell, base_cell,
 * base_variant, pairing, n, ratio, ratio_ci_lo, ratio_ci_hi, within_noise,
 * note, cpu_n, cpu_ratio, cpu_ratio_ci_lo, cpu_ratio_ci_hi
 * (results/README.md). Replaced atomically. Returns 0, or -1 with a
 * message in err. */
int npr_ratios_write(const char *run_dir, const npr_ratio *r, size_t n,
                     char *err, size_t errlen);

#endif
