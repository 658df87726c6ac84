// Tag model behaviour on hand-built address sequences, and the closed-form streaming
// estimate against an independent replay of the same pattern through the tag model
// (L1D -> L2 chain as the hardware serves L1D misses).
#include <gtest/gtest.h>

#include <algorithm>

#include "models/cache/cache_tags.h"
#include "models/cache/l2_controller.h"
#include "models/core/params.h"

namespace dm642 {
namespace {

TEST(CacheTags, L1dGeometryFromTheFactSheet) {
    const CacheGeometry g = l1d_geometry();
    EXPECT_EQ(g.sets(), 128u);  // S5: set index = address bits 12..6
    EXPECT_EQ(l2_cache_geometry(64).sets(), 128u);
    EXPECT_EQ(l2_cache_geometry(32).sets(), 64u);
    EXPECT_THROW(CacheTags(CacheGeometry{48 * 1024, 4, 128, true}), std::invalid_argument);
}

TEST(CacheTags, LruEvictsTheLeastRecentlyUsedWay) {
    CacheTags c(l1d_geometry());
    const uint64_t way_span = 128 * 64;  // same set every 8 KiB
    EXPECT_FALSE(c.access(0, false).hit);
    EXPECT_FALSE(c.access(way_span, false).hit);
    EXPECT_TRUE(c.access(0, false).hit);              // 0 becomes most recent
    EXPECT_FALSE(c.access(2 * way_span, false).hit);  // evicts way_span
    EXPECT_TRUE(c.contains(0));
    EXPECT_FALSE(c.contains(way_span));
    EXPECT_TRUE(c.access(63, false).hit);  // same line as 0
    EXPECT_EQ(c.stats().read_misses, 3u);
    EXPECT_EQ(c.stats().read_hits, 2u);
}

TEST(CacheTags, L1dDoesNotAllocateOnWriteMiss) {
    CacheTags c(l1d_geometry());
    EXPECT_FALSE(c.access(0x100, true).hit);
    EXPECT_FALSE(c.contains(0x100));
    EXPECT_FALSE(c.access(0x100, false).hit);
    EXPECT_TRUE(c.access(0x100, true).hit);
}

TEST(CacheTags, DirtyVictimIsWrittenBack) {
    CacheTags c(l2_cache_geometry(32));  // 64 sets x 4 ways x 128 B
    const uint64_t span = 64 * 128;
    EXPECT_TRUE(c.access(0, true).allocated);  // write-allocate, dirty
    for (uint64_t w = 1; w < 4; ++w)
        c.access(w * span, false);
    const CacheAccessResult r = c.access(4 * span, false);
    EXPECT_TRUE(r.writeback);
    EXPECT_EQ(r.victim_line_address, 0u);
    EXPECT_EQ(c.stats().writebacks, 1u);
}

TEST(CacheTags, AccessRangeSplitsPerLine) {
    CacheTags c(l1d_geometry());
    EXPECT_EQ(c.access_range(60, 8, false), 2u);  // lines 0 and 1
    EXPECT_EQ(c.access_range(0, 128, false), 0u);
}

// Replays the pattern: each access goes to L1; an L1 miss (and a dirty L1 victim) goes to
// the L2 tags at the L1 line address.
struct Replay {
    uint64_t l1 = 0, l2 = 0;
};
Replay replay(const CacheGeometry& g1, const CacheGeometry& g2, const StreamPattern& p) {
    CacheTags l1(g1), l2(g2);
    for (uint32_t pass = 0; pass < p.passes; ++pass) {
        for (uint64_t i = 0; i < p.count; ++i) {
            const uint64_t a = p.base + static_cast<uint64_t>(static_cast<int64_t>(i) * p.stride);
            const uint64_t first = a / g1.line_bytes;
            const uint64_t last = (a + p.access_bytes - 1) / g1.line_bytes;
            for (uint64_t line = first; line <= last; ++line) {
                const CacheAccessResult r = l1.access(line * g1.line_bytes, p.is_write);
                if (r.hit)
                    continue;
                if (r.writeback)
                    l2.access(r.victim_line_address, true);
                l2.access(line * g1.line_bytes, p.is_write);
            }
        }
    }
    return {l1.stats().misses(), l2.stats().misses()};
}

struct Case {
    const char* name;
    StreamPattern p;
    uint32_t l2_kb;
};

// Readable test names in ctest instead of a byte dump.
void PrintTo(const Case& c, std::ostream* os) {
    *os << c.name;
}

class StreamEstimate : public ::testing::TestWithParam<Case> {};

TEST_P(StreamEstimate, MatchesTagReplay) {
    const Case& c = GetParam();
    const CacheGeometry g1 = l1d_geometry();
    const CacheGeometry g2 = l2_cache_geometry(c.l2_kb);
    const Replay r = replay(g1, g2, c.p);
    const StreamMissEstimate e = estimate_stream_misses(g1, g2, c.p, true);
    EXPECT_EQ(e.l1d_misses, r.l1) << c.name;
    EXPECT_EQ(e.l2_misses, r.l2) << c.name;
}

// base, count, stride, access_bytes, passes, is_write
INSTANTIATE_TEST_SUITE_P(
    Patterns, StreamEstimate,
    ::testing::Values(
        // 8 KiB of bytes, 3 passes: fits L1, only cold misses (128 L1, 64 L2).
        Case{"dense_fits", {0x80000000, 8192, 1, 1, 3, false}, 64},
        // 20 KiB, words, 3 passes: overflows L1 (16 KiB), fits a 64 KiB L2.
        Case{"dense_l1_thrash", {0x80000000, 5120, 4, 4, 3, false}, 64},
        // 80 KiB, 2 passes: overflows both with a 64 KiB L2.
        Case{"dense_both_thrash", {0x80000000, 10240, 8, 8, 2, false}, 64},
        // Column walk, stride 8 KiB: every access in one L1 set, 3 lines > 2 ways.
        Case{"same_set_column", {0x80000000, 3, 8192, 4, 4, false}, 64},
        // Stride 4 KiB, 64 rows: L1 sets 0 and 64 get 32 lines each.
        Case{"column_4k", {0x80001000, 64, 4096, 1, 2, false}, 32},
        // Image columns of a 360-pixel-wide frame (irregular line step), 2 passes.
        Case{"stride_360", {0x80000010, 288, 360, 1, 2, false}, 64},
        // Downward dense sweep.
        Case{"dense_down", {0x80005000, 4096, -4, 4, 2, false}, 32},
        // Stride 192: line step 3, one line per access.
        Case{"stride_192", {0x80000000, 200, 192, 8, 3, false}, 32},
        // Unaligned doubles that straddle lines.
        Case{"straddle", {0x8000003C, 500, 64, 8, 2, false}, 64},
        // A write stream: L1 never allocates, L2 allocates on write.
        Case{"write_stream", {0x80000000, 4096, 8, 8, 2, true}, 32}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

TEST(StreamEstimate, WriteStreamMissesEveryAccessInL1) {
    StreamPattern p{0x80000000, 1000, 8, 8, 2, true};
    const CacheGeometry g1 = l1d_geometry();
    const CacheGeometry g2 = l2_cache_geometry(64);
    const StreamMissEstimate e = estimate_stream_misses(g1, g2, p, true);
    const Replay r = replay(g1, g2, p);
    EXPECT_EQ(e.l1d_misses, 2000u);
    EXPECT_EQ(e.l1d_misses, r.l1);
    EXPECT_EQ(e.l2_misses, r.l2);  // 8000 B = 63 L2 lines, fits: cold misses only
    EXPECT_EQ(e.l2_misses, 63u);
}

TEST(StreamEstimate, L2SramPatternHasNoL2Misses) {
    StreamPattern p{0x1000, 100000, 1, 1, 2, false};
    const StreamMissEstimate e =
        estimate_stream_misses(l1d_geometry(), l2_cache_geometry(64), p, false);
    EXPECT_EQ(e.l2_misses, 0u);
    // 100000 bytes from 0x1000: ceil(100000 / 64) = 1563 lines, all overflow L1 twice.
    EXPECT_EQ(e.lines_per_pass_l1, 1563u);
    EXPECT_EQ(e.l1d_misses, 2u * 1563u);
}

// Replays a block pattern row by row in access_bytes units through L1D -> L2.
Replay replay_block(const CacheGeometry& g1, const CacheGeometry& g2, const BlockPattern& p) {
    CacheTags l1(g1), l2(g2);
    for (uint32_t pass = 0; pass < p.passes; ++pass) {
        for (uint64_t r = 0; r < p.rows; ++r) {
            for (uint64_t x = 0; x < p.row_bytes; x += p.access_bytes) {
                const uint64_t a = p.base + r * p.pitch + x;
                const CacheAccessResult res = l1.access(a, p.is_write);
                if (res.hit)
                    continue;
                if (res.writeback)
                    l2.access(res.victim_line_address, true);
                l2.access(a / g1.line_bytes * g1.line_bytes, p.is_write);
            }
        }
    }
    return {l1.stats().misses(), l2.stats().misses()};
}

struct BlockCase {
    const char* name;
    BlockPattern p;
    uint32_t l2_kb;
};
void PrintTo(const BlockCase& c, std::ostream* os) {
    *os << c.name;
}

class BlockEstimate : public ::testing::TestWithParam<BlockCase> {};

TEST_P(BlockEstimate, MatchesTagReplay) {
    const BlockCase& c = GetParam();
    const CacheGeometry g1 = l1d_geometry();
    const CacheGeometry g2 = l2_cache_geometry(c.l2_kb);
    const Replay r = replay_block(g1, g2, c.p);
    const StreamMissEstimate e = estimate_block_misses(g1, g2, c.p, true);
    EXPECT_EQ(e.l1d_misses, r.l1) << c.name;
    EXPECT_EQ(e.l2_misses, r.l2) << c.name;
}

// base, row_bytes, rows, pitch, access_bytes, passes, is_write
INSTANTIATE_TEST_SUITE_P(
    Patterns, BlockEstimate,
    ::testing::Values(
        // A 15-row band of a 360-wide 8-bit image: 5400 B, fits L1D.
        BlockCase{"band_15_rows", {0x80000000, 360, 15, 360, 4, 4, false}, 64},
        // A 16-byte-wide window column 64 rows down a 360-wide image (lines shared by rows).
        BlockCase{"window_column", {0x80000000, 16, 64, 360, 8, 3, false}, 64},
        // A whole 360x288 frame, two passes: overflows L1D and a 64 KiB L2.
        BlockCase{"frame_twice", {0x80000000, 360, 288, 360, 8, 2, false}, 64},
        // Rows of 256 B at a 4 KiB pitch: few L1 sets used, conflict misses.
        BlockCase{"pitch_4k", {0x80000000, 256, 40, 4096, 8, 3, false}, 32},
        // Three 64-byte rows 8 KiB apart: exactly ways + 1 lines in one L1D set.
        BlockCase{"three_in_one_set", {0x80000000, 64, 3, 8192, 8, 3, false}, 64},
        // Writing a band: L1D never allocates, the L2 does.
        BlockCase{"write_band", {0x80000000, 720, 20, 720, 4, 2, true}, 32}),
    [](const ::testing::TestParamInfo<BlockCase>& info) { return std::string(info.param.name); });

TEST(StreamEstimate, StallCyclesWeighTheMisses) {
    StreamMissEstimate e;
    e.l1d_misses = 100;
    e.l2_misses = 10;
    EXPECT_DOUBLE_EQ(stream_stall_cycles(e, MissPenalties{6, 150}), 100 * 6 + 10 * 150);
}

TEST(StreamEstimate, DefaultL2MissPenaltyFromThePlatformParameters) {
    const MissPenalties p = miss_penalties_from(Config{});
    EXPECT_DOUBLE_EQ(p.l1d_miss_cycles, 6.0);
    // Per 128-byte line: CL 3 + 16 beats, a row change (tRP + tRCD = 4) every 16 lines, and
    // about 0.18 % refresh: 19.28 ECLK = 87.0 CPU cycles at 600/133 MHz, plus 8 overhead.
    const double eclk = (3 + 16 + 4.0 / 16) * (1 + 3.75 / 2075);
    EXPECT_NEAR(p.l2_miss_cycles, 8 + eclk * 600.0 / 133.0, 0.05);
}

}  // namespace
}  // namespace dm642
