// CLK (CPU/8 high-resolution time, tick count) and the core's memory path.
#include <gtest/gtest.h>

#include <tlm_utils/simple_target_socket.h>

#include <array>
#include <cstring>

#include "tests/models/dspbios/bench.h"

namespace dm642 {
namespace {

using test::Bench;

TEST(OsClk, GethtimeCountsCpuCyclesOver8) {
    Bench b;
    uint32_t h0 = 0, h1 = 0, h2 = 0;
    uint64_t c0 = 0, c1 = 0, c2 = 0;
    uint32_t countspms = 0, prd = 0, ltime = 0;
    b.os.create_task("t", 5, [&](TaskContext& c) {
        countspms = c.clk_countspms();
        prd = c.clk_getprd();
        h0 = c.clk_gethtime();
        c0 = b.now_cycle();
        c.consume(80000);
        h1 = c.clk_gethtime();
        c1 = b.now_cycle();
        c.consume(1'200'000);  // 2 ms: two CLK ticks interrupt it
        h2 = c.clk_gethtime();
        c2 = b.now_cycle();
        ltime = c.clk_getltime();
    });
    sc_core::sc_start(b.cycle(4 * Bench::kTickCycles));
    EXPECT_EQ(countspms, 75000u);
    EXPECT_EQ(prd, 75000u);
    EXPECT_EQ(c0, b.p.tsk_switch_cycles);
    EXPECT_EQ(h0, c0 / 8);
    EXPECT_EQ(h1 - h0, 10000u);
    EXPECT_EQ(c2 - c1, 1'200'000 + 2 * b.clk_cost());
    EXPECT_EQ(h2, c2 / 8) << "the timer started with the OS at time 0";
    EXPECT_EQ(ltime, 2u);
}

TEST(OsClk, GetltimeCountsTimerTicksAndSleepWakesOnTheTick) {
    Bench b;
    uint32_t after_sleep = 0, at_10_5ms = 0;
    uint64_t done_cycle = 0;
    sc_core::sc_time woke;
    b.os.create_task("t", 5, [&](TaskContext& c) {
        c.sleep(3);
        woke = c.now();
        after_sleep = c.clk_getltime();
        c.consume(10 * Bench::kTickCycles + Bench::kTickCycles / 2 - b.now_cycle());
        at_10_5ms = c.clk_getltime();
        done_cycle = b.now_cycle();
    });
    sc_core::sc_start(b.cycle(12 * Bench::kTickCycles));
    EXPECT_EQ(after_sleep, 3u);
    EXPECT_EQ(woke, b.cycle(3 * Bench::kTickCycles + b.clk_cost() + b.p.tsk_switch_cycles));
    // The consume was stretched by the cost of ticks 4..10: it ends just after 10.5 ms.
    EXPECT_EQ(done_cycle, 10 * Bench::kTickCycles + Bench::kTickCycles / 2 + 7 * b.clk_cost());
    EXPECT_EQ(at_10_5ms, 10u);
    // sc_start(12 ms) ends before the events of 12 ms itself.
    EXPECT_EQ(b.os.clk_hwi().runs(), 11u);
    EXPECT_EQ(b.os.ltime(), 11u);
    EXPECT_EQ(b.timer0.period_interrupts(), 11u);
}

TEST(OsClk, ClkPeriodFollowsTheParameter) {
    OsParams p;
    p.clk_prd_us = 500;
    Bench b(p);
    uint32_t prd = 0;
    b.os.create_task("t", 5, [&](TaskContext& c) { prd = c.clk_getprd(); });
    sc_core::sc_start(b.cycle(3 * Bench::kTickCycles + 1000));  // tick 6's HWI has run
    EXPECT_EQ(prd, 37500u);
    EXPECT_EQ(b.os.ltime(), 6u);
}

// A memory target: b_transport annotates 10 ns, DMI granted for the first 4 KiB only.
struct TestMemory : sc_core::sc_module {
    tlm_utils::simple_target_socket<TestMemory> in{"in"};
    std::array<uint8_t, 8192> bytes{};
    static constexpr uint64_t kBase = 0x80000000u;
    explicit TestMemory(sc_core::sc_module_name name) : sc_core::sc_module(name) {
        in.register_b_transport(this, &TestMemory::b_transport);
        in.register_get_direct_mem_ptr(this, &TestMemory::get_dmi);
    }
    void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
        const uint64_t a = tx.get_address();
        if (a < kBase || a + tx.get_data_length() > kBase + bytes.size()) {
            tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
            return;
        }
        uint8_t* p = bytes.data() + (a - kBase);
        if (tx.is_read())
            std::memcpy(tx.get_data_ptr(), p, tx.get_data_length());
        if (tx.is_write())
            std::memcpy(p, tx.get_data_ptr(), tx.get_data_length());
        delay += sc_core::sc_time(10, sc_core::SC_NS);
        tx.set_response_status(tlm::TLM_OK_RESPONSE);
    }
    bool get_dmi(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi) {
        if (tx.get_address() >= kBase + 4096)
            return false;
        dmi.set_dmi_ptr(bytes.data());
        dmi.set_start_address(kBase);
        dmi.set_end_address(kBase + 4095);
        dmi.allow_read_write();
        return true;
    }
};

TEST(CoreMemory, BusAccessesChargeStallCyclesAndDmiGivesHostPointers) {
    Bench b;
    TestMemory mem("mem");
    b.core.out.bind(mem.in);
    uint32_t value = 0;
    tlm::tlm_response_status bad = tlm::TLM_OK_RESPONSE;
    uint8_t* granted = nullptr;
    uint8_t* refused = reinterpret_cast<uint8_t*>(1);
    uint64_t t0 = 0, t1 = 0;
    Task& task = b.os.create_task("t", 5, [&](TaskContext& c) {
        t0 = b.now_cycle();
        c.write32(TestMemory::kBase + 0x10, 0xDEADBEEFu);
        value = c.read32(TestMemory::kBase + 0x10);
        t1 = b.now_cycle();
        c.read32(0x1000, &bad);
        granted = c.dmi_pointer(TestMemory::kBase + 0x10, 4, false);
        refused = c.dmi_pointer(TestMemory::kBase + 5000, 4, false);
    });
    sc_core::sc_start(b.cycle(100000));
    EXPECT_EQ(value, 0xDEADBEEFu);
    EXPECT_EQ(t1 - t0, 12u) << "10 ns = 6 CPU cycles per access at 600 MHz";
    EXPECT_EQ(bad, tlm::TLM_ADDRESS_ERROR_RESPONSE);
    ASSERT_NE(granted, nullptr);
    uint32_t via_dmi = 0;
    std::memcpy(&via_dmi, granted, 4);
    EXPECT_EQ(via_dmi, 0xDEADBEEFu);
    EXPECT_EQ(refused, nullptr);
    EXPECT_EQ(task.stats().stall_cycles, 12u) << "the refused access annotated no delay";
}

TEST(CoreMemory, UnboundCoreAnswersAddressErrors) {
    Bench b;
    tlm::tlm_response_status st = tlm::TLM_OK_RESPONSE;
    uint8_t* dmi = reinterpret_cast<uint8_t*>(1);
    b.os.create_task("t", 5, [&](TaskContext& c) {
        c.read32(0x80000000u, &st);
        dmi = c.dmi_pointer(0x80000000u, 4, true);
    });
    sc_core::sc_start(b.cycle(10000));
    EXPECT_EQ(st, tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(dmi, nullptr);
}

}  // namespace
}  // namespace dm642

namespace dm642 {
namespace {

using test::Bench;

struct Span {
    std::string who, what;
    sc_core::sc_time begin, end;
};

TEST(CoreTimeline, SpansFollowOwnershipAndActivityLabels) {
    Bench b;
    std::vector<Span> spans;
    b.core.set_span_listener(
        [&](const ExecContext& ctx, const sc_core::sc_time& begin, const sc_core::sc_time& end) {
            spans.push_back({ctx.name(), ctx.activity(), begin, end});
        });
    b.os.create_task("rt", 5, [&](TaskContext& c) {
        c.set_activity("gauss");
        c.consume(10000);
        c.set_activity("sobel");
        c.consume(20000);
        c.set_activity("");
    });
    b.os.bind_hwi(4, "isr", [&](TaskContext& c) { c.consume(100); });
    b.pulse_at(b.cycle(15000), irq_event::kExtInt4);
    sc_core::sc_start(b.cycle(100000));
    const uint64_t sw = b.p.tsk_switch_cycles;
    const uint64_t isr = b.p.hwi_entry_cycles + 100 + b.p.hwi_exit_cycles;
    ASSERT_EQ(spans.size(), 5u);
    EXPECT_EQ(spans[0].who, "rt");
    EXPECT_EQ(spans[0].what, "");
    EXPECT_EQ(spans[0].end, b.cycle(sw));
    EXPECT_EQ(spans[1].what, "gauss");
    EXPECT_EQ(spans[1].end, b.cycle(sw + 10000));
    EXPECT_EQ(spans[2].what, "sobel");
    EXPECT_EQ(spans[2].end, b.cycle(15000));
    EXPECT_EQ(spans[3].who, "isr");
    EXPECT_EQ(spans[3].begin, b.cycle(15000));
    EXPECT_EQ(spans[3].end, b.cycle(15000 + isr));
    // The rest of sobel after the ISR, closed when the task clears its label.
    EXPECT_EQ(spans[4].who, "rt");
    EXPECT_EQ(spans[4].what, "sobel");
    EXPECT_EQ(spans[4].begin, b.cycle(15000 + isr));
    EXPECT_EQ(spans[4].end, b.cycle(sw + 30000 + isr));
}

}  // namespace
}  // namespace dm642
