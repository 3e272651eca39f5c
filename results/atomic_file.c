/* Files written whole or not at all (atomic_file.h). a->f is a stdio
 * stream over the temporary file's descriptor (fopencookie, glibc's), so
 * that the errno of the write that failed is kept rather than read at the
 * close, by when other calls may have changed it. */
#define _GNU_SOURCE
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <unistd.h>

static void note(npr_atomic *a, int e)
{
    if (!a->err)
        a->err = e ? e : EIO;
}

/* After the first failure nothing more is written: the file is lost. */
static ssize_t put(void *cookie, const char *buf, size_t n)
{
    npr_atomic *a = cookie;
    size_t done = 0;
    while (!a->err && done < n) {
        ssize_t k = write(a->fd, buf + done, n - done);
        if (k > 0)
            done += (size_t)k;
        else if (k == 0 || errno != EINTR)
            note(a, k < 0 ? errno : EIO);
    }
    return (ssize_t)done; /* short: stdio marks the stream's error */
}

/* fsync first: a later rename must not outlive the data across a crash. */
static int finish(void *cookie)
{
    npr_atomic *a = cookie;
    if (!a->err && fsync(a->fd) != 0)
        note(a, errno);
    if (close(a->fd) != 0)
        note(a, errno);
    a->fd = -1;
    errno = a->err;
    return a->err ? -1 : 0;
}

int npr_atomic_open(npr_atomic *a, const char *path)
{
    memset(a, 0, sizeof *a);
    a->fd = -1;
    if ((size_t)snprintf(a->path, sizeof a->path, "%s", path) >=
            sizeof a->path ||
        (size_t)snprintf(a->tmp, sizeof a->tmp, "%s.tmp.%ld", path,
                         (long)getpid()) >= sizeof a->tmp) {
        errno = ENAMETOOLONG;
        return -1;
    }
    /* CLOEXEC: a child (gnuplot) must not hold it open */
    a->fd = open(a->tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (a->fd < 0)
        return -1;
    a->f = fopencookie(a, "w", (cookie_io_functions_t){.write = put,
                                                         .close = finish});
    if (!a->f) {
        int e = errno;
        close(a->fd);
        unlink(a->tmp);
        errno = e;
        return -1;
    }
    return 0;
}

int npr_atomic_close(npr_atomic *a)
{
    if (fclose(a->f) != 0)
        note(a, errno);
    a->f = NULL;
    if (!a->err && rename(a->tmp, a->path) != 0)
        note(a, errno);
    if (!a->err)
        return 0;
    unlink(a->tmp);
    errno = a->err;
    return -1;
}

void npr_atomic_discard(npr_atomic *a)
{
    if (!a->f)
        return;
    int e = errno;
    note(a, ECANCELED); /* nor fsync, nor rename */
    fclose(a->f);
    a->f = NULL;
    unlink(a->tmp);
    errno = e;
}

int npr_atomic_write(const char *path, const void *p, size_t n)
{
    npr_atomic a;
    if (npr_atomic_open(&a, path) != 0)
        return -1;
    fwrite(p, 1, n, a.f);
    return npr_atomic_close(&a);
}
