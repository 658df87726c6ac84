#include "models/intc/interrupt_selector.h"

namespace dm642 {

namespace {

// INTSEL field shifts within MUXL (INT4..INT9) and MUXH (INT10..INT15), csl_irqhal.h.
constexpr unsigned kFieldShift[6] = {0, 5, 10, 16, 21, 26};
constexpr uint32_t kMuxWriteMask = 0x7FFF7FFFu;  // the six 5-bit fields; other bits reserved

bool maskable(unsigned cpu_int) {
    return cpu_int >= 4 && cpu_int <= 15;
}

}  // namespace

InterruptSelector::InterruptSelector(sc_core::sc_module_name name, const ClockDomain& clock)
    : Peripheral(name, kWindowBytes, clock),
      muxh_("MUXH", kMuxhOffset, kMuxhReset, Access::kReadWrite, kMuxWriteMask),
      muxl_("MUXL", kMuxlOffset, kMuxlReset, Access::kReadWrite, kMuxWriteMask),
      extpol_("EXTPOL", kExtpolOffset, 0, Access::kReadWrite, 0xFu) {
    add_register(muxh_);
    add_register(muxl_);
    add_register(extpol_);
}

int InterruptSelector::selected_event(unsigned cpu_int) const {
    if (!maskable(cpu_int))
        return -1;
    const unsigned index = (cpu_int - 4) % 6;
    const uint32_t reg = cpu_int < 10 ? muxl_.value() : muxh_.value();
    return static_cast<int>(get_field(reg, kFieldShift[index], 5));
}

void InterruptSelector::map(unsigned event_id, unsigned cpu_int) {
    if (!maskable(cpu_int) || event_id >= irq_event::kCount)
        return;
    Register& reg = cpu_int < 10 ? muxl_ : muxh_;
    reg.set(set_field(reg.value(), kFieldShift[(cpu_int - 4) % 6], 5, event_id));
}

void InterruptSelector::on_event(unsigned event_id) {
    ++stats_.events_in;
    for (const EventObserver& observer : event_observers_)
        observer(event_id);
    if (event_id >= irq_event::kCount) {
        ++stats_.events_invalid;
        return;
    }
    // EXTPOL only inverts the sense of the external pins EXT_INT4-7; the board delivers
    // edges already, so the polarity is stored for the firmware and not applied here.
    bool routed = false;
    for (unsigned cpu_int = 4; cpu_int <= 15; ++cpu_int) {
        if (selected_event(cpu_int) != static_cast<int>(event_id))
            continue;
        routed = true;
        ++stats_.cpu_interrupts_out;
        if (cpu_ != nullptr)
            cpu_->raise_interrupt(cpu_int);
    }
    if (!routed)
        ++stats_.events_unrouted;
}

}  // namespace dm642
