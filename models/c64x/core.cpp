#include "models/c64x/core.h"

#include <algorithm>
#include <stdexcept>

#include "models/core/payload.h"

namespace dm642 {

namespace {
constexpr uint32_t kMaskableBits = 0xFFF0u;  // INT4..INT15
constexpr uint32_t kNmiBit = 1u << 1;        // IFR/IER bit 1 (NMIF / NMIE)
}  // namespace

C64xCore::C64xCore(sc_core::sc_module_name name, const ClockDomain& cpu_clock)
    : sc_core::sc_module(name), out("out"), cpu_clock_(cpu_clock) {
    out.register_invalidate_direct_mem_ptr(this, &C64xCore::invalidate_dmi);
}

ExecContext& C64xCore::create_context(const std::string& name, int priority, ContextKind kind) {
    contexts_.emplace_back(new ExecContext(name, priority, kind));
    return *contexts_.back();
}

void C64xCore::make_ready(ExecContext& ctx) {
    if (ctx.ready_)
        return;
    ctx.ready_ = true;
    ctx.ready_seq_ = ++seq_;
    reschedule();
}

void C64xCore::block(ExecContext& ctx) {
    if (!ctx.ready_)
        return;
    ctx.ready_ = false;
    reschedule();
}

void C64xCore::requeue(ExecContext& ctx) {
    ctx.ready_seq_ = ++seq_;
    reschedule();
}

void C64xCore::reschedule() {
    ExecContext* best = nullptr;
    for (auto& c : contexts_) {
        if (!c->ready_)
            continue;
        if (best == nullptr || c->priority_ > best->priority_ ||
            (c->priority_ == best->priority_ && c->ready_seq_ < best->ready_seq_)) {
            best = c.get();
        }
    }
    if (best != current_)
        switch_to(best);
}

void C64xCore::switch_to(ExecContext* next) {
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    if (current_ != nullptr) {
        ExecContext& prev = *current_;
        if (now > prev.span_start_) {
            prev.stats_.running_time += now - prev.span_start_;
            notify_span(prev, prev.span_start_, now);
        }
        // The owner is waiting for the end of its consume; wake it so it books the cycles
        // done so far and queues for the CPU again.
        if (prev.consuming_)
            prev.preempt_.notify(sc_core::SC_ZERO_TIME);
    }
    if (next == nullptr && current_ != nullptr)
        ++idle_entries_;
    current_ = next;
    if (next != nullptr) {
        next->span_start_ = now;
        ++next->stats_.dispatches;
        next->wake_.notify(sc_core::SC_ZERO_TIME);
    }
}

void C64xCore::close_span(ExecContext& ctx, const sc_core::sc_time& now) {
    if (now > ctx.span_start_) {
        ctx.stats_.running_time += now - ctx.span_start_;
        notify_span(ctx, ctx.span_start_, now);
    }
    ctx.span_start_ = now;
}

void C64xCore::notify_span(const ExecContext& ctx, const sc_core::sc_time& begin,
                           const sc_core::sc_time& end) {
    for (const SpanListener& listener : span_listeners_)
        listener(ctx, begin, end);
}

void C64xCore::close_open_span() {
    if (current_ != nullptr)
        close_span(*current_, sc_core::sc_time_stamp());
}

void C64xCore::set_activity(ExecContext& ctx, const std::string& activity) {
    if (ctx.activity_ == activity)
        return;
    if (current_ == &ctx)
        close_span(ctx, sc_core::sc_time_stamp());
    ctx.activity_ = activity;
}

void C64xCore::wait_dispatch(ExecContext& ctx) {
    while (current_ != &ctx)
        sc_core::wait(ctx.wake_);
    if (dispatch_cost_) {
        const uint64_t cost = dispatch_cost_(ctx);
        if (cost > 0)
            consume(ctx, cost, CycleKind::kOverhead);
    }
}

void C64xCore::consume(ExecContext& ctx, uint64_t cycles, CycleKind kind) {
    consume(ctx, {CycleSpan{cycles, kind}});
}

void C64xCore::consume(ExecContext& ctx, std::initializer_list<CycleSpan> parts) {
    uint64_t remaining = 0;
    for (const CycleSpan& p : parts)
        remaining += p.cycles;
    const CycleSpan* part = parts.begin();
    uint64_t left_in_part = part != parts.end() ? part->cycles : 0;
    // Books `done` cycles to the parts in order.
    auto book = [&](uint64_t done) {
        while (done > 0 && part != parts.end()) {
            const uint64_t n = std::min(done, left_in_part);
            account(ctx, n, part->kind);
            done -= n;
            left_in_part -= n;
            while (left_in_part == 0 && ++part != parts.end())
                left_in_part = part->cycles;
        }
    };
    if (remaining == 0)
        wait_dispatch(ctx);
    while (remaining > 0) {
        wait_dispatch(ctx);
        const sc_core::sc_time now = sc_core::sc_time_stamp();
        // Work starts on a CPU cycle boundary; an interrupt arriving mid-cycle is taken at
        // the end of the cycle in progress.
        const uint64_t start = cpu_clock_.next_cycle_at_or_after(now);
        const sc_core::sc_time end = cpu_clock_.time_of_cycle(start + remaining);
        ctx.consuming_ = true;
        sc_core::wait(end - now, ctx.preempt_);
        ctx.consuming_ = false;
        const uint64_t reached = cpu_clock_.next_cycle_at_or_after(sc_core::sc_time_stamp());
        const uint64_t done = std::min(remaining, reached > start ? reached - start : 0);
        remaining -= done;
        book(done);
        if (remaining > 0 && current_ != &ctx)
            ++ctx.stats_.preemptions;
    }
}

void C64xCore::account(ExecContext& ctx, uint64_t cycles, CycleKind kind) {
    switch (kind) {
        case CycleKind::kCpu:
            ctx.stats_.cpu_cycles += cycles;
            break;
        case CycleKind::kStall:
            ctx.stats_.stall_cycles += cycles;
            break;
        case CycleKind::kOverhead:
            ctx.stats_.overhead_cycles += cycles;
            break;
    }
    busy_cycles_ += cycles;
}

uint64_t C64xCore::idle_cycles() const {
    const uint64_t now = cpu_clock_.cycle_at(sc_core::sc_time_stamp());
    return now > busy_cycles_ ? now - busy_cycles_ : 0;
}

double C64xCore::load() const {
    const uint64_t now = cpu_clock_.cycle_at(sc_core::sc_time_stamp());
    return now == 0 ? 0.0 : static_cast<double>(busy_cycles_) / static_cast<double>(now);
}

// --- Interrupts -------------------------------------------------------------------------

void C64xCore::raise_interrupt(unsigned cpu_int) {
    if (cpu_int >= 16 || cpu_int == 0 || cpu_int == 2 || cpu_int == 3)
        return;  // reserved
    set_ifr(ifr_ | 1u << cpu_int);
    try_take_interrupt();
}

void C64xCore::bind_interrupt(unsigned cpu_int, ExecContext& handler) {
    if (cpu_int >= 16 || (cpu_int != 1 && cpu_int < 4)) {
        throw std::invalid_argument(std::string(name()) + ": CPU interrupt " +
                                    std::to_string(cpu_int) + " cannot take a handler (1, 4-15)");
    }
    handlers_[cpu_int] = &handler;
}

void C64xCore::try_take_interrupt() {
    if ((ifr_ & kNmiBit) && (ier_ & kNmiBit) && !in_nmi_ && handlers_[1] != nullptr) {
        set_ifr(ifr_ & ~kNmiBit);
        in_nmi_ = true;
        ++interrupts_taken_;
        make_ready(*handlers_[1]);
        return;
    }
    // Maskable interrupts need GIE and NMIE (C6000: NMIE = 0 disables all non-reset
    // interrupts); the model does not nest them (GIE is cleared while an ISR runs).
    if (in_isr_ || in_nmi_ || !gie_ || !(ier_ & kNmiBit))
        return;
    const uint32_t pending = ifr_ & ier_ & kMaskableBits;
    for (unsigned n = 4; n <= 15; ++n) {  // INT4 has the highest priority
        if (!(pending & (1u << n)) || handlers_[n] == nullptr)
            continue;
        set_ifr(ifr_ & ~(1u << n));
        in_isr_ = true;
        gie_ = false;
        ++interrupts_taken_;
        make_ready(*handlers_[n]);
        return;
    }
}

void C64xCore::end_interrupt(ExecContext& handler) {
    if (&handler == handlers_[1] && in_nmi_) {
        in_nmi_ = false;
    } else {
        in_isr_ = false;
        gie_ = true;  // B IRP restores GIE from PGIE, which was set when the ISR was taken
    }
    // Take the next pending interrupt before the interrupted context is resumed, as the
    // hardware does when IFR still has enabled bits on return. Block first: when the pending
    // interrupt is this handler's own (a second edge during the ISR), taking it makes the
    // handler ready again, and a later block() would drop that and hang the CPU in the ISR.
    block(handler);
    try_take_interrupt();
}

void C64xCore::set_ifr(uint32_t value) {
    if (value == ifr_)
        return;
    ifr_ = value;
    for (const IfrObserver& observer : ifr_observers_)
        observer(ifr_);
}

void C64xCore::set_ier(uint32_t value) {
    ier_ = value | 1u;
    try_take_interrupt();
}

void C64xCore::write_isr(uint32_t mask) {
    set_ifr(ifr_ | (mask & kMaskableBits));
    try_take_interrupt();
}

void C64xCore::write_icr(uint32_t mask) {
    set_ifr(ifr_ & ~(mask & kMaskableBits));
}

void C64xCore::set_gie(bool enable) {
    gie_ = enable;
    if (enable)
        try_take_interrupt();
}

// --- Memory -----------------------------------------------------------------------------

tlm::tlm_response_status C64xCore::transport(ExecContext& ctx, tlm::tlm_command cmd,
                                             uint64_t address, void* data, unsigned length) {
    wait_dispatch(ctx);
    if (out.size() == 0)
        return tlm::TLM_ADDRESS_ERROR_RESPONSE;
    tlm::tlm_generic_payload tx;
    prepare_payload(tx, cmd, address, data, length);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    out->b_transport(tx, delay);
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    const uint64_t stall =
        cpu_clock_.next_cycle_at_or_after(now + delay) - cpu_clock_.next_cycle_at_or_after(now);
    if (stall > 0)
        consume(ctx, stall, CycleKind::kStall);
    return tx.get_response_status();
}

uint8_t* C64xCore::dmi_pointer(uint64_t address, uint64_t length, bool for_write) {
    if (length == 0)
        return nullptr;
    const uint64_t last = address + length - 1;
    auto usable = [&](const tlm::tlm_dmi& d) {
        return address >= d.get_start_address() && last <= d.get_end_address() &&
               (for_write ? d.is_write_allowed() : d.is_read_allowed());
    };
    for (const tlm::tlm_dmi& d : dmi_regions_) {
        if (usable(d))
            return d.get_dmi_ptr() + (address - d.get_start_address());
    }
    if (out.size() == 0)
        return nullptr;
    tlm::tlm_generic_payload tx;
    tx.set_command(for_write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
    tx.set_address(address);
    tlm::tlm_dmi dmi;
    if (!out->get_direct_mem_ptr(tx, dmi) || !usable(dmi))
        return nullptr;
    dmi_regions_.push_back(dmi);
    return dmi.get_dmi_ptr() + (address - dmi.get_start_address());
}

void C64xCore::invalidate_dmi(sc_dt::uint64 start, sc_dt::uint64 end) {
    dmi_regions_.erase(std::remove_if(dmi_regions_.begin(), dmi_regions_.end(),
                                      [&](const tlm::tlm_dmi& d) {
                                          return d.get_start_address() <= end &&
                                                 d.get_end_address() >= start;
                                      }),
                       dmi_regions_.end());
}

}  // namespace dm642
