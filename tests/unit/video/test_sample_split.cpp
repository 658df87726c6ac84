// The Cb Y Cr Y demultiplexer on both of its paths against the BT.656 sample order read
// directly: group g is Cb[g] Y[2g] Cr[g] Y[2g + 1].
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "models/vport/sample_split.h"

namespace {

struct Planes {
    std::vector<uint8_t> y, cb, cr;
    explicit Planes(size_t groups)
        : y(2 * groups + 1, 0xEE), cb(groups + 1, 0xEE), cr(groups + 1, 0xEE) {}
};

// Every group count up to a whole 720-pixel line and past it, so each count of leftover
// groups after the eight-group steps is covered; the byte past the end must stay untouched.
void expect_split_reads_the_groups_in_order(dm642::SplitPath path) {
    dm642::set_split_path(path);
    std::mt19937 rng(7);
    for (size_t groups = 0; groups <= 370; ++groups) {
        std::vector<uint8_t> active(4 * groups + 32);
        for (uint8_t& b : active)
            b = static_cast<uint8_t>(rng());
        Planes p(groups);
        dm642::split_cbycry(active.data(), groups, p.y.data(), p.cb.data(), p.cr.data());
        for (size_t g = 0; g < groups; ++g) {
            ASSERT_EQ(p.cb[g], active[4 * g]) << groups << " groups, group " << g;
            ASSERT_EQ(p.y[2 * g], active[4 * g + 1]) << groups << " groups, group " << g;
            ASSERT_EQ(p.cr[g], active[4 * g + 2]) << groups << " groups, group " << g;
            ASSERT_EQ(p.y[2 * g + 1], active[4 * g + 3]) << groups << " groups, group " << g;
        }
        ASSERT_EQ(p.y[2 * groups], 0xEE) << groups << " groups";
        ASSERT_EQ(p.cb[groups], 0xEE) << groups << " groups";
        ASSERT_EQ(p.cr[groups], 0xEE) << groups << " groups";
    }
    dm642::set_split_path(dm642::SplitPath::kAuto);
}

TEST(SampleSplit, DefaultPathReadsTheGroupsInOrder) {
    expect_split_reads_the_groups_in_order(dm642::SplitPath::kAuto);
}

TEST(SampleSplit, PortablePathReadsTheGroupsInOrder) {
    expect_split_reads_the_groups_in_order(dm642::SplitPath::kPortable);
}

}  // namespace
