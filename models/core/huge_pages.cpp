#include "models/core/huge_pages.h"

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>

namespace dm642 {

namespace {

// Mapped sizes are rounded to whole huge pages, so the mapping starts and ends on a 2 MiB
// boundary once the over-allocation for the alignment is trimmed.
size_t mapped_bytes(size_t bytes) {
    return (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
}

}  // namespace

void* allocate_zeroed_pages(size_t bytes) {
    if (bytes < kHugePageMinimumBytes) {
        void* p = std::calloc(bytes == 0 ? 1 : bytes, 1);
        if (p == nullptr)
            throw std::bad_alloc();
        return p;
    }
    const size_t size = mapped_bytes(bytes);
    void* raw = mmap(nullptr, size + kHugePageBytes, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED)
        throw std::bad_alloc();
    const auto base = reinterpret_cast<uintptr_t>(raw);
    const uintptr_t aligned = huge_page_ceil(base);
    if (aligned > base)
        munmap(raw, aligned - base);
    // What is left of the extra huge page after the aligned block.
    const uintptr_t tail = base + kHugePageBytes - aligned;
    if (tail > 0)
        munmap(reinterpret_cast<void*>(aligned + size), tail);
    // Advice only: with THP off the memory is ordinary pages, still zeroed.
    madvise(reinterpret_cast<void*>(aligned), size, MADV_HUGEPAGE);
    return reinterpret_cast<void*>(aligned);
}

bool advise_huge_pages_within(uintptr_t begin, uintptr_t end) noexcept {
    const uintptr_t first = huge_page_ceil(begin);
    const uintptr_t last = huge_page_floor(end);
    return last > first &&
           madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE) == 0;
}

void free_zeroed_pages(void* p, size_t bytes) noexcept {
    if (p == nullptr)
        return;
    if (bytes < kHugePageMinimumBytes) {
        std::free(p);
        return;
    }
    munmap(p, mapped_bytes(bytes));
}

}  // namespace dm642
