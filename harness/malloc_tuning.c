#include "malloc_tuning.h"

#include <malloc.h>
#include <stdio.h>

void npr_malloc_tune(int on, char *desc, size_t n)
{
    if (!on) {
        snprintf(desc, n, "off");
        return;
    }
    /* glibc refuses an mmap threshold above half its heap size (32 MiB on
     * 64-bit) and keeps the old one, so ask for that maximum rather than the
     * 1 GiB that reads better but does nothing. */
    long mmap_threshold = 32L << 20;
    long trim_threshold = 1L << 30;
    long top_pad = 256L << 20;
    int ok_mmap = mallopt(M_MMAP_THRESHOLD, (int)mmap_threshold);
    int ok_trim = mallopt(M_TRIM_THRESHOLD, (int)trim_threshold);
    int ok_pad = mallopt(M_TOP_PAD, (int)top_pad);
    snprintf(desc, n, "mmap_threshold=%ld%s;trim_threshold=%ld%s;top_pad=%ld%s",
             mmap_threshold, ok_mmap ? "" : "(refused)", trim_threshold,
             ok_trim ? "" : "(refused)", top_pad, ok_pad ? "" : "(refused)");
}
