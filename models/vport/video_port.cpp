#include "models/vport/video_port.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "models/core/params.h"
#include "models/tvp5150/bt656.h"
#include "models/vport/half_scale.h"
#include "models/vport/sample_split.h"

namespace dm642 {

namespace {

constexpr uint32_t kStatusClearable = vp::kFrmc | vp::kF2c | vp::kF1c;

uint32_t round_up8(uint32_t n) {
    return (n + 7u) & ~7u;
}

}  // namespace

VideoPort::VideoPort(sc_core::sc_module_name name, const ClockDomain& bus_clock, Settings settings)
    : Peripheral(name, vp::kRegisterWindowBytes, bus_clock),
      fifo_in("fifo_in"),
      settings_(settings) {
    for (Register* r : {&vpctl, &vpstat, &vpie, &vpis, &vcastat, &vcactl, &vcastrt1, &vcastop1,
                        &vcastrt2, &vcastop2, &vcavint, &vcathrld, &vcaevtct}) {
        add_register(*r);
    }
    // Status bits are write-1-to-clear (S12 p.57).
    vpis.on_write([this](uint32_t written, uint32_t old) {
        vpis.set(old & ~written);
        reschedule();  // a cleared COVRA must be raised again at the next drop
        return old & ~written;
    });
    vcastat.on_write(
        [](uint32_t written, uint32_t old) { return old & ~(written & kStatusClearable); });
    vcactl.on_write([this](uint32_t written, uint32_t) {
        if (written & vp::kRstch) {
            reset_channel();
            written &= ~vp::kRstch;  // self-clearing
        }
        return written;
    });
    vcathrld.on_write([this](uint32_t written, uint32_t) {
        vcathrld.set(written);
        configure_fifos();
        return written;
    });
    fifo_in.register_b_transport(this, &VideoPort::fifo_transport);
    fifo_in.register_transport_dbg(this, &VideoPort::fifo_transport_dbg);
    configure_fifos();
    SC_METHOD(update);
    sensitive << update_event_;
    dont_initialize();
}

VideoPort::Settings VideoPort::Settings::from_config(const Config& config, unsigned port) {
    Settings s;
    s.port = port;
    s.fifo_bytes = static_cast<uint32_t>(config.get_int("vp.fifo_bytes"));
    s.field_level = config.get_string("run.fidelity") == "field";
    return s;
}

void VideoPort::configure_fifos() {
    candidates_stale_ = true;
    const uint32_t fifo_bytes = settings_.fifo_bytes;
    fifos_[idx(VpFifo::kY)].capacity = fifo_bytes / 2;
    fifos_[idx(VpFifo::kCb)].capacity = fifo_bytes / 4;
    fifos_[idx(VpFifo::kCr)].capacity = fifo_bytes / 4;
    // VCTHRLD1 counts doublewords; Cb/Cr use half of it, rounded up to whole doublewords
    // (assumption: the sources give "1/2 VCTHRLD1" only).
    const uint32_t thr_dw = get_field(vcathrld.value(), 0, 10);
    fifos_[idx(VpFifo::kY)].threshold = thr_dw * 8;
    fifos_[idx(VpFifo::kCb)].threshold = (thr_dw + 1) / 2 * 8;
    fifos_[idx(VpFifo::kCr)].threshold = (thr_dw + 1) / 2 * 8;
}

VideoPort::CaptureSetup VideoPort::capture_setup(const Config& config) {
    CaptureSetup s;
    const auto thr_bytes = static_cast<uint32_t>(config.get_int("vp.threshold_bytes"));
    const uint32_t thr_dw = std::min<uint32_t>((thr_bytes + 7) / 8, 0x3FF);
    s.vcathrld = set_field(set_field(0, 0, 10, thr_dw), 16, 10, thr_dw);
    const bool scale = config.get_bool("vp.scale_half");
    const std::string field = config.get_string("vp.capture_field");
    s.vcactl = vp::kVcen | vp::kCon | (scale ? vp::kScale : 0u);
    if (field == "field1")
        s.vcactl |= vp::kCf1;
    else if (field == "field2")
        s.vcactl |= vp::kCf2;
    else
        s.vcactl |= vp::kFrame;
    const uint32_t line_bytes = round_up8(scale ? 360 : 720);
    const uint32_t events =
        thr_dw == 0 ? 0 : (bt656::kFieldLines * line_bytes + thr_dw * 8 - 1) / (thr_dw * 8);
    s.vcaevtct = set_field(set_field(0, 0, 12, events), 16, 12, events);
    s.vpie = vp::kVie | vp::kCovra | vp::kCcmpa | vp::kSerra;
    return s;
}

void VideoPort::apply(const CaptureSetup& setup) {
    debug_write32(vp::kVcathrld, setup.vcathrld);
    debug_write32(vp::kVcaevtct, setup.vcaevtct);
    debug_write32(vp::kVpie, setup.vpie);
    debug_write32(vp::kVcactl, setup.vcactl);
}

void VideoPort::program_capture(const Config& config) {
    apply(capture_setup(config));
}

void VideoPort::reset_channel() {
    candidates_stale_ = true;
    for (Fifo& f : fifos_) {
        f.data.clear();
        f.pending.clear();
        f.schedule.clear();
        f.next_arrival = kNoArrival;
        f.accepted = 0;
        f.events_issued = 0;
        f.awaiting_service = false;
    }
    in_field_ = false;
    capturing_ = false;
    frame_has_field1_ = false;
    vcastat.set(0);
}

// ---------------------------------------------------------------------------------------
// FIFO level as a function of time.

uint64_t VideoPort::pending_arrived_by(const Fifo& fifo, uint64_t cycle) const {
    uint64_t n = 0;
    for (const Segment& s : fifo.schedule) {
        if (s.arrival(s.consumed) > cycle)
            break;
        uint64_t arrived = s.count;
        if (cycle < s.last)
            arrived = std::min<uint64_t>(s.count, (cycle - s.first) / s.period + 1);
        n += arrived - s.consumed;
        if (arrived < s.count)
            break;
    }
    return n;
}

std::optional<uint64_t> VideoPort::arrival_of_pending(const Fifo& fifo, uint64_t index) const {
    for (const Segment& s : fifo.schedule) {
        const uint64_t remaining = s.count - s.consumed;
        if (index < remaining)
            return s.arrival(s.consumed + index);
        index -= remaining;
    }
    return std::nullopt;
}

void VideoPort::advance_fifo(Fifo& fifo, uint64_t cycle) {
    if (cycle < fifo.next_arrival)
        return;  // nothing has arrived since the last advance (most EDMA reads of the others)
    while (!fifo.schedule.empty()) {
        Segment& s = fifo.schedule.front();
        if (s.arrival(s.consumed) > cycle) {
            fifo.next_arrival = s.arrival(s.consumed);
            return;
        }
        uint64_t arrived = s.count;
        if (cycle < s.last)
            arrived = std::min<uint64_t>(s.count, (cycle - s.first) / s.period + 1);
        const uint64_t k = arrived - s.consumed;
        const uint64_t space = fifo.capacity - fifo.data.size();
        const uint64_t acc = std::min(k, space);
        fifo.data.append(fifo.pending.front(), acc);
        fifo.pending.pop(acc);
        fifo.accepted += acc;
        if (k > acc) {
            // Assumption (hardware behaviour not found): bytes that find the FIFO full are
            // discarded; capture continues with the next byte that fits.
            candidates_stale_ = true;  // dropped bytes move what the candidates point at
            fifo.pending.pop(k - acc);
            fifo.dropped += k - acc;
            if (!fifo.first_overrun_cycle)
                fifo.first_overrun_cycle = s.arrival(s.consumed + acc);
            set_status(vp::kCovra);
        }
        fifo.peak = std::max<uint32_t>(fifo.peak, static_cast<uint32_t>(fifo.data.size()));
        s.consumed += static_cast<uint32_t>(k);
        if (s.consumed < s.count) {
            fifo.next_arrival = s.arrival(s.consumed);
            return;
        }
        fifo.schedule.pop_front();
    }
    fifo.next_arrival = kNoArrival;
}

void VideoPort::advance(uint64_t cycle, bool raise) {
    cycle = std::max(cycle, now_cycle_);  // never backwards (decoupled readers run ahead)
    for (Fifo& f : fifos_)
        advance_fifo(f, cycle);
    now_cycle_ = cycle;
    if (raise)
        raise_events();
}

void VideoPort::raise_events() {
    if (settings_.field_level)
        return;  // raise_field_events() at the end of each field
    for (unsigned i = 0; i < 3; ++i) {
        Fifo& f = fifos_[i];
        if (f.threshold == 0 || f.awaiting_service)
            continue;
        // Event k means the k-th threshold-sized block has entered the FIFO; after it,
        // events stay disabled until the EDMA's first read (S12 VCxTHRLD).
        if (f.accepted / f.threshold > f.events_issued) {
            ++f.events_issued;
            f.awaiting_service = true;
            ++stats_.events[i];
            edma_event[i].pulse();
        }
    }
}

uint64_t VideoPort::wake_candidate(const Fifo& f, bool covr_pending) const {
    uint64_t best = kNoCandidate;
    auto consider = [&best](std::optional<uint64_t> c) {
        if (c && *c < best)
            best = *c;
    };
    const uint64_t space = f.capacity - f.data.size();
    // Wake at the first byte that will not fit, to raise COVRA on time. While COVRA is still
    // set, later drops change no state that is visible before the next read or line, and are
    // counted then (waking per dropped byte would cost an event per byte).
    if (!covr_pending)
        consider(arrival_of_pending(f, space));
    if (f.threshold != 0 && !f.awaiting_service) {
        const uint64_t target = (f.events_issued + 1) * f.threshold;
        if (f.accepted >= target) {
            consider(now_cycle_);
        } else if (target - f.accepted <= space) {  // else only a read can complete it
            consider(arrival_of_pending(f, target - f.accepted - 1));
        }
    }
    return best;
}

void VideoPort::reschedule() {
    reschedule(sc_core::sc_time_stamp());
}

void VideoPort::reschedule(const sc_core::sc_time& earliest) {
    if (settings_.field_level)
        return;  // events are raised per field (raise_field_events), nothing is timed
    const bool covr_pending = (vpis.value() & vp::kCovra) != 0;
    for (unsigned i = 0; i < 3; ++i)
        wake_candidates_[i] = wake_candidate(fifos_[i], covr_pending);
    candidates_stale_ = false;
    candidates_covr_ = covr_pending;
    arm_wake_up(earliest);
}

void VideoPort::reschedule_after_read(unsigned fifo, const sc_core::sc_time& read_time) {
    if (settings_.field_level)
        return;
    const bool covr_pending = (vpis.value() & vp::kCovra) != 0;
    if (candidates_stale_ || covr_pending != candidates_covr_) {
        reschedule(read_time);
        return;
    }
    wake_candidates_[fifo] = wake_candidate(fifos_[fifo], covr_pending);
    if (settings_.check_wake_cache) {
        // A candidate at or before now arms now either way (arm_wake_up clamps to now).
        auto effective = [this](uint64_t c) {
            return c == kNoCandidate ? c : std::max(c, now_cycle_);
        };
        for (unsigned i = 0; i < 3; ++i) {
            if (effective(wake_candidates_[i]) !=
                effective(wake_candidate(fifos_[i], covr_pending)))
                throw std::logic_error(std::string(name()) + ": stale wake-up candidate of FIFO " +
                                       std::to_string(i));
        }
    }
    arm_wake_up(read_time);
}

void VideoPort::arm_wake_up(const sc_core::sc_time& earliest) {
    const uint64_t best = std::min({wake_candidates_[0], wake_candidates_[1], wake_candidates_[2]});
    if (best == kNoCandidate) {
        update_event_.cancel();
        armed_ps_ = kNotArmed;
        return;
    }
    // Never before `earliest`: a reader that runs ahead of the kernel (the EDMA) may find an
    // event due at its own time, which lies after the kernel's; the cycle's start would be
    // earlier still. A reader at the kernel's time gets a delta notification, as before.
    const sc_core::sc_time when =
        std::max(pixel_clock_.time_of_cycle(std::max(best, now_cycle_)), earliest);
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    // Most FIFO reads leave the wake-up where it was. Re-arming it then (cancel + notify) cost
    // ~300 host instructions per read and left a dead entry in SystemC's timed queue each
    // time, which every later queue operation paid for. Keeping the armed notification wakes
    // update() at the same time; only its order among other processes due at that very
    // picosecond may differ, which SystemC leaves unspecified (docs/performance.md, eleventh
    // session: of the shipped traces only starved's per-kernel stall split moved, by <0.06%).
    if (when > now && when.value() == armed_ps_)
        return;
    update_event_.cancel();
    armed_ps_ = when > now ? when.value() : kNotArmed;
    update_event_.notify(when > now ? when - now : sc_core::SC_ZERO_TIME);
}

void VideoPort::update() {
    armed_ps_ = kNotArmed;
    advance(pixel_clock_.cycle_at(sc_core::sc_time_stamp()));
    reschedule();
}

uint32_t VideoPort::fill_level(VpFifo which, const sc_core::sc_time& t) const {
    const Fifo& f = fifos_[idx(which)];
    const uint64_t c = pixel_clock_.cycle_at(t);
    const uint64_t size = f.data.size();
    if (c <= now_cycle_)
        return static_cast<uint32_t>(size);
    return static_cast<uint32_t>(size +
                                 std::min<uint64_t>(f.capacity - size, pending_arrived_by(f, c)));
}

uint32_t VideoPort::peak_fill(VpFifo which) const {
    return std::max(fifos_[idx(which)].peak, fill_level(which, sc_core::sc_time_stamp()));
}

std::optional<sc_core::sc_time> VideoPort::first_overrun(VpFifo which) const {
    const auto& c = fifos_[idx(which)].first_overrun_cycle;
    if (!c)
        return std::nullopt;
    return pixel_clock_.time_of_cycle(*c);
}

std::optional<sc_core::sc_time> VideoPort::first_overrun() const {
    std::optional<sc_core::sc_time> best;
    for (unsigned i = 0; i < 3; ++i) {
        const auto t = first_overrun(static_cast<VpFifo>(i));
        if (t && (!best || *t < *best))
            best = t;
    }
    return best;
}

// ---------------------------------------------------------------------------------------
// Status and interrupt.

void VideoPort::set_status(uint32_t bits) {
    const uint32_t newly = bits & ~vpis.value();
    vpis.set(vpis.value() | bits);
    update_irq(newly);
}

void VideoPort::update_irq(uint32_t newly_set) {
    const uint32_t ie = vpie.value();
    if ((ie & vp::kVie) != 0 && (newly_set & ie & ~vp::kVie) != 0)
        irq.pulse();
}

// ---------------------------------------------------------------------------------------
// BT.656 input.

void VideoPort::start_field(bool field2) {
    in_field_ = true;
    field2_ = field2;
    field_lines_ = 0;
    field_events_start_ = static_cast<uint32_t>(stats_.events[idx(VpFifo::kY)]);
    capturing_ = false;
    const uint32_t ctl = vcactl.value();
    if ((ctl & vp::kVcen) == 0 || (ctl & vp::kBlkcap) != 0 || (ctl & vp::kCmodeMask) != 0) {
        if (!field2)
            frame_has_field1_ = false;
        return;
    }
    const uint32_t st = vcastat.value();
    const bool continuous = (ctl & vp::kCon) != 0;
    bool want = true;
    if (ctl & vp::kFrame) {
        // A frame is field 1 followed by field 2; a field 2 without its field 1 is skipped.
        want = field2 ? frame_has_field1_ : true;
        if (!continuous && (st & vp::kFrmc))
            want = false;
        if (!field2)
            frame_has_field1_ = want;
    } else {
        const bool cf1 = ctl & vp::kCf1, cf2 = ctl & vp::kCf2;
        if (cf1 != cf2)
            want = field2 ? cf2 : cf1;
        if (!continuous && (st & (field2 ? vp::kF2c : vp::kF1c)))
            want = false;
    }
    capturing_ = want;
}

void VideoPort::raise_field_events() {
    for (unsigned i = 0; i < 3; ++i) {
        Fifo& f = fifos_[i];
        if (f.threshold == 0)
            continue;
        const uint64_t due = f.accepted / f.threshold;
        if (due <= f.events_issued)
            continue;
        const uint64_t count = due - f.events_issued;
        f.events_issued = due;
        stats_.events[i] += count;
        edma_event[i].pulse(count);
    }
}

void VideoPort::complete_field() {
    if (capturing_) {
        if (settings_.field_level)
            raise_field_events();
        ++stats_.fields_captured;
        stats_.events_per_field.push_back(static_cast<uint32_t>(stats_.events[idx(VpFifo::kY)]) -
                                          field_events_start_);
        stats_.field_complete_times.push_back(sc_core::sc_time_stamp());
        uint32_t st = vcastat.value() | (field2_ ? vp::kF2c : vp::kF1c);
        uint32_t newly = 0;
        if (vcactl.value() & vp::kFrame) {
            if (field2_) {
                st |= vp::kFrmc;
                ++stats_.frames_captured;
                newly = vp::kCcmpa;
            }
        } else {
            newly = vp::kCcmpa;
        }
        vcastat.set(st);
        if (newly != 0)
            set_status(newly);
    }
    capturing_ = false;
    in_field_ = false;
    if (field2_)
        frame_has_field1_ = false;
}

void VideoPort::push_line(Fifo& fifo, const uint8_t* bytes, uint32_t count, uint64_t first,
                          uint64_t period, uint64_t last) {
    // Every captured line starts on a doubleword boundary (S12): pad with zeros
    // (the pad value is an assumption).
    const uint32_t padded = round_up8(count);
    if (settings_.field_level) {
        fifo.data.append(bytes, count);
        fifo.data.append_fill(padded - count, 0);
        fifo.accepted += padded;
        return;
    }
    fifo.pending.append(bytes, count);
    fifo.pending.append_fill(padded - count, 0);
    fifo.schedule.push_back(Segment{first, period, last, padded});
    // Lines arrive in time order: only a segment pushed into an empty schedule comes first.
    fifo.next_arrival = std::min(fifo.next_arrival, fifo.schedule.back().arrival(0));
}

void VideoPort::capture_line(const uint8_t* active, size_t n_active, uint64_t a0) {
    const size_t n = std::min(n_active, bt656::kActiveBytes);
    if (n < bt656::kActiveBytes)
        ++stats_.short_lines;
    uint8_t y[720], cb[360], cr[360];
    if (n < bt656::kActiveBytes) {  // what a short line lacks is blanking
        std::memset(y, bt656::kBlankY, sizeof y);
        std::memset(cb, bt656::kBlankC, sizeof cb);
        std::memset(cr, bt656::kBlankC, sizeof cr);
    }
    // Whole Cb Y Cr Y groups first, then the bytes of a partial group at the end of a short
    // line.
    const size_t groups = n / 4;
    split_cbycry(active, groups, y, cb, cr);
    for (size_t i = 4 * groups; i < n; ++i) {
        const size_t pair = i / 4;
        switch (i % 4) {
            case 0:
                cb[pair] = active[i];
                break;
            case 1:
                y[2 * pair] = active[i];
                break;
            case 2:
                cr[pair] = active[i];
                break;
            default:
                y[2 * pair + 1] = active[i];
                break;
        }
    }
    // Byte k of the active area is sampled at cycle a0 + k; a filter output enters the FIFO
    // when its last input has been sampled (pipeline latency of the filter not modelled).
    const uint64_t last_y = a0 + 1439, last_cb = a0 + 1436, last_cr = a0 + 1438;
    if (vcactl.value() & vp::kScale) {
        uint8_t ys[360], cbs[180], crs[180];
        half_scale_line(y, 720, ys);
        half_scale_line(cb, 360, cbs);
        half_scale_line(cr, 360, crs);
        // Output j needs Y[2j+2] (byte 4j+5) and Cb[2j+2] (byte 8j+8), Cr byte 8j+10.
        push_line(fifos_[0], ys, 360, a0 + 5, 4, last_y);
        push_line(fifos_[1], cbs, 180, a0 + 8, 8, last_cb);
        push_line(fifos_[2], crs, 180, a0 + 10, 8, last_cr);
    } else {
        push_line(fifos_[0], y, 720, a0 + 1, 2, last_y);
        push_line(fifos_[1], cb, 360, a0, 4, last_cb);
        push_line(fifos_[2], cr, 360, a0 + 2, 4, last_cr);
    }
    ++stats_.lines_captured;
}

void VideoPort::on_line(const uint8_t* bytes, size_t n, const sc_core::sc_time& start) {
    const uint64_t c0 = pixel_clock_.next_cycle_at_or_after(start);
    advance(pixel_clock_.cycle_at(sc_core::sc_time_stamp()));
    ++stats_.lines_seen;
    std::vector<bt656::TimingCode>& codes = line_codes_;
    bt656::find_timing_codes(bytes, n, codes);
    const bt656::TimingCode* sav = nullptr;
    size_t sav_index = 0;
    bool sync_error = false;
    for (size_t k = 0; k < codes.size(); ++k) {
        const bt656::CodeStatus status = codes[k].decoded.status;
        if (status == bt656::CodeStatus::kUncorrectable) {
            ++stats_.sync_errors;
            sync_error = true;
            continue;
        }
        if (status == bt656::CodeStatus::kCorrected)
            ++stats_.corrected_codes;
        if (sav == nullptr && !codes[k].decoded.h) {
            sav = &codes[k];
            sav_index = k;
        }
    }
    if (sync_error)
        set_status(vp::kSerra);
    if (sav == nullptr) {
        // Assumption: without a usable SAV the line is not captured.
        ++stats_.lines_without_sav;
    } else if (sav->decoded.v) {
        if (in_field_)
            complete_field();
    } else {
        if (!in_field_ || sav->decoded.f != field2_) {
            if (in_field_)
                complete_field();
            start_field(sav->decoded.f);
        }
        if (capturing_) {
            if (field_lines_ == 0)
                stats_.field_start_times.push_back(start);
            const size_t begin = sav->position + 4;
            const size_t stop = sav_index + 1 < codes.size() ? codes[sav_index + 1].position : n;
            capture_line(bytes + begin, stop > begin ? stop - begin : 0, c0 + begin);
        }
        ++field_lines_;
        uint32_t st = vcastat.value();
        st = set_field(st, 16, 12, field_lines_);
        st = set_field(st, 12, 1, field2_ ? 1 : 0);
        st = set_field(st, 0, 12, capturing_ ? (vcactl.value() & vp::kScale ? 360 : 720) : 0);
        vcastat.set(st);
    }
    reschedule();
}

// ---------------------------------------------------------------------------------------
// FIFO data window.

void VideoPort::fifo_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
    if (tx.get_byte_enable_ptr() != nullptr) {
        tx.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
        return;
    }
    const uint64_t offset = tx.get_address();
    if (offset >= vp::kFifoWindowBytes) {
        tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    if (!tx.is_read()) {
        tx.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
        return;
    }
    const sc_core::sc_time t = sc_core::sc_time_stamp() + delay;
    // Events found due here are raised by update() (reschedule() wakes it at this time),
    // so the EDMA's on_event is never called from inside its own read.
    advance(pixel_clock_.cycle_at(t), false);
    const auto which = static_cast<VpFifo>(offset / 8);
    Fifo& f = fifos_[offset / 8];
    const auto level_before = static_cast<uint32_t>(f.data.size());
    f.awaiting_service = false;  // service of the previous event begins
    const size_t want = tx.get_data_length();
    const size_t take = std::min(want, f.data.size());
    unsigned char* out = tx.get_data_ptr();
    if (take > 0)  // front() of an empty queue may be null, which memcpy does not take
        std::memcpy(out, f.data.front(), take);
    f.data.pop(take);
    if (take < want) {
        // Assumption: reading an empty FIFO returns zeros (the EDMA read too early/much).
        std::memset(out + take, 0, want - take);
        stats_.underflow_bytes += want - take;
    }
    for (const FillObserver& observer : fill_observers_)
        observer(which, t, level_before, static_cast<uint32_t>(f.data.size()));
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
    reschedule_after_read(static_cast<unsigned>(offset / 8), t);
}

unsigned int VideoPort::fifo_transport_dbg(tlm::tlm_generic_payload& tx) {
    const uint64_t offset = tx.get_address();
    if (!tx.is_read() || offset >= vp::kFifoWindowBytes) {
        tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return 0;
    }
    const Fifo& f = fifos_[offset / 8];
    const size_t take = std::min<size_t>(tx.get_data_length(), f.data.size());
    if (take > 0)
        std::memcpy(tx.get_data_ptr(), f.data.front(), take);
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
    return static_cast<unsigned int>(take);
}

}  // namespace dm642
