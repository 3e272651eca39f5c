#include "csv.h"

#include <errno.h>
#include <stdio_ext.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int npr_csv_commit(FILE *f, long start)
{
    if (fflush(f) == 0 && !ferror(f))
        return 0;
    int e = errno;
    /* What reached the file may end inside a line: drop what stdio still
     * holds (__fpurge: glibc's, since no standard call discards a write
     * buffer) and cut the file back to where the lines began. */
    __fpurge(f);
    clearerr(f);
    if (start >= 0 && ftruncate(fileno(f), (off_t)start) == 0)
        fseek(f, start, SEEK_SET);
    errno = e;
    return -1;
}

int npr_csv_write_row(FILE *f, const char *const *fields, int n)
{
    long start = ftell(f);
    for (int i = 0; i < n; i++) {
        const char *s = fields[i] ? fields[i] : "";
        if (i)
            fputc(',', f);
        if (strpbrk(s, ",\"\r\n")) {
            fputc('"', f);
            for (; *s; s++) {
                if (*s == '"')
                    fputc('"', f);
                fputc(*s, f);
            }
            fputc('"', f);
        } else {
            fputs(s, f);
        }
    }
    fputc('\n', f);
    return npr_csv_commit(f, start);
}

typedef struct buf {
    char *s;
    size_t n, cap;
} buf;

static int put(buf *b, char c)
{
    if (b->n + 1 >= b->cap) {
        size_t cap = b->cap ? b->cap * 2 : 64;
        char *s = realloc(b->s, cap);
        if (!s)
            return -1;
        b->s = s;
        b->cap = cap;
    }
    b->s[b->n++] = c;
    b->s[b->n] = '\0';
    return 0;
}

/* Appends b's text to *fields as its next field; *cap: room for fields. */
static int push_field(char ***fields, int *n, int *cap, buf *b)
{
    if (*n == *cap) {
        int c = *cap ? 2 * *cap : 16;
        char **f = realloc(*fields, (size_t)c * sizeof *f);
        if (!f)
            return -1;
        *fields = f;
        *cap = c;
    }
    char *s = b->s ? b->s : strdup("");
    if (!s)
        return -1;
    (*fields)[(*n)++] = s;
    memset(b, 0, sizeof *b);
    return 0;
}

const char npr_csv_open_quote[] =
    "a quoted field is not closed before the end of the file";

int npr_csv_read_row_at(FILE *f, char ***fields, npr_csv_pos *pos)
{
    int c = fgetc(f), n = 0, cap = 0, quoted = 0, closed = 0;
    const char *why = NULL;
    buf b = {0};
    *fields = NULL;
    if (c == EOF)
        return 0;
    for (;; c = fgetc(f)) {
        if (c == '\n')
            pos->line++;
        if (quoted) {
            if (c == EOF) {
                why = npr_csv_open_quote;
                break;
            }
            if (c == '"') {
                int d = fgetc(f);
                if (d != '"') {
                    quoted = 0;
                    closed = 1;
                    ungetc(d, f);
                    continue;
                }
            }
            if (put(&b, (char)c) != 0)
                why = "out of memory";
        } else if (c == ',') {
            closed = 0;
            if (push_field(fields, &n, &cap, &b) != 0)
                why = "out of memory";
        } else if (c == '\n' || c == EOF) {
            break;
        } else if (c == '\r') {
            continue; /* CR LF reads as LF; a CR elsewhere is dropped */
        } else if (closed) {
            why = "text after a field's closing quote";
        } else if (c == '"') {
            if (b.n == 0)
                quoted = 1;
            else
                why = "a quote inside a field that does not start with one";
        } else if (put(&b, (char)c) != 0) {
            why = "out of memory";
        }
        if (why)
            break;
    }
    if (!why && push_field(fields, &n, &cap, &b) != 0)
        why = "out of memory";
    if (why) {
        /* the rest of a bad row's line is no row of its own */
        while (why != npr_csv_open_quote && c != '\n' && c != EOF)
            if ((c = fgetc(f)) == '\n')
                pos->line++;
        pos->why = why;
        free(b.s);
        npr_csv_free_row(*fields, n);
        *fields = NULL;
        return -1;
    }
    return n;
}

int npr_csv_read_row(FILE *f, char ***fields)
{
    npr_csv_pos pos = {1, NULL};
    return npr_csv_read_row_at(f, fields, &pos);
}

void npr_csv_free_row(char **fields, int n)
{
    for (int i = 0; i < n; i++)
        free(fields[i]);
    free(fields);
}
