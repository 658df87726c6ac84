// SDRAM timing: expectations are hand-computed from the formula in docs/models/sdram.md with
// the default timing (CL 3, tRCD 2, tRP 2, tRC 6, 64-bit bus, 8 column bits, 4 banks).
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "models/core/params.h"
#include "models/sdram/sdram.h"
#include "tests/support/sdram_state.h"

namespace dm642 {
namespace {

Sdram make_sdram(bool refresh = true) {
    SdramTiming t;
    t.refresh_enabled = refresh;
    return Sdram(SdramGeometry{}, t);
}

TEST(Sdram, DecodePutsColumnsLowThenBankThenRow) {
    const Sdram s = make_sdram();
    EXPECT_EQ(s.geometry().row_bytes(), 2048u);
    SdramAddress a = s.decode(8 * 5);
    EXPECT_EQ(a.col, 5u);
    EXPECT_EQ(a.bank, 0u);
    EXPECT_EQ(a.row, 0u);
    a = s.decode(2048 * 3 + 16);
    EXPECT_EQ(a.bank, 3u);
    EXPECT_EQ(a.row, 0u);
    EXPECT_EQ(a.col, 2u);
    a = s.decode(2048 * 4 * 7 + 2048);
    EXPECT_EQ(a.bank, 1u);
    EXPECT_EQ(a.row, 7u);
}

TEST(Sdram, DecodeAndBeatsWithoutPowersOfTwo) {
    // Three banks and a 6-byte bus take the division path; every DM642 configuration takes the
    // shift path. Both must follow the same formula.
    SdramGeometry g;
    g.banks = 3;
    g.bus_bytes = 6;
    SdramTiming t;
    t.refresh_enabled = false;
    Sdram s(g, t);
    for (uint64_t offset : {0ull, 5ull, 6ull, 1535ull, 1536ull, 6000ull, 123457ull, 9999991ull}) {
        const uint64_t word = offset / 6;
        const uint64_t above = word >> g.col_bits;
        const SdramAddress a = s.decode(offset);
        EXPECT_EQ(a.col, word & 0xFFu) << offset;
        EXPECT_EQ(a.bank, above % 3) << offset;
        EXPECT_EQ(a.row, (above / 3) & 0xFFFu) << offset;
    }
    // A burst crossing the 1536-byte row: two segments, beats counted per bus word touched.
    const SdramBurst b = s.access(0, 1530, 12, true);
    EXPECT_EQ(b.row_idle, 2u);
    EXPECT_EQ(b.data_cycles, 1u + 1u);
    EXPECT_EQ(b.end_cycle, 2 * (t.trcd + t.cas_latency) + 2u);
}

TEST(Sdram, RowIdleHitAndConflictCosts) {
    Sdram s = make_sdram(false);
    // idle bank: tRCD 2 + CL 3 + 128/8 = 21
    SdramBurst b = s.access(0, 0, 128, true);
    EXPECT_EQ(b.start_cycle, 0u);
    EXPECT_EQ(b.end_cycle, 21u);
    EXPECT_EQ(b.row_idle, 1u);
    // row hit, queued behind the first: CL 3 + 16 = 19
    b = s.access(0, 128, 128, true);
    EXPECT_EQ(b.start_cycle, 21u);
    EXPECT_EQ(b.end_cycle, 40u);
    EXPECT_EQ(b.row_hits, 1u);
    // write hit: no CAS latency charged, 64/8 = 8
    b = s.access(0, 256, 64, false);
    EXPECT_EQ(b.end_cycle, 48u);
    // bank 0 row 1: conflict tRP 2 + tRCD 2 + CL 3 + 1 beat = 8
    b = s.access(100, 2048 * 4, 8, true);
    EXPECT_EQ(b.start_cycle, 100u);
    EXPECT_EQ(b.end_cycle, 108u);
    EXPECT_EQ(b.row_conflicts, 1u);
    EXPECT_EQ(s.stats().bursts, 4u);
    EXPECT_EQ(s.stats().data_cycles, 16u + 16u + 8u + 1u);
}

TEST(Sdram, UnalignedAndRowCrossingBursts) {
    Sdram s = make_sdram(false);
    // 8 bytes at offset 4 straddle two bus words: 2 beats; idle: 2 + 3 + 2
    EXPECT_EQ(s.burst_cycles(4, 8, true), 7u);
    // 16 bytes at 2040: 8 in bank 0 row 0, 8 in bank 1 row 0: two activations, two CAS.
    const SdramBurst b = s.access(0, 2040, 16, true);
    EXPECT_EQ(b.row_idle, 2u);
    EXPECT_EQ(b.end_cycle, 2u * (2 + 3 + 1));
}

TEST(Sdram, BurstCyclesPredictsAccessWithoutChangingState) {
    Sdram s = make_sdram(false);
    const uint64_t predicted = s.burst_cycles(4096, 100, true);
    EXPECT_EQ(s.stats().bursts, 0u);
    const SdramBurst b = s.access(0, 4096, 100, true);
    EXPECT_EQ(b.end_cycle - b.start_cycle, predicted);
    EXPECT_EQ(s.burst_cycles(4096 + 100, 28, true), 3u + 4u);  // now a hit, 28 B from 4196
}

// access() serves bursts inside one row on a straight-line path and the rest in the general
// loop; over random bursts (inside rows, crossing them, reads and writes, every bank state)
// both must charge what burst_cycles() (the loop alone, no state change) predicts, count
// one row outcome per row segment, and keep the bus timeline.
TEST(Sdram, EveryBurstCostsWhatBurstCyclesPredicts) {
    Sdram s = make_sdram(false);
    uint64_t x = 12345;
    auto next = [&x] {
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        return x >> 33;
    };
    uint64_t busy = 0;
    uint64_t segments = 0;
    for (int i = 0; i < 20000; ++i) {
        const uint64_t row = next() % 8;  // few rows: hits, idle banks and conflicts all occur
        const uint64_t offset = row * 2048 * 4 + (next() % 4) * 2048 + next() % 2048;
        const uint64_t bytes = 1 + next() % (next() % 4 == 0 ? 3000 : 128);
        if (offset + bytes > s.geometry().size_bytes)
            continue;
        const bool is_read = next() % 2 == 0;
        const uint64_t earliest = busy + next() % 8;
        const uint64_t predicted = s.burst_cycles(offset, bytes, is_read);
        const SdramBurst b = s.access(earliest, offset, bytes, is_read);
        ASSERT_EQ(b.start_cycle, std::max(earliest, busy)) << i;
        ASSERT_EQ(b.end_cycle - b.start_cycle, predicted) << i << " at " << offset << " +" << bytes;
        const uint64_t rows_touched = (offset + bytes - 1) / 2048 - offset / 2048 + 1;
        ASSERT_EQ(b.row_hits + b.row_idle + b.row_conflicts, rows_touched) << i;
        ASSERT_EQ(b.data_cycles, (offset + bytes - 1) / 8 - offset / 8 + 1) << i;
        busy = b.end_cycle;
        segments += rows_touched;
    }
    const SdramStats& st = s.stats();
    EXPECT_EQ(st.row_hits + st.row_idle + st.row_conflicts, segments);
    EXPECT_GT(st.row_hits, 0u);
    EXPECT_GT(st.row_idle, 0u);
    EXPECT_GT(st.row_conflicts, 0u);
}

TEST(Sdram, RefreshPushesTheNextAccessAndClosesRows) {
    Sdram s = make_sdram(true);
    s.access(0, 0, 8, true);  // opens bank 0 row 0
    // At the refresh slot 2075 the bus is idle: precharge all (tRP 2) then refresh (tRC 6)
    // occupy 2075..2083.
    const SdramBurst b = s.access(2075, 0, 8, true);
    EXPECT_EQ(b.refreshes, 1u);
    EXPECT_EQ(b.start_cycle, 2083u);
    EXPECT_EQ(b.row_idle, 1u);  // the refresh precharged the open row
    EXPECT_EQ(b.end_cycle, 2083u + 2 + 3 + 1);
    EXPECT_EQ(s.stats().refresh_cycles, 8u);
}

TEST(Sdram, RefreshDueDuringABurstWaitsForItsEnd) {
    Sdram s = make_sdram(true);
    SdramBurst b = s.access(2070, 0, 128, true);  // 2070..2091 covers the 2075 slot
    EXPECT_EQ(b.refreshes, 0u);
    EXPECT_EQ(b.end_cycle, 2091u);
    b = s.access(0, 128, 128, true);
    EXPECT_EQ(b.refreshes, 1u);
    EXPECT_EQ(b.start_cycle, 2091u + 2 + 6);  // precharge all + refresh after the burst
    EXPECT_EQ(b.end_cycle, 2099u + 2 + 3 + 16);
}

TEST(Sdram, LongIdleGapCountsEveryRefreshSlot) {
    Sdram s = make_sdram(true);
    const SdramBurst b = s.access(10 * 2075 + 3, 0, 8, true);
    EXPECT_EQ(s.stats().refreshes, 10u);
    EXPECT_EQ(b.refreshes, 10u);
    // Nothing was open, so no precharge: pushed to the end of the 10th refresh (tRC).
    EXPECT_EQ(b.start_cycle, 10u * 2075 + 6);
}

TEST(Sdram, DisabledRefreshNeverStalls) {
    Sdram s = make_sdram(false);
    const SdramBurst b = s.access(5000, 0, 8, true);
    EXPECT_EQ(b.start_cycle, 5000u);
    EXPECT_EQ(s.stats().refreshes, 0u);
}

// time_burst() is access() without the per-burst record: the same span and the same state
// after every call, through row hits, idle banks, conflicts, row-crossing bursts and
// refreshes, on the shift path and the division path.
TEST(SdramTimeBurst, IsAccessWithoutTheRecord) {
    SdramGeometry odd;
    odd.banks = 3;
    odd.bus_bytes = 6;
    for (const SdramGeometry& g : {SdramGeometry{}, odd}) {
        SdramTiming t;
        t.refresh_period_cycles = 700;  // a refresh every few dozen bursts
        Sdram with_record(g, t), span_only(g, t);
        uint64_t lcg = 12345, cycle = 0;
        auto next = [&lcg] {
            lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
            return lcg >> 33;
        };
        uint64_t hits = 0, conflicts = 0, refreshes = 0;
        for (int i = 0; i < 20000; ++i) {
            // Mostly nearby addresses (row hits), sometimes far ones (conflicts, other banks).
            const uint64_t offset = next() % 8 == 0 ? next() % (g.size_bytes - 4096)
                                                    : (next() % 64) * 64 + (next() % 4) * 2048;
            const uint64_t bytes = 1 + next() % 256;
            const bool is_read = next() % 2 == 0;
            cycle += next() % 40;
            const SdramBurst b = with_record.access(cycle, offset, bytes, is_read);
            const SdramSpan s = span_only.time_burst(cycle, offset, bytes, is_read);
            ASSERT_EQ(s.start_cycle, b.start_cycle) << i;
            ASSERT_EQ(s.end_cycle, b.end_cycle) << i;
            ASSERT_TRUE(testing::same_sdram_state(span_only, with_record)) << i;
            hits = with_record.stats().row_hits;
            conflicts = with_record.stats().row_conflicts;
            refreshes = with_record.stats().refreshes;
        }
        // The sequence reached every case it is meant to compare.
        EXPECT_GT(hits, 1000u);
        EXPECT_GT(conflicts, 1000u);
        EXPECT_GT(refreshes, 100u);
    }
    Sdram s = make_sdram();
    EXPECT_THROW(s.time_burst(0, s.geometry().size_bytes - 4, 8, true), std::out_of_range);
    EXPECT_THROW(s.time_burst(0, 0, 0, true), std::out_of_range);
}

// time_run() is time_burst() chunk by chunk, each chunk arriving at its predecessor's end:
// the same run and the same state after every call, with runs that cross rows, start and
// end off a chunk boundary, meet refreshes, and use bursts that are not whole bus words.
TEST(SdramTimeRun, IsTimeBurstChunkByChunk) {
    SdramGeometry odd;
    odd.banks = 3;
    odd.bus_bytes = 6;
    for (const SdramGeometry& g : {SdramGeometry{}, odd}) {
        for (const uint32_t burst : {128u, 96u, 64u, 20u}) {
            SdramTiming t;
            t.refresh_period_cycles = 700;
            Sdram by_run(g, t), by_chunk(g, t);
            uint64_t lcg = 777, cycle = 0;
            auto next = [&lcg] {
                lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
                return lcg >> 33;
            };
            for (int i = 0; i < 3000; ++i) {
                const uint64_t length = 1 + next() % 3000;
                const uint64_t offset = next() % 4 == 0 ? next() % (g.size_bytes - length)
                                                        : (next() % 256) * 32 + (next() % 3) * 2048;
                const bool is_read = next() % 2 == 0;
                cycle += next() % 200;
                const SdramRun run = by_run.time_run(cycle, offset, length, burst, is_read);
                SdramRun expected;
                expected.end_cycle = cycle;
                for (uint64_t pos = offset; pos < offset + length;) {
                    const uint64_t end = std::min(offset + length, (pos / burst + 1) * burst);
                    const SdramSpan s =
                        by_chunk.time_burst(expected.end_cycle, pos, end - pos, is_read);
                    expected.busy_cycles += s.end_cycle - s.start_cycle;
                    expected.max_latency_cycles =
                        std::max(expected.max_latency_cycles, s.end_cycle - expected.end_cycle);
                    ++expected.bursts;
                    expected.end_cycle = s.end_cycle;
                    pos = end;
                }
                ASSERT_EQ(run.end_cycle, expected.end_cycle) << burst << " " << i;
                ASSERT_EQ(run.bursts, expected.bursts) << burst << " " << i;
                ASSERT_EQ(run.busy_cycles, expected.busy_cycles) << burst << " " << i;
                ASSERT_EQ(run.max_latency_cycles, expected.max_latency_cycles) << burst << " " << i;
                ASSERT_TRUE(testing::same_sdram_state(by_run, by_chunk)) << burst << " " << i;
            }
            EXPECT_GT(by_run.stats().refreshes, 100u);
            EXPECT_GT(by_run.stats().row_conflicts, 100u);
        }
    }
}

TEST(Sdram, OutOfRangeBurstThrows) {
    Sdram s = make_sdram();
    EXPECT_THROW(s.access(0, (32u << 20) - 4, 8, true), std::out_of_range);
    EXPECT_THROW(s.access(0, 0, 0, true), std::out_of_range);
}

TEST(Sdram, SequentialFormulaMatchesBurstByBurstAccess) {
    // The closed form against the device driven burst by burst (1 MiB, 128-byte bursts).
    for (const bool refresh : {false, true}) {
        Sdram s = make_sdram(refresh);
        uint64_t end = 0;
        for (uint64_t off = 0; off < (1u << 20); off += 128)
            end = s.access(0, off, 128, true).end_cycle;
        const double f = sequential_transfer_cycles(s.geometry(), s.timing(), 1u << 20, 128, true);
        if (!refresh) {
            EXPECT_EQ(end, 157688u);  // 8192 x (3 + 16) + 4 x 2 + 508 x (2 + 2)
            EXPECT_DOUBLE_EQ(f, 157688.0);
        } else {
            EXPECT_NEAR(static_cast<double>(end), f, 0.001 * f);
        }
    }
}

TEST(Sdram, ConfigDefaultsMatchTheBoardSetup) {
    const Config config;
    const SdramTiming t = sdram_timing_from(config);
    EXPECT_EQ(t.refresh_period_cycles, 2075u);  // 15.6 us x 133 MHz, EVM SDTIM 0x81B (S16)
    EXPECT_EQ(t.cas_latency, 3u);
    const SdramGeometry g = sdram_geometry_from(config);
    EXPECT_EQ(g.size_bytes, 32u << 20);
    EXPECT_EQ(g.bus_bytes, 8u);
}

}  // namespace
}  // namespace dm642
