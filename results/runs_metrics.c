#include "runs_metrics.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

void npr_runs_metrics_format(const npr_runs_metrics *m,
                             char text[][NPR_RUNS_METRIC_TEXT],
                             const char *v[])
{
#define NPR_RUNS_METRIC_FORMAT(col, type, fmt, when, merge, fields)          \
    if (m->has_##col) {                                                      \
        snprintf(text[NPR_RUNS_COL_##col], NPR_RUNS_METRIC_TEXT, fmt,        \
                 m->col);                                                    \
        v[NPR_RUNS_COL_##col] = text[NPR_RUNS_COL_##col];                    \
    }
    NPR_RUNS_METRICS(NPR_RUNS_METRIC_FORMAT)
#undef NPR_RUNS_METRIC_FORMAT
}

static int parse_D(const char *s, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    return end != s && *end == '\0' ? 0 : -1;
}

static int parse_L(const char *s, long *out)
{
    char *end;
    errno = 0;
    *out = strtol(s, &end, 10);
    return end != s && *end == '\0' && errno == 0 ? 0 : -1;
}

static int parse_Z(const char *s, size_t *out)
{
    char *end;
    errno = 0;
    unsigned long long u = strtoull(s, &end, 10);
    *out = (size_t)u;
    return end != s && *end == '\0' && errno == 0 && s[0] != '-' ? 0 : -1;
}

int npr_runs_metrics_parse(const char *const field[], npr_runs_metrics *m,
                           npr_runs_column *bad)
{
#define NPR_RUNS_METRIC_PARSE(col, type, fmt, when, merge, fields)           \
    {                                                                        \
        const char *s = field[NPR_RUNS_COL_##col];                           \
        m->col = 0;                                                          \
        m->has_##col = s && s[0];                                            \
        if (m->has_##col && parse_##type(s, &m->col) != 0) {                 \
            m->has_##col = 0;                                                \
            if (bad)                                                         \
                *bad = NPR_RUNS_COL_##col;                                   \
            return -1;                                                       \
        }                                                                    \
    }
    NPR_RUNS_METRICS(NPR_RUNS_METRIC_PARSE)
#undef NPR_RUNS_METRIC_PARSE
    return 0;
}
