/*
 * env.json: what a run ran on and how it was built, so that two runs'
 * numbers can be judged comparable (or not) long after the machine is
 * gone. One JSON object, written once per run directory:
 *
 *   start_time       UTC, ISO 8601 ("2024-05-01T12:34:56Z")
 *   command_line     argv as an array of strings
 *   backend, gl_vendor, gl_renderer, gl_version, malloc_tuning
 *                    as the caller passes them (null when not given)
 *   cpu_model        /proc/cpuinfo "model name" (null when absent, e.g. on
 *                    most ARM kernels)
 *   cpu_count        sysconf(_SC_NPROCESSORS_ONLN) (null if unknown)
 *   environment      {"LP_NUM_THREADS": ..., "GALLIUM_DRIVER": ...}: the
 *                    values, or null when unset
 *   build_type, compiler
 *                    of the npr library (CMAKE_BUILD_TYPE, compiler id and
 *                    version)
 *   git_revision     the commit the binary was built from (40 hex
 *                    digits), binary_revision without its "-dirty-"
 *                    part; "unknown" for a build without git
 *   binary_revision  the commit the binary was built from, compiled in
 *                    (cmake/revision.cmake): "-dirty-" and a hash of the
 *                    uncommitted diff follow it for a build of a changed
 *                    tree; "unknown" for a build without git. Both name
 *                    what was timed, whatever the source tree holds now
 *                    or wherever the binary is installed
 *   git_dirty        true when the build's tracked files had uncommitted
 *                    changes (binary_revision has "-dirty-"), false when
 *                    not, null when unknown
 *   hostname, os     gethostname; uname's sysname, release and machine
 *   shard            "i/N" for a run of shard i of N (--shard), else null
 *   cells_total      cells of the whole suite, before sharding
 *   suite_digest     16 hex digits: FNV-1a over every cell's full spec,
 *                    before sharding; shards of one suite share it, and
 *                    `nprbench merge` joins only those
 *   tone_sigma_px    the width of the Gaussian tone_err is taken through
 *                    (NPR_TONE_SIGMA_PX, results/tone_repro.h): runs of
 *                    builds with another width have other tone_err
 *   schedule         "rounds" (each round one repetition of every cell, in
 *                    a seeded order) or "sequential" (--sequential); null
 *                    when not a run
 *   schedule_seed    the seed of the rounds' orders (--interleave-seed)
 *   resumes          how many times `nprbench run --resume` continued the
 *                    run (0 for a run that ran in one go)
 *   resume_time      UTC ISO 8601 of the last resume, null if none
 *   resume_forced    what did not match env.json when a resume went ahead
 *                    with --force (every forced resume's, joined with
 *                    "; "), null when none was forced
 *   plugins          [{"path": real path, "xxh3": 16 hex digits}, ...]:
 *                    every plugin loaded (harness/plugin.h), [] for none
 *   shader_files     the files the cells' file parameters name (shade=glsl's
 *                    vert=, frag=, geom=), one object a cell and file:
 *                    {"cell": N (runs.csv's cell), "key": "vert",
 *                    "file": absolute path, "hash": XXH3-64 of its
 *                    contents as 16 hex digits when the run started, or
 *                    null when it could not be read}; [] when none
 *
 * Strings are escaped per RFC 8259; bytes that are not valid UTF-8 are
 * written as U+FFFD, so the file always parses.
 */
#ifndef NPR_ENV_H
#define NPR_ENV_H

#include <stddef.h>
#include <time.h>

/* One entry of env.json's shader_files. */
typedef struct npr_env_file {
    long cell;        /* runs.csv's cell */
    const char *key;  /* the parameter: "vert" */
    const char *path; /* as the cell holds it (absolute) */
    const char *hash; /* 16 hex digits, or NULL: unreadable */
} npr_env_file;

/* What only the caller knows. Valid when zero-initialised: a NULL string
 * is written as null, start_time NULL as the time of the call. Nothing is
 * retained or freed by npr_env_write. */
typedef struct npr_env_info {
    const char *backend; /* the backend that started, e.g. "egl-device" */
    const char *gl_vendor, *gl_renderer, *gl_version;
    int argc;
    char *const *argv; /* argc entries */
    const char *start_time; /* UTC ISO 8601, see npr_env_format_time */
    const char *malloc_tuning; /* npr_malloc_tune's description */
    const char *shard;         /* "i/N", or NULL */
    long cells_total;          /* < 0: not written */
    const char *suite_digest;  /* NULL: not written */
    const char *schedule;      /* "rounds", "sequential", or NULL */
    unsigned long schedule_seed;
    long resumes;              /* times resumed (--resume) */
    const char *resume_time;   /* the last resume's, or NULL */
    const char *resume_forced; /* see resume_forced above, or NULL */
    int plugins;               /* entries of plugin_paths and _hashes */
    const char *const *plugin_paths;
    const char *const *plugin_hashes;
    const npr_env_file *files; /* shader_files: file_count of them */
    size_t file_count;
} npr_env_info;

/* "model name : X" from /proc/cpuinfo into out (env.json's cpu_model);
 * 0 when found, -1 when not. */
int npr_env_cpu_model(char *out, size_t n);

/* The binary's own revision, as env.json's binary_revision. */
const char *npr_env_binary_revision(void);

/* Room for "YYYY-MM-DDTHH:MM:SSZ" and its NUL. */
#define NPR_ENV_TIME_LEN 21

/* Formats t as UTC ISO 8601 with a Z suffix into out. */
void npr_env_format_time(time_t t, char out[NPR_ENV_TIME_LEN]);

/* The suite digest of env.json: FNV-1a 64 over strings, each with its
 * terminating NUL. Start from NPR_ENV_DIGEST_INIT, add each string, then
 * format it as 16 lowercase hex digits into out[17]. */
#define NPR_ENV_DIGEST_INIT 0xcbf29ce484222325ull
unsigned long long npr_env_digest_add(unsigned long long h, const char *s);
void npr_env_digest_format(unsigned long long h, char out[17]);

/* Gathers the machine's details, writes env.json to path (whole or not
 * at all, atomic_file.h) and returns 0; -1 with errno set when the file
 * cannot be written. info may be NULL (as if zero-initialised). */
int npr_env_write(const char *path, const npr_env_info *info);

#endif
