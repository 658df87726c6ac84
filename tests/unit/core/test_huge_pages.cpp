// models/core/huge_pages.h: zeroed blocks, huge-page aligned from half a huge page up, usable
// to their last byte, and a std::vector allocator over them. Whether the kernel really backs
// them with huge pages depends on the host (THP mode, fragmentation), so that is measured by
// tests/bench/bench_page_faults.cpp, not asserted here.
#include "models/core/huge_pages.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace dm642 {
namespace {

bool all_zero(const uint8_t* p, size_t n) {
    for (size_t i = 0; i < n; ++i) {
        if (p[i] != 0)
            return false;
    }
    return true;
}

TEST(HugePages, LargeBlocksAreZeroedAlignedAndWritableToTheEnd) {
    for (size_t bytes : {kHugePageMinimumBytes, size_t{1080000}, kHugePageBytes, kHugePageBytes + 1,
                         size_t{32} << 20}) {
        auto* p = static_cast<uint8_t*>(allocate_zeroed_pages(bytes));
        ASSERT_NE(p, nullptr) << bytes;
        EXPECT_EQ(reinterpret_cast<uintptr_t>(p) % kHugePageBytes, 0u) << bytes;
        EXPECT_TRUE(all_zero(p, bytes)) << bytes;
        std::memset(p, 0xA5, bytes);
        EXPECT_EQ(p[bytes - 1], 0xA5) << bytes;
        free_zeroed_pages(p, bytes);
    }
}

TEST(HugePages, SmallBlocksComeFromTheHeapZeroed) {
    for (size_t bytes : {size_t{0}, size_t{1}, size_t{4096}, kHugePageMinimumBytes - 1}) {
        auto* p = static_cast<uint8_t*>(allocate_zeroed_pages(bytes));
        ASSERT_NE(p, nullptr) << bytes;
        EXPECT_TRUE(all_zero(p, bytes)) << bytes;
        free_zeroed_pages(p, bytes);
    }
    free_zeroed_pages(nullptr, kHugePageBytes);  // a no-op, like free(nullptr)
}

// Fresh blocks of the same size come back zeroed, not with the previous block's bytes.
TEST(HugePages, AReallocatedBlockIsZeroAgain) {
    for (int round = 0; round < 3; ++round) {
        auto* p = static_cast<uint8_t*>(allocate_zeroed_pages(kHugePageBytes));
        ASSERT_TRUE(all_zero(p, kHugePageBytes)) << round;
        std::memset(p, 0xFF, kHugePageBytes);
        free_zeroed_pages(p, kHugePageBytes);
    }
}

TEST(HugePages, VectorAllocatorBehavesLikeTheStandardOne) {
    std::vector<uint8_t, HugePageAllocator<uint8_t>> v;
    v.resize(1728 * 625);  // one encoded BT.656 frame
    EXPECT_TRUE(all_zero(v.data(), v.size()));
    v[v.size() - 1] = 7;
    std::vector<uint8_t, HugePageAllocator<uint8_t>> copy = v;
    EXPECT_EQ(copy, v);
    v.resize(16);  // shrinking keeps the block; growing again reallocates and copies
    v.resize(3 * kHugePageBytes, 1);
    EXPECT_EQ(v[15], 0);
    EXPECT_EQ(v.back(), 1);
}

}  // namespace
}  // namespace dm642
