/*
 * Folders the harness writes into: run directories, ab's repetitions,
 * saved frames, the mesh cache.
 */
#ifndef NPR_FS_H
#define NPR_FS_H

/* Creates the folder path and every missing folder above it, as mkdir -p
 * does (mode 0777 less the umask); one that exists already is no error.
 * Returns 0, or -1 with errno set (ENAMETOOLONG for a path of PATH_MAX
 * bytes or more, which is never created in part). */
int npr_mkdir_p(const char *path);

#endif
