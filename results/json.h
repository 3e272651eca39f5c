/*
 * Writing JSON strings (RFC 8259), for env.json and ab.json, and reading
 * back env.json's one array of strings.
 */
#ifndef NPR_JSON_H
#define NPR_JSON_H

#include <stdio.h>

/* Writes str to f as a JSON string, or null for NULL. Quote, backslash
 * and control characters are escaped; bytes that are not well-formed
 * UTF-8 are written as U+FFFD, so that the file always parses. */
void npr_json_string(FILE *f, const char *str);

/* The array of strings "key": [...] in json (as env.json writes its
 * command_line), decoded, into *items: a NULL-terminated malloc'd array
 * of malloc'd strings. Returns their count, or -1 (*items NULL) when the
 * key is absent or its array is not one of strings. */
int npr_json_strings(const char *json, const char *key, char ***items);

#endif
