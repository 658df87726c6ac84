// The report's FIFO-fill log (tb/run/figures.h): peaks per bin, and a bounded number of bins
// however long the run.
#include <gtest/gtest.h>

#include <algorithm>
#include <systemc>

#include "tb/run/figures.h"

namespace dm642 {
namespace {

sc_core::sc_time at_ms(double ms) {
    return sc_core::sc_time(ms, sc_core::SC_MS);
}

// VP0's Y FIFO alone (attach() would need a board).
class FillLogWithOneSeries : public ::testing::Test {
protected:
    FillLogWithOneSeries() { log.add_series(0, 0, 2560); }
    FifoFillLog log;
};

TEST_F(FillLogWithOneSeries, KeepsThePeakOfEachBin) {
    log.record(0, 0, at_ms(0.1), 100);
    log.record(0, 0, at_ms(0.4), 300);
    log.record(0, 0, at_ms(0.45), 200);
    log.record(0, 0, at_ms(1.2), 50);
    const FifoFillLog::Series& s = log.series()[0];
    EXPECT_DOUBLE_EQ(log.bin_ms(), 0.5);
    ASSERT_EQ(s.peak.size(), 3u);
    EXPECT_EQ(s.peak[0], 300u);
    EXPECT_EQ(s.peak[1], FifoFillLog::kNoSample);
    EXPECT_EQ(s.peak[2], 50u);
    EXPECT_EQ(s.reads, 4u);
}

TEST_F(FillLogWithOneSeries, MergesBinsInsteadOfGrowingPastTheBound) {
    // One sample per first-width bin over three times the bound's span: the bins merge twice
    // (0.5 -> 1 -> 2 ms), each merged bin keeps the highest of its samples, and the empty
    // stretch stays empty.
    const double span_ms = FifoFillLog::kFirstBinMs * FifoFillLog::kMaxBins;
    for (size_t i = 0; i < 3 * FifoFillLog::kMaxBins; ++i) {
        const double t = (static_cast<double>(i) + 0.5) * FifoFillLog::kFirstBinMs;
        if (t > span_ms && t < span_ms + 10.0)
            continue;  // 10 ms without a read
        log.record(0, 0, at_ms(t), static_cast<uint32_t>(i % 7));
    }
    const FifoFillLog::Series& s = log.series()[0];
    EXPECT_DOUBLE_EQ(log.bin_ms(), 4 * FifoFillLog::kFirstBinMs);
    EXPECT_LE(s.peak.size(), FifoFillLog::kMaxBins);
    EXPECT_EQ(s.peak.size(), 3 * FifoFillLog::kMaxBins / 4);
    // Bin k covers first-width bins 4k..4k+3, whose levels are (4k..4k+3) mod 7.
    for (size_t k : {size_t{0}, size_t{1}, size_t{5}, s.peak.size() - 1}) {
        uint32_t want = 0;
        for (size_t i = 4 * k; i < 4 * k + 4; ++i)
            want = std::max(want, static_cast<uint32_t>(i % 7));
        EXPECT_EQ(s.peak[k], want) << "bin " << k;
    }
    const size_t gap_bin = static_cast<size_t>((span_ms + 5.0) / log.bin_ms());
    EXPECT_EQ(s.peak[gap_bin], FifoFillLog::kNoSample);
}

}  // namespace
}  // namespace dm642
