// Large, sparsely or sequentially touched host buffers of the models (the SDRAM array, the
// cameras' encoded frames) on transparent huge pages where the kernel offers them on request
// (THP mode "madvise" or "always"). A first touch of fresh memory is a page fault, 10-15 us of
// CPU each on the paravirtualised VMs we measure on (tests/bench/bench_page_faults.cpp); on a
// 2 MiB page one fault covers 512 of them, so a short run no longer spends a quarter of its
// simulation faulting in the capture buffers and frames (docs/performance.md, "Ninth
// session"). The price is resident memory in 2 MiB steps, so it is for blocks of their own
// of at least half a huge page; the run's heap gets the same advice as a whole
// (back_heap_growth_with_huge_pages in host_allocator.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>

namespace dm642 {

inline constexpr size_t kHugePageBytes = size_t{2} << 20;
// From half a huge page up (an encoded camera frame is 1.08 MB), at most half the resident
// memory is padding; smaller blocks are not worth a mapping of their own.
inline constexpr size_t kHugePageMinimumBytes = kHugePageBytes / 2;

// Zero-filled memory; from kHugePageMinimumBytes up its own mapping, 2 MiB aligned, a whole
// number of huge pages long and advised for huge pages; smaller requests are ordinary
// calloc'ed blocks. Throws std::bad_alloc. Free with the same size.
void* allocate_zeroed_pages(size_t bytes);
void free_zeroed_pages(void* p, size_t bytes) noexcept;

// The first huge-page boundary at or after `address`, and the last at or before it.
constexpr uintptr_t huge_page_ceil(uintptr_t address) {
    return (address + kHugePageBytes - 1) & ~(uintptr_t{kHugePageBytes} - 1);
}
constexpr uintptr_t huge_page_floor(uintptr_t address) {
    return address & ~(uintptr_t{kHugePageBytes} - 1);
}

// Advises the whole huge pages inside [begin, end) for transparent huge pages (memory that is
// already the process's, such as the heap's top). False when the range holds no whole huge
// page or the kernel refused the advice.
bool advise_huge_pages_within(uintptr_t begin, uintptr_t end) noexcept;

// The same as a standard allocator for std::vector (zeroed memory, so a resize() to the final
// size costs no page faults until the bytes are written).
template <class T>
struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
    T* allocate(size_t n) { return static_cast<T*>(allocate_zeroed_pages(n * sizeof(T))); }
    void deallocate(T* p, size_t n) noexcept { free_zeroed_pages(p, n * sizeof(T)); }
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const noexcept {
        return true;
    }
    template <class U>
    bool operator!=(const HugePageAllocator<U>&) const noexcept {
        return false;
    }
};

}  // namespace dm642
