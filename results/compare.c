#include "compare.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "compare_int.h"
#include "csv.h"
#include "labels.h"
#include "spec_text.h"
#include "stats.h"
#include "table.h"

const char *const npr_verdict_names[] = {
#define NPR_VERDICT_NAME(id, name) name,
    NPR_VERDICTS(NPR_VERDICT_NAME)
#undef NPR_VERDICT_NAME
};

npr_verdict npr_compare_verdict(double lo, double hi, double p, double noise)
{
    if (isnan(lo) || isnan(hi))
        return NPR_VERDICT_NO_CHANGE;
    /* No test made (ft_median_ms alone): the threshold decides. */
    int rejects = isnan(p) || p < NPR_COMPARE_ALPHA;
    if (rejects && lo > noise)
        return NPR_VERDICT_REGRESSED;
    if (rejects && hi < -noise)
        return NPR_VERDICT_IMPROVED;
    if (lo >= -noise && hi <= noise)
        return NPR_VERDICT_WITHIN_NOISE;
    return NPR_VERDICT_NO_CHANGE;
}

void npr_compare_judge(npr_compare_row *row, const npr_shift *s, double sd,
                       int paired, double noise)
{
    row->change = row->raw_change = isnan(s->est) ? NAN : exp(s->est) - 1.0;
    row->lo = row->hi = row->p = NAN;
    row->reps_needed = 0;
    row->note[0] = '\0';
    size_t least = paired ? npr_paired_min_n(NPR_LEVEL)
                          : npr_unpaired_min_n(NPR_LEVEL);
    double gap = fabs(fabs(s->est) - noise);
    size_t need = npr_reps_needed(sd, gap, NPR_LEVEL, paired);
    const char *unit = paired ? "pairs" : "a side";
    if (!s->has_ci) {
        row->verdict = NPR_VERDICT_NO_CHANGE;
        row->reps_needed = need > least ? need : least;
        int o;
        if (paired)
            o = snprintf(row->note, sizeof row->note,
                         "too few pairs for a 95%% interval: %zu, needs %zu",
                         s->n, least);
        else
            o = snprintf(row->note, sizeof row->note,
                         "too few repetitions for a 95%% interval: %zu and "
                         "%zu, needs %zu a side",
                         s->m, s->n, least);
        if (need > least && o > 0 && (size_t)o < sizeof row->note)
            snprintf(row->note + o, sizeof row->note - (size_t)o,
                     "; about %zu %s to tell against the %g%% noise "
                     "threshold",
                     need, unit, 100.0 * noise);
        return;
    }
    row->lo = exp(s->lo) - 1.0;
    row->hi = exp(s->hi) - 1.0;
    row->p = s->p;
    row->verdict = npr_compare_verdict(row->lo, row->hi, row->p, noise);
    if (row->verdict != NPR_VERDICT_NO_CHANGE)
        return;
    if (need == 0) {
        snprintf(row->note, sizeof row->note,
                 "cannot tell: the change lies on the %g%% noise threshold, "
                 "which no number of repetitions tells apart",
                 100.0 * noise);
        return;
    }
    /* The repetitions at hand were shown not to be enough, whatever the
     * normal approximation behind npr_reps_needed says for small n. */
    size_t have = paired ? s->n : s->m < s->n ? s->m : s->n;
    if (need <= have)
        need = have + 1;
    row->reps_needed = need;
    if (paired)
        snprintf(row->note, sizeof row->note,
                 "cannot tell against the %g%% noise threshold from %zu "
                 "pairs: about %zu pairs would tell",
                 100.0 * noise, s->n, need);
    else
        snprintf(row->note, sizeof row->note,
                 "cannot tell against the %g%% noise threshold from %zu and "
                 "%zu repetitions: about %zu a side would tell",
                 100.0 * noise, s->m, s->n, need);
}

static const char usage[] =
    "usage: nprbench compare BASE_DIR NEW_DIR [options]\n"
    "\n"
    "Compares two runs cell by cell. Cells are matched by their spec with\n"
    "save=, cell_timeout=, ratio_base=, target= and repeat_max= left out\n"
    "(none changes what is timed). The repetition is the statistical unit, not\n"
    "the frame: frames of one repetition share one process and one minute\n"
    "of the machine's speed. So each repetition is summarised by its median\n"
    "frame time (frames.csv), on a log scale, and per cell:\n"
    "  change    exp(s) - 1, s the Hodges-Lehmann shift of NEW's log\n"
    "            repetition medians against BASE's (the median of all\n"
    "            differences new - base); +10% is 10% slower\n"
    "  interval  95%, from the order statistics of those differences that\n"
    "            the exact Mann-Whitney distribution gives; none when a side\n"
    "            has fewer than 4 repetitions (3 against 3 cannot reach\n"
    "            p < 0.05)\n"
    "  p         the two-sided Mann-Whitney U test of the same values\n"
    "  verdict   regressed / improved: p < 0.05 and the whole interval\n"
    "            beyond the noise threshold on that side; within-noise:\n"
    "            the whole interval inside [-noise, +noise]; no-change\n"
    "            otherwise (cannot tell): the note then says about how many\n"
    "            repetitions a side would tell, from the pooled spread of\n"
    "            both sides' log repetition medians and the estimate's\n"
    "            distance from the threshold\n"
    "base and new ms are the medians of the repetition medians. Without\n"
    "frames.csv the change comes from runs.csv's ft_median_ms, with no\n"
    "interval, and the verdict from the noise threshold alone.\n"
    "\n"
    "On stderr it says where the runs' env.json differ (build, machine, GL,\n"
    "llvmpipe's threads) and when most cells moved the same way: a shift\n"
    "the cells share is more often the machine than the variants.\n"
    "\n"
    "--normalize takes each cell's change relative to that shared shift:\n"
    "the median of the log shifts of the cells with an interval (stated\n"
    "with its distribution-free 95% interval). Each cell's standard error\n"
    "is its interval's width / (2 x 1.96) on the log scale, and since the\n"
    "machine does not shift every cell equally a between-cell variance\n"
    "tau^2 (DerSimonian-Laird) is added: the interval is (s - shared) +-\n"
    "1.96 sqrt(se^2 + tau^2), p from the normal approximation, then the\n"
    "same verdicts. Never done unless asked.\n"
    "\n"
    "options:\n"
    "  --noise PCT            noise threshold in percent (default 2)\n"
    "  --normalize            changes relative to the shift cells share\n"
    "  --fail-on-regression   exit 1 when any cell regressed\n"
    "  --out FILE             write the table there (default\n"
    "                         NEW_DIR/compare.csv)\n"
    "  -h, --help             this text\n"
    "\n"
    "compare.csv: spec, model, shade, lines, base_median_ms, new_median_ms,\n"
    "change, change_ci_lo, change_ci_hi, p_value, verdict, note, base_reps,\n"
    "new_reps, reps_needed, normalized (1: change is relative to the shared\n"
    "shift), raw_change (the cell's own change). Fractions, not percent.\n"
    "\n"
    "exit status: 0 done, 1 a cell regressed (with --fail-on-regression),\n"
    "2 bad arguments or an unreadable run, 3 compare.csv not written.\n";

/* ---- matching and comparing ------------------------------------------- */

typedef struct result {
    const cell *base, *new_;
    npr_compare_row row;
    npr_shift s; /* the log shift, when s.has_ci: what --normalize uses */
    double sd;   /* pooled sd of the log repetition medians */
} result;

static int cmp_by_spec(const void *a, const void *b)
{
    const cell *x = *(const cell *const *)a, *y = *(const cell *const *)b;
    int c = strcmp(x->key, y->key);
    /* Ties by position, so the k-th duplicate pairs with the k-th. */
    return c ? c : (x > y) - (x < y);
}

/* match[i] = the base cell paired with new cell i, or NULL. Base cells
 * left unpaired keep paired[j] == 0. */
static int match_cells(const run *base, const run *new_, const cell **match,
                       char *paired)
{
    const cell **b = malloc((base->n ? base->n : 1) * sizeof *b);
    const cell **n = malloc((new_->n ? new_->n : 1) * sizeof *n);
    if (!b || !n) {
        free(b);
        free(n);
        return -1;
    }
    for (size_t i = 0; i < base->n; i++)
        b[i] = &base->cells[i];
    for (size_t i = 0; i < new_->n; i++)
        n[i] = &new_->cells[i];
    qsort(b, base->n, sizeof *b, cmp_by_spec);
    qsort(n, new_->n, sizeof *n, cmp_by_spec);
    size_t i = 0, j = 0;
    while (i < base->n && j < new_->n) {
        int c = strcmp(b[i]->key, n[j]->key);
        if (c == 0) {
            match[n[j] - new_->cells] = b[i];
            paired[b[i] - base->cells] = 1;
            i++;
            j++;
        } else if (c < 0) {
            i++;
        } else {
            j++;
        }
    }
    free(b);
    free(n);
    return 0;
}

/* The median of a cell's repetition medians, or its ft_median_ms, into
 * *ms. Returns -1 on memory. */
static int cell_ms(const cell *c, double *ms)
{
    if (c->nreps == 0) {
        *ms = c->ft_median;
        return 0;
    }
    return npr_median_of_copy(c->rep_ms, c->nreps, ms);
}

/* A label from NEW, or from BASE where NEW lacks the column. */
#define LABEL(r, field)                                                      \
    ((r)->new_ && ((r)->new_->field[0] || !(r)->base) ? (r)->new_->field     \
                                                      : (r)->base->field)

/* Fills in r->row for the pair r->base, r->new_. Returns -1 on memory. */
static int compare_pair(result *r, double noise)
{
    const cell *b = r->base, *n = r->new_;
    npr_compare_row *w = &r->row;
    *w = (npr_compare_row){
        .spec = LABEL(r, spec), .model = LABEL(r, model),
        .shade = LABEL(r, shade), .lines = LABEL(r, lines),
        .base_ms = NAN, .new_ms = NAN, .change = NAN, .lo = NAN, .hi = NAN,
        .p = NAN, .raw_change = NAN};
    r->s.has_ci = 0;
    r->sd = NAN;
    size_t most = (b ? b->nreps : 0) + (n ? n->nreps : 0) + 1;
    double *scratch = malloc(most * sizeof *scratch);
    if (!scratch)
        return -1;
    if (!b || !n) {
        const cell *c = b ? b : n;
        w->verdict = b ? NPR_VERDICT_MISSING_IN_NEW
                       : NPR_VERDICT_MISSING_IN_BASE;
        if (c->ok) {
            if (cell_ms(c, b ? &w->base_ms : &w->new_ms) != 0) {
                free(scratch);
                return -1;
            }
            *(b ? &w->base_reps : &w->new_reps) = c->nreps;
        } else {
            snprintf(w->note, sizeof w->note, "error in %s%s%s",
                     b ? "base" : "new", c->error[0] ? ": " : "", c->error);
        }
        free(scratch);
        return 0;
    }
    w->verdict = NPR_VERDICT_NOT_COMPARED;
    if (!b->ok || !n->ok) {
        const cell *bad = !b->ok ? b : n;
        snprintf(w->note, sizeof w->note, "error in %s%s%s",
                 !b->ok && !n->ok ? "both" : !b->ok ? "base" : "new",
                 bad->error[0] ? ": " : "", bad->error);
        free(scratch);
        return 0;
    }
    if (b->nreps > 0 && n->nreps > 0) {
        if (cell_ms(b, &w->base_ms) != 0 || cell_ms(n, &w->new_ms) != 0) {
            free(scratch);
            return -1;
        }
        size_t m = b->nreps, k = n->nreps;
        double *lb = scratch, *ln = scratch + m;
        npr_log_values(b->rep_ms, m, lb);
        npr_log_values(n->rep_ms, k, ln);
        npr_shift s;
        if (npr_shift_unpaired(lb, m, ln, k, NPR_LEVEL, &s) != 0) {
            free(scratch);
            return -1;
        }
        if (m + k > 2)
            r->sd = sqrt((npr_sum_sq_dev(lb, m) + npr_sum_sq_dev(ln, k)) /
                         (double)(m + k - 2));
        /* Below the minimum on either side, no interval: 3 against 10
         * could reach one, but it would rest on 3 repetitions of a side. */
        size_t least = npr_unpaired_min_n(NPR_LEVEL);
        if (m < least || k < least) {
            s.has_ci = 0;
            s.lo = s.hi = s.p = NAN;
        }
        npr_compare_judge(w, &s, r->sd, 0, noise);
        w->base_reps = m;
        w->new_reps = k;
        r->s = s;
        free(scratch);
        return 0;
    }
    free(scratch);
    /* One side without frames: both from ft_median_ms, so that the two
     * medians are taken the same way. */
    w->base_ms = b->ft_median;
    w->new_ms = n->ft_median;
    w->base_reps = b->nreps;
    w->new_reps = n->nreps;
    if (!(w->base_ms > 0.0) || !(w->new_ms > 0.0)) {
        snprintf(w->note, sizeof w->note,
                 "no frame times and no ft_median_ms in %s",
                 !(w->base_ms > 0.0) ? "base" : "new");
        return 0;
    }
    w->change = w->raw_change = w->new_ms / w->base_ms - 1.0;
    w->verdict = npr_compare_verdict(w->change, w->change, NAN, noise);
    const char *side = b->nreps == 0 && n->nreps == 0 ? "either run"
                       : b->nreps == 0                ? "base"
                                                      : "new";
    snprintf(w->note, sizeof w->note,
             "no frame times in %s: change from ft_median_ms, no interval "
             "or p-value, verdict from the noise threshold alone",
             side);
    return 0;
}

/* ---- --normalize ------------------------------------------------------- */

/* An interval of zero width (every difference tied) would give its cell
 * infinite weight in tau^2; it counts as +-0.0001% instead. */
#define SE_FLOOR 1e-6

typedef struct shared_shift {
    size_t k;       /* cells it is taken over (0: not normalised) */
    npr_shift ci;   /* median of their log shifts, with its interval */
    double tau;     /* between-cell standard deviation, log scale */
} shared_shift;

/* Takes every cell with an interval relative to the median of their log
 * shifts (compare.h says how). Returns -1 on memory. */
static int normalize(result *rs, size_t n, double noise, shared_shift *out)
{
    memset(out, 0, sizeof *out);
    double *y = malloc((n + 1) * sizeof *y), *se = malloc((n + 1) * sizeof *se);
    if (!y || !se) {
        free(y);
        free(se);
        return -1;
    }
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (!rs[i].s.has_ci)
            continue;
        y[k] = rs[i].s.est;
        se[k] = (rs[i].s.hi - rs[i].s.lo) / (2.0 * NPR_COMPARE_Z);
        if (!(se[k] > SE_FLOOR))
            se[k] = SE_FLOOR;
        k++;
    }
    if (k < 2) {
        free(y);
        free(se);
        return 0;
    }
    if (npr_median_ci(y, k, NPR_LEVEL, &out->ci) != 0) {
        free(y);
        free(se);
        return -1;
    }
    double shared = out->ci.est;
    double tau2 = npr_dl_tau2(y, se, k, shared);
    out->k = k;
    out->tau = sqrt(tau2);
    for (size_t i = 0, j = 0; i < n; i++) {
        result *r = &rs[i];
        if (!r->s.has_ci)
            continue;
        double d = r->s.est - shared, sd = sqrt(se[j] * se[j] + tau2);
        j++;
        npr_shift t = r->s;
        t.est = d;
        t.lo = d - NPR_COMPARE_Z * sd;
        t.hi = d + NPR_COMPARE_Z * sd;
        t.level = NPR_LEVEL;
        t.p = erfc(fabs(d) / sd / sqrt(2.0));
        double raw = r->row.raw_change;
        npr_compare_judge(&r->row, &t, r->sd, 0, noise);
        r->row.raw_change = raw;
        r->row.normalized = 1;
        /* tau does not shrink with repetitions: past the gap, more of
         * them cannot tell. */
        if (r->row.verdict == NPR_VERDICT_NO_CHANGE &&
            NPR_COMPARE_Z * out->tau >= fabs(fabs(d) - noise)) {
            r->row.reps_needed = 0;
            snprintf(r->row.note, sizeof r->row.note,
                     "cannot tell: the cells' spread around the shared shift "
                     "(tau %.1f%%) is wider than the change's distance from "
                     "the %g%% noise threshold; more repetitions will not "
                     "tell",
                     100.0 * out->tau, 100.0 * noise);
        }
    }
    free(y);
    free(se);
    return 0;
}

/* ---- output ------------------------------------------------------------ */

static void fmt(char *out, size_t n, const char *format, double v)
{
    if (isnan(v))
        out[0] = '\0';
    else
        snprintf(out, n, format, v);
}

static void fmt_count(char *out, size_t n, size_t v)
{
    if (v == 0)
        out[0] = '\0';
    else
        snprintf(out, n, "%zu", v);
}

int npr_compare_write_csv(FILE *f, const npr_compare_row *rows, size_t n)
{
    static const char *const header[] = {
        "spec",           "model",         "shade",        "lines",
        "base_median_ms", "new_median_ms", "change",       "change_ci_lo",
        "change_ci_hi",   "p_value",       "verdict",      "note",
        "base_reps",      "new_reps",      "reps_needed",  "normalized",
        "raw_change"};
    enum { NCOL = sizeof header / sizeof header[0] };
    if (npr_csv_write_row(f, header, NCOL) != 0)
        return -1;
    for (size_t i = 0; i < n; i++) {
        const npr_compare_row *r = &rows[i];
        char num[10][32];
        fmt(num[0], 32, "%.4f", r->base_ms);
        fmt(num[1], 32, "%.4f", r->new_ms);
        fmt(num[2], 32, "%.6f", r->change);
        fmt(num[3], 32, "%.6f", r->lo);
        fmt(num[4], 32, "%.6f", r->hi);
        fmt(num[5], 32, "%.6g", r->p);
        fmt_count(num[6], 32, r->base_reps);
        fmt_count(num[7], 32, r->new_reps);
        fmt_count(num[8], 32, r->reps_needed);
        fmt(num[9], 32, "%.6f", r->raw_change);
        const char *v[NCOL] = {
            r->spec,  r->model,  r->shade,  r->lines,
            num[0],   num[1],    num[2],    num[3],
            num[4],   num[5],    npr_verdict_names[r->verdict],
            r->note,  num[6],    num[7],    num[8],
            r->normalized ? "1" : "0",      num[9]};
        if (npr_csv_write_row(f, v, NCOL) != 0)
            return -1;
    }
    return 0;
}

int npr_compare_save_csv(const char *path, const npr_compare_row *rows,
                         size_t n)
{
    npr_atomic out;
    if (npr_atomic_open(&out, path) != 0)
        return -1;
    npr_compare_write_csv(out.f, rows, n); /* a failure fails out */
    return npr_atomic_close(&out);
}

void npr_compare_print_table(FILE *f, const npr_compare_row *rows, size_t n,
                             const char *base_name, const char *new_name)
{
    const char **specs = malloc((n ? n : 1) * sizeof *specs);
    char(*label)[NPR_LABEL_LEN] = malloc((n ? n : 1) * sizeof *label);
    if (specs && label) {
        for (size_t i = 0; i < n; i++)
            specs[i] = rows[i].spec;
        npr_label_cells(specs, n, 1, label);
    }
    char bh[32], nh[32];
    snprintf(bh, sizeof bh, "%s ms", base_name);
    snprintf(nh, sizeof nh, "%s ms", new_name);
    fprintf(f, "%-15s %8s  %-18s %7s %9s %9s %7s  %s\n", "verdict", "change",
            "95% interval", "p", bh, nh, "reps", "cell");
    for (size_t i = 0; i < n; i++) {
        const npr_compare_row *r = &rows[i];
        char change[16] = "-", ci[40] = "-", p[16] = "-", bms[16] = "-",
             nms[16] = "-", reps[24] = "-";
        if (!isnan(r->change))
            snprintf(change, sizeof change, "%+.1f%%", 100.0 * r->change);
        if (!isnan(r->lo))
            snprintf(ci, sizeof ci, "[%+.1f%%, %+.1f%%]", 100.0 * r->lo,
                     100.0 * r->hi);
        if (!isnan(r->p))
            snprintf(p, sizeof p, r->p < 0.001 ? "<0.001" : "%.3f", r->p);
        if (!isnan(r->base_ms))
            snprintf(bms, sizeof bms, "%.3f", r->base_ms);
        if (!isnan(r->new_ms))
            snprintf(nms, sizeof nms, "%.3f", r->new_ms);
        if (r->base_reps || r->new_reps)
            snprintf(reps, sizeof reps, "%zu/%zu", r->base_reps,
                     r->new_reps);
        /* Without memory for labels, the spec itself still names it. */
        const char *name = specs && label ? label[i] : r->spec;
        fprintf(f, "%-15s %8s  %-18s %7s %9s %9s %7s  %s%s%s%s\n",
                npr_verdict_names[r->verdict], change, ci, p, bms, nms, reps,
                name, r->note[0] ? "  (" : "", r->note,
                r->note[0] ? ")" : "");
    }
    free(specs);
    free(label);
    size_t count[NPR_VERDICT_COUNT] = {0};
    for (size_t i = 0; i < n; i++)
        count[rows[i].verdict]++;
    fprintf(f, "%zu cell%s:", n, n == 1 ? "" : "s");
    const char *sep = " ";
    for (int v = 0; v < NPR_VERDICT_COUNT; v++) {
        if (count[v]) {
            fprintf(f, "%s%zu %s", sep, count[v], npr_verdict_names[v]);
            sep = ", ";
        }
    }
    fprintf(f, "\n");
}

/* ---- what explains a change besides the variants ---------------------- */

/* Says on stderr which of what the runs' env.json record about the build,
 * the machine and the GL differs: any of these changes speed for every
 * cell, and should be read before the verdicts. */
static void say_env_differences(const run *base, const run *new_)
{
    static const char *const keys[] = {
        "backend",     "gl_renderer",    "gl_version",     "cpu_model",
        "cpu_count",   "LP_NUM_THREADS", "GALLIUM_DRIVER", "malloc_tuning",
        "build_type",  "compiler",       "git_revision",   "hostname",
        "os"};
    const run *runs[2] = {base, new_};
    const char *env[2];
    for (int k = 0; k < 2; k++) {
        env[k] = runs[k]->d.env;
        if (!env[k])
            fprintf(stderr, "nprbench compare: %s has no env.json: whether "
                    "the build or the machine changed is not known\n",
                    runs[k]->d.dir);
    }
    for (size_t i = 0; env[0] && env[1] && i < sizeof keys / sizeof *keys;
         i++) {
        char a[512], b[512];
        npr_json_flat_value(env[0], keys[i], a, sizeof a);
        npr_json_flat_value(env[1], keys[i], b, sizeof b);
        if (strcmp(a, b) != 0)
            fprintf(stderr, "nprbench compare: env.json: %s is %s in BASE "
                    "but %s in NEW\n", keys[i], a[0] ? a : "null",
                    b[0] ? b : "null");
    }
}

/* When at least 3 in 4 of the compared cells (and 4 or more) moved beyond
 * the noise threshold in one direction, says so on stderr with their
 * median change (each cell's own, before any --normalize): a change every
 * cell shares is more often the machine's speed, or something every frame
 * pays, than the variants. */
static void say_common_shift(const result *rs, size_t n, double noise,
                             int normalized)
{
    double *change = malloc((n + 1) * sizeof *change);
    size_t m = 0, up = 0, down = 0;
    for (size_t i = 0; change && i < n; i++) {
        double c = rs[i].row.raw_change;
        if (!rs[i].base || !rs[i].new_ || isnan(c))
            continue;
        change[m++] = c;
        up += c >= noise;
        down += c <= -noise;
    }
    size_t same = up > down ? up : down;
    if (change && m >= 4 && 4 * same >= 3 * m)
        fprintf(stderr, "nprbench compare: %zu of %zu compared cells are %s "
                "by the noise threshold or more: a shift the cells share "
                "(median change %+.1f%%). A change every cell shares is more "
                "often the machine's speed than the variants: see the "
                "env.json lines, if any; %s, or time two builds in "
                "alternation with `nprbench ab`\n", same, m,
                up > down ? "slower" : "faster",
                100.0 * npr_median(change, m),
                normalized ? "--normalize has taken each cell relative to it"
                           : "--normalize takes each cell relative to it");
    free(change);
}

/* --normalize's shared shift on stdout (before the table) and stderr. */
static void say_shared_shift(const shared_shift *sh, size_t compared)
{
    if (sh->k == 0) {
        fprintf(stderr, "nprbench compare: --normalize: %zu cell%s with a "
                "95%% interval, at least 2 are needed for a shared shift: "
                "changes are each cell's own\n", compared,
                compared == 1 ? "" : "s");
        printf("normalize: not done (fewer than 2 cells with an interval)\n");
        return;
    }
    char ci[96];
    if (sh->ci.has_ci)
        snprintf(ci, sizeof ci, "95%% interval %+.1f%% .. %+.1f%%",
                 100.0 * (exp(sh->ci.lo) - 1.0),
                 100.0 * (exp(sh->ci.hi) - 1.0));
    else
        snprintf(ci, sizeof ci, "no interval: a median needs %zu cells "
                 "for one", npr_median_min_n(NPR_LEVEL));
    double shared = 100.0 * (exp(sh->ci.est) - 1.0);
    printf("normalized: changes are relative to the shift the cells share, "
           "%+.1f%% (the median over %zu cells; %s); tau %.1f%%\n", shared,
           sh->k, ci, 100.0 * sh->tau);
    fprintf(stderr, "nprbench compare: --normalize: the cells share a shift "
            "of %+.1f%% (the median over %zu cells with an interval; %s); "
            "each cell's change is taken relative to it. The machine does "
            "not shift every cell equally: tau = %.1f%% (their spread around "
            "it) widens every interval\n", shared, sh->k, ci,
            100.0 * sh->tau);
}

/* ---- the command ------------------------------------------------------- */

int npr_compare_parse_noise(const char *s, double *out)
{
    char buf[64], *end;
    snprintf(buf, sizeof buf, "%s", s);
    size_t len = strlen(buf);
    if (len > 0 && buf[len - 1] == '%')
        buf[len - 1] = '\0';
    errno = 0;
    double v = strtod(buf, &end);
    if (end == buf || *end || errno || !isfinite(v) || v < 0.0)
        return -1;
    *out = v / 100.0;
    return 0;
}

int npr_compare_main(int argc, char **argv)
{
    const char *dirs[2] = {NULL, NULL}, *out = NULL;
    double noise = NPR_COMPARE_NOISE;
    int fail_on_regression = 0, ndirs = 0, want_normalize = 0;

    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            fputs(usage, stdout);
            return NPR_EXIT_OK;
        } else if (strcmp(a, "--noise") == 0 || strcmp(a, "--out") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "nprbench compare: %s needs an argument\n%s",
                        a, usage);
                return NPR_EXIT_USAGE;
            }
            const char *v = argv[++i];
            if (strcmp(a, "--out") == 0) {
                out = v;
            } else if (npr_compare_parse_noise(v, &noise) != 0) {
                fprintf(stderr, "nprbench compare: --noise %s: not a "
                        "percentage >= 0 (e.g. 2 for 2%%)\n", v);
                return NPR_EXIT_USAGE;
            }
        } else if (strcmp(a, "--fail-on-regression") == 0) {
            fail_on_regression = 1;
        } else if (strcmp(a, "--normalize") == 0) {
            want_normalize = 1;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "nprbench compare: unknown option %s\n%s", a,
                    usage);
            return NPR_EXIT_USAGE;
        } else if (ndirs == 2) {
            fprintf(stderr, "nprbench compare: one BASE_DIR and one NEW_DIR, "
                    "'%s' is a third\n%s", a, usage);
            return NPR_EXIT_USAGE;
        } else {
            dirs[ndirs++] = a;
        }
    }
    if (ndirs < 2) {
        fprintf(stderr, "nprbench compare: name BASE_DIR and NEW_DIR\n%s",
                usage);
        return NPR_EXIT_USAGE;
    }

    run base, new_;
    char err[ERR], path[4096];
    int rc = NPR_EXIT_USAGE;
    const cell **match = NULL;
    char *paired = NULL;
    result *rs = NULL;
    npr_compare_row *rows = NULL;
    if (compare_run_load(&base, dirs[0], err) != 0) {
        fprintf(stderr, "nprbench compare: %s\n", err);
        return rc;
    }
    if (compare_run_load(&new_, dirs[1], err) != 0) {
        fprintf(stderr, "nprbench compare: %s\n", err);
        compare_run_free(&base);
        return rc;
    }
    match = calloc(new_.n + 1, sizeof *match);
    paired = calloc(base.n + 1, 1);
    rs = calloc(new_.n + base.n + 1, sizeof *rs);
    rows = calloc(new_.n + base.n + 1, sizeof *rows);
    if (!match || !paired || !rs || !rows ||
        match_cells(&base, &new_, match, paired))
        goto oom;

    size_t n = 0;
    for (size_t i = 0; i < new_.n; i++)
        rs[n++] = (result){.base = match[i], .new_ = &new_.cells[i]};
    for (size_t i = 0; i < base.n; i++)
        if (!paired[i])
            rs[n++] = (result){.base = &base.cells[i]};
    size_t compared = 0;
    for (size_t i = 0; i < n; i++) {
        if (compare_pair(&rs[i], noise) != 0)
            goto oom;
        compared += rs[i].s.has_ci;
    }
    shared_shift sh = {0};
    if (want_normalize && normalize(rs, n, noise, &sh) != 0)
        goto oom;
    int regressed = 0;
    for (size_t i = 0; i < n; i++) {
        rows[i] = rs[i].row;
        regressed |= rows[i].verdict == NPR_VERDICT_REGRESSED;
    }

    if (!out) {
        snprintf(path, sizeof path, "%s/compare.csv", dirs[1]);
        out = path;
    }
    printf("base %s%s, new %s%s, noise %g%%\n", dirs[0],
           base.has_frames ? "" : " (no frames.csv)", dirs[1],
           new_.has_frames ? "" : " (no frames.csv)", 100.0 * noise);
    if (want_normalize)
        say_shared_shift(&sh, compared);
    npr_compare_print_table(stdout, rows, n, "base", "new");
    say_env_differences(&base, &new_);
    say_common_shift(rs, n, noise, sh.k > 0);
    if (npr_compare_save_csv(out, rows, n) != 0) {
        fprintf(stderr, "nprbench compare: cannot write %s: %s\n", out,
                strerror(errno));
        rc = NPR_EXIT_OUTPUT;
        goto done;
    }
    printf("wrote %s\n", out);
    rc = fail_on_regression && regressed ? NPR_EXIT_REGRESSED
                                         : NPR_EXIT_OK;
    goto done;
oom:
    fprintf(stderr, "nprbench compare: out of memory\n");
done:
    free(match);
    free(paired);
    free(rs);
    free(rows);
    compare_run_free(&base);
    compare_run_free(&new_);
    return rc;
}
