/*
 * glibc allocator tuning for llvmpipe: llvmpipe allocates and frees large
 * per-frame buffers, and glibc's default of returning them to the kernel
 * each frame (mmap for large blocks, trimming the heap top) turns every
 * frame into page faults: a naive GL loop drawing the bunny on llvmpipe
 * spends most of its time in them (perf), and raising the mmap and trim
 * thresholds and the top pad (mallopt, as the MALLOC_*_ environment
 * variables would) made that loop 2.5-2.8x faster on a 2-core Debian 12
 * machine. Inside this harness, which renders into an FBO, the gain is
 * far smaller (docs/benchmarking.md). Keeping the memory in the
 * process costs resident memory, so it is recorded with the results
 * (runs.csv's malloc_tuning) and can be switched off.
 */
#ifndef NPR_MALLOC_TUNING_H
#define NPR_MALLOC_TUNING_H

#include <stddef.h>

/* Applies the tuning (before any GL context exists) and describes in desc
 * what glibc accepted, e.g. "mmap_threshold=33554432,trim_threshold=...",
 * or "off" when on is 0. */
void npr_malloc_tune(int on, char *desc, size_t n);

#endif
