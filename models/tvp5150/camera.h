// A PAL camera feeding a TVP5150 decoder: replays frames (cv::Mat of any size, fitted by
// fit_to_pal) at 625/50 timing and hands each BT.656 line to a Bt656Sink at the time its
// first byte appears. One SystemC event per line; no per-sample activity.
#pragma once

#include <opencv2/core.hpp>
#include <systemc>

#include <cstdint>
#include <functional>
#include <set>
#include <vector>

#include "models/core/clock.h"
#include "models/tvp5150/bt656.h"
#include "models/tvp5150/bt656_sink.h"
#include "models/tvp5150/frame_cache.h"
#include "models/tvp5150/pal_fit.h"

namespace dm642 {

struct CameraTiming {
    // Start of frame 0 line 1 (the first EAV), in 27 MHz byte clocks from t = 0. Two cameras
    // are not genlocked, so each gets its own phase.
    uint64_t phase_cycles = 0;
    // Frame k starts late by a uniform pseudo-random amount in [0, jitter] byte clocks after
    // its nominal slot (phase + k * 1728 * 625), and never before the previous frame ended;
    // deterministic per seed.
    uint64_t jitter_cycles = 0;
    uint64_t jitter_seed = 1;
    // Frames (0-based) that are not delivered: the camera emits nothing during their slot.
    std::set<uint64_t> dropped_frames;
    // Frame slots to run (including dropped ones); 0 = until the provider returns an empty
    // image.
    uint64_t frames = 0;
};

class Config;

// Timing of the left (right = false) or right camera from camera.left_phase_us /
// camera.right_phase_us, camera.jitter_us and camera.jitter_seed; frames and drops are the
// scenario's business and stay at their defaults.
CameraTiming camera_timing_from(const Config& config, bool right);

class Tvp5150Camera : public sc_core::sc_module {
public:
    using FrameProvider = std::function<cv::Mat(uint64_t frame_index)>;
    // A hook to corrupt a line before it leaves the decoder (fault injection: BT.656 sync
    // errors, truncated lines). The vector may be resized.
    using LineFilter = std::function<void(uint64_t frame, int line, std::vector<uint8_t>& bytes)>;

    static constexpr uint64_t kByteClockHz = 27'000'000;
    static constexpr uint64_t kFrameCycles = bt656::kLineBytes * bt656::kLinesPerFrame;

    // A raw BT.656 capture: the bytes of one frame slot, starting at line 1. They are sent
    // as is in 1728-byte lines (a short last line is sent short; a slot with fewer than 625
    // lines stays silent for the rest); an empty vector ends the stream.
    using RawProvider = std::function<std::vector<uint8_t>(uint64_t frame_index)>;

    SC_HAS_PROCESS(Tvp5150Camera);
    Tvp5150Camera(sc_core::sc_module_name name, CameraTiming timing, FrameProvider frames = {});
    // Replaces the picture source with raw captures; call before sc_start.
    void set_raw_source(RawProvider raw) { raw_ = std::move(raw); }

    void bind(Bt656Sink& sink) { sink_ = &sink; }
    void set_line_filter(LineFilter filter) { filter_ = std::move(filter); }
    // Sends the lines of a field after its first as one batch at the start time of its last
    // active line, each line still with its own start time: for a sink that takes no timing
    // from when a line arrives (the video port at run.fidelity=field), one activation per
    // field instead of one per line. Only the stored encoding is batched (no raw source, no
    // line filter); the lines that start and end a field, and blanking, go out on time.
    // Call before sc_start.
    void set_line_batching(bool on) { batch_lines_ = on; }
    // Distinct source images whose encoding is kept (EncodedFrameCache); 0 re-encodes every
    // frame. Call before sc_start.
    void set_frame_cache_capacity(size_t n) { cache_ = EncodedFrameCache(n); }
    const EncodedFrameCache& frame_cache() const { return cache_; }

    // The frame slot and line (1..625) being sent: valid inside the sink's on_line and the
    // line filter, which see the line these name.
    uint64_t current_frame() const { return frame_; }
    int current_line() const { return line_; }

    const CameraTiming& timing() const { return timing_; }
    const ClockDomain& byte_clock() const { return clock_; }
    // Start cycle (first EAV of line 1) of frame slot k, jitter included.
    uint64_t frame_start_cycle(uint64_t k) const;

    struct Stats {
        uint64_t frames_delivered = 0;
        uint64_t frames_dropped = 0;
        uint64_t lines_emitted = 0;
        std::vector<sc_core::sc_time> frame_start_times;  // delivered frames only
    };
    const Stats& stats() const { return stats_; }
    // Fit of the last delivered frame (geometry of an any-size source in the PAL picture).
    const PalFit& last_fit() const { return fit_; }

private:
    void start_of_simulation() override;
    void emit_line();
    void send_line();
    bool next_line();
    bool load_frame();
    bool deferrable(int line) const;
    int batch_end(int line) const;
    sc_core::sc_time line_start(int line) const;
    uint64_t jitter_of(uint64_t k) const;

    CameraTiming timing_;
    FrameProvider frames_;
    RawProvider raw_;
    std::vector<uint8_t> raw_frame_;
    LineFilter filter_;
    Bt656Sink* sink_ = nullptr;
    ClockDomain clock_{"camera_byte_clock", kByteClockHz};
    sc_core::sc_event line_event_;
    uint64_t frame_ = 0;
    uint64_t frame_start_ = 0;
    PalFit fit_;
    int line_ = 1;
    int batch_last_ = 1;  // the last line the next activation sends
    bool batch_lines_ = false;
    bool frame_valid_ = false;
    EncodedFrameCache cache_;
    const EncodedFrame* encoded_ = nullptr;  // frame_'s lines, valid until the next load
    std::vector<uint8_t> line_bytes_;
    Stats stats_;
};

}  // namespace dm642
