// The DSP/BIOS test bench: core + interrupt selector + timer 0 + Os, wired like the board
// (TINT0 -> INT14 through the reset MUXH). Each TEST builds one and calls sc_start once.
#pragma once

#include <systemc>

#include <string>
#include <vector>

#include "models/c64x/core.h"
#include "models/dspbios/os.h"
#include "models/intc/interrupt_selector.h"
#include "models/timer/timer.h"
#include "tests/support/socket_binder.h"

namespace dm642::test {

using dm642::testing::SocketBinder;

struct Bench {
    ClockDomain cpu{"cpu", 600'000'000};
    C64xCore core{"core", cpu};
    InterruptSelector intc{"intc", cpu};
    Timer timer0{"timer0", cpu};
    SocketBinder d0{"d0"}, d1{"d1"};
    OsParams p;
    Os os;
    std::vector<std::string> log;

    explicit Bench(OsParams params = {}) : p(params), os("os", core, timer0, params) {
        d0.out.bind(intc.in);
        d1.out.bind(timer0.in);
        timer0.tint.bind(intc, irq_event::kTint0);
        intc.bind_cpu(core);
    }
    sc_core::sc_time cycle(uint64_t n) const { return cpu.time_of_cycle(n); }
    uint64_t now_cycle() const { return cpu.cycle_at(sc_core::sc_time_stamp()); }
    // A device edge on system event `event` at time t (EXT_INT4 reaches INT4 at reset).
    void pulse_at(sc_core::sc_time t, unsigned event) {
        sc_core::sc_spawn(
            [this, t, event] {
                sc_core::wait(t);
                intc.on_event(event);
            },
            sc_core::sc_gen_unique_name("device"));
    }
    // One CLK tick's cost to whatever it interrupts.
    uint64_t clk_cost() const { return p.hwi_entry_cycles + p.clk_hwi_cycles + p.hwi_exit_cycles; }
    static constexpr uint64_t kTickCycles = 600'000;  // 1 ms at 600 MHz
};

}  // namespace dm642::test
