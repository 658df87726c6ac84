#include <gtest/gtest.h>

#include "models/core/clock.h"

using dm642::ClockDomain;
using sc_core::SC_PS;
using sc_core::sc_time;

TEST(ClockDomain, CycleTimesComeFromAbsoluteCountsSoTheyDoNotDrift) {
    const ClockDomain cpu("cpu", 600'000'000);
    // One cycle is 1666.67 ps (rounded up to the next ps); a million cycles are 1666666666.67 ps.
    EXPECT_EQ(cpu.time_of_cycle(1), sc_time(1667, SC_PS));
    EXPECT_EQ(cpu.time_of_cycle(3), sc_time(5000, SC_PS));
    EXPECT_EQ(cpu.time_of_cycle(1'000'000), sc_time(1'666'666'667, SC_PS));
    // Summing per-cycle delays the way a careless model would drifts; ours does not.
    sc_time accumulated = sc_core::SC_ZERO_TIME;
    for (int i = 0; i < 1'000'000; ++i)
        accumulated += cpu.delay_for(accumulated, 1);
    EXPECT_EQ(accumulated, cpu.time_of_cycle(1'000'000));
}

TEST(ClockDomain, CycleAtIsTheInverseOnBoundaries) {
    const ClockDomain eclk("eclk", 133'000'000);
    for (uint64_t c : {0ull, 1ull, 7ull, 133ull, 1'000'003ull}) {
        EXPECT_EQ(eclk.cycle_at(eclk.time_of_cycle(c)), c) << c;
        EXPECT_EQ(eclk.next_cycle_at_or_after(eclk.time_of_cycle(c)), c);
        EXPECT_EQ(eclk.next_cycle_at_or_after(eclk.time_of_cycle(c) + sc_time(1, SC_PS)), c + 1);
    }
}

TEST(ClockDomain, DelayForAlignsToTheNextEdge) {
    const ClockDomain clk("clk", 100'000'000);  // 10 ns
    EXPECT_EQ(clk.delay_for(sc_time(3, sc_core::SC_NS), 2), sc_time(27, sc_core::SC_NS));
    EXPECT_EQ(clk.delay_for(sc_time(10, sc_core::SC_NS), 0), sc_core::SC_ZERO_TIME);
}

TEST(ClockDomain, ZeroFrequencyIsRejected) {
    EXPECT_THROW(ClockDomain("bad", 0), std::invalid_argument);
    EXPECT_THROW(dm642::mhz_to_hz(-1.0), std::invalid_argument);
    EXPECT_EQ(dm642::mhz_to_hz(133.0), 133'000'000u);
}

TEST(ClockDomain, SixtyFourBitPathAgreesWithTheExactFormula) {
    // The conversions use a reduced fraction in 64 bits when the product fits; they must give
    // exactly the 128-bit results, on both sides of the limit and for frequencies whose
    // fraction does not reduce.
    using u128 = unsigned __int128;
    constexpr uint64_t kPs = 1'000'000'000'000ULL;
    uint64_t state = 0x9E3779B97F4A7C15ull;
    auto next = [&state]() {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        return state;
    };
    for (uint64_t f : {27'000'000ull, 133'000'000ull, 300'000'000ull, 600'000'000ull,
                       133'333'333ull, 1ull, 999'999'937ull}) {
        const ClockDomain clk("clk", f);
        for (int i = 0; i < 20000; ++i) {
            // Small, run-sized and huge magnitudes.
            const uint64_t r = next();
            const uint64_t c = i % 3 == 0 ? r % 1'000'000'000ull : (i % 3 == 1 ? r >> 20 : r >> 8);
            const u128 want_ps = (static_cast<u128>(c) * kPs + f - 1) / f;
            if (want_ps <= UINT64_MAX) {
                ASSERT_EQ(dm642::to_ps(clk.time_of_cycle(c)), static_cast<uint64_t>(want_ps))
                    << f << " " << c;
            }
            const uint64_t ps = i % 2 == 0 ? r % 100'000'000'000'000ull : r;
            const u128 want_c = static_cast<u128>(ps) * f / kPs;
            ASSERT_EQ(clk.cycle_at(dm642::from_ps(ps)), static_cast<uint64_t>(want_c))
                << f << " " << ps;
            // The first edge at or after ps: want_c, or the next one if want_c's edge is
            // earlier (next_cycle_at_or_after takes it from the division's remainder).
            const u128 edge_ps = (want_c * kPs + f - 1) / f;
            const u128 want_next = edge_ps < ps ? want_c + 1 : want_c;
            ASSERT_EQ(clk.next_cycle_at_or_after(dm642::from_ps(ps)),
                      static_cast<uint64_t>(want_next))
                << f << " " << ps;
        }
    }
}

// from_ps writes the value into an sc_time itself instead of calling sc_time::from_value: the
// two must agree everywhere, up to the largest value an sc_time holds.
TEST(Clock, FromPsIsFromValue) {
    for (const uint64_t ps :
         {uint64_t{0}, uint64_t{1}, uint64_t{1667}, uint64_t{37'037}, uint64_t{1'666'666'667},
          uint64_t{1} << 40, (uint64_t{1} << 63) + 5, ~uint64_t{0}}) {
        EXPECT_EQ(dm642::from_ps(ps), sc_core::sc_time::from_value(ps)) << ps;
        EXPECT_EQ(dm642::to_ps(dm642::from_ps(ps)), ps) << ps;
    }
}
