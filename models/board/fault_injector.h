// Fault injection and the video-input monitor of the Board (docs/models/board.md "Faults").
//
// Injection stays outside the models it disturbs, at the places a test engineer would put a
// probe on real hardware:
//  - on the BT.656 wire between each TVP5150 and its video port: the camera's line filter
//    corrupts EAV/SAV codes (bt656_sync_error) or flips seeded random bits
//    (bt656_bit_errors), and the wire carries nothing while a camera has lost sync;
//  - on the VP -> EDMA event lines: a stalled port's threshold events are held back for the
//    window (nobody services the FIFO, so it overruns) and released at its end;
//  - at the EDMA's and EMIF's public controls: Edma::set_enabled for edma_disabled; for
//    edma_starved, either the capture PaRAM entries' OPT.PRI (the queue) rewritten for the
//    window, or urgent SDRAM copies on a spare EDMA channel (kStarveChannel) that share out
//    the given bytes over the window and take the transfer controller first.
// Dropped frames are camera timing (CameraTiming::dropped_frames) and need no injector.
//
// The monitor watches each video port from the same wire: after every line it reads the
// port's counters, so each effect is recorded with its port, time and camera frame/line
// (sync errors, lines without SAV, silent input, fields that ended short, FIFO overruns).
// One line is one call: no per-byte or per-pixel activity.
#pragma once

#include <systemc>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "models/core/event_line.h"
#include "models/edma/edma.h"
#include "models/emif/emif.h"
#include "models/tvp5150/bt656_sink.h"
#include "models/tvp5150/camera.h"
#include "models/vport/video_port.h"

namespace dm642 {

struct BoardFault {
    enum class Kind {
        kFifoStall,
        kEdmaDisabled,
        kEdmaStarved,
        kBt656SyncError,
        kBt656BitErrors,
        kCameraSyncLoss,
    };
    Kind kind = Kind::kFifoStall;
    unsigned camera = 0;  // bt656_*, camera_sync_loss (camera i feeds VP i)
    unsigned port = 0;    // fifo_stall
    sc_core::sc_time start = sc_core::SC_ZERO_TIME;  // window [start, end)
    sc_core::sc_time end = sc_core::SC_ZERO_TIME;
    uint64_t frame = 0;  // bt656_sync_error: camera frame slot
    int line = 1;        // bt656_sync_error: 1..625
    uint64_t bytes = 0;  // edma_starved: urgent traffic in the window (0 = use priority)
    int priority = -1;   // edma_starved: capture queue 0..3 in the window
    double rate = 0;     // bt656_bit_errors: per bit (0 = use count)
    uint64_t count = 0;  // bt656_bit_errors: bits per frame
    uint64_t seed = 1;
};

// What the injector did, per fault (same order as the faults given).
struct FaultInjection {
    bool applied = false;            // the window opened / the line or frame was reached
    uint64_t lines_corrupted = 0;    // bt656_*: lines changed by the filter
    uint64_t bits_flipped = 0;       // bt656_*: bits changed (sync errors: in the XY codes)
    uint64_t code_bits_flipped = 0;  // bits_flipped that fell inside an EAV/SAV preamble
    uint64_t lines_suppressed = 0;   // camera_sync_loss: lines the wire did not carry
    uint64_t events_held = 0;        // fifo_stall: EDMA events held back
    uint64_t traffic_bytes = 0;      // edma_starved (bytes): urgent copies scheduled
    uint64_t copies_issued = 0;      // ... 64 KiB copies triggered
    uint64_t copies_lost = 0;        // ... triggers that found the previous one still latched
    unsigned entries_changed = 0;    // edma_starved (priority): PaRAM entries retargeted
    // Capture TRs (VP channels) whose event came in the window: count and the longest
    // latency from event to last write done; and the same before the window, for comparison.
    uint64_t capture_trs = 0;
    sc_core::sc_time max_capture_wait = sc_core::SC_ZERO_TIME;
    sc_core::sc_time max_capture_wait_before = sc_core::SC_ZERO_TIME;
    uint64_t missed_edma_events = 0;  // capture channel events lost (ER already set) in window
};

// One effect seen at a video port.
struct VideoIncident {
    enum class Kind {
        kSyncError,      // uncorrectable EAV/SAV code (VPIS.SERRA)
        kCorrectedCode,  // a single-bit code error the port corrected
        kNoSav,          // a line without a usable SAV: not captured
        kInputSilent,    // no line arrived for longer than the timing allows
        kShortField,     // a captured field ended with fewer than 288 lines
        kLongField,      // ... or with more
        kFifoOverrun,    // bytes dropped in [start, end]
        kFrameMissing,   // whole frame slots without input (dropped frames)
    };
    Kind kind = Kind::kSyncError;
    unsigned port = 0;
    sc_core::sc_time start = sc_core::SC_ZERO_TIME;
    sc_core::sc_time end = sc_core::SC_ZERO_TIME;
    uint64_t frame = 0;   // camera frame slot of the line (first missing slot for kFrameMissing)
    int line = 0;         // 1..625 (0 = n/a)
    uint64_t amount = 0;  // lines missing / field lines / bytes dropped / frames missing
    unsigned fifo = 0;    // kFifoOverrun: 0 Y, 1 Cb, 2 Cr
    // kInputSilent: frame/line are where the input resumed; false = it never did (reported
    // at the end of the run, frame/line of the first withheld line).
    bool resumed = true;
};

const char* video_incident_name(VideoIncident::Kind kind);

class FaultInjector : public sc_core::sc_module {
public:
    static constexpr unsigned kCameras = 2;
    // edma_starved (bytes) copies run on this channel: no DM642 event source drives it.
    static constexpr unsigned kStarveChannel = 41;
    static constexpr uint32_t kStarveChunk = 64 * 1024;
    static constexpr unsigned kPorts = 3;

    SC_HAS_PROCESS(FaultInjector);
    // The cameras must not be bound to their ports yet: the injector binds itself between.
    // Throws std::invalid_argument for a fault naming a camera or port that does not exist.
    FaultInjector(sc_core::sc_module_name name, std::vector<BoardFault> faults,
                  std::array<Tvp5150Camera*, kCameras> cameras,
                  std::array<VideoPort*, kPorts> ports, Edma& edma, Emif& emif,
                  const std::vector<unsigned>& capture_channels);
    ~FaultInjector() override;

    // The receiver a port's EDMA event line binds to (forwards to the EDMA unless stalled).
    EventReceiver& event_gate(unsigned port);

    // Reports input that is still silent at the end of the run (a sync loss with no line
    // after it, which the per-line watch cannot see); call once after the simulation.
    void finish();

    const std::vector<BoardFault>& faults() const { return faults_; }
    const std::vector<FaultInjection>& injections() const { return injections_; }
    // Incidents in time order per port, merged; corrected codes are summarised, not listed
    // one by one past kMaxListed per port.
    const std::vector<VideoIncident>& incidents() const { return incidents_; }
    uint64_t corrected_codes(unsigned port) const { return corrected_[port]; }
    static constexpr size_t kMaxListed = 1000;

private:
    class Wire;
    class Gate;
    struct Action {
        sc_core::sc_time time;
        size_t fault;
        bool open;
    };
    void start_of_simulation() override;
    void act();
    void copy();
    uint64_t missed_capture_events() const;
    void open_window(size_t i);
    void close_window(size_t i);
    void filter_line(unsigned camera, uint64_t frame, int line, std::vector<uint8_t>& bytes);
    // The port counters a line can move, taken before it is delivered (not the whole Stats:
    // its per-field vectors would be copied for every line).
    struct LineCounters {
        uint64_t sync_errors = 0;
        uint64_t lines_without_sav = 0;
        uint64_t corrected_codes = 0;
        uint64_t fields_captured = 0;
    };
    void after_line(unsigned port, uint64_t frame, int line, const sc_core::sc_time& start,
                    const LineCounters& before, uint32_t field_lines_before, size_t n);
    void add_incident(const VideoIncident& incident);
    void on_tr(const EdmaTrRecord& tr);
    bool silent(unsigned camera, const sc_core::sc_time& t) const;
    void retarget_capture_priority(size_t fault, bool restore);

    std::vector<BoardFault> faults_;
    std::vector<FaultInjection> injections_;
    std::array<Tvp5150Camera*, kCameras> cameras_;
    std::array<VideoPort*, kPorts> ports_;
    Edma& edma_;
    Emif& emif_;
    std::vector<unsigned> capture_channels_;
    std::array<std::unique_ptr<Wire>, kCameras> wires_;
    std::array<std::unique_ptr<Gate>, kPorts> gates_;
    struct Copy {
        sc_core::sc_time time;
        size_t fault;
        uint32_t bytes;
    };
    std::vector<Copy> copies_;
    size_t next_copy_ = 0;
    uint64_t copy_count_ = 0;
    sc_core::sc_event copy_event_;
    std::vector<Action> actions_;
    size_t next_action_ = 0;
    sc_core::sc_event action_event_;
    unsigned edma_disabled_depth_ = 0;
    // Saved OPT.PRI per PaRAM entry while a priority fault holds it.
    std::vector<std::vector<std::pair<unsigned, unsigned>>> saved_priority_;
    std::vector<uint64_t> missed_at_open_;

    // Monitor state per port.
    struct PortWatch {
        bool seen_line = false;
        sc_core::sc_time last_start = sc_core::SC_ZERO_TIME;
        uint64_t last_frame = 0;
        int last_line = 0;
        std::array<uint64_t, 3> dropped{};
        std::array<std::optional<size_t>, 3> open_overrun;  // index into incidents_
        sc_core::sc_time last_line_time = sc_core::SC_ZERO_TIME;
        uint64_t listed = 0;
        // Lines the wire withheld since the last forwarded one: first start, last start.
        std::optional<sc_core::sc_time> withheld_from;
        sc_core::sc_time withheld_to = sc_core::SC_ZERO_TIME;
        uint64_t withheld = 0;
        uint64_t withheld_frame = 0;
        int withheld_line = 0;
    };
    std::array<PortWatch, kPorts> watch_{};
    std::array<uint64_t, kPorts> corrected_{};
    std::vector<VideoIncident> incidents_;
    sc_core::sc_time line_period_;
    std::array<sc_core::sc_time, kCameras> silence_threshold_;
    // Bit-error map of the current frame slot per fault (count mode), one bit per stream bit.
    std::vector<uint64_t> bit_frame_;
    std::vector<std::vector<uint64_t>> bit_positions_;
};

}  // namespace dm642
