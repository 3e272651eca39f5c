/*
 * The report's first section (report_int.h): the run directory, its
 * cells' count and what env.json says the run ran on.
 */
#include "report_int.h"

void section_run(report *rp, const report_section *sec)
{
    run *r = &rp->r;
    npr_doc *d = &rp->d;
    static const char *const keys[] = {
        "start_time",    "command_line", "shard",     "backend",
        "gl_renderer",   "gl_version",   "cpu_model", "cpu_count",
        "malloc_tuning", "build_type",   "compiler",  "git_revision",
        "git_dirty",     "binary_revision", "hostname", "os",
        "resume_time",   "resume_forced"};
    npr_doc_h(d, 1, sec->id, sec->title);
    size_t ok = 0, failed = 0;
    for (size_t i = 0; i < r->t.nrows; i++)
        is_ok(r, i) ? ok++ : failed++;
    npr_doc_text(d, "Run directory %s: %zu cell%s, %zu ok, %zu failed.", r->dir,
                 r->t.nrows, r->t.nrows == 1 ? "" : "s", ok, failed);
    if (!r->env) {
        npr_doc_text(d, "No env.json in the run directory: what the run ran on "
                        "is not known.");
        return;
    }
    static const char *const cols[] = {"env.json", "value"};
    npr_doc_table(d, "env", cols, 2);
    for (size_t k = 0; k < sizeof keys / sizeof *keys; k++) {
        char v[2048];
        npr_json_flat_value(r->env, keys[k], v, sizeof v);
        if (!v[0])
            continue; /* absent or null: resume_time for a run never resumed */
        const char *row[] = {keys[k], v};
        npr_doc_row(d, NULL, row, 2);
    }
    npr_doc_table_end(d);
}
