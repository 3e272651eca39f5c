#include "flight.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* What a flight holds, for the messages that reject one. */
#define FLIGHT_FORMAT                                                        \
    "a flight's first line is '" NPR_FLIGHT_HEADER "', then one "            \
    "'AZIMUTH ELEVATION DISTANCE' line a frame (degrees, degrees, model "  \
    "units), as the viewer records it"

int npr_pose_check(const npr_pose *p, char *err, size_t errlen)
{
    const struct {
        const char *name;
        double v, lo, hi;
    } range[] = {
        {"azimuth", p->azimuth, -NPR_POSE_AZIMUTH_MAX, NPR_POSE_AZIMUTH_MAX},
        {"elevation", p->elevation, -NPR_POSE_ELEVATION_MAX,
         NPR_POSE_ELEVATION_MAX},
        {"distance", p->distance, NPR_POSE_DISTANCE_MIN,
         NPR_POSE_DISTANCE_MAX},
    };
    for (int i = 0; i < 3; i++)
        if (!(range[i].v >= range[i].lo && range[i].v <= range[i].hi)) {
            snprintf(err, errlen, "%s %.17g is outside %g..%g",
                     range[i].name, range[i].v, range[i].lo, range[i].hi);
            return -1;
        }
    return 0;
}

int npr_flight_write(const char *path, const npr_pose *poses, size_t n,
                     char *err, size_t errlen)
{
    char msg[256];
    if (n == 0) {
        snprintf(err, errlen, "%s: no poses to write (a flight holds at "
                 "least one)", path);
        return -1;
    }
    if (n > NPR_FLIGHT_MAX_POSES) {
        snprintf(err, errlen, "%s: %zu poses, more than a flight holds "
                 "(%d)", path, n, (int)NPR_FLIGHT_MAX_POSES);
        return -1;
    }
    for (size_t i = 0; i < n; i++)
        if (npr_pose_check(&poses[i], msg, sizeof msg) != 0) {
            snprintf(err, errlen, "%s: pose %zu: %s", path, i, msg);
            return -1;
        }
    size_t tn = strlen(path) + 32;
    char *tmp = malloc(tn);
    if (!tmp) {
        snprintf(err, errlen, "%s: out of memory", path);
        return -1;
    }
    snprintf(tmp, tn, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f) {
        snprintf(err, errlen, "%s: cannot write: %s", tmp, strerror(errno));
        free(tmp);
        return -1;
    }
    int bad = fprintf(f, "%s\n", NPR_FLIGHT_HEADER) < 0;
    for (size_t i = 0; !bad && i < n; i++)
        bad = fprintf(f, "%.17g %.17g %.17g\n", poses[i].azimuth,
                      poses[i].elevation, poses[i].distance) < 0;
    int saved = errno;
    if (fclose(f) != 0 && !bad) {
        bad = 1;
        saved = errno;
    }
    if (!bad && rename(tmp, path) != 0) {
        bad = 1;
        saved = errno;
    }
    if (bad) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(saved));
        unlink(tmp);
    }
    free(tmp);
    return bad ? -1 : 0;
}

static char *trim_end(char *s)
{
    size_t n = strlen(s);
    while (n && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ' ||
                 s[n - 1] == '\t'))
        s[--n] = '\0';
    return s;
}

/* One pose line into p: three numbers and nothing after them. Returns 0,
 * or -1 with a message (without the file and line) in err. */
static int parse_pose(const char *s, npr_pose *p, char *err, size_t errlen)
{
    double v[3];
    const char *at = s;
    for (int i = 0; i < 3; i++) {
        char *end;
        errno = 0;
        v[i] = strtod(at, &end);
        if (end == at || errno == ERANGE || !isfinite(v[i]) ||
            (*end && *end != ' ' && *end != '\t')) {
            snprintf(err, errlen, "'%.60s' is not a pose: write AZIMUTH "
                     "ELEVATION DISTANCE, three numbers", s);
            return -1;
        }
        at = end;
    }
    at += strspn(at, " \t");
    if (*at) {
        snprintf(err, errlen, "'%.60s' has more than AZIMUTH ELEVATION "
                 "DISTANCE", s);
        return -1;
    }
    p->azimuth = v[0];
    p->elevation = v[1];
    p->distance = v[2];
    return npr_pose_check(p, err, errlen);
}

/* Appends p to *poses (*n of them, room for *cap). Returns 0 or -1. */
static int push_pose(npr_pose **poses, size_t *n, size_t *cap,
                     const npr_pose *p)
{
    if (*n == *cap) {
        size_t ncap = *cap ? *cap * 2 : 256;
        npr_pose *q = realloc(*poses, ncap * sizeof *q);
        if (!q)
            return -1;
        *poses = q;
        *cap = ncap;
    }
    (*poses)[(*n)++] = *p;
    return 0;
}

int npr_flight_read(const char *path, npr_pose **poses, size_t *n,
                    char *err, size_t errlen)
{
    *poses = NULL;
    *n = 0;
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: cannot read the flight: %s (%s)", path,
                 strerror(errno), FLIGHT_FORMAT);
        return -1;
    }
    char *line = NULL, msg[256];
    size_t linecap = 0, cap = 0;
    ssize_t len;
    int lineno = 0, rc = 0;
    while (rc == 0 && (len = getline(&line, &linecap, f)) >= 0) {
        lineno++;
        if ((size_t)len != strlen(line)) {
            snprintf(err, errlen, "%s:%d: the line holds a NUL byte (%s)",
                     path, lineno, FLIGHT_FORMAT);
            rc = -1;
            break;
        }
        char *s = trim_end(line);
        if (lineno == 1) {
            if (strcmp(s, NPR_FLIGHT_HEADER) != 0) {
                snprintf(err, errlen, "%s:1: not an nprbench flight (%s)",
                         path, FLIGHT_FORMAT);
                rc = -1;
            }
            continue;
        }
        s += strspn(s, " \t");
        if (!*s || *s == '#')
            continue;
        npr_pose p;
        if (parse_pose(s, &p, msg, sizeof msg) != 0) {
            snprintf(err, errlen, "%s:%d: %s (%s)", path, lineno, msg,
                     FLIGHT_FORMAT);
            rc = -1;
        } else if (*n == NPR_FLIGHT_MAX_POSES) {
            snprintf(err, errlen, "%s:%d: more than %d poses", path, lineno,
                     (int)NPR_FLIGHT_MAX_POSES);
            rc = -1;
        } else if (push_pose(poses, n, &cap, &p) != 0) {
            snprintf(err, errlen, "%s: out of memory", path);
            rc = -1;
        }
    }
    if (rc == 0 && ferror(f)) {
        snprintf(err, errlen, "%s: read error: %s", path, strerror(errno));
        rc = -1;
    }
    if (rc == 0 && lineno == 0) {
        snprintf(err, errlen, "%s: the file is empty, not a flight (%s)",
                 path, FLIGHT_FORMAT);
        rc = -1;
    }
    if (rc == 0 && *n == 0) {
        snprintf(err, errlen, "%s: the flight holds no poses (%s)", path,
                 FLIGHT_FORMAT);
        rc = -1;
    }
    free(line);
    fclose(f);
    if (rc != 0) {
        free(*poses);
        *poses = NULL;
        *n = 0;
    }
    return rc;
}

/* ---- the process-wide cache -------------------------------------------- */

typedef struct flight_entry {
    struct flight_entry *next;
    char *path;
    struct stat st; /* the file as it was read */
    npr_flight flight;
} flight_entry;

static flight_entry *flights; /* newest first */

/* Whether two stats describe the same contents, as far as stat tells. */
static int same_file(const struct stat *a, const struct stat *b)
{
    return a->st_dev == b->st_dev && a->st_ino == b->st_ino &&
           a->st_size == b->st_size &&
           a->st_mtim.tv_sec == b->st_mtim.tv_sec &&
           a->st_mtim.tv_nsec == b->st_mtim.tv_nsec;
}

const npr_flight *npr_flight_load(const char *path, char *err,
                                  size_t errlen)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        snprintf(err, errlen, "%s: cannot read the flight: %s (%s)", path,
                 strerror(errno), FLIGHT_FORMAT);
        return NULL;
    }
    for (flight_entry *e = flights; e; e = e->next)
        if (strcmp(e->path, path) == 0 && same_file(&e->st, &st))
            return &e->flight;
    flight_entry *e = calloc(1, sizeof *e);
    char *copy = strdup(path);
    npr_pose *poses = NULL;
    size_t n = 0;
    if (!e || !copy) {
        snprintf(err, errlen, "%s: out of memory", path);
    } else if (npr_flight_read(path, &poses, &n, err, errlen) == 0) {
        e->path = copy;
        e->st = st;
        e->flight.poses = poses;
        e->flight.count = n;
        e->next = flights;
        flights = e;
        return &e->flight;
    }
    free(copy);
    free(e);
    return NULL;
}
