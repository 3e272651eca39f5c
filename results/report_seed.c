/*
 * The report's 2004 table, re-run (report_int.h): the 2004 program's frame
 * rates on the bunny beside this run's, as ratios to cool-to-warm shading.
 */
#include "report_int.h"

#include "family.h"
#include "spec_text.h"

/* The 2004 write-up's table (Radeon 9700, Stanford bunny) is the family
 * table's: each family the 2004 program had gives a row (its in_2004),
 * matched in a run by its base variant, the family's 2004 one. */
typedef npr_family seed_row;

static int spec_has(const char *spec, const char *kv)
{
    char key[64];
    snprintf(key, sizeof key, "%.*s", (int)strcspn(kv, "="), kv);
    char v[128];
    npr_spec_value(spec, key, v, sizeof v);
    return strcmp(v, kv + strlen(key) + 1) == 0;
}

static int seed_lines_row(const seed_row *s)
{
    return s->kind == NPR_FAMILY_LINES;
}

/* The variant of cell i that technique s is about: lines= for the lines
 * row, shade= for the others. */
static const char *seed_variant(const run *r, size_t i, const seed_row *s)
{
    return fld(r, i,
               seed_lines_row(s) ? NPR_RUNS_COL_lines : NPR_RUNS_COL_shade);
}

static int seed_is_2004(const run *r, size_t i, const seed_row *s)
{
    return strcmp(seed_variant(r, i, s), s->base) == 0;
}

/* Whether cell i is one of technique s's cells: on the bunny, of its
 * family, lines only for the lines row and shading only for the others. */
static int seed_match(const run *r, size_t i, const seed_row *s)
{
    if (!is_ok(r, i) || strcmp(fld(r, i, NPR_RUNS_COL_model), "bunny") != 0)
        return 0;
    if (npr_family_of_variant(seed_variant(r, i, s)) != s)
        return 0;
    if (seed_lines_row(s) ? strcmp(fld(r, i, NPR_RUNS_COL_shade), "none") != 0
                          : has_lines(r, i))
        return 0;
    const char *kv = s->in_2004.setting;
    return !kv || spec_has(fld(r, i, NPR_RUNS_COL_spec), kv);
}

/* Where cell i goes in technique s's rows: the 2004 variant first. */
static long seed_order(const run *r, const seed_row *s, size_t i)
{
    return cell_no(r, i) + (seed_is_2004(r, i, s) ? 0 : 1L << 40);
}

void section_seed(report *rp, const report_section *sec)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    /* the base: the first bunny cell of the base row's 2004 variant */
    const seed_row *br = NULL;
    for (const seed_row *s = npr_families; s->name; s++)
        br = s->in_2004.is_base ? s : br;
    long base = -1;
    int any = 0;
    for (size_t i = 0; br && i < r->t.nrows; i++) {
        for (const seed_row *s = npr_families; s->name; s++)
            any |= s->in_2004.technique && seed_match(r, i, s);
        if (base < 0 && seed_match(r, i, br) && seed_is_2004(r, i, br))
            base = (long)i;
    }
    if (!any || base < 0)
        return;
    long base_cell = cell_no(r, (size_t)base);
    npr_doc_h(d, 2, sec->id, sec->title);
    npr_doc_text(
        d,
        "The 2004 program's frame rates on the Stanford bunny "
        "(Radeon 9700) beside this run's, as ratios to %s "
        "shading (the 2004 method, %s: cell %s, %s fps here, "
        "%.0f fps then), since absolute fps on different hardware do "
        "not compare. Rows marked 2004 are the 2004 program's own "
        "variants; the others are later methods of the same technique. "
        "This run's ratio is shown with its 95%% interval in brackets.",
        br->title, br->base, fld(r, (size_t)base, NPR_RUNS_COL_cell),
        fld(r, (size_t)base, NPR_RUNS_COL_fps), br->in_2004.fps);
    explain_ratios(rp);
    static const char *const cols[] = {
        "technique", "2004 fps", "2004 ratio", "cell", "variant",
        "method",    "fps",      "ratio",      "note"};
    npr_doc_table(d, "seed", cols, 9);
    for (const seed_row *sr = npr_families; sr->name; sr++) {
        if (!sr->in_2004.technique)
            continue;
        size_t *idx = malloc(r->t.nrows * sizeof *idx), n = 0;
        if (!idx)
            return;
        /* the 2004 variant's cells first, then the later ones, each in
         * cell order (an interleaved run writes rows as cells finish) */
        for (size_t i = 0; i < r->t.nrows; i++)
            if (seed_match(r, i, sr))
                idx[n++] = i;
        for (size_t a = 1; a < n; a++)
            for (size_t b = a; b > 0 && seed_order(r, sr, idx[b - 1]) >
                                            seed_order(r, sr, idx[b]);
                 b--) {
                size_t t = idx[b];
                idx[b] = idx[b - 1];
                idx[b - 1] = t;
            }
        char(*lab)[LABEL_LEN] = calloc(n ? n : 1, sizeof *lab);
        if (lab)
            label_cells(r, idx, n, 0, lab);
        char f04[32], q04[32];
        snprintf(f04, sizeof f04, "%.0f", sr->in_2004.fps);
        snprintf(q04, sizeof q04, "%.2f", sr->in_2004.fps / br->in_2004.fps);
        if (n == 0) {
            const char *v[] = {sr->in_2004.technique, f04, q04, "",
                               "not in this run", "", "", "", ""};
            npr_doc_row(d, NULL, v, 9);
        }
        for (size_t j = 0; j < n && lab; j++) {
            size_t i = idx[j];
            npr_ratio q;
            if (!rp->rr)
                ratio_missing(rp, cell_no(r, i), &q);
            else if (npr_ratio_between(rp->rr, cell_no(r, i), base_cell,
                                       &q) != 0)
                snprintf(q.note, sizeof q.note, "out of memory");
            char ratio[96], note[NPR_RATIO_NOTE_LEN + 16];
            ratio_text(&q, ratio, sizeof ratio, note, sizeof note);
            const char *row[] = {j ? "" : sr->in_2004.technique,
                                 j ? "" : f04,
                                 j ? "" : q04,
                                 fld(r, i, NPR_RUNS_COL_cell),
                                 lab[j],
                                 seed_is_2004(r, i, sr) ? "2004" : "later",
                                 fld(r, i, NPR_RUNS_COL_fps),
                                 ratio,
                                 note};
            npr_doc_row(d, NULL, row, 9);
        }
        free(lab);
        free(idx);
    }
    npr_doc_table_end(d);
}
