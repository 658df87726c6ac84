#include "models/timer/timer.h"

#include <cstring>

namespace dm642 {

namespace {
using namespace timer_ctl;
// Writable CTL bits: FUNC, INVOUT, DATOUT, PWID, GO, HLD, C/P, CLKSRC, INVINP. DATIN and
// TSTAT are read-only; bits 5 and 12-31 are reserved.
constexpr uint32_t kCtlWriteMask = bit(kFunc) | bit(kInvout) | bit(kDatout) | bit(kPwid) |
                                   bit(kGo) | bit(kHld) | bit(kCp) | bit(kClksrc) | bit(kInvinp);
constexpr uint64_t kWrap = 1ull << 32;
}  // namespace

Timer::Timer(sc_core::sc_module_name name, const ClockDomain& cpu_clock)
    : Peripheral(name, kWindowBytes, cpu_clock),
      cpu_clock_(cpu_clock),
      ctl_("CTL", kCtlOffset, 0, Access::kReadWrite, kCtlWriteMask),
      prd_("PRD", kPrdOffset, 0),
      cnt_("CNT", kCntOffset, 0) {
    add_register(ctl_);
    add_register(prd_);
    add_register(cnt_);
    ctl_.on_write([this](uint32_t written, uint32_t old) { return write_ctl(written, old); });
    ctl_.on_read(
        [this](uint32_t stored) { return (stored & ~bit(kTstat)) | (tstat_now() << kTstat); });
    prd_.on_write([this](uint32_t written, uint32_t) {
        if (!running_)
            return written;
        const uint64_t tick = tick_floor(sc_core::sc_time_stamp());
        const uint32_t cnt = counter_at_tick(tick);
        prd_.set(written);
        anchor(tick, cnt);
        return written;
    });
    cnt_.on_write([this](uint32_t written, uint32_t) {
        deliver_due_now();
        if (running_)
            anchor(tick_floor(sc_core::sc_time_stamp()), written);
        return written;
    });
    SC_HAS_PROCESS(Timer);
    SC_METHOD(on_period);
    sensitive << period_event_;
    dont_initialize();
}

uint64_t Timer::tick_floor(const sc_core::sc_time& t) const {
    return cpu_clock_.cycle_at(t) / kCpuCyclesPerTick;
}

uint64_t Timer::tick_ceil(const sc_core::sc_time& t) const {
    const uint64_t cycle = cpu_clock_.next_cycle_at_or_after(t);
    return (cycle + kCpuCyclesPerTick - 1) / kCpuCyclesPerTick;
}

uint32_t Timer::counter_at_tick(uint64_t tick) const {
    if (!running_ || tick < anchor_tick_)
        return running_ ? anchor_cnt_ : cnt_.value();
    const uint64_t elapsed = tick - anchor_tick_;
    const uint64_t prd = prd_.value();
    const uint64_t first_len = first_due_tick_ - anchor_tick_;
    if (prd == 0 || elapsed < first_len)
        return static_cast<uint32_t>((anchor_cnt_ + elapsed) % kWrap);
    return static_cast<uint32_t>((elapsed - first_len) % prd);
}

uint32_t Timer::counter() const {
    return counter_at_tick(tick_floor(sc_core::sc_time_stamp()));
}

sc_core::sc_time Timer::next_interrupt_time() const {
    return due_scheduled_ ? cpu_clock_.time_of_cycle(next_due_tick_ * kCpuCyclesPerTick)
                          : sc_core::SC_ZERO_TIME;
}

uint32_t Timer::tstat_now() const {
    const uint32_t ctl = ctl_.value();
    if (get_field(ctl, kCp, 1) != 0)
        return static_cast<uint32_t>(interrupts_ & 1u);
    if (!any_due_)
        return 0;
    const uint64_t width = get_field(ctl, kPwid, 1) != 0 ? 2 : 1;
    return tick_floor(sc_core::sc_time_stamp()) - last_due_tick_ < width ? 1u : 0u;
}

void Timer::anchor(uint64_t tick, uint32_t cnt) {
    period_event_.cancel();
    due_scheduled_ = false;
    running_ = true;
    anchor_tick_ = tick;
    anchor_cnt_ = cnt;
    const uint64_t prd = prd_.value();
    // The counter resets to 0 and TINT pulses when CNT reaches PRD; a CNT above PRD counts on
    // to the 32-bit wrap first (the hardware compares for equality).
    const uint64_t first_len = cnt < prd ? prd - cnt : kWrap - cnt + prd;
    first_due_tick_ = tick + first_len;
    if (prd == 0)
        return;  // assumption: no TINT with PRD = 0, the counter free-runs
    next_due_tick_ = first_due_tick_;
    schedule();
}

void Timer::schedule() {
    const sc_core::sc_time due = cpu_clock_.time_of_cycle(next_due_tick_ * kCpuCyclesPerTick);
    period_event_.notify(due - sc_core::sc_time_stamp());
    due_scheduled_ = true;
}

void Timer::stop() {
    period_event_.cancel();
    due_scheduled_ = false;
    running_ = false;
}

uint32_t Timer::write_ctl(uint32_t written, uint32_t) {
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    deliver_due_now();
    const bool hld = get_field(written, kHld, 1) != 0;
    const bool go = get_field(written, kGo, 1) != 0;
    const bool internal = get_field(written, kClksrc, 1) != 0;
    if (go && hld) {
        // Reset and start: CNT = 0, first increment at the next timer clock edge.
        if (internal) {
            anchor(tick_ceil(now), 0);
        } else {
            stop();
            cnt_.set(0);
        }
    } else if (!hld || !internal) {
        // Held, or clocked from TINP, which the board does not drive: the count freezes.
        if (running_) {
            cnt_.set(counter());
            stop();
        }
    } else if (!running_) {
        anchor(tick_ceil(now), cnt_.value());  // HLD 0 -> 1 without GO resumes the count
    }
    return written & ~bit(kGo) & ~bit(kDatin) & ~bit(kTstat);
}

void Timer::deliver_due_now() {
    // A TINT due at this very instant whose method has not run yet belongs before a register
    // write that re-anchors the count (which would otherwise cancel it).
    if (due_scheduled_ && next_interrupt_time() <= sc_core::sc_time_stamp()) {
        period_event_.cancel();
        on_period();
    }
}

void Timer::on_period() {
    due_scheduled_ = false;
    last_due_tick_ = next_due_tick_;
    any_due_ = true;
    ++interrupts_;
    tint.pulse();
    tint_edma.pulse();
    next_due_tick_ += prd_.value();
    if (running_ && prd_.value() != 0)
        schedule();
}

bool Timer::window_access(tlm::tlm_generic_payload& tx, uint64_t offset, bool debug) {
    // CNT is derived from time on every read, debug reads included; writes and malformed
    // accesses take the ordinary register path (with its TLM error responses).
    if (offset != kCntOffset || !tx.is_read() || tx.get_data_length() != 4 ||
        tx.get_streaming_width() != 4 || tx.get_byte_enable_ptr() != nullptr) {
        return false;
    }
    (void)debug;
    const uint32_t value = counter();
    std::memcpy(tx.get_data_ptr(), &value, 4);
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
    return true;
}

}  // namespace dm642
