#include "tb/run/fault_checks.h"

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "models/edma/param.h"
#include "models/tvp5150/bt656.h"

namespace dm642 {

namespace {

using Kind = VideoIncident::Kind;

// The failure list of report.json stays readable on a stream full of bit errors; the
// counts in `detail` and the faults section keep the totals.
constexpr size_t kMaxFailuresPerKind = kMaxFailureLines;
constexpr size_t kMaxDetectedPerFault = 20;
constexpr size_t kMaxIncidentsInJson = 200;
// An effect of a window fault is looked for until this long after the window closed: a
// FIFO held full, or a ring of buffers thrown out of step, shows up a little later.
constexpr double kAftermathMs = 5.0;

double ms(const sc_core::sc_time& t) {
    return t.to_seconds() * 1e3;
}

const char* fifo_name(unsigned f) {
    static const char* names[] = {"Y", "Cb", "Cr"};
    return names[f % 3];
}

std::string describe(const VideoIncident& i) {
    switch (i.kind) {
        case Kind::kSyncError:
            return fmt::format(
                "VP{} sync error at camera {} frame {} line {}, {:.3f} ms ({} uncorrectable "
                "EAV/SAV code(s), VPIS.SERRA)",
                i.port, i.port, i.frame, i.line, ms(i.start), i.amount);
        case Kind::kCorrectedCode:
            return fmt::format(
                "VP{} corrected {} EAV/SAV code(s) at camera {} frame {} line {}, "
                "{:.3f} ms",
                i.port, i.amount, i.port, i.frame, i.line, ms(i.start));
        case Kind::kNoSav:
            return fmt::format("VP{} lost camera {} frame {} line {} at {:.3f} ms (no usable SAV)",
                               i.port, i.port, i.frame, i.line, ms(i.start));
        case Kind::kInputSilent:
            return fmt::format(
                "camera {} lost sync {:.3f}..{:.3f} ms: VP{} got no BT.656 for {} lines "
                "({} frame {} line {})",
                i.port, ms(i.start), ms(i.end), i.port, i.amount,
                i.resumed ? "resumed at" : "still silent at the end, from", i.frame, i.line);
        case Kind::kShortField:
        case Kind::kLongField:
            return fmt::format(
                "VP{} field ended at {:.3f} ms with {} of {} lines (camera {} "
                "frame {})",
                i.port, ms(i.start), i.amount, bt656::kFieldLines, i.port, i.frame);
        case Kind::kFifoOverrun:
            return fmt::format("VP{} {} FIFO overran {:.3f}..{:.3f} ms, {} bytes dropped", i.port,
                               fifo_name(i.fifo), ms(i.start), ms(i.end), i.amount);
        case Kind::kFrameMissing:
            return fmt::format("VP{} got no camera {} frame {}{} ({:.3f}..{:.3f} ms silent)",
                               i.port, i.port, i.frame,
                               i.amount > 1 ? fmt::format("..{}", i.frame + i.amount - 1) : "",
                               ms(i.start), ms(i.end));
    }
    return "?";
}

bool fails_run(Kind kind) {
    return kind == Kind::kSyncError || kind == Kind::kNoSav || kind == Kind::kInputSilent ||
           kind == Kind::kShortField || kind == Kind::kLongField;
}

bool overlaps(const VideoIncident& i, double from_ms, double to_ms) {
    return ms(i.end) >= from_ms && ms(i.start) <= to_ms;
}

nlohmann::json incident_json(const VideoIncident& i) {
    nlohmann::json j = {{"kind", video_incident_name(i.kind)},
                        {"component", fmt::format("VP{}", i.port)},
                        {"start_ms", ms(i.start)},
                        {"end_ms", ms(i.end)},
                        {"camera_frame", i.frame},
                        {"line", i.line},
                        {"amount", i.amount}};
    if (i.kind == Kind::kFifoOverrun)
        j["fifo"] = fifo_name(i.fifo);
    return j;
}

}  // namespace

std::vector<BoardFault> board_faults(const Scenario& scenario) {
    std::vector<BoardFault> out;
    for (const Fault& f : scenario.faults) {
        BoardFault b;
        switch (f.type) {
            case FaultType::kFifoStall:
                b.kind = BoardFault::Kind::kFifoStall;
                break;
            case FaultType::kEdmaDisabled:
                b.kind = BoardFault::Kind::kEdmaDisabled;
                break;
            case FaultType::kEdmaStarved:
                b.kind = BoardFault::Kind::kEdmaStarved;
                break;
            case FaultType::kBt656SyncError:
                b.kind = BoardFault::Kind::kBt656SyncError;
                break;
            case FaultType::kBt656BitErrors:
                b.kind = BoardFault::Kind::kBt656BitErrors;
                break;
            case FaultType::kCameraSyncLoss:
                b.kind = BoardFault::Kind::kCameraSyncLoss;
                break;
            case FaultType::kFrameDrop:
                continue;  // already in the camera's drop list
        }
        b.camera = f.camera < 0 ? 0 : static_cast<unsigned>(f.camera);
        b.port = f.port < 0 ? 0 : static_cast<unsigned>(f.port);
        b.start = sc_core::sc_time(f.at_ms, sc_core::SC_MS);
        b.end = sc_core::sc_time(f.at_ms + f.duration_ms, sc_core::SC_MS);
        b.frame = f.frame;
        b.line = f.line;
        b.bytes = f.bytes;
        b.priority = f.priority;
        b.rate = f.rate;
        b.count = f.count;
        b.seed = f.seed;
        out.push_back(b);
    }
    return out;
}

FaultReport check_faults(const Scenario& scenario, Board& board) {
    FaultInjector& inj = board.faults();
    inj.finish();
    const std::vector<VideoIncident>& incidents = inj.incidents();
    FaultReport r;
    r.check.name = "video_input";

    // --- The check: every port's integrity, whatever caused it (a fault, or a corrupt raw
    // capture).
    std::array<size_t, 8> per_kind{};
    for (const VideoIncident& i : incidents) {
        const size_t k = static_cast<size_t>(i.kind);
        ++per_kind[k];
        if (fails_run(i.kind)) {
            r.check.pass = false;
            if (per_kind[k] <= kMaxFailuresPerKind)
                r.check.failures.push_back("video_input: " + describe(i));
        }
    }
    for (size_t k = 0; k < per_kind.size(); ++k) {
        if (fails_run(static_cast<Kind>(k)) && per_kind[k] > kMaxFailuresPerKind)
            r.check.failures.push_back(fmt::format("video_input: {} more {} (faults.incidents)",
                                                   per_kind[k] - kMaxFailuresPerKind,
                                                   video_incident_name(static_cast<Kind>(k))));
    }
    uint64_t corrected = 0;
    for (unsigned p = 0; p < FaultInjector::kPorts; ++p)
        corrected += inj.corrected_codes(p);
    r.check.detail = fmt::format(
        "{} sync errors, {} lines without SAV, {} silent spans, {} fields of the wrong length, "
        "{} missing frames (not gated), {} corrected codes",
        per_kind[static_cast<size_t>(Kind::kSyncError)],
        per_kind[static_cast<size_t>(Kind::kNoSav)],
        per_kind[static_cast<size_t>(Kind::kInputSilent)],
        per_kind[static_cast<size_t>(Kind::kShortField)] +
            per_kind[static_cast<size_t>(Kind::kLongField)],
        per_kind[static_cast<size_t>(Kind::kFrameMissing)], corrected);

    // --- Each injected fault and what was seen of it.
    nlohmann::json list = nlohmann::json::array();
    size_t board_index = 0;
    for (const Fault& f : scenario.faults) {
        nlohmann::json j = {{"type", fault_type_name(f.type)}, {"where", f.where}};
        std::vector<std::string> detected;
        auto add = [&detected](const std::string& line) { detected.push_back(line); };
        auto incidents_where = [&](auto pred) {
            size_t n = 0, shown = 0;
            for (const VideoIncident& i : incidents) {
                if (!pred(i))
                    continue;
                ++n;
                if (shown++ < kMaxDetectedPerFault)
                    add(describe(i));
            }
            if (n > kMaxDetectedPerFault)
                add(fmt::format("... {} more (faults.incidents)", n - kMaxDetectedPerFault));
            return n;
        };
        const double from = f.at_ms, to = f.at_ms + f.duration_ms;
        if (f.type == FaultType::kFrameDrop) {
            j["camera"] = f.camera;
            j["frame"] = f.frame;
            const uint64_t cam_dropped =
                board.camera(static_cast<unsigned>(f.camera)).stats().frames_dropped;
            j["injected"] = {
                {"applied",
                 f.frame < board.camera(static_cast<unsigned>(f.camera)).stats().frames_delivered +
                               cam_dropped}};
            incidents_where([&](const VideoIncident& i) {
                return i.kind == Kind::kFrameMissing && i.port == static_cast<unsigned>(f.camera) &&
                       f.frame >= i.frame && f.frame < i.frame + i.amount;
            });
        } else {
            const BoardFault& b = inj.faults().at(board_index);
            const FaultInjection& in = inj.injections().at(board_index);
            ++board_index;
            nlohmann::json injected = {{"applied", in.applied}};
            switch (f.type) {
                case FaultType::kFifoStall:
                    j["port"] = f.port;
                    j["window_ms"] = {from, to};
                    injected["edma_events_held"] = in.events_held;
                    incidents_where([&](const VideoIncident& i) {
                        return i.kind == Kind::kFifoOverrun && i.port == b.port &&
                               overlaps(i, from, to + kAftermathMs);
                    });
                    break;
                case FaultType::kEdmaDisabled:
                case FaultType::kEdmaStarved:
                    j["window_ms"] = {from, to};
                    if (f.type == FaultType::kEdmaStarved) {
                        if (f.priority >= 0) {
                            j["priority"] = edma_priority_name(static_cast<unsigned>(f.priority));
                            injected["param_entries_retargeted"] = in.entries_changed;
                        } else {
                            j["bytes"] = f.bytes;
                            injected["urgent_traffic_bytes"] = in.traffic_bytes;
                            injected["copies_issued"] = in.copies_issued;
                            injected["copies_lost"] = in.copies_lost;
                        }
                    }
                    injected["capture_trs_in_window"] = in.capture_trs;
                    injected["max_capture_wait_us"] = in.max_capture_wait.to_seconds() * 1e6;
                    injected["max_capture_wait_before_us"] =
                        in.max_capture_wait_before.to_seconds() * 1e6;
                    injected["missed_capture_events"] = in.missed_edma_events;
                    if (in.missed_edma_events > 0)
                        add(
                            fmt::format("EDMA lost {} capture event(s) in {:.3f}..{:.3f} ms (ER "
                                        "already set)",
                                        in.missed_edma_events, from, to));
                    if (f.type == FaultType::kEdmaStarved)
                        add(fmt::format(
                            "EDMA capture TRs waited up to {:.3f} us in {:.3f}..{:.3f} "
                            "ms ({} TRs; before the window up to {:.3f} us)",
                            in.max_capture_wait.to_seconds() * 1e6, from, to, in.capture_trs,
                            in.max_capture_wait_before.to_seconds() * 1e6));
                    incidents_where([&](const VideoIncident& i) {
                        return i.kind == Kind::kFifoOverrun && overlaps(i, from, to + kAftermathMs);
                    });
                    break;
                case FaultType::kBt656SyncError:
                    j["camera"] = f.camera;
                    j["frame"] = f.frame;
                    j["line"] = f.line;
                    injected["bits_flipped"] = in.bits_flipped;
                    incidents_where([&](const VideoIncident& i) {
                        return i.port == b.camera && i.frame == f.frame &&
                               (((i.kind == Kind::kSyncError || i.kind == Kind::kNoSav) &&
                                 i.line == f.line) ||
                                i.kind == Kind::kShortField || i.kind == Kind::kLongField);
                    });
                    break;
                case FaultType::kBt656BitErrors: {
                    j["camera"] = f.camera;
                    if (f.rate > 0)
                        j["rate"] = f.rate;
                    else
                        j["count"] = f.count;
                    j["seed"] = f.seed;
                    injected["bits_flipped"] = in.bits_flipped;
                    injected["bits_in_timing_codes"] = in.code_bits_flipped;
                    injected["lines_corrupted"] = in.lines_corrupted;
                    add(fmt::format("VP{} corrected {} EAV/SAV code(s) in total", b.camera,
                                    inj.corrected_codes(b.camera)));
                    // Silence is not a bit error's doing; every other failing effect on the
                    // port may be.
                    incidents_where([&](const VideoIncident& i) {
                        return i.port == b.camera && fails_run(i.kind) &&
                               i.kind != Kind::kInputSilent;
                    });
                    break;
                }
                case FaultType::kCameraSyncLoss:
                    j["camera"] = f.camera;
                    j["window_ms"] = {from, to};
                    injected["lines_suppressed"] = in.lines_suppressed;
                    incidents_where([&](const VideoIncident& i) {
                        return i.port == b.camera &&
                               (i.kind == Kind::kInputSilent || i.kind == Kind::kFrameMissing ||
                                i.kind == Kind::kShortField || i.kind == Kind::kLongField) &&
                               overlaps(i, from, to + kAftermathMs);
                    });
                    break;
                case FaultType::kFrameDrop:
                    break;
            }
            j["injected"] = injected;
        }
        j["detected"] = detected;
        if (detected.empty())
            j["detected"].push_back("no effect detected");
        list.push_back(j);
    }

    nlohmann::json inc = nlohmann::json::array();
    for (size_t i = 0; i < incidents.size() && i < kMaxIncidentsInJson; ++i)
        inc.push_back(incident_json(incidents[i]));
    r.json = {{"injected", list},
              {"incidents", inc},
              {"incidents_total", incidents.size()},
              {"corrected_codes",
               {inj.corrected_codes(0), inj.corrected_codes(1), inj.corrected_codes(2)}}};
    return r;
}

}  // namespace dm642
