/*
 * RFC 4180 CSV: fields with a comma, quote, CR or LF are quoted, quotes
 * doubled. The reader takes what the writer writes and any RFC 4180 file
 * (CR LF line ends too), and refuses what RFC 4180 does not allow: a
 * quote inside a field that does not start with one, text after a
 * closing quote.
 */
#ifndef NPR_CSV_H
#define NPR_CSV_H

#include <stdio.h>

/* Writes one row of n fields and a newline, then flushes, so a crash
 * later loses no row already written. Returns 0 or -1 (I/O error, errno
 * its own; the row is then cut off again, npr_csv_commit). */
int npr_csv_write_row(FILE *f, const char *const *fields, int n);

/* Flushes lines written to f since offset start (ftell before the
 * first). Returns 0, or -1 when that fails (a full disk): the file is then
 * cut back to start, so that it still ends with a whole line (nothing is
 * cut when start < 0, f being no file), f is usable again and errno is the
 * failure's. */
int npr_csv_commit(FILE *f, long start);

/* Where a reader is in its file, for messages that name a line. */
typedef struct npr_csv_pos {
    long line;       /* the line the next row starts on: 1 at the start */
    const char *why; /* after a malformed row: what is wrong with it */
} npr_csv_pos;

/* The why of a quoted field that the file ends inside. */
extern const char npr_csv_open_quote[];

/* Reads one row. On success returns the number of fields and sets *fields
 * to a malloc'd array of malloc'd strings (free with npr_csv_free_row).
 * Returns 0 at end of file, -1 on a malformed row (pos->why says how: a
 * quote in a field that does not start with one, text after a closing
 * quote, the file ending inside a quoted field, npr_csv_open_quote) or a
 * memory error ("out of memory"). A malformed row is read to the end of
 * its line, so the next call starts at the next one. pos->line is moved
 * past every line the row took (a quoted field may hold newlines): the
 * row began on the value it had before. */
int npr_csv_read_row_at(FILE *f, char ***fields, npr_csv_pos *pos);

/* npr_csv_read_row_at without counting lines. */
int npr_csv_read_row(FILE *f, char ***fields);
void npr_csv_free_row(char **fields, int n);

#endif
