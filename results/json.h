/*
 * Writing JSON strings (RFC 8259), for env.json and ab.json, reading
 * back env.json's one array of strings, and checking that a file read
 * back (env.json from another machine) is JSON.
 */
#ifndef NPR_JSON_H
#define NPR_JSON_H

#include <stdio.h>

/* Writes str to f as a JSON string, or null for NULL. Quote, backslash
 * and control characters are escaped; bytes that are not well-formed
 * UTF-8 are written as U+FFFD, so that the file always parses. */
void npr_json_string(FILE *f, const char *str);

/* How deep npr_json_check lets arrays and objects nest (env.json's go 2
 * deep): deeper is refused rather than recursed into. */
#define NPR_JSON_DEPTH_MAX 64

/* Whether text[0..len) is one JSON value (RFC 8259: UTF-8, every string,
 * number and literal well-formed), with nothing but white space around
 * it, nested at most NPR_JSON_DEPTH_MAX deep. Returns 0, or -1 with the
 * line (from 1) where it stops being JSON in *line and what is wrong there
 * in *why (a static string). */
int npr_json_check(const char *text, size_t len, long *line,
                   const char **why);

/* The array of strings "key": [...] in json (as env.json writes its
 * command_line), decoded, into *items: a NULL-terminated malloc'd array
 * of malloc'd strings. Returns their count, or -1 (*items NULL) when the
 * key is absent or its array is not one of strings. */
int npr_json_strings(const char *json, const char *key, char ***items);

#endif
