/*
 * `nprbench ab`: the spec each binary gets holds repeat= and captures=
 * once each, set to 1 and 0, and leaves out base=, target= and
 * repeat_max= at their defaults (and only then); the real binary timed
 * against itself on one tiny cell writes compare.csv in compare's columns
 * with an interval that holds its estimate, and ab.csv with every
 * repetition in the A B, B A order; too few pairs give no interval and
 * say so; a failing cell is not compared and exits 1; bad command lines
 * exit 2 and an occupied --out 3, before anything runs. Against a binary
 * that lacks a key (a wrapper script standing in for an older build), ab
 * reads the keys from its `list keys`, leaves the key out where the cell
 * holds the implied value within the tolerance, and refuses the cell,
 * naming binary, key and value, where it does not.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ab.h"
#include "cli.h"
#include "compare.h"
#include "spec.h"
#include "stats.h"
#include "table.h"
#include "cli_test.h"
#include "tmp_test.h"

#define TINY "model=cube:shade=test.triangle:size=64x64:frames=20:warmup=2"

static char tmpdir[256];

static void path_in(char *out, size_t n, const char *name)
{
    snprintf(out, n, "%s/%s", tmpdir, name);
}

/* How many ':'-separated tokens of spec start with key=. */
static int count_key(const char *spec, const char *key)
{
    size_t k = strlen(key);
    int count = 0;
    for (const char *p = spec; *p;) {
        size_t len = strcspn(p, ":");
        count += len > k && strncmp(p, key, k) == 0 && p[k] == '=';
        p += len;
        if (*p == ':')
            p++;
    }
    return count;
}

/* The name this build gives the key of a cell's ratio base (base=, or
 * ratio_base= where it was renamed). */
static const char *base_key(void)
{
    for (const npr_param_def *d = npr_harness_params; d->name; d++)
        if (strcmp(d->name, "ratio_base") == 0)
            return d->name;
    return "base";
}

/* CELL_SPEC of the one cell spec expands to. */
static void cell_spec_of(const char *spec, char *out, size_t n)
{
    npr_cell_list l = {0};
    char err[1024];
    if (npr_spec_expand(spec, NULL, "test", &l, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(l.count, 1);
    assert_int_equal(npr_ab_cell_spec(&l.cells[0], out, n), 0);
    npr_cell_list_free(&l);
}

static void cell_spec_sets_repeat_and_captures_once(void **unused)
{
    char s[8192], v[64];
    cell_spec_of(TINY ":repeat=5:captures=7", s, sizeof s);
    assert_int_equal(count_key(s, "repeat"), 1);
    assert_int_equal(count_key(s, "captures"), 1);
    npr_spec_value(s, "repeat", v, sizeof v);
    assert_string_equal(v, "1");
    npr_spec_value(s, "captures", v, sizeof v);
    assert_string_equal(v, "0");
    /* defaults of the newer keys are left out */
    assert_int_equal(count_key(s, base_key()), 0);
    assert_int_equal(count_key(s, "target"), 0);
    assert_int_equal(count_key(s, "repeat_max"), 0);
    /* what the cell is stays: its model and frames */
    npr_spec_value(s, "model", v, sizeof v);
    assert_string_equal(v, "cube");
    npr_spec_value(s, "frames", v, sizeof v);
    assert_string_equal(v, "20");

    /* and it parses back as one cell (no key given twice) */
    npr_cell_list l = {0};
    char err[1024];
    assert_int_equal(npr_spec_expand(s, NULL, "again", &l, err, sizeof err),
                     0);
    assert_int_equal(l.count, 1);
    npr_cell_list_free(&l);

    /* repeat=auto too becomes one repetition; a target= of 3.0 is the
     * default written otherwise */
    cell_spec_of(TINY ":repeat=auto:target=3.0", s, sizeof s);
    assert_int_equal(count_key(s, "repeat"), 1);
    npr_spec_value(s, "repeat", v, sizeof v);
    assert_string_equal(v, "1");
    assert_int_equal(count_key(s, "target"), 0);
}

static void cell_spec_keeps_newer_keys_that_are_not_defaults(void **unused)
{
    char s[8192], v[64], spec[256];
    snprintf(spec, sizeof spec, TINY ":target=5:repeat_max=12:%s=gooch.pixel",
             base_key());
    cell_spec_of(spec, s, sizeof s);
    assert_int_equal(count_key(s, "target"), 1);
    assert_int_equal(count_key(s, "repeat_max"), 1);
    assert_int_equal(count_key(s, base_key()), 1);
    npr_spec_value(s, "target", v, sizeof v);
    assert_string_equal(v, "5");
    npr_spec_value(s, base_key(), v, sizeof v);
    assert_string_equal(v, "gooch.pixel");
}

/* An excerpt of `nprbench list keys` as b43fd55 prints it, help lines
 * and all, followed by a variant's parameters: the keys are the lines
 * indented by two spaces in the first section only. */
static const char old_list[] =
    "harness keys (any spec):\n"
    "  model    text; default bunny\n"
    "           a built-in model name or a mesh file path\n"
    "  repeat   an integer in 1..1000; default 3\n"
    "           repetitions of the cell\n"
    "  light    one of camera|world|object; default camera\n"
    "  capture_stride an integer in 1..10000; default 1\n"
    "  set      a model set (below); sweeps model= over its models\n"
    "\n"
    "shading (shade=) variants:\n"
    "  gooch.vertex: cool-to-warm per vertex\n"
    "    light_azimuth  a number; default 0\n";

static int key_index(const char *name)
{
    for (int k = 0; k < NPR_KEY_COUNT; k++)
        if (strcmp(npr_harness_params[k].name, name) == 0)
            return k;
    fail_msg("no key %s", name);
    return -1;
}

static void keys_are_read_from_the_list_section_only(void **unused)
{
    unsigned char known[NPR_KEY_COUNT];
    assert_int_equal(npr_ab_parse_keys(old_list, known), 0);
    int n = 0;
    for (int k = 0; k < NPR_KEY_COUNT; k++)
        n += known[k];
    assert_int_equal(n, 4); /* model, repeat, light, capture_stride */
    assert_true(known[key_index("model")]);
    assert_true(known[key_index("capture_stride")]);
    assert_false(known[key_index("light_azimuth")]);
    assert_false(known[key_index("captures")]);

    /* this build's own `list keys` names every key */
    FILE *p = popen("'" NPR_BINARY "' list keys", "r");
    assert_non_null(p);
    static char text[1 << 17];
    size_t len = fread(text, 1, sizeof text - 1, p);
    text[len] = '\0';
    assert_int_equal(pclose(p), 0);
    assert_int_equal(npr_ab_parse_keys(text, known), 0);
    for (int k = 0; k < NPR_KEY_COUNT; k++)
        if (!known[k])
            fail_msg("list keys does not name %s", npr_harness_params[k].name);
    /* and shows what ab gives older builds: the late keys' implied values */
    assert_non_null(strstr(text, "\n  light_azimuth a number in -3600..3600; "
                                 "default -75; builds before it implied "
                                 "-16.70 (within 0.01)\n"));

    /* a text without the section is not taken for an empty one */
    assert_int_equal(npr_ab_parse_keys("usage: nprbench list\n", known), -1);
}

/* The spec for a binary that knows old_list's keys and this build's
 * others except the light's direction. */
static int spec_without_light_keys(const char *spec, char *out, size_t n,
                                   char *why, size_t nwhy)
{
    unsigned char known[NPR_KEY_COUNT];
    memset(known, 1, sizeof known);
    known[key_index("light_azimuth")] = 0;
    known[key_index("light_elevation")] = 0;
    npr_cell_list l = {0};
    char err[1024];
    if (npr_spec_expand(spec, NULL, "test", &l, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(l.count, 1);
    int rc = npr_ab_binary_spec(&l.cells[0], known, NULL, "old-nprbench", out, n,
                                why, nwhy);
    npr_cell_list_free(&l);
    return rc;
}

static void a_lacking_key_is_left_out_only_at_the_implied_value(void **unused)
{
    char s[8192], why[2048];
    /* (-0.3, 0.5, 1), the light before the keys, within 0.01 degrees */
    assert_int_equal(spec_without_light_keys(TINY ":light_azimuth=-16.695:"
                                             "light_elevation=25.59", s,
                                             sizeof s, why, sizeof why),
                     0);
    assert_int_equal(count_key(s, "light_azimuth"), 0);
    assert_int_equal(count_key(s, "light_elevation"), 0);
    assert_int_equal(count_key(s, "light"), 1);
    assert_int_equal(count_key(s, "repeat"), 1);

    /* 0.02 degrees off, and the default: refused, every such key named
     * with its value */
    assert_int_equal(spec_without_light_keys(TINY ":light_azimuth=-16.72", s,
                                             sizeof s, why, sizeof why),
                     1);
    assert_non_null(strstr(why, "old-nprbench does not know"));
    assert_non_null(strstr(why, "light_azimuth=-16.72"));
    assert_non_null(strstr(why, "light_elevation=30"));
    assert_non_null(strstr(why, "implied -16.70, within 0.01"));
}

static void a_lacking_key_that_is_not_late_is_refused(void **unused)
{
    unsigned char known[NPR_KEY_COUNT];
    memset(known, 1, sizeof known);
    known[key_index("split")] = 0;
    npr_cell_list l = {0};
    char err[1024], s[8192], why[2048];
    if (npr_spec_expand(TINY, NULL, "test", &l, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(npr_ab_binary_spec(&l.cells[0], known, NULL, "old", s,
                                        sizeof s, why, sizeof why),
                     1);
    assert_non_null(strstr(why, "split=8"));
    assert_non_null(strstr(why, "not a late key"));
    /* known NULL: every key known, the spec is CELL_SPEC */
    char want[8192];
    assert_int_equal(npr_ab_binary_spec(&l.cells[0], NULL, NULL, "new", s,
                                        sizeof s, why, sizeof why),
                     0);
    assert_int_equal(npr_ab_cell_spec(&l.cells[0], want, sizeof want), 0);
    assert_string_equal(s, want);
    npr_cell_list_free(&l);
}

/* This build's `list`, less every line of silhouette.tree's threads=
 * (the parameter and its help), as an older build's would read; and
 * less width= too where drop_width. */
static char *list_without(int drop_width)
{
    FILE *p = popen("'" NPR_BINARY "' list", "r");
    assert_non_null(p);
    static char text[1 << 18];
    size_t len = fread(text, 1, sizeof text - 1, p);
    text[len] = '\0';
    assert_int_equal(pclose(p), 0);
    char *out = malloc(len + 1);
    assert_non_null(out);
    size_t used = 0;
    int in_tree = 0, skip = 0;
    for (char *l = text; *l;) {
        size_t n = strcspn(l, "\n");
        if (strncmp(l, "  ", 2) == 0 && l[2] != ' ')
            in_tree = strncmp(l + 2, "silhouette.tree:", 16) == 0;
        if (strncmp(l, "    ", 4) == 0 && l[4] != ' ')
            skip = in_tree && (strncmp(l + 4, "threads ", 8) == 0 ||
                               (drop_width && strncmp(l + 4, "width ", 6) == 0));
        else if (strncmp(l, "    ", 4) != 0)
            skip = 0;
        if (!skip) {
            memcpy(out + used, l, n);
            used += n;
            out[used++] = '\n';
        }
        l += n + (l[n] == '\n');
    }
    out[used] = '\0';
    return out;
}

static int tree_spec_for(const char *params, const char *spec, char *out,
                         size_t n, char *why, size_t nwhy)
{
    npr_cell_list l = {0};
    char err[1024];
    if (npr_spec_expand(spec, NULL, "test", &l, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(l.count, 1);
    int rc = npr_ab_binary_spec(&l.cells[0], NULL, params, "old", out, n,
                                why, nwhy);
    npr_cell_list_free(&l);
    return rc;
}

#define TREE TINY ":lines=silhouette.tree"

static void a_lacking_variant_parameter_is_left_out_at_its_late_value(
    void **unused)
{
    char s[8192], why[2048];
    /* this build's own list shows every parameter: nothing left out */
    FILE *p = popen("'" NPR_BINARY "' list", "r");
    assert_non_null(p);
    static char text[1 << 18];
    size_t len = fread(text, 1, sizeof text - 1, p);
    text[len] = '\0';
    assert_int_equal(pclose(p), 0);
    char *all = npr_ab_parse_params(text);
    assert_non_null(all);
    assert_non_null(strstr(all, "\nsilhouette.tree.threads\n"));
    assert_non_null(strstr(all, "gooch.vertex.cool\n"));
    assert_null(strstr(all, "harness")); /* not the key section */
    assert_int_equal(tree_spec_for(all, TREE, s, sizeof s, why, sizeof why),
                     0);
    assert_int_equal(count_key(s, "threads"), 1);
    free(all);

    /* an older list without threads=: the late value 1 is left out, the
     * default 2 is refused naming variant, parameter, value and implied */
    char *old = list_without(0), *known = npr_ab_parse_params(old);
    assert_non_null(known);
    assert_null(strstr(known, "silhouette.tree.threads"));
    assert_non_null(strstr(known, "silhouette.tree.width"));
    assert_int_equal(tree_spec_for(known, TREE ":threads=1", s, sizeof s,
                                   why, sizeof why),
                     0);
    assert_int_equal(count_key(s, "threads"), 0);
    assert_int_equal(count_key(s, "width"), 1);
    assert_int_equal(tree_spec_for(known, TREE, s, sizeof s, why,
                                   sizeof why),
                     1);
    assert_non_null(strstr(why, "silhouette.tree's parameter threads"));
    assert_non_null(strstr(why, "threads=2"));
    assert_non_null(strstr(why, "implied 1"));
    /* qualified in a cell of two line variants */
    assert_int_equal(tree_spec_for(known, TINY ":lines=silhouette.tree+"
                                   "silhouette.cached:silhouette.tree.threads=1",
                                   s, sizeof s, why, sizeof why),
                     0);
    assert_int_equal(count_key(s, "silhouette.tree.threads"), 0);
    assert_int_equal(count_key(s, "silhouette.tree.width"), 1);
    free(known);
    free(old);

    /* a lacking parameter with no late value is refused as such */
    old = list_without(1);
    known = npr_ab_parse_params(old);
    assert_int_equal(tree_spec_for(known, TREE ":threads=1", s, sizeof s,
                                   why, sizeof why),
                     1);
    assert_non_null(strstr(why, "parameter width (the cell's width=2"));
    assert_non_null(strstr(why, "not in the variant's late list"));
    free(known);
    free(old);

    /* a text that shows no variant's parameters is not taken for one
     * without any */
    assert_null(npr_ab_parse_params("usage: nprbench list\n"));
}

static void read_table(const char *dir, const char *file, npr_table *t)
{
    char p[700], err[1024];
    snprintf(p, sizeof p, "%s/%s", dir, file);
    if (npr_table_read(p, t, err, sizeof err) != 0)
        fail_msg("%s", err);
}

static double field_num(const npr_table *t, size_t r, const char *col)
{
    int c = npr_table_col(t, col);
    assert_true(c >= 0);
    const char *s = npr_table_get(t, r, c);
    if (!s[0])
        fail_msg("%s is empty", col);
    return strtod(s, NULL);
}

/* compare.csv's header as compare writes it. */
static void compare_header(npr_table *t)
{
    char p[600], err[1024];
    path_in(p, sizeof p, "header.csv");
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    assert_int_equal(npr_compare_write_csv(f, NULL, 0), 0);
    fclose(f);
    if (npr_table_read(p, t, err, sizeof err) != 0)
        fail_msg("%s", err);
}

static void the_binary_against_itself_in_alternating_pairs(void **unused)
{
    enum { PAIRS = 6 };
    char out[512];
    path_in(out, sizeof out, "self");
    assert_int_equal(CLI("ab", NPR_BINARY, NPR_BINARY, "-b", TINY, "--pairs",
                         "6", "--out", out),
                     NPR_EXIT_OK);

    npr_table cmp, hdr, ab;
    read_table(out, "compare.csv", &cmp);
    compare_header(&hdr);
    assert_int_equal(cmp.ncols, hdr.ncols);
    for (int i = 0; i < hdr.ncols; i++)
        assert_string_equal(cmp.header[i], hdr.header[i]);
    assert_int_equal(cmp.nrows, 1);
    double change = field_num(&cmp, 0, "change");
    double lo = field_num(&cmp, 0, "change_ci_lo");
    double hi = field_num(&cmp, 0, "change_ci_hi");
    double p = field_num(&cmp, 0, "p_value");
    assert_true(lo <= change && change <= hi);
    assert_true(p >= 0.0 && p <= 1.0);
    assert_true(field_num(&cmp, 0, "base_reps") == PAIRS);
    assert_true(field_num(&cmp, 0, "new_reps") == PAIRS);
    assert_true(field_num(&cmp, 0, "base_median_ms") > 0.0);
    const char *verdict =
        npr_table_get(&cmp, 0, npr_table_col(&cmp, "verdict"));
    int known = 0;
    for (int v = 0; v < NPR_VERDICT_COUNT; v++)
        known |= strcmp(verdict, npr_verdict_names[v]) == 0;
    assert_true(known);
    assert_string_not_equal(verdict, "not-compared");
    /* the spec each binary ran */
    const char *spec = npr_table_get(&cmp, 0, npr_table_col(&cmp, "spec"));
    assert_int_equal(count_key(spec, "repeat"), 1);
    assert_int_equal(count_key(spec, "captures"), 1);
    assert_string_equal(npr_table_get(&cmp, 0, npr_table_col(&cmp, "model")),
                        "cube");

    /* every repetition, A B in the first pair, B A in the second, ... */
    read_table(out, "ab.csv", &ab);
    assert_int_equal(ab.nrows, 2 * PAIRS);
    int c_pair = npr_table_col(&ab, "pair"), c_bin = npr_table_col(&ab,
                                                                   "binary");
    int c_order = npr_table_col(&ab, "order"), c_st = npr_table_col(&ab,
                                                                    "status");
    int c_dir = npr_table_col(&ab, "run_dir");
    assert_true(c_pair >= 0 && c_bin >= 0 && c_order >= 0 && c_st >= 0 &&
                c_dir >= 0);
    for (size_t r = 0; r < ab.nrows; r++) {
        int pair = (int)(r / 2), second = (int)(r % 2);
        const char *want = (pair % 2 == 0) != (second == 1) ? "a" : "b";
        assert_int_equal(atoi(npr_table_get(&ab, r, c_pair)), pair + 1);
        assert_int_equal(atoi(npr_table_get(&ab, r, c_order)), second + 1);
        assert_string_equal(npr_table_get(&ab, r, c_bin), want);
        assert_string_equal(npr_table_get(&ab, r, c_st), "ok");
        assert_true(field_num(&ab, r, "ms") > 0.0);
        /* each repetition is a run directory of its own, with its log */
        char p2[1200];
        snprintf(p2, sizeof p2, "%s/runs.csv", npr_table_get(&ab, r, c_dir));
        assert_int_equal(access(p2, R_OK), 0);
        snprintf(p2, sizeof p2, "%s/log.txt", npr_table_get(&ab, r, c_dir));
        assert_int_equal(access(p2, R_OK), 0);
    }

    /* both binaries named, with what their env.json says */
    char jp[600];
    snprintf(jp, sizeof jp, "%s/ab.json", out);
    char *json = npr_file_slurp(jp);
    assert_non_null(json);
    char v[512];
    npr_json_flat_value(json, "binary", v, sizeof v);
    assert_string_equal(v, NPR_BINARY);
    assert_non_null(strstr(json, "\"git_revision\""));
    assert_non_null(strstr(json, "\"build_type\": \"" NPR_BUILD_TYPE "\""));
    free(json);

    npr_table_free(&cmp);
    npr_table_free(&hdr);
    npr_table_free(&ab);
}

static void too_few_pairs_give_no_interval_and_say_so(void **unused)
{
    char out[512];
    path_in(out, sizeof out, "two");
    assert_int_equal(CLI("ab", NPR_BINARY, NPR_BINARY, "-b", TINY, "--pairs",
                         "2", "--out", out),
                     NPR_EXIT_OK);
    npr_table cmp;
    read_table(out, "compare.csv", &cmp);
    assert_int_equal(cmp.nrows, 1);
    assert_string_equal(
        npr_table_get(&cmp, 0, npr_table_col(&cmp, "change_ci_lo")), "");
    assert_string_equal(npr_table_get(&cmp, 0, npr_table_col(&cmp, "verdict")),
                        "no-change");
    char want[128];
    snprintf(want, sizeof want, "too few pairs for a 95%% interval: 2, "
             "needs %zu", npr_paired_min_n(NPR_LEVEL));
    assert_non_null(
        strstr(npr_table_get(&cmp, 0, npr_table_col(&cmp, "note")), want));
    npr_table_free(&cmp);
}

/* A cell whose repetition fails is not compared, its row says which
 * binary failed in which pair, its other pairs are skipped, the others
 * still run, and the exit status is 1. */
static void a_failing_cell_is_not_compared_and_exits_1(void **unused)
{
    char out[512];
    path_in(out, sizeof out, "fail");
    assert_int_equal(CLI("ab", NPR_BINARY, NPR_BINARY, "-b", TINY, "-b",
                         "model=/nonexistent/mesh.obj:shade=test.triangle:"
                         "size=64x64:frames=5:warmup=0",
                         "--pairs", "2", "--out", out),
                     NPR_EXIT_CELLS);
    npr_table cmp, ab;
    read_table(out, "compare.csv", &cmp);
    assert_int_equal(cmp.nrows, 2);
    int c_v = npr_table_col(&cmp, "verdict"), c_n = npr_table_col(&cmp,
                                                                  "note");
    assert_string_equal(npr_table_get(&cmp, 0, c_v), "no-change");
    assert_string_equal(npr_table_get(&cmp, 1, c_v), "not-compared");
    assert_non_null(strstr(npr_table_get(&cmp, 1, c_n), "failed in pair 1"));
    assert_non_null(strstr(npr_table_get(&cmp, 1, c_n), "/nonexistent"));
    read_table(out, "ab.csv", &ab);
    /* 2 pairs of the good cell, one repetition of the failing one */
    assert_int_equal(ab.nrows, 5);
    npr_table_free(&cmp);
    npr_table_free(&ab);
}

static void bad_command_lines_and_occupied_output_run_nothing(void **unused)
{
    char out[512], busy[512], p[600];
    path_in(out, sizeof out, "never");
    assert_int_equal(CLI("ab", "--help"), NPR_EXIT_OK);
    assert_int_equal(CLI("ab", NPR_BINARY, NPR_BINARY, "-b", TINY),
                     NPR_EXIT_USAGE); /* no --out */
    assert_int_equal(CLI("ab", NPR_BINARY, "-b", TINY, "--out", out),
                     NPR_EXIT_USAGE); /* one binary */
    assert_int_equal(CLI("ab", NPR_BINARY, NPR_BINARY, "--out", out),
                     NPR_EXIT_USAGE); /* no cells */
    assert_int_equal(CLI("ab", "/no/such/nprbench", NPR_BINARY, "-b", TINY,
                         "--out", out),
                     NPR_EXIT_USAGE);
    assert_int_equal(CLI("ab", NPR_BINARY, NPR_BINARY, "-b", TINY, "--pairs",
                         "0", "--out", out),
                     NPR_EXIT_USAGE);
    assert_int_equal(CLI("ab", NPR_BINARY, NPR_BINARY, "-b", TINY, "--seed",
                         "x", "--out", out),
                     NPR_EXIT_USAGE);
    assert_int_equal(CLI("ab", NPR_BINARY, NPR_BINARY, "-b",
                         "model=cube:shade=no.such.variant", "--out", out),
                     NPR_EXIT_USAGE);
    assert_int_equal(CLI("ab", NPR_BINARY, NPR_BINARY, "-b", TINY, "--bogus",
                         "--out", out),
                     NPR_EXIT_USAGE);
    struct stat st;
    assert_int_not_equal(stat(out, &st), 0); /* nothing was created */

    path_in(busy, sizeof busy, "busy");
    assert_int_equal(mkdir(busy, 0777), 0);
    snprintf(p, sizeof p, "%s/something", busy);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fclose(f);
    assert_int_equal(CLI("ab", NPR_BINARY, NPR_BINARY, "-b", TINY, "--out",
                         busy),
                     NPR_EXIT_OUTPUT);
    snprintf(p, sizeof p, "%s/ab.csv", busy);
    assert_int_not_equal(access(p, F_OK), 0);
}

/* A stand-in for a build from before light_elevation=: its `list` lacks
 * the key, it refuses a spec that names it as such a build does, it logs
 * the arguments of each run, and otherwise it is this build. */
static void write_old_binary(const char *path, const char *args_log)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f,
            "#!/bin/sh\n"
            "if [ \"$1\" = list ]; then\n"
            "    '%s' \"$@\" | grep -v '^  light_elevation '\n"
            "    exit 0\n"
            "fi\n"
            "echo \"$*\" >> '%s'\n"
            "case \"$*\" in *light_elevation=*)\n"
            "    echo \"nprbench: unknown key 'light_elevation'\" >&2\n"
            "    exit 2;;\n"
            "esac\n"
            "exec '%s' \"$@\"\n",
            NPR_BINARY, args_log, NPR_BINARY);
    fclose(f);
    assert_int_equal(chmod(path, 0755), 0);
}

static void against_a_binary_without_a_key(void **unused)
{
    char out[512], old[512], args[512];
    path_in(out, sizeof out, "older");
    path_in(old, sizeof old, "old-nprbench.sh");
    path_in(args, sizeof args, "old-args.txt");
    write_old_binary(old, args);
    /* cell 1 at the implied 25.59 within 0.01: runs on both; cell 2 at
     * the default 30: refused before anything runs */
    assert_int_equal(CLI("ab", old, NPR_BINARY, "-b",
                         TINY ":light_elevation=25.595", "-b", TINY,
                         "--pairs", "2", "--out", out),
                     NPR_EXIT_CELLS);
    npr_table cmp, ab;
    read_table(out, "compare.csv", &cmp);
    assert_int_equal(cmp.nrows, 2);
    int c_v = npr_table_col(&cmp, "verdict"), c_n = npr_table_col(&cmp,
                                                                  "note");
    assert_string_equal(npr_table_get(&cmp, 0, c_v), "no-change");
    assert_string_equal(npr_table_get(&cmp, 1, c_v), "not-compared");
    const char *note = npr_table_get(&cmp, 1, c_n);
    assert_non_null(strstr(note, old));
    assert_non_null(strstr(note, "light_elevation=30"));
    assert_non_null(strstr(note, "implied 25.59"));

    /* only cell 1 ran: two pairs, all ok; A never saw the key, B did */
    read_table(out, "ab.csv", &ab);
    assert_int_equal(ab.nrows, 4);
    int c_cell = npr_table_col(&ab, "cell"), c_bin = npr_table_col(&ab,
                                                                   "binary");
    for (size_t r = 0; r < ab.nrows; r++) {
        assert_string_equal(npr_table_get(&ab, r, c_cell), "1");
        assert_string_equal(npr_table_get(&ab, r, npr_table_col(&ab,
                                                                "status")),
                            "ok");
        if (strcmp(npr_table_get(&ab, r, c_bin), "b") == 0) {
            char p[1200];
            snprintf(p, sizeof p, "%s/runs.csv",
                     npr_table_get(&ab, r, npr_table_col(&ab, "run_dir")));
            char *runs = npr_file_slurp(p);
            assert_non_null(runs);
            assert_non_null(strstr(runs, "light_elevation=25.595"));
            free(runs);
        }
    }
    char *seen = npr_file_slurp(args);
    assert_non_null(seen);
    int runs = 0;
    for (const char *p = seen; (p = strstr(p, "run -b ")); p++)
        runs++;
    assert_int_equal(runs, 2);
    assert_null(strstr(seen, "light_elevation"));
    assert_non_null(strstr(seen, "light_azimuth=-75"));
    free(seen);
    npr_table_free(&cmp);
    npr_table_free(&ab);
}

static int setup(void **unused)
{
    return tmp_test_make(tmpdir, sizeof tmpdir, NPR_TEST_TMP, "ab");
}

static int teardown(void **unused)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cell_spec_sets_repeat_and_captures_once),
        cmocka_unit_test(cell_spec_keeps_newer_keys_that_are_not_defaults),
        cmocka_unit_test(the_binary_against_itself_in_alternating_pairs),
        cmocka_unit_test(too_few_pairs_give_no_interval_and_say_so),
        cmocka_unit_test(a_failing_cell_is_not_compared_and_exits_1),
        cmocka_unit_test(bad_command_lines_and_occupied_output_run_nothing),
        cmocka_unit_test(keys_are_read_from_the_list_section_only),
        cmocka_unit_test(a_lacking_key_is_left_out_only_at_the_implied_value),
        cmocka_unit_test(a_lacking_key_that_is_not_late_is_refused),
        cmocka_unit_test(
            a_lacking_variant_parameter_is_left_out_at_its_late_value),
        cmocka_unit_test(against_a_binary_without_a_key),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
