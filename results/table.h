/*
 * A CSV file read whole into memory (runs.csv, frames.csv), with columns
 * found by header name, and the flat env.json beside it. For the commands
 * that read run directories back (report, merge).
 */
#ifndef NPR_TABLE_H
#define NPR_TABLE_H

#include <stddef.h>

typedef struct npr_table {
    char **header; /* ncols names */
    int ncols;
    char ***rows;  /* nrows rows of ncols fields each */
    size_t nrows;
} npr_table;

/* Reads the CSV file at path: a header row, then rows with as many fields
 * (blank lines are skipped).
 * Returns 0, or -1 with a message naming the file (and the row) in err;
 * *t is then empty. Free with npr_table_free. */
int npr_table_read(const char *path, npr_table *t, char *err, size_t errlen);

/* The column called name, or -1. */
int npr_table_col(const npr_table *t, const char *name);

/* Row r's field in column col, or "" when col is -1. */
const char *npr_table_get(const npr_table *t, size_t r, int col);

void npr_table_free(npr_table *t);

/* The whole of a file, NUL-terminated (malloc'd), or NULL. */
char *npr_file_slurp(const char *path);

/* The value of "key" in a flat JSON object as env.json writes it, as text:
 * a string's contents (escapes left as written, enough for comparing and
 * showing), an array of strings' items joined by spaces, a number, or ""
 * for null or absent. */
void npr_json_flat_value(const char *json, const char *key, char *out,
                         size_t n);

#endif
