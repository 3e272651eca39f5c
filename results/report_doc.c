/*
 * The report's page and summary, written side by side: every heading,
 * paragraph, table and image goes to index.html (escaped) and to
 * summary.md at once, so the two cannot disagree.
 */
#include "report_doc.h"

#include <stdarg.h>
#include <stdio.h>

static void html_esc(FILE *f, const char *s)
{
    for (; *s; s++)
        switch (*s) {
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '&': fputs("&amp;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
}

/* Markdown table cells: a bar would end the cell, a newline the row. */
static void md_esc(FILE *f, const char *s)
{
    for (; *s; s++) {
        if (*s == '|')
            fputc('\\', f);
        fputc(*s == '\n' ? ' ' : *s, f);
    }
}

void npr_doc_h(npr_doc *d, int level, const char *id, const char *title)
{
    fprintf(d->html, "<h%d id=\"%s\">", level, id);
    html_esc(d->html, title);
    fprintf(d->html, "</h%d>\n", level);
    fprintf(d->md, "\n%.*s %s\n\n", level, "####", title);
}

void npr_doc_text(npr_doc *d, const char *fmt, ...)
{
    char buf[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    fputs("<p>", d->html);
    html_esc(d->html, buf);
    fputs("</p>\n", d->html);
    fprintf(d->md, "%s\n\n", buf);
}

/* A paragraph that should not be missed. */
void npr_doc_warn(npr_doc *d, const char *text)
{
    fputs("<p class=\"warn\">", d->html);
    html_esc(d->html, text);
    fputs("</p>\n", d->html);
    fprintf(d->md, "**%s**\n\n", text);
}

void npr_doc_table(npr_doc *d, const char *cls, const char *const *cols,
                      int n)
{
    fprintf(d->html, "<div class=\"scroll\"><table class=\"%s\"><thead>"
            "<tr>", cls);
    for (int c = 0; c < n; c++) {
        fputs("<th>", d->html);
        html_esc(d->html, cols[c]);
        fputs("</th>", d->html);
    }
    fputs("</tr></thead><tbody>\n", d->html);
    fputs("|", d->md);
    for (int c = 0; c < n; c++) {
        fputc(' ', d->md);
        md_esc(d->md, cols[c]);
        fputs(" |", d->md);
    }
    fputs("\n|", d->md);
    for (int c = 0; c < n; c++)
        fputs(" --- |", d->md);
    fputc('\n', d->md);
}

/* One row; cell is the runs.csv cell number for data-cell, or NULL. */
void npr_doc_row(npr_doc *d, const char *cell, const char *const *v, int n)
{
    if (cell) {
        fputs("<tr data-cell=\"", d->html);
        html_esc(d->html, cell);
        fputs("\">", d->html);
    } else {
        fputs("<tr>", d->html);
    }
    fputs("|", d->md);
    for (int c = 0; c < n; c++) {
        fputs("<td>", d->html);
        html_esc(d->html, v[c]);
        fputs("</td>", d->html);
        fputc(' ', d->md);
        md_esc(d->md, v[c]);
        fputs(" |", d->md);
    }
    fputs("</tr>\n", d->html);
    fputc('\n', d->md);
}

void npr_doc_table_end(npr_doc *d)
{
    fputs("</tbody></table></div>\n", d->html);
    fputc('\n', d->md);
}

/* An image of the report directory (src relative to it). */
void npr_doc_img(npr_doc *d, const char *src, const char *alt)
{
    fputs("<figure><a href=\"", d->html);
    html_esc(d->html, src);
    fputs("\"><img src=\"", d->html);
    html_esc(d->html, src);
    fputs("\" alt=\"", d->html);
    html_esc(d->html, alt);
    fputs("\"></a><figcaption>", d->html);
    html_esc(d->html, alt);
    fputs("</figcaption></figure>\n", d->html);
    fprintf(d->md, "![%s](%s)\n\n", alt, src);
}

const char npr_doc_page_head[] =
    "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
    "<title>nprbench report</title>\n<style>\n"
    "body{font-family:sans-serif;margin:1.5em;max-width:110em;color:#222}\n"
    "div.scroll{overflow-x:auto;max-width:100%}\n"
    "table{border-collapse:collapse;margin:.5em 0 1.5em;font-size:.85em}\n"
    "th,td{border:1px solid #ccc;padding:.15em .4em;text-align:left;"
    "vertical-align:top}\n"
    "th{background:#eee;position:sticky;top:0}\n"
    "tbody tr:nth-child(even){background:#f8f8f8}\n"
    "table.cells td:last-child{font-size:.8em;color:#555}\n"
    "figure{display:inline-block;margin:.5em}\n"
    "figure img{max-width:100%;border:1px solid #ddd}\n"
    "figure img[src$=\".svg\"]{width:800px}\n"
    "figcaption{font-size:.85em;color:#555}\n"
    "p.warn{color:#a00}\n"
    "</style></head><body>\n";

