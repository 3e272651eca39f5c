/*
 * Spec strings as runs.csv's spec column holds them (key=value tokens
 * joined by ':'), read and edited as text: what results/ needs of a spec
 * without parsing it into a cell (harness/spec.h does that).
 */
#ifndef NPR_SPEC_TEXT_H
#define NPR_SPEC_TEXT_H

#include <stddef.h>

/* The value of key= in a spec string as npr_cell_spec_text writes it
 * (key=value tokens joined by ':'), or "" when the key is absent. */
void npr_spec_value(const char *spec, const char *key, char *out, size_t n);

/* The spec string without its key= token (unchanged when it has none):
 * out holds at least strlen(spec) + 1 bytes for the whole result; a token
 * that does not fit in n is left out. */
void npr_spec_without(const char *spec, const char *key, char *out,
                      size_t n);

/* npr_spec_without for each of nkeys keys at once. */
void npr_spec_without_keys(const char *spec, const char *const *keys,
                           size_t nkeys, char *out, size_t n);

/* The spec string with key= set to value: the token replaced where it
 * stands, or appended when the spec has none. out holds n bytes; returns
 * 0, or -1 when the result does not fit. */
int npr_spec_with(const char *spec, const char *key, const char *value,
                  char *out, size_t n);

#endif
