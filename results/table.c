#include "table.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"

int npr_table_rows_open(npr_table_rows *s, const char *path, char *err,
                        size_t errlen)
{
    memset(s, 0, sizeof *s);
    s->path = path;
    s->pos.line = 1;
    if (!(s->f = fopen(path, "rb"))) {
        int e = errno;
        snprintf(err, errlen, "%s: %s", path, strerror(e));
        return e == ENOENT ? 1 : -1;
    }
    int n = npr_csv_read_row_at(s->f, &s->header, &s->pos);
    if (n < 0) {
        snprintf(err, errlen, "%s: line 1: the header is malformed: %s",
                 path, s->pos.why);
        fclose(s->f);
        return -1;
    }
    s->ncols = n;
    return 0;
}

int npr_table_rows_next(npr_table_rows *s, char ***fields, long *line,
                        char *err, size_t errlen)
{
    for (;;) {
        *line = s->pos.line;
        int n = s->ncols ? npr_csv_read_row_at(s->f, fields, &s->pos) : 0;
        if (n == 0)
            return 0;
        if (n == 1 && s->ncols > 1 && (*fields)[0][0] == '\0') {
            npr_csv_free_row(*fields, n); /* a blank line */
            continue;
        }
        if (n == s->ncols && !feof(s->f)) {
            s->nread++;
            return 1;
        }
        /* A torn last line, as a killed or full-disk writer leaves it: one
         * that ends without its newline (the read met EOF), or the file's
         * last line with too few fields. It is left out with a warning, so
         * that the whole rows before it stay readable. A quote the file
         * ends inside tears only its own line: one that takes in the lines
         * after it is a stray quote, as is any other malformed line. */
        int last = feof(s->f) != 0;
        if (!last && n > 0 && n < s->ncols) {
            int c = fgetc(s->f);
            last = c == EOF;
            if (c != EOF)
                ungetc(c, s->f);
        }
        const char *torn = NULL;
        if (last && n == s->ncols)
            torn = "no newline at its end";
        else if (last && n > 0 && n < s->ncols)
            torn = "fewer fields than the header";
        else if (last && n < 0 && s->pos.why == npr_csv_open_quote &&
                 s->pos.line == *line)
            torn = "a quote left open";
        if (n > 0)
            npr_csv_free_row(*fields, n);
        *fields = NULL;
        if (torn) {
            fprintf(stderr, "nprbench: %s: line %ld, the last, is cut "
                    "short (%s): left out; the %zu rows before it are "
                    "read\n", s->path, *line, torn, s->nread);
            return 0;
        }
        if (n < 0)
            snprintf(err, errlen, "%s: line %ld: %s", s->path, *line,
                     s->pos.why);
        else
            snprintf(err, errlen, "%s: line %ld: %d field%s, but the "
                     "header has %d", s->path, *line, n, n == 1 ? "" : "s",
                     s->ncols);
        return -1;
    }
}

void npr_table_rows_close(npr_table_rows *s)
{
    if (s->header)
        npr_csv_free_row(s->header, s->ncols);
    if (s->f)
        fclose(s->f);
    memset(s, 0, sizeof *s);
}

int npr_table_read(const char *path, npr_table *t, char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    npr_table_rows s;
    if (npr_table_rows_open(&s, path, err, errlen) != 0)
        return -1;
    if (s.ncols == 0) {
        snprintf(err, errlen, "%s: line 1: no header row (the file is "
                 "empty)", path);
        npr_table_rows_close(&s);
        return -1;
    }
    size_t cap = 0;
    int rc;
    char **fields;
    long line;
    while ((rc = npr_table_rows_next(&s, &fields, &line, err, errlen)) > 0) {
        if (t->nrows == cap) {
            size_t c = cap ? 2 * cap : 256;
            char ***g = realloc(t->rows, c * sizeof *g);
            if (g)
                t->rows = g;
            long *l = g ? realloc(t->line, c * sizeof *l) : NULL;
            if (!l) {
                npr_csv_free_row(fields, s.ncols);
                snprintf(err, errlen, "%s: line %ld: out of memory", path,
                         line);
                rc = -1;
                break;
            }
            t->line = l;
            cap = c;
        }
        t->line[t->nrows] = line;
        t->rows[t->nrows++] = fields;
    }
    /* the header is the table's now */
    t->header = s.header;
    t->ncols = s.ncols;
    s.header = NULL;
    npr_table_rows_close(&s);
    if (rc < 0) {
        npr_table_free(t);
        return -1;
    }
    return 0;
}

int npr_table_col(const npr_table *t, const char *name)
{
    for (int i = 0; i < t->ncols; i++)
        if (strcmp(t->header[i], name) == 0)
            return i;
    return -1;
}

const char *npr_table_get(const npr_table *t, size_t r, int col)
{
    return col < 0 ? "" : t->rows[r][col];
}

void npr_table_free(npr_table *t)
{
    for (size_t r = 0; r < t->nrows; r++)
        npr_csv_free_row(t->rows[r], t->ncols);
    free(t->rows);
    free(t->line);
    if (t->header)
        npr_csv_free_row(t->header, t->ncols);
    memset(t, 0, sizeof *t);
}

char *npr_file_slurp(const char *path)
{
    return npr_file_slurp_n(path, NULL);
}

char *npr_file_slurp_n(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0;
    char *s = malloc(cap);
    for (size_t r; s && (r = fread(s + n, 1, cap - n - 1, f)) > 0;) {
        n += r;
        if (n + 1 == cap) {
            char *t = realloc(s, cap *= 2);
            if (!t)
                free(s);
            s = t;
        }
    }
    fclose(f);
    if (s)
        s[n] = '\0';
    if (len)
        *len = n;
    return s;
}

/* Where "key": is in json, or NULL. */
static const char *flat_key(const char *json, const char *key, size_t *len)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    *len = strlen(pat);
    return json ? strstr(json, pat) : NULL;
}

long npr_json_flat_line(const char *json, const char *key)
{
    size_t len;
    const char *at = flat_key(json, key, &len);
    long line = 1;
    for (const char *p = json; at && p < at; p++)
        line += *p == '\n';
    return at ? line : 0;
}

void npr_json_flat_value(const char *json, const char *key, char *out,
                         size_t n)
{
    size_t len;
    const char *p = flat_key(json, key, &len);
    out[0] = '\0';
    if (!p)
        return;
    p += len;
    if (*p == '[') { /* an array of strings: its items, space-separated */
        size_t i = 0;
        int in_str = 0;
        for (p++; *p && (in_str || *p != ']') && i + 1 < n; p++) {
            if (*p == '"')
                in_str = !in_str;
            else if (in_str && *p == '\\' && p[1])
                out[i++] = *++p;
            else if (in_str)
                out[i++] = *p;
            else if (*p == ',')
                out[i++] = ' ';
        }
        out[i] = '\0';
    } else if (*p == '"') {
        size_t i = 0;
        for (p++; *p && *p != '"' && i + 1 < n; p++) {
            if (*p == '\\' && p[1])
                out[i++] = *p++;
            if (i + 1 < n)
                out[i++] = *p;
        }
        out[i] = '\0';
    } else if (strncmp(p, "null", 4) != 0) {
        size_t end = strcspn(p, ",\n}");
        snprintf(out, n, "%.*s", (int)end, p);
    }
}
