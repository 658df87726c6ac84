// The host process's allocator policy for simulation runs. Every ranged frame allocates the
// same few hundred-kilobyte maps (filtered images, cost and disparity maps) and frees them
// again. glibc's defaults hand such blocks back to the kernel: the first ones are mmap'ed and
// unmapped one by one, and once its dynamic threshold has risen, the top of the heap is
// trimmed whenever more than twice that threshold is free. The next frame then faults every
// page in again, and on the paravirtualised VMs we run on a fault (plus the TLB shoot-down of
// the unmap) costs microseconds: 26% of the simulation's CPU time on traces/default without
// the trace (docs/performance.md, "Where it stands (fifth session: the allocator policy)").
//
// keep_freed_memory_for_reuse() keeps freed memory in the process for the next frame: blocks
// up to 32 MiB (glibc's largest mmap threshold on 64-bit) come from the heap, and the heap is
// trimmed only when 256 MiB sit free at its top. Peak RSS does not change (the same buffers
// are reused, measured), and memory still goes back to the kernel at exit. Under
// AddressSanitizer, which brings its own allocator, and with another C library it does
// nothing.
#pragma once

// Any C library header defines __GLIBC__ (through <features.h>); without one included first,
// the test below would silently compile the policy away, as it did once when main.cpp lost
// the headers it happened to include before this one.
#include <cstdlib>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#include <malloc.h>
#endif

namespace dm642 {

// True when the policy is in effect (glibc accepted both values); false under
// AddressSanitizer, with another C library, or when glibc refused a value (the defaults then
// stay, which is only slower).
inline bool keep_freed_memory_for_reuse() {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
    constexpr int kLargestHeapBlock = 32 << 20;
    constexpr int kFreeTopBeforeTrim = 256 << 20;
    const bool threshold = mallopt(M_MMAP_THRESHOLD, kLargestHeapBlock) != 0;
    const bool trim = mallopt(M_TRIM_THRESHOLD, kFreeTopBeforeTrim) != 0;
    return threshold && trim;
#else
    return false;
#endif
}

}  // namespace dm642
