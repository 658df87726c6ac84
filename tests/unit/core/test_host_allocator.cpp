// The allocator policy of models/core/host_allocator.h. Its header comes first here, before
// any other, because the policy depends on __GLIBC__, which only a C library header defines:
// included first, a header that forgot to bring one in compiles the policy away silently.
#include "models/core/host_allocator.h"

#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "models/core/host_process.h"

namespace dm642 {
namespace {

// Writes every page of a fresh block of `bytes`, frees it, and returns the page faults that
// took.
long touch_and_free(size_t bytes) {
    const long before = static_cast<long>(process_minor_faults());
    auto* block = static_cast<char*>(std::malloc(bytes));
    if (block == nullptr)
        return -1;
    std::memset(block, 1, bytes);
    // The block escapes, so the compiler cannot drop the malloc, memset and free as unused.
    asm volatile("" : : "r"(block) : "memory");
    const long faults = static_cast<long>(process_minor_faults()) - before;
    std::free(block);
    return faults;
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kPolicyApplies = false;  // AddressSanitizer brings its own allocator
#else
constexpr bool kPolicyApplies = true;
#endif

TEST(HostAllocator, PolicyIsInEffectWithGlibc) {
    if (!kPolicyApplies)
        GTEST_SKIP() << "AddressSanitizer's allocator";
    EXPECT_TRUE(keep_freed_memory_for_reuse());
}

// What the policy is for: a frame's maps, freed and allocated again for the next frame, reuse
// the pages already faulted in instead of being unmapped and faulted again.
TEST(HostAllocator, AFreedMapIsReusedWithoutNewPageFaults) {
    if (!kPolicyApplies)
        GTEST_SKIP() << "AddressSanitizer's allocator";
    ASSERT_TRUE(keep_freed_memory_for_reuse());
    constexpr size_t kMap = 4 << 20;  // above glibc's default mmap threshold
    const long first = touch_and_free(kMap);
    const long again = touch_and_free(kMap);
    ASSERT_GT(first, 0);
    EXPECT_LT(again, first / 10) << "first " << first << " faults, again " << again;
}

// A sweep's driver prepares its points' inputs inside with_large_blocks_unmapped_when_freed:
// a block freed there must go back to the kernel (so a forked point never reuses, and copies,
// the driver's pages), and afterwards the policy must hold again. The same 4 MiB block, freed
// inside and allocated again, faults in anew; after the call a freed block is reused.
TEST(HostAllocator, BlocksFreedWhileUnmappingAreFaultedInAgainAndThePolicyReturns) {
    if (!kPolicyApplies)
        GTEST_SKIP() << "AddressSanitizer's allocator";
    ASSERT_TRUE(keep_freed_memory_for_reuse());
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
    // Earlier tests of this process may have left free space at the heap's top, which serves
    // a block before any threshold is asked; the blocks here must need new memory.
    malloc_trim(0);
#endif
    constexpr size_t kMap = 4 << 20;
    long inside_first = 0;
    long inside_again = 0;
    with_large_blocks_unmapped_when_freed([&] {
        inside_first = touch_and_free(kMap);
        inside_again = touch_and_free(kMap);
    });
    ASSERT_GT(inside_first, 0);
    EXPECT_GT(inside_again, inside_first / 2)
        << "first " << inside_first << " faults, again " << inside_again;
    // The first block after the call may find heap pages faulted in earlier; the second one
    // reuses the first's either way: a tenth of its 1 024 pages is the bound.
    const long after_first = touch_and_free(kMap);
    const long after_again = touch_and_free(kMap);
    EXPECT_LT(after_again, static_cast<long>(kMap / 4096 / 10))
        << "first " << after_first << " faults, again " << after_again;
}

// The VmFlags of the mapping that holds `address` (/proc/self/smaps), empty when not found.
std::string vm_flags_of(const void* address) {
    std::ifstream smaps("/proc/self/smaps");
    const auto at = reinterpret_cast<uintptr_t>(address);
    std::string line;
    bool inside = false;
    while (std::getline(smaps, line)) {
        uintptr_t begin = 0, end = 0;
        if (std::sscanf(line.c_str(), "%" SCNxPTR "-%" SCNxPTR, &begin, &end) == 2 &&
            line.find(':') > line.find(' ')) {
            inside = begin <= at && at < end;
            continue;
        }
        if (inside && line.rfind("VmFlags:", 0) == 0)
            return line;
    }
    return "";
}

// The heap's growth reserved by back_heap_growth_with_huge_pages() carries the huge-page
// advice ("hg" in VmFlags), and a block allocated after it lands there. (Whether the kernel
// then backs it with huge pages depends on the host: tests/bench/bench_page_faults.cpp.)
TEST(HostAllocator, HeapGrowthIsAdvisedForHugePages) {
    if (!kPolicyApplies)
        GTEST_SKIP() << "AddressSanitizer's allocator";
    ASSERT_TRUE(keep_freed_memory_for_reuse());
    if (!back_heap_growth_with_huge_pages(size_t{64} << 20))
        GTEST_SKIP() << "no transparent huge pages on this kernel";
    void* volatile block = std::malloc(size_t{8} << 20);
    ASSERT_NE(block, nullptr);
    // Its middle: the block may begin below the first 2 MiB boundary of the growth.
    const std::string flags = vm_flags_of(static_cast<char*>(block) + (size_t{4} << 20));
    std::free(block);
    EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;
}

}  // namespace
}  // namespace dm642
