/*
 * Files written once appear whole or not at all: each is written under a
 * temporary name beside it, PATH.tmp.PID, and renamed over PATH only when
 * every byte reached the disk, so that a reader, a kill or a full disk
 * finds the old file, the whole new one, or none, never a part of one.
 *
 *     npr_atomic a;
 *     if (npr_atomic_open(&a, path) != 0) ... errno
 *     fprintf(a.f, ...);
 *     if (npr_atomic_close(&a) != 0) ... errno, the first failure's
 *
 * a.f keeps the errno of the first write that failed (a full disk, a file
 * size limit), so the message can name the real error even when other
 * calls came between it and the close.
 */
#ifndef NPR_ATOMIC_FILE_H
#define NPR_ATOMIC_FILE_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct npr_atomic {
    FILE *f;  /* write here, between open and close */
    int err;  /* errno of the first failed write, fsync or close; 0 */
    int fd;
    char path[4400], tmp[4440];
} npr_atomic;

/* Creates path's temporary file and a->f on it. Returns 0, or -1 with
 * errno (nothing is left behind). a must stay where it is until
 * npr_atomic_close or npr_atomic_discard, which a->f writes through. */
int npr_atomic_open(npr_atomic *a, const char *path);

/* Closes a->f and, when every write, fsync and close succeeded, renames
 * the file over path. Returns 0, or -1 with errno the first failure's:
 * the temporary file is then removed and path is as it was. */
int npr_atomic_close(npr_atomic *a);

/* Closes a->f and removes the temporary file, for a writer that gives up;
 * errno is kept. Does nothing when a->f is NULL. */
void npr_atomic_discard(npr_atomic *a);

/* Writes the n bytes at p to path whole (npr_atomic_open ... _close).
 * Returns 0, or -1 with errno. */
int npr_atomic_write(const char *path, const void *p, size_t n);

#ifdef __cplusplus
}
#endif

#endif
