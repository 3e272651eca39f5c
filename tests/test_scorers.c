/*
 * The capture pass's scorers against runs.csv's metrics table: every
 * column a scorer fills (merge rule CAPTURE) names a registered scorer;
 * every other column is filled by a stage of the harness (its merge
 * rule); scorers' names are unique, each applies and finishes and fills a
 * column or a tidy file. A column that nothing claims fails here.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "runs_metrics.h"
#include "scorer.h"

typedef struct metric_row {
    const char *column, *merge, *filler;
} metric_row;

#define STR_(...) #__VA_ARGS__
#define STR(x) STR_ x
static const metric_row metrics[] = {
#define ROW(col, type, fmt, when, merge, fields) {#col, #merge, STR(fields)},
    NPR_RUNS_METRICS(ROW)
#undef ROW
};
enum { METRIC_COUNT = sizeof metrics / sizeof metrics[0] };

static const npr_scorer *scorer_named(const char *name)
{
    for (int i = 0; npr_scorers[i]; i++)
        if (strcmp(npr_scorers[i]->name, name) == 0)
            return npr_scorers[i];
    return NULL;
}

static void every_column_is_claimed(void **state)
{
    (void)state;
    static const char *const stages[] = {"FINISH", "PREPARE", "FIRST",
                                         "MAX", "MEAN", NULL};
    int scored = 0;
    for (int i = 0; i < METRIC_COUNT; i++) {
        const metric_row *m = &metrics[i];
        if (strcmp(m->merge, "CAPTURE") != 0) {
            int stage = 0;
            for (int k = 0; stages[k]; k++)
                stage |= strcmp(m->merge, stages[k]) == 0;
            if (!stage)
                fail_msg("%s: merge rule %s is neither a stage nor CAPTURE",
                         m->column, m->merge);
            continue;
        }
        scored++;
        const npr_scorer *s = scorer_named(m->filler);
        if (!s)
            fail_msg("%s names scorer %s, which is not registered",
                     m->column, m->filler);
    }
    assert_true(scored >= 20);
}

/* Every scorer has a unique name, applies and finishes, and fills some
 * column of the table or a tidy file of its own. */
static void every_scorer_fills_something(void **state)
{
    (void)state;
    for (int i = 0; npr_scorers[i]; i++) {
        const npr_scorer *s = npr_scorers[i];
        assert_non_null(s->name);
        assert_true(s->applies && s->finish); /* the others are optional */
        assert_true(!s->tidy_file == !s->tidy_header);
        for (int j = i + 1; npr_scorers[j]; j++)
            assert_string_not_equal(s->name, npr_scorers[j]->name);
        int columns = 0;
        for (int k = 0; k < METRIC_COUNT; k++)
            columns += strcmp(metrics[k].merge, "CAPTURE") == 0 &&
                       strcmp(metrics[k].filler, s->name) == 0;
        if (!columns && !s->tidy_file)
            fail_msg("scorer %s fills no column and no tidy file", s->name);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_column_is_claimed),
        cmocka_unit_test(every_scorer_fills_something),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
