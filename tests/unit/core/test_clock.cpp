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
