/*
 * The report's first section (report_int.h): the run directory, its
 * cells' count, what env.json says the run ran on, and the shader files
 * its cells read with their hashes (env.json's shader_files).
 */
#include <stdlib.h>
#include <string.h>

#include "report_int.h"

/* env.json's shader_files as a table: one object a line (env.h). */
static void shader_files(npr_doc *d, const char *env)
{
    const char *p = strstr(env, "\"shader_files\": [");
    if (!p)
        return;
    p = strchr(p, '[') + 1;
    int any = 0;
    static const char *const cols[] = {"cell", "key", "file", "XXH3-64"};
    while ((p = strchr(p, '\n')) && strncmp(p, "\n  {", 4) == 0) {
        p++;
        size_t len = strcspn(p, "\n");
        char *obj = malloc(len + 1);
        if (!obj)
            break;
        memcpy(obj, p, len);
        obj[len] = '\0';
        char v[4][2048];
        static const char *const keys[] = {"cell", "key", "file", "hash"};
        for (int k = 0; k < 4; k++)
            npr_json_flat_value(obj, keys[k], v[k], sizeof v[k]);
        free(obj);
        if (!any) {
            npr_doc_text(d, "The shader files the cells read (their hash "
                            "as the run started):");
            npr_doc_table(d, "shader_files", cols, 4);
            any = 1;
        }
        const char *row[] = {v[0], v[1], v[2], v[3][0] ? v[3] : "unreadable"};
        npr_doc_row(d, NULL, row, 4);
        p += len;
    }
    if (any)
        npr_doc_table_end(d);
}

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
    shader_files(d, r->env);
}
