/*
 * Families: the techniques variants belong to (cool-to-warm shading, cel
 * shading, pencil shading, silhouettes, ...), each declared once, in the
 * static table npr_families (algorithms/family.c), with what the results
 * judge its cells by: the variant its speed ratios are taken against, the
 * reference its accuracy is measured against, and that accuracy's measure.
 *
 * Why here, in the lowest layer: results/ (which reads runs.csv rows, and
 * they name variants), variants/, harness/ and viewer/ all read it, and
 * results/ may not include variants/. So a family lists its variants by
 * name, and that list is the one place a variant's family is declared:
 * runs.csv's shade= and lines= columns hold the same names, so results/
 * finds a row's family without variants/, and nothing needs a family
 * field in each variant (which would be a second declaration to keep
 * equal) or a name prefix (gooch.vertex is a gooch variant because the
 * gooch family lists it, not because of its first word). The table is
 * data: no GL, nothing run at start-up. tests/test_family.c walks it
 * against the registry: every registered variant is in exactly one
 * family, of its kind; each family's base and reference are registered
 * variants of that family.
 *
 * A cell of several line variants (lines=a+b) is placed by
 * results/cell_family.h from the families of its variants.
 */
#ifndef NPR_FAMILY_H
#define NPR_FAMILY_H

/* What a family's variants draw: the shade= or the lines= of a cell. */
typedef enum npr_family_kind {
    NPR_FAMILY_SHADE = 0,
    NPR_FAMILY_LINES,
    NPR_FAMILY_KIND_COUNT
} npr_family_kind;

/* The error a family's cells are judged by, lower being better, on the
 * report's trade-off plot and in runs.csv's pareto column; results/
 * evaluates it from a row (npr_runs_family_error, results/runs_metrics.h).
 * X(id, name as the report writes it, the plot's axis label) */
#define NPR_ACCURACIES(X)                                                    \
    X(NONE, "", "")                                                          \
    X(RMSE_REF, "rmse_ref", "error: rmse_ref")                               \
    X(TONE_ERR, "tone_err", "error: tone_err (against the target tone)")     \
    X(LINE_F1, "1 - line_f1", "error: 1 - line_f1")

typedef enum npr_accuracy {
#define NPR_ACCURACY_ENUM(id, name, axis) NPR_ACCURACY_##id,
    NPR_ACCURACIES(NPR_ACCURACY_ENUM)
#undef NPR_ACCURACY_ENUM
    NPR_ACCURACY_COUNT
} npr_accuracy;

/* Each accuracy's name and axis label, indexed by npr_accuracy. */
extern const char *const npr_accuracy_names[];
extern const char *const npr_accuracy_axes[];

/* What the 2004 program had of a family, for the report's re-run of its
 * results table (results/report_seed.c) and the viewer's 2004 sub-window.
 * All zero for a family it did not have. */
typedef struct npr_family_2004 {
    const char *technique; /* its row of the 2004 table; NULL: none */
    double fps;            /* that row's frame rate (Radeon 9700, bunny) */
    const char *setting;   /* key=value its cells must hold, or NULL */
    int is_base;           /* the table's ratios are to this row */
    int slider;            /* place on the shading slider, from 1; 0: off */
} npr_family_2004;

typedef struct npr_family {
    const char *name;  /* "gooch": the trade-off plot's, the report's */
    const char *title; /* for people: "cool-to-warm" */
    npr_family_kind kind;
    /* Its variants' names, NULL-terminated: the one declaration of which
     * variant belongs to which family. */
    const char *const *variants;
    /* ratio_base=auto's variant: the family's 2004 variant, against which
     * its cells' speed is given; NULL: none (set ratio_base=). */
    const char *base;
    /* The variant its accuracy is measured against (the most accurate way
     * the harness renders what the family approximates); NULL with
     * target_tone or for a family judged by nothing. */
    const char *reference;
    /* 1: judged against the target tone t = (1 + n.l) / 2 instead of a
     * reference variant (pencil; results/tone_repro.h). */
    int target_tone;
    npr_accuracy accuracy;
    /* The variant that draws the closed-form truth of the family's lines
     * on the models that have one (ref=analytic scores against it instead
     * of `reference`); NULL: none. */
    const char *truth;
    /* 1: the harness's own test variants, left out of `nprbench list`
     * and of the viewer's cycling (specs may still name them). */
    int hidden;
    /* The parameter of its variants that names, cell by cell, the family
     * a cell is judged as (shade=glsl's glsl_family=gooch: the user's own
     * shaders, whose technique only the user knows); NULL for a family
     * whose variants are its own. A cell whose parameter names a family
     * takes that family's base, reference, accuracy and plot
     * (npr_family_of_cell); one whose parameter is "none" stays in this
     * family, which has none of them. */
    const char *family_key;
    npr_family_2004 in_2004;
} npr_family;

/* The families, in the order the report's 2004 table lists them; ends
 * with an entry whose name is NULL. */
extern const npr_family npr_families[];

/* The family of that name, or NULL. */
const npr_family *npr_family_find(const char *name);

/* The family that lists the variant of that name, or NULL (no family
 * lists it: an unknown or unregistered name, or "none"). */
const npr_family *npr_family_of_variant(const char *variant);

/* Places a variant registered at run time (a plugin's, whose family
 * no table here can list) in the family of that name: from then on
 * npr_family_of_variant gives it, in this process. variant must outlive
 * the process's use of the table. Returns 0, or -1 when there is no such
 * family, the variant has a family already, or NPR_FAMILY_JOINED_MAX
 * have joined. */
enum { NPR_FAMILY_JOINED_MAX = 256 };
int npr_family_join(const char *variant, const char *family);
/* The family a cell's variant of that name is judged as, params being
 * the cell's params text as runs.csv's params column writes it
 * ("vert=...:glsl_family=gooch:..."; NULL or "" for none): the family the
 * variant's family_key names in params where it has one, else
 * npr_family_of_variant's. */
const npr_family *npr_family_of_cell(const char *variant, const char *params);

/* The family of that name that a family_key value names: "none" and an
 * unknown name give NULL. */
const npr_family *npr_family_named_by_key(const char *value);

#endif
