/*
 * Every capture scorer, one line each, in the order the capture pass runs
 * them: X(name) for the const npr_scorer npr_scorer_<name> that
 * harness/score_<name>.c defines. The lines scorer comes before stability,
 * which reads the line masks it draws. No include guard.
 */
X(reference)
X(tone)
X(lines)
X(stability)
X(nan)
/* For the harness's own tests (harness/score_test.c). */
X(test_centre)
