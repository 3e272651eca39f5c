/*
 * The report's two documents written side by side (report_doc.c): HTML for
 * the page, Markdown for summary.md. Text is passed plain; each writer
 * escapes it for its format.
 */
#ifndef NPR_REPORT_DOC_H
#define NPR_REPORT_DOC_H

#include <stdio.h>

typedef struct npr_doc {
    FILE *html, *md;
} npr_doc;

/* The page's opening, up to <body>: its inline style sheet. */
extern const char npr_doc_page_head[];

/* A heading of level 1-3; id is its HTML anchor. */
void npr_doc_h(npr_doc *d, int level, const char *id, const char *title);

/* A paragraph, printf-style (up to 4 KB). */
void npr_doc_text(npr_doc *d, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* A paragraph that should not be missed (red on the page, bold in md). */
void npr_doc_warn(npr_doc *d, const char *text);

/* Opens a table of class cls with n column headings; rows follow with
 * npr_doc_row, then npr_doc_table_end. Wide tables scroll in their box. */
void npr_doc_table(npr_doc *d, const char *cls, const char *const *cols,
                   int n);

/* One row of n fields; cell, when not NULL, becomes the row's data-cell
 * attribute (runs.csv's cell number). */
void npr_doc_row(npr_doc *d, const char *cell, const char *const *v, int n);

void npr_doc_table_end(npr_doc *d);

/* An image of the report directory (src relative to it), linked to
 * itself, with alt as its caption. */
void npr_doc_img(npr_doc *d, const char *src, const char *alt);

#endif
