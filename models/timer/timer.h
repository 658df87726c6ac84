// One DM642 32-bit general-purpose timer (CTL/PRD/CNT, TI CSL csl_timerhal.h). Event-driven:
// CNT is derived from the simulated time when read, and one sc_event is scheduled per period
// (never per tick), as in VCML's sp804. The internal clock is CPU/8 (CTL.CLKSRC = 1 on C64x),
// counted on CPU cycle boundaries so no rounding drift accumulates.
#pragma once

#include <systemc>

#include <cstdint>

#include "models/core/event_line.h"
#include "models/core/peripheral.h"

namespace dm642 {

// CTL fields (lsb, width), csl_timerhal.h _TIMER_CTL_*_SHIFT/_MASK.
namespace timer_ctl {
constexpr unsigned kFunc = 0;     // 0 = TOUT is GPIO, 1 = timer output
constexpr unsigned kInvout = 1;   // invert TOUT
constexpr unsigned kDatout = 2;   // TOUT value when FUNC = 0
constexpr unsigned kDatin = 3;    // TINP pin value (read-only)
constexpr unsigned kPwid = 4;     // pulse width: 0 = one, 1 = two timer clocks
constexpr unsigned kGo = 6;       // 1 = reset CNT and start (when HLD = 1); self-clearing
constexpr unsigned kHld = 7;      // 0 = counter held (TIMER_CTL_HLD_YES = 0), 1 = counting
constexpr unsigned kCp = 8;       // 0 = pulse mode, 1 = clock (50 % duty) mode
constexpr unsigned kClksrc = 9;   // 0 = external TINP, 1 = internal CPU/8 on C64x
constexpr unsigned kInvinp = 10;  // invert TINP
constexpr unsigned kTstat = 11;   // timer status (read-only)
constexpr uint32_t bit(unsigned lsb) {
    return 1u << lsb;
}
}  // namespace timer_ctl

class Timer : public Peripheral {
public:
    static constexpr uint64_t kBase[3] = {0x01940000u, 0x01980000u, 0x01AC0000u};
    // Each timer owns a 256 KiB slot of the DM642 memory map; only CTL/PRD/CNT decode.
    static constexpr uint64_t kWindowBytes = 0x40000u;
    static constexpr uint32_t kCtlOffset = 0x0;
    static constexpr uint32_t kPrdOffset = 0x4;
    static constexpr uint32_t kCntOffset = 0x8;
    static constexpr uint64_t kCpuCyclesPerTick = 8;  // TIMER_CTL_CLKSRC_CPUOVR8

    // TINT to the interrupt selector (event irq_event::kTint0/1/2) and the same edge to the
    // EDMA as a synchronisation event; either may stay unbound.
    EventLine tint;
    EventLine tint_edma;

    // `cpu_clock` is the C64x core clock; the timer counts every 8th CPU cycle.
    Timer(sc_core::sc_module_name name, const ClockDomain& cpu_clock);

    // Model-side views (no bus timing), used by DSP/BIOS CLK and by tests.
    uint32_t counter() const;  // CNT at sc_time_stamp()
    uint32_t period() const { return prd_.value(); }
    bool counting() const { return running_; }
    uint64_t period_interrupts() const { return interrupts_; }
    // Time of the next TINT; SC_ZERO_TIME when none is scheduled.
    sc_core::sc_time next_interrupt_time() const;

private:
    bool window_access(tlm::tlm_generic_payload& tx, uint64_t offset, bool debug) override;

    uint64_t tick_floor(const sc_core::sc_time& t) const;
    uint64_t tick_ceil(const sc_core::sc_time& t) const;
    uint32_t counter_at_tick(uint64_t tick) const;
    uint32_t tstat_now() const;
    // Restarts counting from `cnt` at tick `tick` and schedules the next TINT.
    void anchor(uint64_t tick, uint32_t cnt);
    void stop();
    void schedule();
    uint32_t write_ctl(uint32_t written, uint32_t old);
    void on_period();
    void deliver_due_now();

    const ClockDomain& cpu_clock_;
    Register ctl_;
    Register prd_;
    Register cnt_;  // holds the value while halted; derived while counting
    sc_core::sc_event period_event_;

    bool running_ = false;
    uint64_t anchor_tick_ = 0;
    uint32_t anchor_cnt_ = 0;
    uint64_t first_due_tick_ = 0;  // first TINT after the anchor
    uint64_t next_due_tick_ = 0;   // TINT the event is scheduled for
    bool due_scheduled_ = false;
    uint64_t last_due_tick_ = 0;  // most recent TINT, for TSTAT
    bool any_due_ = false;
    uint64_t interrupts_ = 0;
};

}  // namespace dm642
