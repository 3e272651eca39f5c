/*
 * Writing JSON strings (RFC 8259), for env.json and ab.json.
 */
#ifndef NPR_JSON_H
#define NPR_JSON_H

#include <stdio.h>

/* Writes str to f as a JSON string, or null for NULL. Quote, backslash
 * and control characters are escaped; bytes that are not well-formed
 * UTF-8 are written as U+FFFD, so that the file always parses. */
void npr_json_string(FILE *f, const char *str);

#endif
