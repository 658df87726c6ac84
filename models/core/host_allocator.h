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
#include <unistd.h>
#endif

#include <cstddef>
#include <cstdint>

#include "models/core/huge_pages.h"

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

// Runs `work` with glibc's default mmap threshold (128 KiB) instead of
// keep_freed_memory_for_reuse()'s, then restores the policy. A block of 128 KiB or more that
// finds no free space in the heap gets a mapping of its own, and goes back to the kernel
// when freed instead of staying in the heap. For a process that forks afterwards
// (a sweep preparing its points' inputs): a child reusing a freed block of the parent's
// heap pays a copy-on-write fault for every page it writes, where fresh memory would be
// faulted in per huge page (back_heap_growth_with_huge_pages). Blocks `work` keeps stay
// mappings of their own, which a child only reads. Under AddressSanitizer or with another C
// library it just runs `work`.
template <class Work>
void with_large_blocks_unmapped_when_freed(Work&& work) {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
    constexpr int kGlibcDefaultMmapThreshold = 128 << 10;
    struct Restore {
        ~Restore() { keep_freed_memory_for_reuse(); }
    } restore;
    mallopt(M_MMAP_THRESHOLD, kGlibcDefaultMmapThreshold);
#endif
    work();
}

// For a process that will touch tens of MiB of heap (`dm642tb run`: the kernels' maps, the
// trace): grows the heap's top by `reserve` bytes once and advises that range for
// transparent huge pages, so its first touches fault per 2 MiB instead of per 4 KiB
// (~1 350 faults of a 25-frame run, 10-15 us each on our VMs; docs/performance.md). The range
// is only reserved: resident memory grows as it is touched, in 2 MiB steps. Needs
// keep_freed_memory_for_reuse() first (its trim threshold keeps the range in the heap).
// Returns whether the advice was taken; false under AddressSanitizer, with another C
// library, or when the kernel has no transparent huge pages.
inline bool back_heap_growth_with_huge_pages(size_t reserve = size_t{128} << 20) {
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
    constexpr int kDefaultTopPad = 128 << 10;  // glibc's M_TOP_PAD default
    if (reserve > size_t{1} << 30 || mallopt(M_TOP_PAD, static_cast<int>(reserve)) == 0)
        return false;
    const auto before = reinterpret_cast<uintptr_t>(sbrk(0));
    // One allocation larger than any free space at the top makes malloc extend the heap by
    // it plus the top pad. volatile: the compiler may otherwise drop the unused pair.
    void* volatile grow = malloc(size_t{1} << 20);
    free(grow);
    const auto after = reinterpret_cast<uintptr_t>(sbrk(0));
    mallopt(M_TOP_PAD, kDefaultTopPad);
    return advise_huge_pages_within(before, after);
#else
    (void)reserve;
    return false;
#endif
}

}  // namespace dm642
