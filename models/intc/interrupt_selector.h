// C64x interrupt selector of the DM642: maps the 32 system events (TINT0, EDMA_INT, VINTx, ...)
// onto the twelve maskable CPU interrupts INT4..INT15 through MUXH/MUXL. The selector only
// routes edges; the CPU-side flag and enable registers (IFR, IER, ISR, ICR, GIE, NMIE) belong
// to the core (models/c64x/core.h), as on the chip, where they are CPU control registers.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "models/core/event_line.h"
#include "models/core/peripheral.h"

namespace dm642 {

// System event numbers of the DM642 (TI CSL csl_irq.h, IRQ_EVT_*; DM642-specific ones marked
// "DM642" there). Peripherals bind their EventLines to the selector with these ids.
namespace irq_event {
constexpr unsigned kDspInt = 0;
constexpr unsigned kTint0 = 1;
constexpr unsigned kTint1 = 2;
constexpr unsigned kSdIntA = 3;
constexpr unsigned kExtInt4 = 4;
constexpr unsigned kExtInt5 = 5;
constexpr unsigned kExtInt6 = 6;
constexpr unsigned kExtInt7 = 7;
constexpr unsigned kEdmaInt = 8;
constexpr unsigned kEmuDtDma = 9;
constexpr unsigned kEmuRtdxRx = 10;
constexpr unsigned kEmuRtdxTx = 11;
constexpr unsigned kXint0 = 12;
constexpr unsigned kRint0 = 13;
constexpr unsigned kXint1 = 14;
constexpr unsigned kRint1 = 15;
constexpr unsigned kGpInt0 = 16;
constexpr unsigned kXint2 = 17;  // not bonded out on the DM642 (no McBSP2); kept for the map
constexpr unsigned kRint2 = 18;
constexpr unsigned kTint2 = 19;
constexpr unsigned kSdIntB = 20;
constexpr unsigned kPciWake = 21;
constexpr unsigned kI2cInt0 = 22;  // csl_irq.h also names 22 QDMAERR on other C64x parts
constexpr unsigned kI2cInt1 = 23;
constexpr unsigned kMacInt = 24;
constexpr unsigned kVint0 = 25;
constexpr unsigned kVint1 = 26;
constexpr unsigned kVint2 = 27;
constexpr unsigned kAxint0 = 28;
constexpr unsigned kArint0 = 29;
constexpr unsigned kCount = 32;  // IRQ_EVENT_CNT
}  // namespace irq_event

// The CPU side of the selector's outputs: the core latches IFR bit `cpu_int` (4..15).
class CpuInterruptInput {
public:
    virtual ~CpuInterruptInput() = default;
    virtual void raise_interrupt(unsigned cpu_int) = 0;
};

struct InterruptSelectorStats {
    uint64_t events_in = 0;        // pulses received
    uint64_t events_unrouted = 0;  // pulses whose event no INTSEL field selects
    uint64_t events_invalid = 0;   // pulses with an event id >= 32
    uint64_t cpu_interrupts_out = 0;
};

class InterruptSelector : public Peripheral, public EventReceiver {
public:
    static constexpr uint64_t kBase = 0x019C0000u;  // csl_irqhal.h _IRQ_MUXH_ADDR
    // DM642 memory map reserves 0x019C0000-0x019FFFFF (256 KiB) for the selector; only
    // MUXH/MUXL/EXTPOL are decoded, everything else answers TLM_ADDRESS_ERROR_RESPONSE.
    static constexpr uint64_t kWindowBytes = 0x40000u;
    static constexpr uint32_t kMuxhOffset = 0x0;
    static constexpr uint32_t kMuxlOffset = 0x4;
    static constexpr uint32_t kExtpolOffset = 0x8;
    // Reset values from the INTSEL*_DEFAULT fields of csl_irqhal.h: INT4..9 = events 4..9,
    // INT10 = 3 (SDINT), INT11 = 10, INT12 = 11, INT13 = 0 (DSPINT), INT14 = 1 (TINT0),
    // INT15 = 2 (TINT1).
    static constexpr uint32_t kMuxhReset = 0x08202D43u;
    static constexpr uint32_t kMuxlReset = 0x250718A4u;

    InterruptSelector(sc_core::sc_module_name name, const ClockDomain& clock);

    void bind_cpu(CpuInterruptInput& cpu) { cpu_ = &cpu; }

    // EventReceiver: a system event edge; forwarded to every CPU interrupt selecting it.
    void on_event(unsigned event_id) override;

    // The system event currently selected for CPU interrupt 4..15; -1 for other numbers.
    int selected_event(unsigned cpu_int) const;
    // Model-side helper for tests and the board: writes the INTSEL field of `cpu_int`.
    void map(unsigned event_id, unsigned cpu_int);

    const InterruptSelectorStats& selector_stats() const { return stats_; }

    // Observers of every system event edge received (timeline and waves writers), called in
    // the order added with the event id, at the edge's time, before it is routed.
    using EventObserver = std::function<void(unsigned event_id)>;
    void add_event_observer(EventObserver observer) {
        event_observers_.push_back(std::move(observer));
    }

private:
    Register muxh_;
    Register muxl_;
    Register extpol_;
    CpuInterruptInput* cpu_ = nullptr;
    InterruptSelectorStats stats_;
    std::vector<EventObserver> event_observers_;
};

}  // namespace dm642
