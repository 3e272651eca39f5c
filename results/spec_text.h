/*
 * Spec strings as runs.csv's spec column holds them (key=value tokens
 * joined by ':'), read and edited as text: what results/ needs of a spec
 * without parsing it into a cell (harness/spec.h does that), and the
 * attributes of the harness keys it names (spec_keys.h).
 */
#ifndef NPR_SPEC_TEXT_H
#define NPR_SPEC_TEXT_H

#include <stddef.h>

#include "spec_keys.h"

/* A harness key as results/ reads the spec column: the name and attribute
 * columns of its NPR_HARNESS_KEYS line. */
typedef struct npr_spec_key {
    const char *name;
    unsigned attrs;      /* npr_key_attr bits */
    const char *implied; /* NPR_ATTR_LATE: the value older builds implied */
    double tol;          /* how far a number may lie from it; else 0 */
} npr_spec_key;

/* Every harness key in NPR_HARNESS_KEYS' order (so harness/spec.h's
 * npr_key indexes it), then {NULL}. */
extern const npr_spec_key npr_spec_keys[];

/* The harness key called name, or NULL (a variant's key, or set=). */
const npr_spec_key *npr_spec_key_find(const char *name);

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

/* npr_spec_without_keys for every harness key with any of the attrs bits
 * (npr_key_attr). */
void npr_spec_without_attrs(const char *spec, unsigned attrs, char *out,
                            size_t n);

/* The spec string with key= set to value: the token replaced where it
 * stands, or appended when the spec has none. out holds n bytes; returns
 * 0, or -1 when the result does not fit. */
int npr_spec_with(const char *spec, const char *key, const char *value,
                  char *out, size_t n);

#endif
