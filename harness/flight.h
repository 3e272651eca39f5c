/*
 * Flights: one camera pose a frame, recorded to a text file (the viewer
 * writes one while the user moves) that camera=flight replays frame for
 * frame.
 *
 * The file is text: a first line "# nprbench flight 1", then one line a
 * frame, "AZIMUTH ELEVATION DISTANCE": degrees about +y measured from +z,
 * degrees above the xz plane, and the eye's distance from the model's
 * centre in model units (the model fills the unit sphere), written with
 * %.17g so that they read back exactly. Other lines starting with '#' are
 * comments, and blank lines are skipped; frame i of the flight is its
 * i-th pose line.
 */
#ifndef NPR_FLIGHT_H
#define NPR_FLIGHT_H

#include <stddef.h>

/* Where the eye is: the pose camera=static takes from the azimuth=,
 * elevation= and distance= keys, and a flight takes one of a frame. */
typedef struct npr_pose {
    double azimuth, elevation, distance;
} npr_pose;

#define NPR_FLIGHT_HEADER "# nprbench flight 1"

/* The poses a view may take, the pose keys' ranges too: azimuth within ten
 * turns either way, elevation short of the poles (where the view's +y up
 * vector is undefined), distance outside the unit sphere with room for
 * the automatic near plane (distance - 1.05) in front of it. */
#define NPR_POSE_AZIMUTH_MAX 3600.0
#define NPR_POSE_ELEVATION_MAX 89.0
#define NPR_POSE_DISTANCE_MIN 1.2
#define NPR_POSE_DISTANCE_MAX 1000.0

/* The most poses a flight holds: frames='s own cap. */
enum { NPR_FLIGHT_MAX_POSES = 10000000 };

/* Checks p against the ranges above. Returns 0, or -1 with a message
 * naming the value and its range. */
int npr_pose_check(const npr_pose *p, char *err, size_t errlen);

/* Writes n poses (n > 0, each within the ranges) to path as a flight,
 * through a temporary file renamed over path, so that a reader never sees
 * half a flight. Returns 0, or -1 with a message naming the file. */
int npr_flight_write(const char *path, const npr_pose *poses, size_t n,
                     char *err, size_t errlen);

/* Reads the flight at path into *poses (malloc'd, for the caller to free)
 * and *n (at least 1). Returns 0, or -1 with a message that names the
 * file, and the line for a bad one, and says what a flight holds; *poses
 * is then NULL. */
int npr_flight_read(const char *path, npr_pose **poses, size_t *n,
                    char *err, size_t errlen);

/* A flight as cells hold it: read-only, alive until the process ends. */
typedef struct npr_flight {
    const npr_pose *poses;
    size_t count;
} npr_flight;

/* The flight at path from a process-wide cache: read at the first call
 * for a path, and again when the file has changed since (another size,
 * time or inode), in a new entry; no entry is ever freed. Returns it, or
 * NULL with npr_flight_read's message.
 *
 * Cells are plain structs copied by value, into arrays and into the
 * children forked for them, and some outlive the list that made them, so
 * a cell points at its poses rather than owning them: entries that live
 * as long as the process are valid in every copy, in every child, and
 * after any list is freed, and a suite that names one file in many cells
 * reads it once. Not thread-safe; spec expansion runs on one thread. */
const npr_flight *npr_flight_load(const char *path, char *err,
                                  size_t errlen);

#endif
