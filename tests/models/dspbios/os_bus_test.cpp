// Firmware reaching the timers and the interrupt selector through the system bus, as on the
// board: register reads/writes at their DM642 addresses, remapping a timer interrupt.
#include <gtest/gtest.h>

#include "models/c64x/core.h"
#include "models/core/bus.h"
#include "models/dspbios/os.h"
#include "models/intc/interrupt_selector.h"
#include "models/timer/timer.h"

namespace dm642 {
namespace {

struct BusBench {
    ClockDomain cpu{"cpu", 600'000'000};
    C64xCore core{"core", cpu};
    Bus bus{"bus"};
    InterruptSelector intc{"intc", cpu};
    Timer timer0{"timer0", cpu};
    Timer timer1{"timer1", cpu};
    Os os{"os", core, timer0};

    BusBench() {
        core.out.bind(bus.in);
        bus.out.bind(intc.in);
        bus.out.bind(timer0.in);
        bus.out.bind(timer1.in);
        bus.map(InterruptSelector::kBase, InterruptSelector::kWindowBytes, 0, "intc");
        bus.map(Timer::kBase[0], Timer::kWindowBytes, 1, "timer0");
        bus.map(Timer::kBase[1], Timer::kWindowBytes, 2, "timer1");
        timer0.tint.bind(intc, irq_event::kTint0);
        timer1.tint.bind(intc, irq_event::kTint1);
        intc.bind_cpu(core);
    }
    uint64_t now_cycle() const { return cpu.cycle_at(sc_core::sc_time_stamp()); }
};

TEST(OsBus, FirmwareReadsTimer0AndRemapsTimer1ThroughTheBus) {
    BusBench b;
    uint32_t prd0 = 0, cnt0 = 0;
    uint64_t cnt0_cycle = 0, start1_cycle = 0, access_cycles = 0;
    tlm::tlm_response_status hole = tlm::TLM_OK_RESPONSE;
    Hwi& hwi = b.os.bind_hwi(6, "timer1_isr", [](TaskContext& c) { c.consume(100); });
    b.os.create_task("fw", 5, [&](TaskContext& c) {
        prd0 = c.read32(Timer::kBase[0] + Timer::kPrdOffset);
        cnt0_cycle = b.now_cycle();
        cnt0 = c.read32(Timer::kBase[0] + Timer::kCntOffset);
        access_cycles = b.now_cycle() - cnt0_cycle;
        c.read32(Timer::kBase[0] + 0xC, &hole);
        // IRQ_map(IRQ_EVT_TINT1, 6): INTSEL6 is MUXL bits 14:10.
        const uint32_t muxl = c.read32(InterruptSelector::kBase + InterruptSelector::kMuxlOffset);
        c.write32(InterruptSelector::kBase + InterruptSelector::kMuxlOffset,
                  (muxl & ~(0x1Fu << 10)) | (irq_event::kTint1 << 10));
        c.write32(Timer::kBase[1] + Timer::kPrdOffset, 7500);  // 100 us
        start1_cycle = b.now_cycle();
        c.write32(Timer::kBase[1] + Timer::kCtlOffset, timer_ctl::bit(timer_ctl::kGo) |
                                                           timer_ctl::bit(timer_ctl::kHld) |
                                                           timer_ctl::bit(timer_ctl::kClksrc));
        c.sleep(2);
    });
    const uint64_t end_cycle = 1'800'000;  // 3 ms
    sc_core::sc_start(b.cpu.time_of_cycle(end_cycle));
    EXPECT_EQ(prd0, 75000u) << "DSP/BIOS programmed timer 0 for 1 ms ticks";
    EXPECT_EQ(cnt0, cnt0_cycle / 8);
    EXPECT_EQ(access_cycles, 1u) << "one peripheral cycle per register access";
    EXPECT_EQ(hole, tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(b.intc.selected_event(6), static_cast<int>(irq_event::kTint1));
    // Timer 1 starts at the first tick edge after the CTL write; TINT1 every 7500 ticks.
    const uint64_t start_tick = (start1_cycle + 7) / 8;
    const uint64_t expected = (end_cycle - 1 - start_tick * 8) / (7500 * 8);
    EXPECT_EQ(b.timer1.period_interrupts(), expected);
    EXPECT_EQ(hwi.runs(), expected) << "every TINT1 reached INT6's HWI";
    EXPECT_EQ(b.os.ltime(), 2u);
}

}  // namespace
}  // namespace dm642
