/*
 * What the spec parser (spec.c) and its part about a cell's variants
 * (spec_variants.c: lines= values and variant keys) share; only they
 * include it.
 */
#ifndef NPR_SPEC_INT_H
#define NPR_SPEC_INT_H

#include <stddef.h>

#include "spec.h"

/* A line's shade= and lines= values: each kind's sweep, as given. */
typedef struct npr_line_names {
    const char *const *values[NPR_KIND_COUNT];
    int counts[NPR_KIND_COUNT];
} npr_line_names;

/* The key of each kind's values: "shade", "lines". */
extern const char *const npr_kind_key[NPR_KIND_COUNT];

/* s without its leading and trailing white space (cut in place). */
char *npr_spec_trim(char *s);

/* The index of v's parameter that the variant key `key` sets, or -1 (also
 * for v NULL): a plain key ("width") sets its parameter in every variant
 * that declares it, a qualified one ("silhouette.tree.width") only in the
 * variant it names. A u_NAME key sets v's UNIFORMS parameter, if it has
 * one (params.h). */
int npr_variant_key_param(const npr_variant *v, const char *key);

/* 1 when key sets a PATH parameter (params.h) of some variant: for the
 * parser's word on a path that a ':' or ',' cut. */
int npr_key_is_path(const char *key);

/* The variants of one shade= or lines= value into out, in slot order:
 * none, one, or for lines= up to NPR_MAX_LINE_VARIANTS. Returns their
 * count, or -1 with a message that names the value. */
int npr_value_variants(npr_variant_kind kind, const char *value,
                       const npr_variant **out, char *err, size_t errlen);

/* Checks a variant key of a spec against its line's variants: it must set
 * a parameter of one of them, a qualified key one of the variant it
 * names. Returns 0, or -1 with a message that names origin, the key, its
 * variant and parameter, and what the line's variants take. */
int npr_check_variant_key(const npr_line_names *ln, const char *key,
                          const char *origin, char *err, size_t errlen);

#endif
