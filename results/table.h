/*
 * A CSV file read whole into memory (runs.csv, reps.csv, shards.csv) or
 * a row at a time (frames.csv), with columns found by header name, and
 * the flat env.json beside it. For the commands that read run
 * directories back (report, merge).
 */
#ifndef NPR_TABLE_H
#define NPR_TABLE_H

#include <stddef.h>
#include <stdio.h>

#include "csv.h"

typedef struct npr_table {
    char **header; /* ncols names */
    int ncols;
    char ***rows;  /* nrows rows of ncols fields each */
    size_t nrows;
    long *line;    /* the line of the file each row starts on */
} npr_table;

/* Reads the CSV file at path: a header row, then rows with as many fields
 * (blank lines are skipped). A torn last line, as a killed or full-disk
 * writer leaves it, is left out with a warning on stderr naming the file
 * and the line: one that ends without its newline (the last field may be
 * cut), with a quoted field the file ends inside (within that line), or
 * the file's last line with fewer fields than the header. A bad line
 * anywhere else is an error.
 * Returns 0, or -1 with a message naming the file and the line in err;
 * *t is then empty. Free with npr_table_free. */
int npr_table_read(const char *path, npr_table *t, char *err, size_t errlen);

/* A CSV file read a row at a time by npr_table_read's rules, for files
 * too large to hold (frames.csv). */
typedef struct npr_table_rows {
    FILE *f;
    const char *path; /* not owned */
    char **header;    /* ncols names; ncols 0 for an empty file */
    int ncols;
    npr_csv_pos pos;
    size_t nread;     /* rows returned so far */
} npr_table_rows;

/* Opens path and reads its header into s. Returns 0, 1 when there is no
 * such file, or -1; both with a message naming the file (and the line) in
 * err. Close with npr_table_rows_close, after 0 only. */
int npr_table_rows_open(npr_table_rows *s, const char *path, char *err,
                        size_t errlen);

/* The next row into *fields (s->ncols of them; free with
 * npr_csv_free_row) and the line it starts on into *line. Returns 1, 0 at
 * the end (a torn last line left out, with its warning), or -1 with a
 * message naming the file and the line in err. */
int npr_table_rows_next(npr_table_rows *s, char ***fields, long *line,
                        char *err, size_t errlen);

void npr_table_rows_close(npr_table_rows *s);

/* The column called name, or -1. */
int npr_table_col(const npr_table *t, const char *name);

/* Row r's field in column col, or "" when col is -1. */
const char *npr_table_get(const npr_table *t, size_t r, int col);

void npr_table_free(npr_table *t);

/* The whole of a file, NUL-terminated (malloc'd), or NULL; its length
 * (which a NUL inside it would hide) into *len when len is not NULL. */
char *npr_file_slurp_n(const char *path, size_t *len);
char *npr_file_slurp(const char *path);

/* The value of "key" in a flat JSON object as env.json writes it, as text:
 * a string's contents (escapes left as written, enough for comparing and
 * showing), an array of strings' items joined by spaces, a number, or ""
 * for null or absent. */
void npr_json_flat_value(const char *json, const char *key, char *out,
                         size_t n);

/* The line (from 1) of "key" in json, as npr_json_flat_value finds it, or
 * 0 when it is absent: for messages about its value. */
long npr_json_flat_line(const char *json, const char *key);

#endif
