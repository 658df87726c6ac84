// Pulse-type system events: EDMA synchronisation events (VP threshold, timer) and CPU
// interrupt events (EDMA_INT, TINTx, VPx). The DM642 routes these as edges, so they are method
// calls, not level signals: a level sc_signal raised and lowered in one delta would be lost.
// Receivers latch the event (ER, IFR) and do their own scheduling; models that want a
// waveform trace the receiver's latched state (waves.vcd).
#pragma once

#include <cstdint>

namespace dm642 {

class EventReceiver {
public:
    virtual ~EventReceiver() = default;
    // Called at the simulated time of the edge (sc_time_stamp(); senders that run ahead in
    // temporal decoupling must sync before pulsing).
    virtual void on_event(unsigned event_id) = 0;
    // `count` edges at once (the field-level video port raises a field's events together);
    // receivers that can take them as a batch override it.
    virtual void on_events(unsigned event_id, uint64_t count) {
        for (uint64_t i = 0; i < count; ++i)
            on_event(event_id);
    }
};

// The sender's side: bound once by the board, pulsed by the model. An unbound line counts
// pulses but goes nowhere (a peripheral whose event the firmware does not use).
class EventLine {
public:
    void bind(EventReceiver& receiver, unsigned event_id) {
        receiver_ = &receiver;
        event_id_ = event_id;
    }
    bool bound() const { return receiver_ != nullptr; }
    unsigned event_id() const { return event_id_; }
    void pulse() {
        ++pulses_;
        if (receiver_ != nullptr)
            receiver_->on_event(event_id_);
    }
    void pulse(uint64_t count) {
        pulses_ += count;
        if (receiver_ != nullptr && count > 0)
            receiver_->on_events(event_id_, count);
    }
    uint64_t pulses() const { return pulses_; }

private:
    EventReceiver* receiver_ = nullptr;
    unsigned event_id_ = 0;
    uint64_t pulses_ = 0;
};

}  // namespace dm642
