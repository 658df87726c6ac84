// The allocator policy of models/core/host_allocator.h. Its header comes first here, before
// any other, because the policy depends on __GLIBC__, which only a C library header defines:
// included first, a header that forgot to bring one in compiles the policy away silently.
#include "models/core/host_allocator.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <cstring>

namespace dm642 {
namespace {

long minor_faults() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_minflt;
}

// Writes every page of a fresh block of `bytes`, frees it, and returns the page faults that
// took.
long touch_and_free(size_t bytes) {
    const long before = minor_faults();
    auto* block = static_cast<char*>(std::malloc(bytes));
    if (block == nullptr)
        return -1;
    std::memset(block, 1, bytes);
    // The block escapes, so the compiler cannot drop the malloc, memset and free as unused.
    asm volatile("" : : "r"(block) : "memory");
    const long faults = minor_faults() - before;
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

}  // namespace
}  // namespace dm642
