// Preemption, priorities and SWI ordering. One bench and one sc_start per TEST.
#include <gtest/gtest.h>

#include "models/core/params.h"
#include "tests/models/dspbios/bench.h"

namespace dm642 {
namespace {

using test::Bench;

TEST(OsScheduling, TaskAloneFinishesAfterItsCyclesAndOneSwitch) {
    Bench b;
    sc_core::sc_time finish;
    b.os.create_task("work", 5, [&](TaskContext& c) {
        c.consume(100000);
        finish = c.now();
    });
    sc_core::sc_start(b.cycle(200000));
    EXPECT_EQ(finish, b.cycle(b.p.tsk_switch_cycles + 100000));
    // 200 000 cycles simulated, busy for the switch and the work, idle for the rest.
    EXPECT_DOUBLE_EQ(b.core.load(), (b.p.tsk_switch_cycles + 100000) / 200000.0);
    EXPECT_EQ(b.core.idle_cycles(), 200000 - b.p.tsk_switch_cycles - 100000);
}

TEST(OsScheduling, HwiPreemptsTaskMidConsumeAndDelaysItByExactlyTheIsr) {
    Bench b;
    sc_core::sc_time finish, isr_body;
    Task& task = b.os.create_task("work", 5, [&](TaskContext& c) {
        c.consume(100000);
        finish = c.now();
    });
    Hwi& hwi = b.os.bind_hwi(4, [&](TaskContext& c) {
        isr_body = c.now();
        c.consume(1000);
    });
    b.pulse_at(b.cycle(30000), irq_event::kExtInt4);
    sc_core::sc_start(b.cycle(200000));
    const uint64_t isr_total = b.p.hwi_entry_cycles + 1000 + b.p.hwi_exit_cycles;
    EXPECT_EQ(isr_body, b.cycle(30000 + b.p.hwi_entry_cycles));
    EXPECT_EQ(finish, b.cycle(b.p.tsk_switch_cycles + 100000 + isr_total));
    EXPECT_EQ(task.stats().cpu_cycles, 100000u);
    EXPECT_EQ(task.stats().overhead_cycles, b.p.tsk_switch_cycles);
    EXPECT_EQ(task.stats().preemptions, 1u);
    EXPECT_EQ(hwi.stats().cpu_cycles, 1000u);
    EXPECT_EQ(hwi.stats().overhead_cycles, b.p.hwi_entry_cycles + b.p.hwi_exit_cycles);
    EXPECT_EQ(hwi.runs(), 1u);
    EXPECT_EQ(hwi.name(), "hwi4");
    EXPECT_EQ(b.os.task_switches(), 1u) << "returning from the HWI is no task switch";
}

TEST(OsScheduling, InterruptArrivingMidCycleIsTakenAtTheCycleEnd) {
    Bench b;
    sc_core::sc_time finish, isr_body;
    b.os.create_task("work", 5, [&](TaskContext& c) {
        c.consume(100000);
        finish = c.now();
    });
    b.os.bind_hwi(4, "isr", [&](TaskContext& c) {
        isr_body = c.now();
        c.consume(1000);
    });
    b.pulse_at(b.cycle(30000) + sc_core::sc_time(400, sc_core::SC_PS), irq_event::kExtInt4);
    sc_core::sc_start(b.cycle(200000));
    EXPECT_EQ(isr_body, b.cycle(30001 + b.p.hwi_entry_cycles));
    EXPECT_EQ(finish, b.cycle(b.p.tsk_switch_cycles + 100000 + b.p.hwi_entry_cycles + 1000 +
                              b.p.hwi_exit_cycles));
}

TEST(OsScheduling, SemPostReadiesAHigherTaskThatPreemptsThePoster) {
    Bench b;
    Semaphore& sem = b.os.create_semaphore("go", 0);
    sc_core::sc_time high_woke, low_after_post;
    b.os.create_task("high", 7, [&](TaskContext& c) {
        b.log.push_back("high pend");
        c.sem_pend(sem);
        high_woke = c.now();
        b.log.push_back("high woke");
        c.consume(5000);
        b.log.push_back("high done");
    });
    b.os.create_task("low", 3, [&](TaskContext& c) {
        c.consume(10000);
        b.log.push_back("low post");
        c.sem_post(sem);
        low_after_post = c.now();
        b.log.push_back("low after post");
    });
    sc_core::sc_start(b.cycle(100000));
    EXPECT_EQ(b.log, (std::vector<std::string>{"high pend", "low post", "high woke", "high done",
                                               "low after post"}));
    const uint64_t sw = b.p.tsk_switch_cycles, sem_c = b.p.sem_cycles;
    // high: switch + pend; low: switch + 10000 + post; high: switch back.
    const uint64_t woke = sw + sem_c + sw + 10000 + sem_c + sw;
    EXPECT_EQ(high_woke, b.cycle(woke));
    EXPECT_EQ(low_after_post, b.cycle(woke + 5000 + sw));
    EXPECT_EQ(b.os.task_switches(), 4u);
}

TEST(OsScheduling, EqualPrioritiesRunInReadyOrderAndYieldRotates) {
    Bench b;
    auto body = [&](const std::string& name, bool yield_first) {
        return [&b, name, yield_first](TaskContext& c) {
            b.log.push_back(name);
            if (yield_first)
                c.yield();
            c.consume(1000);
            b.log.push_back(name + " done");
        };
    };
    b.os.create_task("D", 4, body("D", true));
    b.os.create_task("A", 4, body("A", false));
    b.os.create_task("B", 4, body("B", false));
    b.os.create_task("C", 4, body("C", false));
    sc_core::sc_start(b.cycle(100000));
    EXPECT_EQ(b.log, (std::vector<std::string>{"D", "A", "A done", "B", "B done", "C", "C done",
                                               "D done"}));
}

TEST(OsScheduling, HigherPriorityTaskRunsFirstAtStart) {
    Bench b;
    b.os.create_task("low", 2, [&](TaskContext& c) {
        b.log.push_back("low");
        c.consume(10);
    });
    b.os.create_task("high", 9, [&](TaskContext& c) {
        b.log.push_back("high");
        c.consume(10);
    });
    sc_core::sc_start(b.cycle(10000));
    EXPECT_EQ(b.log, (std::vector<std::string>{"high", "low"}));
}

TEST(OsScheduling, SwisRunAfterTheHwiByPriorityToCompletion) {
    Bench b;
    Swi* mid = nullptr;
    Swi& lo = b.os.create_swi("lo", 1, [&](TaskContext& c) {
        b.log.push_back("lo start");
        c.consume(300);
        c.swi_post(*mid);  // higher: runs at once, inside lo's run
        b.log.push_back("lo end");
    });
    mid = &b.os.create_swi("mid", 3, [&](TaskContext& c) {
        b.log.push_back("mid");
        c.consume(200);
    });
    Swi& hi = b.os.create_swi("hi", 5, [&](TaskContext& c) {
        b.log.push_back("hi");
        c.consume(500);
    });
    b.os.bind_hwi(4, "isr", [&](TaskContext& c) {
        c.swi_post(lo);
        c.swi_post(hi);
        b.log.push_back("hwi end");
    });
    sc_core::sc_time finish;
    b.os.create_task("work", 5, [&](TaskContext& c) {
        c.consume(50000);
        finish = c.now();
        b.log.push_back("task done");
    });
    b.pulse_at(b.cycle(10000), irq_event::kExtInt4);
    sc_core::sc_start(b.cycle(200000));
    EXPECT_EQ(b.log, (std::vector<std::string>{"hwi end", "hi", "lo start", "mid", "lo end",
                                               "task done"}));
    const uint64_t hwi = b.p.hwi_entry_cycles + 2 * b.p.swi_post_cycles + b.p.hwi_exit_cycles;
    const uint64_t swis = 3 * b.p.swi_run_cycles + 500 + 300 + b.p.swi_post_cycles + 200;
    EXPECT_EQ(finish, b.cycle(b.p.tsk_switch_cycles + 50000 + hwi + swis));
    EXPECT_EQ(lo.runs(), 1u);
    EXPECT_EQ(hi.runs(), 1u);
    EXPECT_EQ(lo.stats().preemptions, 0u) << "mid ran at lo's post, not mid-consume";
}

TEST(OsScheduling, HwiPreemptsARunningSwiAndPostingTwiceRunsTwice) {
    Bench b;
    sc_core::sc_time swi_end;
    Swi& swi = b.os.create_swi("s", 2, [&](TaskContext& c) {
        c.consume(20000);
        swi_end = c.now();
    });
    b.os.bind_hwi(4, "post", [&](TaskContext& c) { c.swi_post(swi); });
    b.os.bind_hwi(5, "busy", [&](TaskContext& c) { c.consume(700); });
    b.pulse_at(b.cycle(1000), irq_event::kExtInt4);
    b.pulse_at(b.cycle(5000), irq_event::kExtInt5);
    b.pulse_at(b.cycle(6000), irq_event::kExtInt4);  // posted again while running
    sc_core::sc_start(b.cycle(200000));
    EXPECT_EQ(swi.runs(), 2u);
    EXPECT_EQ(swi.posts(), 2u);
    EXPECT_EQ(swi.stats().preemptions, 2u);
    const uint64_t post_isr = b.p.hwi_entry_cycles + b.p.swi_post_cycles + b.p.hwi_exit_cycles;
    const uint64_t busy_isr = b.p.hwi_entry_cycles + 700 + b.p.hwi_exit_cycles;
    const uint64_t end = 1000 + 2 * post_isr + busy_isr + 2 * (b.p.swi_run_cycles + 20000);
    EXPECT_EQ(swi_end, b.cycle(end));
}

}  // namespace
}  // namespace dm642

namespace dm642 {
namespace {

using test::Bench;

// The ranging firmware's pattern: an ISR posts a semaphore that a higher task pends on.
TEST(OsScheduling, HwiPostReadiesAHigherTaskThatRunsAfterTheHwiReturns) {
    Bench b;
    Semaphore& sem = b.os.create_semaphore("field", 0);
    sc_core::sc_time high_woke, low_done;
    Task& low = b.os.create_task("low", 2, [&](TaskContext& c) {
        c.consume(100000);
        low_done = c.now();
    });
    b.os.create_task("high", 8, [&](TaskContext& c) {
        c.sem_pend(sem);
        high_woke = c.now();
        c.consume(5000);
    });
    b.os.bind_hwi(8, "edma_isr", [&](TaskContext& c) { c.sem_post(sem); });
    b.pulse_at(b.cycle(30000), irq_event::kEdmaInt);
    sc_core::sc_start(b.cycle(200000));
    const uint64_t sw = b.p.tsk_switch_cycles;
    const uint64_t isr = b.p.hwi_entry_cycles + b.p.sem_cycles + b.p.hwi_exit_cycles;
    EXPECT_EQ(high_woke, b.cycle(30000 + isr + sw));
    // low: first dispatch after high blocked; then delayed by the ISR, the switch to high,
    // high's work and the switch back.
    EXPECT_EQ(low_done, b.cycle(sw + b.p.sem_cycles + sw + 100000 + isr + sw + 5000 + sw));
    EXPECT_EQ(low.stats().preemptions, 1u);
    EXPECT_EQ(low.stats().overhead_cycles, 2 * sw);
}

TEST(OsParamsTable, DefaultsOfTheParameterTableMatchTheStructDefaults) {
    const Config config;
    const OsParams from_table = OsParams::from_config(config);
    const OsParams built_in;
    EXPECT_EQ(from_table.hwi_entry_cycles, built_in.hwi_entry_cycles);
    EXPECT_EQ(from_table.hwi_exit_cycles, built_in.hwi_exit_cycles);
    EXPECT_EQ(from_table.swi_post_cycles, built_in.swi_post_cycles);
    EXPECT_EQ(from_table.swi_run_cycles, built_in.swi_run_cycles);
    EXPECT_EQ(from_table.tsk_switch_cycles, built_in.tsk_switch_cycles);
    EXPECT_EQ(from_table.sem_cycles, built_in.sem_cycles);
    EXPECT_EQ(from_table.clk_hwi_cycles, built_in.clk_hwi_cycles);
    EXPECT_EQ(from_table.clk_prd_us, built_in.clk_prd_us);
    for (const char* name :
         {"dspbios.hwi_entry_cycles", "dspbios.hwi_exit_cycles", "dspbios.swi_post_cycles",
          "dspbios.swi_run_cycles", "dspbios.tsk_switch_cycles", "dspbios.sem_cycles",
          "dspbios.clk_hwi_cycles"}) {
        const ParamSpec* spec = platform_param_schema().find(name);
        ASSERT_NE(spec, nullptr) << name;
        EXPECT_EQ(spec->source.rfind("assumption", 0), 0u) << name << " must be an assumption";
    }
}

TEST(OsParamsTable, SetOverridesReachTheOs) {
    Config config;
    config.set_assignment("dspbios.tsk_switch_cycles=333");
    EXPECT_EQ(OsParams::from_config(config).tsk_switch_cycles, 333u);
}

}  // namespace
}  // namespace dm642

namespace dm642 {
namespace {

using test::Bench;

TEST(OsScheduling, HigherSwiPostedByAnHwiPreemptsALowerSwiMidConsume) {
    Bench b;
    sc_core::sc_time lo_end, hi_start;
    Swi& lo = b.os.create_swi("lo", 1, [&](TaskContext& c) {
        c.consume(20000);
        lo_end = c.now();
    });
    Swi& hi = b.os.create_swi("hi", 9, [&](TaskContext& c) {
        hi_start = c.now();
        c.consume(3000);
    });
    b.os.bind_hwi(4, [&](TaskContext& c) { c.swi_post(lo); });
    b.os.bind_hwi(5, [&](TaskContext& c) { c.swi_post(hi); });
    b.pulse_at(b.cycle(1000), irq_event::kExtInt4);
    b.pulse_at(b.cycle(8000), irq_event::kExtInt5);
    sc_core::sc_start(b.cycle(100000));
    const uint64_t post_isr = b.p.hwi_entry_cycles + b.p.swi_post_cycles + b.p.hwi_exit_cycles;
    EXPECT_EQ(hi_start, b.cycle(8000 + post_isr + b.p.swi_run_cycles));
    EXPECT_EQ(lo_end, b.cycle(1000 + 2 * post_isr + 2 * b.p.swi_run_cycles + 20000 + 3000));
    EXPECT_EQ(lo.stats().preemptions, 1u);
    EXPECT_EQ(hi.runs(), 1u);
}

}  // namespace
}  // namespace dm642
