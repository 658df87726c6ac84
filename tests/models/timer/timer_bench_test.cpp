// Timer timing under sc_start: one bench per TEST (each TEST runs in its own process).
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "models/timer/timer.h"
#include "tests/support/socket_binder.h"

namespace dm642 {
namespace {

using namespace timer_ctl;
constexpr uint32_t kStart = bit(kGo) | bit(kHld) | bit(kClksrc);

using dm642::testing::SocketBinder;

struct PulseLog : EventReceiver {
    std::vector<sc_core::sc_time> times;
    std::vector<unsigned> ids;
    void on_event(unsigned id) override {
        times.push_back(sc_core::sc_time_stamp());
        ids.push_back(id);
    }
};

struct Bench {
    ClockDomain cpu{"cpu", 600'000'000};
    Timer timer{"timer", cpu};
    PulseLog log;
    SocketBinder driver{"driver"};
    Bench() {
        timer.tint.bind(log, 1);
        driver.out.bind(timer.in);
    }
    sc_core::sc_time cycle(uint64_t n) const { return cpu.time_of_cycle(n); }
    // Runs `stimulus` as an SC_THREAD, then simulates until `until`.
    void run(std::function<void()> stimulus, sc_core::sc_time until) {
        sc_core::sc_spawn(std::move(stimulus), "stimulus");
        sc_core::sc_start(until);
    }
    void wait_until(const sc_core::sc_time& t) { sc_core::wait(t - sc_core::sc_time_stamp()); }
    uint32_t cnt() {
        uint32_t v = 0;
        timer.debug_read32(Timer::kCntOffset, v);
        return v;
    }
};

TEST(TimerBench, PeriodInterruptsEveryPrdTicksOfCpuOver8) {
    Bench b;
    std::vector<uint32_t> samples;
    b.run(
        [&] {
            b.timer.debug_write32(Timer::kPrdOffset, 100);
            b.timer.debug_write32(Timer::kCtlOffset, kStart);
            b.wait_until(b.cycle(8 * 37 + 3));  // mid-tick: CNT = 37
            samples.push_back(b.cnt());
            b.wait_until(b.cycle(8 * 100 + 8 * 5));  // 5 ticks into the second period
            samples.push_back(b.cnt());
        },
        b.cycle(8 * 100 * 5) + sc_core::sc_time(1, sc_core::SC_PS));
    ASSERT_EQ(b.log.times.size(), 5u);
    for (size_t k = 0; k < 5; ++k) {
        EXPECT_EQ(b.log.times[k], b.cycle(8 * 100 * (k + 1))) << "TINT " << k;
        EXPECT_EQ(b.log.ids[k], 1u);
    }
    EXPECT_EQ(b.timer.period_interrupts(), 5u);
    ASSERT_EQ(samples.size(), 2u);
    EXPECT_EQ(samples[0], 37u);
    EXPECT_EQ(samples[1], 5u);
}

TEST(TimerBench, CountsAtCpuOver8ForAnyCpuClock) {
    // 720 MHz grade: 90 MHz timer clock, 1 ms = 90 000 increments.
    ClockDomain cpu{"cpu720", 720'000'000};
    Timer timer{"timer720", cpu};
    SocketBinder driver{"driver"};
    driver.out.bind(timer.in);
    uint32_t at_1ms = 0;
    sc_core::sc_spawn(
        [&] {
            timer.debug_write32(Timer::kPrdOffset, 0xFFFFFFFFu);
            timer.debug_write32(Timer::kCtlOffset, kStart);
            sc_core::wait(sc_core::sc_time(1, sc_core::SC_MS));
            at_1ms = timer.counter();
        },
        "stimulus");
    sc_core::sc_start(sc_core::sc_time(2, sc_core::SC_MS));
    EXPECT_EQ(at_1ms, 90000u);
}

TEST(TimerBench, HoldFreezesTheCountAndResumeContinuesIt) {
    Bench b;
    uint32_t held_a = 0, held_b = 0, resumed = 0;
    b.run(
        [&] {
            b.timer.debug_write32(Timer::kPrdOffset, 100);
            b.timer.debug_write32(Timer::kCtlOffset, kStart);
            b.wait_until(b.cycle(8 * 130));                          // CNT = 30
            b.timer.debug_write32(Timer::kCtlOffset, bit(kClksrc));  // HLD = 0
            held_a = b.cnt();
            b.wait_until(b.cycle(8 * 1000));
            held_b = b.cnt();
            b.timer.debug_write32(Timer::kCtlOffset, bit(kHld) | bit(kClksrc));  // resume
            b.wait_until(b.cycle(8 * 1010));
            resumed = b.cnt();
        },
        b.cycle(8 * 1100) + sc_core::sc_time(1, sc_core::SC_PS));
    EXPECT_EQ(held_a, 30u);
    EXPECT_EQ(held_b, 30u);
    EXPECT_EQ(resumed, 40u);
    // One TINT before the hold (tick 100), none while held, the next 70 ticks after resume.
    ASSERT_EQ(b.log.times.size(), 2u);
    EXPECT_EQ(b.log.times[0], b.cycle(8 * 100));
    EXPECT_EQ(b.log.times[1], b.cycle(8 * (1000 + 70)));
}

TEST(TimerBench, GoRestartsFromZero) {
    Bench b;
    b.run(
        [&] {
            b.timer.debug_write32(Timer::kPrdOffset, 100);
            b.timer.debug_write32(Timer::kCtlOffset, kStart);
            b.wait_until(b.cycle(8 * 60));
            b.timer.debug_write32(Timer::kCtlOffset, kStart);  // restart at tick 60
        },
        b.cycle(8 * 200) + sc_core::sc_time(1, sc_core::SC_PS));
    ASSERT_EQ(b.log.times.size(), 1u);
    EXPECT_EQ(b.log.times[0], b.cycle(8 * 160));
}

TEST(TimerBench, PrdAndCntWritesWhileCountingReschedule) {
    Bench b;
    b.run(
        [&] {
            b.timer.debug_write32(Timer::kPrdOffset, 100);
            b.timer.debug_write32(Timer::kCtlOffset, kStart);
            b.wait_until(b.cycle(8 * 50));
            b.timer.debug_write32(Timer::kPrdOffset, 60);  // CNT 50 -> TINT at tick 60
            b.wait_until(b.cycle(8 * 70));                 // CNT = 10
            b.timer.debug_write32(Timer::kCntOffset, 55);  // -> TINT 5 ticks later
        },
        b.cycle(8 * 190));
    ASSERT_EQ(b.log.times.size(), 3u);
    EXPECT_EQ(b.log.times[0], b.cycle(8 * 60));
    EXPECT_EQ(b.log.times[1], b.cycle(8 * 75));
    EXPECT_EQ(b.log.times[2], b.cycle(8 * 135));
}

TEST(TimerBench, StartMidTickCountsFromTheNextTickEdge) {
    Bench b;
    uint32_t before_edge = 99, after_edge = 99;
    b.run(
        [&] {
            b.wait_until(b.cycle(8 * 10 + 3));  // mid-tick
            b.timer.debug_write32(Timer::kPrdOffset, 20);
            b.timer.debug_write32(Timer::kCtlOffset, kStart);
            b.wait_until(b.cycle(8 * 12 - 1));
            before_edge = b.cnt();
            b.wait_until(b.cycle(8 * 12));
            after_edge = b.cnt();
        },
        b.cycle(8 * 40) + sc_core::sc_time(1, sc_core::SC_PS));
    EXPECT_EQ(before_edge, 0u);
    EXPECT_EQ(after_edge, 1u);
    ASSERT_EQ(b.log.times.size(), 1u);
    EXPECT_EQ(b.log.times[0], b.cycle(8 * (11 + 20)));
}

TEST(TimerBench, PulseModeTstatIsHighForOneTickAfterTint) {
    Bench b;
    std::vector<uint32_t> tstat;
    auto bus_read_ctl = [&] {
        uint32_t v = 0;
        tlm::tlm_generic_payload tx;
        tx.set_command(tlm::TLM_READ_COMMAND);
        tx.set_address(Timer::kCtlOffset);
        tx.set_data_ptr(reinterpret_cast<unsigned char*>(&v));
        tx.set_data_length(4);
        tx.set_streaming_width(4);
        sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
        b.timer.transport(tx, delay);
        EXPECT_EQ(tx.get_response_status(), tlm::TLM_OK_RESPONSE);
        tstat.push_back((v >> kTstat) & 1u);
    };
    b.run(
        [&] {
            b.timer.debug_write32(Timer::kPrdOffset, 10);
            b.timer.debug_write32(Timer::kCtlOffset, kStart);
            b.wait_until(b.cycle(8 * 5));
            bus_read_ctl();  // before the first TINT
            b.wait_until(b.cycle(8 * 10 + 1));
            bus_read_ctl();  // in the tick of the TINT
            b.wait_until(b.cycle(8 * 11));
            bus_read_ctl();  // one tick later
        },
        b.cycle(8 * 15));
    EXPECT_EQ(tstat, (std::vector<uint32_t>{0, 1, 0}));
}

}  // namespace
}  // namespace dm642

namespace dm642 {
namespace {

// A register write at the very instant of a TINT keeps that TINT and re-periods from it. (The
// reference kernel runs the timer's method before the writing thread in that delta; the model
// also delivers a due TINT first if the order is the other way round.)
TEST(TimerBench, WriteAtTheInstantOfATintKeepsTheTint) {
    ClockDomain cpu{"cpu", 600'000'000};
    Timer timer{"timer", cpu};
    SocketBinder driver{"driver"};
    driver.out.bind(timer.in);
    PulseLog log;
    timer.tint.bind(log, 1);
    sc_core::sc_spawn(
        [&] {
            timer.debug_write32(Timer::kPrdOffset, 100);
            timer.debug_write32(Timer::kCtlOffset, kStart);
            sc_core::wait(cpu.time_of_cycle(8 * 100));
            timer.debug_write32(Timer::kPrdOffset, 50);  // same instant as the first TINT
        },
        "stimulus");
    sc_core::sc_start(cpu.time_of_cycle(8 * 160));
    ASSERT_EQ(log.times.size(), 2u);
    EXPECT_EQ(log.times[0], cpu.time_of_cycle(8 * 100));
    EXPECT_EQ(log.times[1], cpu.time_of_cycle(8 * 150));
}

}  // namespace
}  // namespace dm642
