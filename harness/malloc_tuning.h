/*
 * glibc allocator tuning for llvmpipe (../shared/PERFORMANCE.md): llvmpipe
 * allocates and frees large per-frame buffers, and glibc's default of
 * returning them to the kernel each frame turns every frame into page
 * faults. Keeping the memory in the process costs resident memory, so it
 * is recorded with the results and can be switched off.
 */
#ifndef NPR_MALLOC_TUNING_H
#define NPR_MALLOC_TUNING_H

#include <stddef.h>

/* Applies the tuning (before any GL context exists) and describes in desc
 * what glibc accepted, e.g. "mmap_threshold=33554432,trim_threshold=...",
 * or "off" when on is 0. */
void npr_malloc_tune(int on, char *desc, size_t n);

#endif
