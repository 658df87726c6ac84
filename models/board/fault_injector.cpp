#include "models/board/fault_injector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/core/register.h"
#include "models/tvp5150/bt656.h"

namespace dm642 {

namespace {

uint64_t splitmix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// A small counter-based generator: the flips of a line or frame depend only on (seed,
// camera, frame, line), not on what was simulated before, so a shorter run flips the same bits.
class Stream {
public:
    explicit Stream(uint64_t key) : state_(splitmix64(key)) {}
    uint64_t next() { return splitmix64(state_++); }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)

private:
    uint64_t state_;
};

uint64_t key_of(uint64_t seed, unsigned camera, uint64_t frame, int line) {
    return splitmix64(splitmix64(splitmix64(seed) ^ camera) ^ frame) ^ static_cast<uint64_t>(line);
}

constexpr uint64_t kFrameBits = bt656::kLineBytes * bt656::kLinesPerFrame * 8;

// Offsets of the two timing-reference preambles (FF 00 00 XY) of a standard line.
bool in_timing_code(size_t byte) {
    return byte < bt656::kEavOffset + 4 ||
           (byte >= bt656::kSavOffset && byte < bt656::kSavOffset + 4);
}

}  // namespace

const char* video_incident_name(VideoIncident::Kind kind) {
    switch (kind) {
        case VideoIncident::Kind::kSyncError:
            return "sync_error";
        case VideoIncident::Kind::kCorrectedCode:
            return "corrected_code";
        case VideoIncident::Kind::kNoSav:
            return "line_without_sav";
        case VideoIncident::Kind::kInputSilent:
            return "input_silent";
        case VideoIncident::Kind::kShortField:
            return "short_field";
        case VideoIncident::Kind::kLongField:
            return "long_field";
        case VideoIncident::Kind::kFifoOverrun:
            return "fifo_overrun";
        case VideoIncident::Kind::kFrameMissing:
            return "frame_missing";
    }
    return "?";
}

// The BT.656 wire of one camera: the camera's line filter tells it which frame/line is coming,
// it drops what a camera without sync would not send, forwards the rest to the port and lets
// the monitor compare the port's counters before and after.
class FaultInjector::Wire : public Bt656Sink {
public:
    Wire(FaultInjector& owner, unsigned camera, const Tvp5150Camera& source)
        : owner_(owner), camera_(camera), source_(source) {}
    void on_line(const uint8_t* bytes, size_t n, const sc_core::sc_time& start) override {
        const uint64_t frame = source_.current_frame();
        const int line = source_.current_line();
        if (owner_.silent(camera_, start)) {
            for (size_t i = 0; i < owner_.faults_.size(); ++i) {
                const BoardFault& f = owner_.faults_[i];
                if (f.kind == BoardFault::Kind::kCameraSyncLoss && f.camera == camera_ &&
                    start >= f.start && start < f.end) {
                    ++owner_.injections_[i].lines_suppressed;
                    owner_.injections_[i].applied = true;
                }
            }
            PortWatch& w = owner_.watch_[camera_];
            if (!w.withheld_from) {
                w.withheld_from = start;
                w.withheld_frame = frame;
                w.withheld_line = line;
            }
            w.withheld_to = start;
            ++w.withheld;
            return;
        }
        VideoPort& port = *owner_.ports_[camera_];
        const VideoPort::Stats& stats = port.stats();
        const LineCounters before{stats.sync_errors, stats.lines_without_sav, stats.corrected_codes,
                                  stats.fields_captured};
        const uint32_t field_lines = get_field(port.vcastat.value(), 16, 12);
        port.on_line(bytes, n, start);
        owner_.after_line(camera_, frame, line, start, before, field_lines, n);
    }

private:
    FaultInjector& owner_;
    unsigned camera_;
    const Tvp5150Camera& source_;
};

// The VP -> EDMA event lines of one port: held while the port is stalled.
class FaultInjector::Gate : public EventReceiver {
public:
    Gate(FaultInjector& owner, unsigned port) : owner_(owner), port_(port) {}
    void on_event(unsigned id) override {
        if (depth == 0) {
            owner_.edma_.on_event(id);
            return;
        }
        // The port raises no further event on a FIFO until its first read, so one held
        // event per line is all that can accumulate.
        if (std::find(held.begin(), held.end(), id) == held.end())
            held.push_back(id);
        for (size_t i = 0; i < owner_.faults_.size(); ++i) {
            const BoardFault& f = owner_.faults_[i];
            const sc_core::sc_time now = sc_core::sc_time_stamp();
            if (f.kind == BoardFault::Kind::kFifoStall && f.port == port_ && now >= f.start &&
                now < f.end)
                ++owner_.injections_[i].events_held;
        }
    }
    void on_events(unsigned id, uint64_t count) override {
        if (depth == 0) {
            owner_.edma_.on_events(id, count);
            return;
        }
        EventReceiver::on_events(id, count);
    }
    void release() {
        std::vector<unsigned> ids;
        ids.swap(held);
        for (unsigned id : ids)
            owner_.edma_.on_event(id);
    }
    unsigned depth = 0;
    std::vector<unsigned> held;

private:
    FaultInjector& owner_;
    unsigned port_;
};

FaultInjector::FaultInjector(sc_core::sc_module_name name, std::vector<BoardFault> faults,
                             std::array<Tvp5150Camera*, kCameras> cameras,
                             std::array<VideoPort*, kPorts> ports, Edma& edma, Emif& emif,
                             const std::vector<unsigned>& capture_channels)
    : sc_core::sc_module(name),
      faults_(std::move(faults)),
      injections_(faults_.size()),
      cameras_(cameras),
      ports_(ports),
      edma_(edma),
      emif_(emif),
      capture_channels_(capture_channels),
      saved_priority_(faults_.size()),
      missed_at_open_(faults_.size(), 0),
      bit_frame_(faults_.size(), ~0ull),
      bit_positions_(faults_.size()) {
    const ClockDomain& byte_clock = cameras_[0]->byte_clock();
    line_period_ = byte_clock.time_of_cycle(bt656::kLineBytes);
    for (unsigned c = 0; c < kCameras; ++c) {
        // A frame may start late by up to the camera's jitter; only a longer pause is silence.
        silence_threshold_[c] =
            byte_clock.time_of_cycle(2 * bt656::kLineBytes + cameras_[c]->timing().jitter_cycles);
        wires_[c] = std::make_unique<Wire>(*this, c, *cameras_[c]);
        cameras_[c]->bind(*wires_[c]);
        // Only a fault that changes bytes needs the camera to copy each line for the filter;
        // without one the port reads the camera's stored encoding in place.
        const bool changes_bytes =
            std::any_of(faults_.begin(), faults_.end(), [c](const BoardFault& f) {
                return f.camera == c && (f.kind == BoardFault::Kind::kBt656SyncError ||
                                         f.kind == BoardFault::Kind::kBt656BitErrors);
            });
        if (changes_bytes) {
            cameras_[c]->set_line_filter(
                [this, c](uint64_t frame, int line, std::vector<uint8_t>& bytes) {
                    filter_line(c, frame, line, bytes);
                });
        }
    }
    for (unsigned p = 0; p < kPorts; ++p)
        gates_[p] = std::make_unique<Gate>(*this, p);

    for (size_t i = 0; i < faults_.size(); ++i) {
        const BoardFault& f = faults_[i];
        const bool on_camera = f.kind == BoardFault::Kind::kBt656SyncError ||
                               f.kind == BoardFault::Kind::kBt656BitErrors ||
                               f.kind == BoardFault::Kind::kCameraSyncLoss;
        if (on_camera && f.camera >= kCameras)
            throw std::invalid_argument("fault injector: no camera " + std::to_string(f.camera));
        if (f.kind == BoardFault::Kind::kFifoStall && f.port >= kPorts)
            throw std::invalid_argument("fault injector: no video port " + std::to_string(f.port));
        const bool windowed =
            f.kind == BoardFault::Kind::kFifoStall || f.kind == BoardFault::Kind::kEdmaDisabled ||
            f.kind == BoardFault::Kind::kEdmaStarved || f.kind == BoardFault::Kind::kCameraSyncLoss;
        if (windowed) {
            actions_.push_back({f.start, i, true});
            actions_.push_back({f.end, i, false});
        }
        if (f.kind == BoardFault::Kind::kEdmaStarved && f.bytes > 0) {
            // Urgent SDRAM-to-SDRAM copies on a spare EDMA channel, 64 KiB each, triggered at
            // even steps over the window: the transfer controller serves the urgent queue
            // first, burst by burst, so while copies are queued the capture channels (high
            // by default) wait. (An EMIF bus master would not do it: the EMIF serves the
            // EDMA's accesses on arrival, docs/models/emif.md.)
            const uint64_t n = (f.bytes + kStarveChunk - 1) / kStarveChunk;
            const double span_s = (f.end - f.start).to_seconds();
            for (uint64_t r = 0; r < n; ++r) {
                const sc_core::sc_time t =
                    f.start +
                    sc_core::sc_time(span_s * static_cast<double>(r) / static_cast<double>(n),
                                     sc_core::SC_SEC);
                const auto bytes = static_cast<uint32_t>(
                    std::min<uint64_t>(kStarveChunk, f.bytes - r * kStarveChunk));
                copies_.push_back({t, i, bytes});
            }
            injections_[i].traffic_bytes = f.bytes;
        }
    }
    std::stable_sort(copies_.begin(), copies_.end(),
                     [](const Copy& a, const Copy& b) { return a.time < b.time; });
    std::stable_sort(actions_.begin(), actions_.end(),
                     [](const Action& a, const Action& b) { return a.time < b.time; });
    edma_.add_tr_observer([this](const EdmaTrRecord& tr) { on_tr(tr); });
    SC_METHOD(act);
    sensitive << action_event_;
    dont_initialize();
    SC_METHOD(copy);
    sensitive << copy_event_;
    dont_initialize();
}

FaultInjector::~FaultInjector() = default;

EventReceiver& FaultInjector::event_gate(unsigned port) {
    return *gates_.at(port);
}

void FaultInjector::start_of_simulation() {
    if (!actions_.empty())
        action_event_.notify(actions_.front().time);
    if (!copies_.empty())
        copy_event_.notify(copies_.front().time);
}

void FaultInjector::copy() {
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    const uint64_t sdram = emif_.sdram().geometry().size_bytes;
    // The top 2 MiB of SDRAM: the lower half is copied onto the upper, 64 KiB at a time.
    const uint64_t region = std::min<uint64_t>(sdram / 2, 1ull << 20);
    const uint64_t src = kSdramBase + sdram - 2 * region;
    while (next_copy_ < copies_.size() && copies_[next_copy_].time <= now) {
        const Copy& c = copies_[next_copy_++];
        const uint64_t chunks = std::max<uint64_t>(1, region / kStarveChunk);
        const uint64_t at = (copy_count_++ % chunks) * kStarveChunk;
        EdmaOptions opt;
        opt.priority = static_cast<unsigned>(EdmaPriority::kUrgent);
        opt.esize = EdmaElementSize::k32Bit;
        opt.sum = EdmaAddressMode::kIncrement;
        opt.dum = EdmaAddressMode::kIncrement;
        opt.frame_sync = true;  // one event moves the whole 1-D frame
        EdmaParam p;
        p.opt = encode_opt(opt);
        p.src = static_cast<uint32_t>(src + at);
        p.dst = static_cast<uint32_t>(src + region + at);
        p.set_counts(0, (c.bytes + 3) / 4);
        // A trigger that finds the previous one still latched is lost, as on the hardware.
        if ((edma_.er() >> kStarveChannel) & 1u) {
            ++injections_[c.fault].copies_lost;
            continue;
        }
        edma_.set_param(kStarveChannel, p);
        edma_.write_esr(1ull << kStarveChannel);
        ++injections_[c.fault].copies_issued;
    }
    if (next_copy_ < copies_.size())
        copy_event_.notify(copies_[next_copy_].time - now);
}

void FaultInjector::act() {
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    while (next_action_ < actions_.size() && actions_[next_action_].time <= now) {
        const Action& a = actions_[next_action_++];
        if (a.open)
            open_window(a.fault);
        else
            close_window(a.fault);
    }
    if (next_action_ < actions_.size())
        action_event_.notify(actions_[next_action_].time - now);
}

uint64_t FaultInjector::missed_capture_events() const {
    uint64_t n = 0;
    for (unsigned ch : capture_channels_)
        n += edma_.channel_stats(ch).missed_events;
    return n;
}

void FaultInjector::open_window(size_t i) {
    const BoardFault& f = faults_[i];
    FaultInjection& inj = injections_[i];
    missed_at_open_[i] = missed_capture_events();
    switch (f.kind) {
        case BoardFault::Kind::kFifoStall:
            ++gates_[f.port]->depth;
            inj.applied = true;
            break;
        case BoardFault::Kind::kEdmaDisabled:
            if (edma_disabled_depth_++ == 0)
                edma_.set_enabled(false);
            inj.applied = true;
            break;
        case BoardFault::Kind::kEdmaStarved:
            if (f.priority >= 0)
                retarget_capture_priority(i, false);
            inj.applied = true;
            break;
        default:
            break;  // camera_sync_loss is checked per line on the wire
    }
}

void FaultInjector::close_window(size_t i) {
    const BoardFault& f = faults_[i];
    FaultInjection& inj = injections_[i];
    inj.missed_edma_events = missed_capture_events() - missed_at_open_[i];
    switch (f.kind) {
        case BoardFault::Kind::kFifoStall:
            if (--gates_[f.port]->depth == 0)
                gates_[f.port]->release();
            break;
        case BoardFault::Kind::kEdmaDisabled:
            if (--edma_disabled_depth_ == 0)
                edma_.set_enabled(true);
            break;
        case BoardFault::Kind::kEdmaStarved:
            if (f.priority >= 0)
                retarget_capture_priority(i, true);
            break;
        default:
            break;
    }
}

// The capture channels' entries and every entry their LINK chains reach (the ring of
// reloads) get OPT.PRI = the fault's queue; the old PRI of each is restored at the end. TRs
// already queued keep their queue, as on the hardware.
void FaultInjector::retarget_capture_priority(size_t i, bool restore) {
    auto& saved = saved_priority_[i];
    if (restore) {
        for (const auto& [entry, pri] : saved) {
            EdmaParam p = edma_.param(entry);
            p.opt = set_field(p.opt, 29, 3, pri);
            edma_.set_param(entry, p);
        }
        saved.clear();
        return;
    }
    std::vector<unsigned> seen;
    for (unsigned ch : capture_channels_) {
        unsigned entry = ch;
        while (std::find(seen.begin(), seen.end(), entry) == seen.end()) {
            seen.push_back(entry);
            EdmaParam p = edma_.param(entry);
            saved.emplace_back(entry, get_field(p.opt, 29, 3));
            p.opt = set_field(p.opt, 29, 3, static_cast<uint32_t>(faults_[i].priority));
            edma_.set_param(entry, p);
            if (!p.options().link)
                break;
            const auto next = edma_entry_of_link(p.link());
            if (!next || *next == kEdmaNullEntry)
                break;
            entry = *next;
        }
    }
    injections_[i].entries_changed = static_cast<unsigned>(saved.size());
}

bool FaultInjector::silent(unsigned camera, const sc_core::sc_time& t) const {
    for (const BoardFault& f : faults_) {
        if (f.kind == BoardFault::Kind::kCameraSyncLoss && f.camera == camera && t >= f.start &&
            t < f.end)
            return true;
    }
    return false;
}

void FaultInjector::filter_line(unsigned camera, uint64_t frame, int line,
                                std::vector<uint8_t>& bytes) {
    for (size_t i = 0; i < faults_.size(); ++i) {
        const BoardFault& f = faults_[i];
        if (f.camera != camera)
            continue;
        FaultInjection& inj = injections_[i];
        if (f.kind == BoardFault::Kind::kBt656SyncError && f.frame == frame && f.line == line) {
            // Two flipped bits in each XY word: two bits from a valid code word and at least
            // two from every other, so the port cannot correct them (VPIS.SERRA).
            for (const size_t xy : {bt656::kEavOffset + 3, bt656::kSavOffset + 3}) {
                if (xy < bytes.size()) {
                    bytes[xy] ^= 0x03;
                    inj.bits_flipped += 2;
                    inj.code_bits_flipped += 2;
                }
            }
            ++inj.lines_corrupted;
            inj.applied = true;
        } else if (f.kind == BoardFault::Kind::kBt656BitErrors) {
            const uint64_t line_bits = bytes.size() * 8;
            uint64_t flipped = 0;
            auto flip = [&](uint64_t bit) {
                bytes[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
                ++flipped;
                inj.code_bits_flipped += in_timing_code(bit / 8) ? 1 : 0;
            };
            if (f.rate > 0) {
                // Gaps between flips are geometric: one draw per flip, not per bit.
                Stream rng(key_of(f.seed, camera, frame, line));
                if (f.rate >= 1) {
                    for (uint64_t b = 0; b < line_bits; ++b)
                        flip(b);
                } else {
                    const double log_q = std::log1p(-f.rate);
                    double pos = -1;
                    for (;;) {
                        pos += 1 + std::floor(std::log1p(-rng.uniform()) / log_q);
                        if (!(pos < static_cast<double>(line_bits)))
                            break;
                        flip(static_cast<uint64_t>(pos));
                    }
                }
            } else {
                if (bit_frame_[i] != frame) {
                    // `count` distinct positions in the frame slot, drawn once per frame as a
                    // bit map: set `count` random bits, or, past half the slot, set all and
                    // clear the rest, so drawing never takes more than ~1.4 tries per bit.
                    Stream rng(key_of(f.seed, camera, frame, 0));
                    std::vector<uint64_t>& map = bit_positions_[i];
                    const uint64_t want = std::min<uint64_t>(f.count, kFrameBits);
                    const bool invert = want > kFrameBits / 2;
                    map.assign(kFrameBits / 64, invert ? ~0ull : 0ull);
                    for (uint64_t done = 0, todo = invert ? kFrameBits - want : want;
                         done < todo;) {
                        const uint64_t bit = rng.next() % kFrameBits;
                        uint64_t& word = map[bit / 64];
                        const uint64_t mask = 1ull << (bit % 64);
                        if (((word & mask) != 0) == invert) {
                            word ^= mask;
                            ++done;
                        }
                    }
                    bit_frame_[i] = frame;
                }
                const uint64_t first = static_cast<uint64_t>(line - 1) * bt656::kLineBytes * 8;
                const std::vector<uint64_t>& map = bit_positions_[i];
                for (uint64_t b = 0; b < line_bits && first + b < kFrameBits; ++b) {
                    if ((map[(first + b) / 64] >> ((first + b) % 64)) & 1u)
                        flip(b);
                }
            }
            if (flipped > 0) {
                inj.bits_flipped += flipped;
                ++inj.lines_corrupted;
                inj.applied = true;
            }
        }
    }
}

void FaultInjector::add_incident(const VideoIncident& incident) {
    incidents_.push_back(incident);
}

void FaultInjector::after_line(unsigned port, uint64_t frame, int line,
                               const sc_core::sc_time& start, const LineCounters& before,
                               uint32_t field_lines_before, size_t n) {
    (void)n;
    const VideoPort& vp = *ports_[port];
    const VideoPort::Stats& now = vp.stats();
    PortWatch& w = watch_[port];

    // Silence on the wire before this line.
    if (w.seen_line && start - w.last_start > silence_threshold_[port]) {
        VideoIncident gap;
        gap.port = port;
        gap.start = w.last_start + line_period_;
        gap.end = start;
        if (w.last_line == bt656::kLinesPerFrame && line == 1 && frame > w.last_frame + 1) {
            gap.kind = VideoIncident::Kind::kFrameMissing;
            gap.frame = w.last_frame + 1;
            gap.amount = frame - w.last_frame - 1;
        } else {
            gap.kind = VideoIncident::Kind::kInputSilent;
            gap.frame = frame;
            gap.line = line;
            const double lines = (start - w.last_start) / line_period_;
            gap.amount = static_cast<uint64_t>(std::llround(std::max(0.0, lines - 1)));
        }
        add_incident(gap);
    }
    w.seen_line = true;
    w.withheld_from.reset();
    w.withheld = 0;
    w.last_start = start;
    w.last_frame = frame;
    w.last_line = line;

    auto line_incident = [&](VideoIncident::Kind kind, uint64_t amount) {
        VideoIncident inc;
        inc.kind = kind;
        inc.port = port;
        inc.start = inc.end = start;
        inc.frame = frame;
        inc.line = line;
        inc.amount = amount;
        add_incident(inc);
    };
    if (now.sync_errors > before.sync_errors)
        line_incident(VideoIncident::Kind::kSyncError, now.sync_errors - before.sync_errors);
    if (now.lines_without_sav > before.lines_without_sav)
        line_incident(VideoIncident::Kind::kNoSav, 1);
    if (now.corrected_codes > before.corrected_codes) {
        corrected_[port] += now.corrected_codes - before.corrected_codes;
        if (w.listed++ < kMaxListed)
            line_incident(VideoIncident::Kind::kCorrectedCode,
                          now.corrected_codes - before.corrected_codes);
    }
    if (now.fields_captured > before.fields_captured &&
        field_lines_before != static_cast<uint32_t>(bt656::kFieldLines)) {
        line_incident(field_lines_before < static_cast<uint32_t>(bt656::kFieldLines)
                          ? VideoIncident::Kind::kShortField
                          : VideoIncident::Kind::kLongField,
                      field_lines_before);
    }

    // FIFO overruns: the port counts dropped bytes up to the current line when it takes one,
    // so the counters are exact at line granularity; a run of lines with drops is one episode.
    for (unsigned fi = 0; fi < 3; ++fi) {
        const uint64_t dropped = vp.dropped_bytes(static_cast<VpFifo>(fi));
        const uint64_t delta = dropped - w.dropped[fi];
        w.dropped[fi] = dropped;
        if (delta == 0) {
            w.open_overrun[fi].reset();
            continue;
        }
        if (w.open_overrun[fi]) {
            VideoIncident& inc = incidents_[*w.open_overrun[fi]];
            inc.end = start;
            inc.amount += delta;
            continue;
        }
        VideoIncident inc;
        inc.kind = VideoIncident::Kind::kFifoOverrun;
        inc.port = port;
        inc.fifo = fi;
        // Bytes were dropped after the previous line started; the port knows the very first.
        inc.start = w.last_line_time;
        const auto first = vp.first_overrun(static_cast<VpFifo>(fi));
        if (first && *first >= w.last_line_time && *first <= start)
            inc.start = *first;
        inc.end = start;
        inc.frame = frame;
        inc.line = line;
        inc.amount = delta;
        w.open_overrun[fi] = incidents_.size();
        add_incident(inc);
    }
    w.last_line_time = start;
}

void FaultInjector::finish() {
    for (unsigned p = 0; p < kCameras; ++p) {
        PortWatch& w = watch_[p];
        if (!w.withheld_from)
            continue;
        VideoIncident gap;
        gap.kind = VideoIncident::Kind::kInputSilent;
        gap.port = p;
        gap.start = *w.withheld_from;
        gap.end = w.withheld_to + line_period_;
        gap.frame = w.withheld_frame;
        gap.line = w.withheld_line;
        gap.amount = w.withheld;
        gap.resumed = false;
        add_incident(gap);
        w.withheld_from.reset();
        w.withheld = 0;
    }
}

void FaultInjector::on_tr(const EdmaTrRecord& tr) {
    if (std::find(capture_channels_.begin(), capture_channels_.end(), tr.channel) ==
        capture_channels_.end())
        return;
    const sc_core::sc_time wait = tr.end_time - tr.event_time;
    for (size_t i = 0; i < faults_.size(); ++i) {
        const BoardFault& f = faults_[i];
        if (f.kind != BoardFault::Kind::kEdmaStarved && f.kind != BoardFault::Kind::kEdmaDisabled &&
            f.kind != BoardFault::Kind::kFifoStall)
            continue;
        FaultInjection& inj = injections_[i];
        if (tr.event_time < f.start) {
            inj.max_capture_wait_before = std::max(inj.max_capture_wait_before, wait);
        } else if (tr.event_time < f.end) {
            ++inj.capture_trs;
            inj.max_capture_wait = std::max(inj.max_capture_wait, wait);
        }
    }
}

}  // namespace dm642
