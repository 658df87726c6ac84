// The observer hooks the run's trace recorder listens to (tb/run/trace_recorder.cpp): event
// edges at the selector, IFR changes and ownership spans at the core. One bench per TEST.
#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <vector>

#include "models/c64x/core.h"
#include "models/intc/interrupt_selector.h"
#include "models/timer/timer.h"
#include "tests/support/socket_binder.h"

namespace dm642 {
namespace {

using dm642::testing::SocketBinder;

struct Bench {
    ClockDomain cpu{"cpu", 600'000'000};
    C64xCore core{"core", cpu};
    InterruptSelector intc{"intc", cpu};
    Timer timer0{"timer0", cpu};
    SocketBinder d0{"d0"}, d1{"d1"};
    Bench() {
        d0.out.bind(intc.in);
        d1.out.bind(timer0.in);
        timer0.tint.bind(intc, irq_event::kTint0);
        intc.bind_cpu(core);
    }
    // A CPU interrupt 14 handler that spends `cycles` per interrupt.
    void handler14(uint64_t cycles) {
        ExecContext& ctx = core.create_context("isr14", 1002, ContextKind::kHwi);
        core.bind_interrupt(14, ctx);
        sc_core::sc_spawn(
            [this, &ctx, cycles] {
                for (;;) {
                    core.wait_dispatch(ctx);
                    core.consume(ctx, cycles);
                    core.end_interrupt(ctx);
                }
            },
            "isr14");
    }
};

TEST(TraceHooks, EventAndIfrObserversSeeEveryEdgeAndChange) {
    Bench b;
    b.handler14(100);
    std::vector<std::pair<unsigned, sc_core::sc_time>> edges;
    std::vector<std::pair<sc_core::sc_time, uint32_t>> ifr;
    b.intc.add_event_observer(
        [&](unsigned id) { edges.emplace_back(id, sc_core::sc_time_stamp()); });
    b.core.add_ifr_observer([&](uint32_t v) { ifr.emplace_back(sc_core::sc_time_stamp(), v); });
    sc_core::sc_spawn(
        [&] {
            b.core.set_ier((1u << 14) | (1u << 1));
            b.core.set_gie(true);
            b.intc.on_event(40);  // not a DM642 event: still observed, never routed
            b.timer0.debug_write32(Timer::kPrdOffset, 1000);
            b.timer0.debug_write32(Timer::kCtlOffset, timer_ctl::bit(timer_ctl::kGo) |
                                                          timer_ctl::bit(timer_ctl::kHld) |
                                                          timer_ctl::bit(timer_ctl::kClksrc));
        },
        "setup");
    sc_core::sc_start(b.cpu.time_of_cycle(8 * 1000 * 2 + 1));
    ASSERT_EQ(edges.size(), 3u);
    EXPECT_EQ(edges[0], std::make_pair(40u, sc_core::SC_ZERO_TIME));
    for (size_t k = 1; k < 3; ++k)
        EXPECT_EQ(edges[k], std::make_pair(irq_event::kTint0, b.cpu.time_of_cycle(8000 * k)));
    // Each TINT0 latches IFR bit 14 and the core takes it at once: set, then cleared.
    ASSERT_EQ(ifr.size(), 4u);
    for (size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(ifr[2 * k], std::make_pair(b.cpu.time_of_cycle(8000 * (k + 1)), 1u << 14));
        EXPECT_EQ(ifr[2 * k + 1], std::make_pair(b.cpu.time_of_cycle(8000 * (k + 1)), 0u));
    }
}

TEST(TraceHooks, PendingFlagIsReportedUntilTakenAndSoftwareWritesToo) {
    Bench b;
    b.handler14(100);
    std::vector<std::pair<sc_core::sc_time, uint32_t>> ifr;
    b.core.add_ifr_observer([&](uint32_t v) { ifr.emplace_back(sc_core::sc_time_stamp(), v); });
    sc_core::sc_spawn(
        [&] {
            b.core.set_ier((1u << 14) | (1u << 1));  // GIE still off: the flag waits
            b.core.write_isr(1u << 14);
            b.core.write_isr(1u << 14);  // no change, no call
            b.core.write_isr(1u << 5);
            b.core.write_icr(1u << 5);
            sc_core::wait(b.cpu.time_of_cycle(50));
            b.core.set_gie(true);
        },
        "setup");
    sc_core::sc_start(b.cpu.time_of_cycle(500));
    const std::vector<std::pair<sc_core::sc_time, uint32_t>> expected = {
        {sc_core::SC_ZERO_TIME, 1u << 14},
        {sc_core::SC_ZERO_TIME, (1u << 14) | (1u << 5)},
        {sc_core::SC_ZERO_TIME, 1u << 14},
        {b.cpu.time_of_cycle(50), 0u}};
    EXPECT_EQ(ifr, expected);
}

TEST(TraceHooks, EverySpanListenerHearsAndCloseOpenSpanReportsTheOwner) {
    Bench b;
    ExecContext& task = b.core.create_context("task", 1, ContextKind::kTask);
    std::vector<std::tuple<std::string, sc_core::sc_time, sc_core::sc_time>> first, second,
        replaced;
    b.core.add_span_listener([&](const ExecContext&, const sc_core::sc_time&,
                                 const sc_core::sc_time&) { replaced.emplace_back(); });
    // set_span_listener drops the one above; the next one adds to it.
    b.core.set_span_listener(
        [&](const ExecContext& c, const sc_core::sc_time& s, const sc_core::sc_time& e) {
            first.emplace_back(c.activity(), s, e);
        });
    b.core.add_span_listener(
        [&](const ExecContext& c, const sc_core::sc_time& s, const sc_core::sc_time& e) {
            second.emplace_back(c.activity(), s, e);
        });
    sc_core::sc_spawn(
        [&] {
            b.core.make_ready(task);
            b.core.set_activity(task, "a");
            b.core.consume(task, 100);
            b.core.set_activity(task, "b");
            b.core.consume(task, 1000);
        },
        "task");
    sc_core::sc_start(b.cpu.time_of_cycle(300));
    ASSERT_EQ(first.size(), 1u);  // "a" closed by the relabel; "b" still open
    b.core.close_open_span();
    b.core.close_open_span();  // nothing new since: no empty span
    const auto t100 = b.cpu.time_of_cycle(100);
    const auto t300 = b.cpu.time_of_cycle(300);
    const decltype(first) expected = {{"a", sc_core::SC_ZERO_TIME, t100}, {"b", t100, t300}};
    EXPECT_EQ(first, expected);
    EXPECT_EQ(second, expected);
    EXPECT_TRUE(replaced.empty());
}

}  // namespace
}  // namespace dm642
