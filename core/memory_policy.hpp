// Process-wide memory settings, chosen once by a program's main (the CLI's, a benchmark's)
// and never by a library: how freed memory is kept for what the process allocates next.
#pragma once

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace magnav {

// Memory a process frees stays in it for what it allocates next, instead of going back to
// the kernel: blocks up to 32 MB come from the heap and are reused there, so a process that
// simulates run after run does not fault in its buffers afresh for every run.
inline void keep_freed_memory_for_reuse() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

// For a command that works through a few big buffers one after another (analyze of a long
// log): as above, and one heap for all threads, so that a buffer one thread frees (the
// parsed second half, a log's spent columns) is reused by the next one another allocates
// instead of a fresh one being zeroed.
inline void reuse_freed_memory_for_big_buffers() {
  keep_freed_memory_for_reuse();
#ifdef __GLIBC__
  mallopt(M_ARENA_MAX, 1);
#endif
}

}  // namespace magnav
