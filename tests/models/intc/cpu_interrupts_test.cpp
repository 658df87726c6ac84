// Selector -> core: IFR/IER/ISR/ICR/GIE/NMIE semantics with a real timer as the source.
// One bench per TEST (each TEST runs in its own process).
#include <gtest/gtest.h>

#include <string>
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
    std::vector<std::pair<unsigned, sc_core::sc_time>> taken;  // (int, start of handler)

    SocketBinder d0{"d0"}, d1{"d1"};
    Bench() {
        d0.out.bind(intc.in);
        d1.out.bind(timer0.in);
        timer0.tint.bind(intc, irq_event::kTint0);
        intc.bind_cpu(core);
    }
    // A handler context for `cpu_int` that spends `cycles` and returns from interrupt.
    void handler(unsigned cpu_int, uint64_t cycles) {
        ExecContext& ctx =
            core.create_context("isr" + std::to_string(cpu_int),
                                1000 + 16 - static_cast<int>(cpu_int), ContextKind::kHwi);
        core.bind_interrupt(cpu_int, ctx);
        sc_core::sc_spawn(
            [this, &ctx, cpu_int, cycles] {
                for (;;) {
                    core.wait_dispatch(ctx);
                    taken.emplace_back(cpu_int, sc_core::sc_time_stamp());
                    core.consume(ctx, cycles);
                    core.end_interrupt(ctx);
                }
            },
            sc_core::sc_gen_unique_name("isr"));
    }
    void start_timer(uint32_t prd) {
        timer0.debug_write32(Timer::kPrdOffset, prd);
        timer0.debug_write32(Timer::kCtlOffset, timer_ctl::bit(timer_ctl::kGo) |
                                                    timer_ctl::bit(timer_ctl::kHld) |
                                                    timer_ctl::bit(timer_ctl::kClksrc));
    }
};

TEST(CpuInterrupts, TimerInterruptIsTakenAtTheTintTime) {
    Bench b;
    b.handler(14, 100);
    sc_core::sc_spawn(
        [&] {
            b.core.set_ier((1u << 14) | (1u << 1));
            b.core.set_gie(true);
            b.start_timer(1000);
        },
        "setup");
    sc_core::sc_start(b.cpu.time_of_cycle(8 * 1000 * 3 + 1));
    ASSERT_EQ(b.taken.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(b.taken[k].first, 14u);
        EXPECT_EQ(b.taken[k].second, b.cpu.time_of_cycle(8 * 1000 * (k + 1)));
    }
    EXPECT_EQ(b.core.interrupts_taken(), 3u);
    EXPECT_EQ(b.core.ifr(), 0u);
}

TEST(CpuInterrupts, WithoutNmieOrGieTheFlagStaysPending) {
    Bench b;
    b.handler(14, 100);
    uint32_t ifr_no_nmie = 0, ifr_no_gie = 0;
    size_t taken_before = 99;
    sc_core::sc_spawn(
        [&] {
            b.core.set_ier(1u << 14);  // NMIE clear
            b.core.set_gie(true);
            b.start_timer(1000);
            sc_core::wait(b.cpu.time_of_cycle(8 * 1000 + 10));
            ifr_no_nmie = b.core.ifr();
            b.core.set_gie(false);
            b.core.set_ier((1u << 14) | (1u << 1));  // NMIE set, GIE still clear
            ifr_no_gie = b.core.ifr();
            taken_before = b.taken.size();
            b.core.set_gie(true);  // now the pending flag is taken
        },
        "setup");
    sc_core::sc_start(b.cpu.time_of_cycle(8 * 1000 + 500));
    EXPECT_EQ(ifr_no_nmie, 1u << 14);
    EXPECT_EQ(ifr_no_gie, 1u << 14);
    EXPECT_EQ(taken_before, 0u);
    ASSERT_EQ(b.taken.size(), 1u);
    EXPECT_EQ(b.taken[0].second, b.cpu.time_of_cycle(8 * 1000 + 10));
    EXPECT_EQ(b.core.ifr(), 0u);
}

TEST(CpuInterrupts, IcrClearsAndIsrSetsFlags) {
    Bench b;
    b.handler(5, 50);
    uint32_t after_icr = 1;
    sc_core::sc_spawn(
        [&] {
            b.core.set_ier(1u << 1);
            b.core.set_gie(true);
            b.intc.on_event(irq_event::kExtInt5);  // IER bit 5 clear: stays pending
            b.core.write_icr(1u << 5);
            after_icr = b.core.ifr();
            sc_core::wait(b.cpu.time_of_cycle(100));
            b.core.set_ier((1u << 5) | (1u << 1));
            b.core.write_isr(1u << 5);  // software interrupt
        },
        "setup");
    sc_core::sc_start(b.cpu.time_of_cycle(1000));
    EXPECT_EQ(after_icr, 0u);
    ASSERT_EQ(b.taken.size(), 1u);
    EXPECT_EQ(b.taken[0].second, b.cpu.time_of_cycle(100));
}

TEST(CpuInterrupts, LowerNumberWinsAndInterruptsDoNotNest) {
    Bench b;
    b.handler(4, 300);
    b.handler(9, 200);
    sc_core::sc_spawn(
        [&] {
            b.core.set_ier((1u << 4) | (1u << 9) | (1u << 1));
            b.core.write_isr(1u << 9);  // both pending before GIE is set
            b.core.write_isr(1u << 4);
            b.core.set_gie(true);
        },
        "setup");
    sc_core::sc_start(b.cpu.time_of_cycle(2000));
    ASSERT_EQ(b.taken.size(), 2u);
    EXPECT_EQ(b.taken[0].first, 4u);
    EXPECT_EQ(b.taken[0].second, sc_core::SC_ZERO_TIME);
    EXPECT_EQ(b.taken[1].first, 9u);
    EXPECT_EQ(b.taken[1].second, b.cpu.time_of_cycle(300)) << "INT9 waits for INT4's return";
    EXPECT_TRUE(b.core.gie());
}

TEST(CpuInterrupts, NmiPreemptsAMaskableHandler) {
    Bench b;
    b.handler(4, 1000);
    ExecContext& nmi = b.core.create_context("nmi", 5000, ContextKind::kHwi);
    b.core.bind_interrupt(1, nmi);
    sc_core::sc_time nmi_start, isr4_end;
    sc_core::sc_spawn(
        [&] {
            b.core.wait_dispatch(nmi);
            nmi_start = sc_core::sc_time_stamp();
            b.core.consume(nmi, 100);
            b.core.end_interrupt(nmi);
        },
        "nmi_thread");
    sc_core::sc_spawn(
        [&] {
            b.core.set_ier((1u << 4) | (1u << 1));
            b.core.set_gie(true);
            b.core.write_isr(1u << 4);
            sc_core::wait(b.cpu.time_of_cycle(400));
            b.core.raise_nmi();
        },
        "setup");
    sc_core::sc_start(b.cpu.time_of_cycle(3000));
    EXPECT_EQ(nmi_start, b.cpu.time_of_cycle(400));
    // INT4's handler lost the CPU for the NMI's 100 cycles.
    const auto& isr4 = b.core.contexts().front()->stats();
    EXPECT_EQ(isr4.cpu_cycles, 1000u);
    EXPECT_EQ(isr4.preemptions, 1u);
    EXPECT_EQ(isr4.running_time, b.cpu.time_of_cycle(1000));
}

// A consume of several parts must time and book exactly like one consume per part, also when
// interrupts land inside its parts (the firmware's line-fill slices rely on it). Parts of
// 300 CPU, 200 stall, 500 CPU cycles: TINT0 at 480 lands in the stall part (the task has done
// 480), the one at 960 in the last part (it has done 860); each handler takes 100 cycles.
struct PartsBench : Bench {
    ExecContext& task = core.create_context("task", 1, ContextKind::kTask);
    sc_core::sc_time finish;
    template <typename Body>
    void run(Body body) {
        handler(14, 100);
        sc_core::sc_spawn(
            [this, body] {
                core.set_ier((1u << 14) | (1u << 1));
                core.set_gie(true);
                start_timer(60);  // TINT0 every 8 * 60 = 480 CPU cycles
                core.make_ready(task);
                body();
                finish = sc_core::sc_time_stamp();
                core.block(task);
            },
            "task_thread");
        sc_core::sc_start(cpu.time_of_cycle(1400));  // before the third TINT0 (1440)
    }
    // The 300 CPU / 200 stall / 500 CPU work with both handlers' 100 cycles added.
    void expect_split_work_booked() const {
        EXPECT_EQ(finish, cpu.time_of_cycle(1000 + 2 * 100)) << "two handlers' cycles added";
        EXPECT_EQ(task.stats().cpu_cycles, 800u);
        EXPECT_EQ(task.stats().stall_cycles, 200u);
        EXPECT_EQ(task.stats().preemptions, 2u);
    }
};

TEST(CpuConsumeParts, PartsTimeAndBookLikeSeparateConsumes) {
    PartsBench b;
    b.run([&b] {
        b.core.consume(b.task, {CycleSpan{300, CycleKind::kCpu}, CycleSpan{200, CycleKind::kStall},
                                CycleSpan{500, CycleKind::kCpu}});
    });
    b.expect_split_work_booked();
}

TEST(CpuConsumeParts, SeparateConsumesGiveTheSameFinish) {
    PartsBench b;
    b.run([&b] {
        b.core.consume(b.task, 300, CycleKind::kCpu);
        b.core.consume(b.task, 200, CycleKind::kStall);
        b.core.consume(b.task, 500, CycleKind::kCpu);
    });
    b.expect_split_work_booked();
}

TEST(CpuConsumeParts, EmptyPartsAreSkippedAndBookingFollowsTheOrder) {
    PartsBench b;
    b.run([&b] {
        b.core.consume(b.task,
                       {CycleSpan{0, CycleKind::kStall}, CycleSpan{600, CycleKind::kCpu},
                        CycleSpan{0, CycleKind::kCpu}, CycleSpan{50, CycleKind::kOverhead}});
    });
    // TINT0 at 480 splits the CPU part; the overhead part runs after it.
    EXPECT_EQ(b.finish, b.cpu.time_of_cycle(650 + 100));
    EXPECT_EQ(b.task.stats().cpu_cycles, 600u);
    EXPECT_EQ(b.task.stats().preemptions, 1u);
    EXPECT_EQ(b.task.stats().stall_cycles, 0u);
    EXPECT_EQ(b.task.stats().overhead_cycles, 50u);
}

}  // namespace
}  // namespace dm642
