/*
 * Typed parameters: the harness's own keys and every variant's declared
 * parameters share one description (npr_param_def) and one parser, so that
 * `nprbench list`, error messages and the `params` column all agree.
 */
#ifndef NPR_PARAMS_H
#define NPR_PARAMS_H

#include <stddef.h>

#define NPR_PARAM_TYPES(X)                                                   \
    X(INT, "integer")                                                        \
    X(FLOAT, "number")                                                       \
    X(COLOR, "#rrggbb")                                                      \
    X(ENUM, "one of")                                                        \
    X(SIZE, "WxH")                                                           \
    X(STRING, "text")                                                        \
    X(COLOR_LIST, "none, or #rrggbb colours joined by +")                   \
    X(PATH, "a file path without ':' or ','")                                \
    X(UNIFORMS, "u_NAME=VALUE keys")                                          \
    X(FAMILY, "none, or a shading family")

typedef enum npr_param_type {
#define NPR_PARAM_TYPE_ENUM(id, what) NPR_PARAM_##id,
    NPR_PARAM_TYPES(NPR_PARAM_TYPE_ENUM)
#undef NPR_PARAM_TYPE_ENUM
    NPR_PARAM_TYPE_COUNT
} npr_param_type;

/* One parameter. Tables of these are static const and end with a NULL
 * name. `def` is the default written as in a spec. min/max bound INT,
 * FLOAT and each side of SIZE; `choices` lists ENUM values as "a|b|c". */
typedef struct npr_param_def {
    const char *name;
    npr_param_type type;
    const char *def;
    double min, max;
    const char *choices;
    const char *help;
} npr_param_def;

enum { NPR_VALUE_TEXT_MAX = 256 };

/* A parsed value: the canonical text (as written back into specs and CSV)
 * and its decoded form. */
typedef struct npr_value {
    char text[NPR_VALUE_TEXT_MAX];
    long i;       /* INT; ENUM: index into choices; SIZE: width;
                     COLOR_LIST: number of colours (0 for "none") */
    long j;       /* SIZE: height */
    double f;     /* FLOAT */
    float rgb[3]; /* COLOR, each in [0,1] */
} npr_value;

/* Parses text for def into out. Returns 0, or -1 with a message that names
 * the key, the bad value and what is allowed. */
int npr_param_parse(const npr_param_def *def, const char *text,
                    npr_value *out, char *err, size_t errlen);

/* COLOR_LIST: "none" (no colours) or #rrggbb items joined by '+', since
 * ',' already means a sweep (colors=#ff0000+#00ff00). Only the count is
 * kept in the value, so that cells stay small; a list is at most
 * NPR_COLOR_LIST_MAX colours, which is what the value's text holds. */
enum { NPR_COLOR_LIST_MAX = NPR_VALUE_TEXT_MAX / 8 };

/* Decodes a parsed COLOR_LIST value into out (room for max colours, each
 * channel in [0,1]). Returns the number of colours written: the list's
 * count, or max if that is smaller. */
int npr_param_color_list(const npr_value *v, float out[][3], int max);

/* PATH: a file's path, refused when it holds ':' or ',' (the spec
 * grammar's separators) and made absolute against the current directory
 * when it is relative, so that the cell names the same file from any
 * directory later (its text is the absolute path). Empty only as an
 * empty default (unset). Whether the file exists is not checked here:
 * that is the cell's setup's, which fails its row naming the file.
 *
 * UNIFORMS: the u_NAME=VALUE keys of a spec, gathered into one value
 * (text "u_a=1:u_b=0.2/0.4/0.6", sorted by name; "" for none), which a
 * variant that declares such a parameter takes whatever NAME is: a
 * variant made of the user's shaders, whose uniforms only the linked
 * program knows. A VALUE is one number or several joined by '/' (the
 * ',' of a vector would be a sweep), or a #rrggbb colour; its fit to
 * the uniform's type is the setup's to check. npr_param_parse takes the
 * gathered text, npr_param_uniform_set adds one key to it.
 *
 * FAMILY: "none" or the name of a shading family of algorithms/family.c
 * that is not hidden (gooch, cel, pencil). */

/* The prefix of the keys a UNIFORMS parameter takes. */
#define NPR_UNIFORM_PREFIX "u_"

/* Sets key (u_NAME) to text in v, a parsed UNIFORMS value: replaces
 * NAME's value where v has one, else inserts it in name order. Returns
 * 0, or -1 with a message naming the key and what it takes (the value
 * grammar, the name's characters, the room left). */
int npr_param_uniform_set(npr_value *v, const char *key, const char *text,
                          char *err, size_t errlen);

/* The items of a parsed UNIFORMS value, one at a time: call with *at = 0
 * first; each call writes the next item's key (u_NAME) and value text
 * and returns 1, or returns 0 after the last. */
int npr_param_uniform_next(const npr_value *v, size_t *at, char *key,
                           size_t keylen, char *val, size_t vallen);

/* The value text of key in a parsed UNIFORMS value into out; 0 when
 * found, -1 when v holds no such key. */
int npr_param_uniform_get(const npr_value *v, const char *key, char *out,
                          size_t n);

/* Decodes a uniform VALUE (numbers joined by '/', or #rrggbb as its three
 * channels in [0,1]) into out (room for max numbers). Returns how many
 * numbers it holds (3 for a colour; more than max when only the first max
 * were written), or -1 when it is neither. *is_color is set to 1 for a
 * colour. */
int npr_param_uniform_numbers(const char *text, double *out, int max,
                              int *is_color);

/* Writes "what is allowed" for def (e.g. "an integer in 1..1000000",
 * "one of camera|world|object") into buf. */
void npr_param_describe(const npr_param_def *def, char *buf, size_t n);

/* Index of name in a NULL-terminated table, or -1. */
int npr_param_find(const npr_param_def *defs, const char *name);

/* Number of entries of a NULL-terminated table. */
int npr_param_count(const npr_param_def *defs);

#endif
