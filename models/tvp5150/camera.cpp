#include "models/tvp5150/camera.h"

#include <algorithm>
#include <cmath>

#include "models/core/params.h"

namespace dm642 {

namespace {

uint64_t splitmix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

}  // namespace

CameraTiming camera_timing_from(const Config& config, bool right) {
    CameraTiming t;
    const double us_per_cycle = 1e6 / static_cast<double>(Tvp5150Camera::kByteClockHz);
    const double phase_us =
        config.get_double(right ? "camera.right_phase_us" : "camera.left_phase_us");
    t.phase_cycles = static_cast<uint64_t>(std::llround(phase_us / us_per_cycle));
    t.jitter_cycles =
        static_cast<uint64_t>(std::llround(config.get_double("camera.jitter_us") / us_per_cycle));
    t.jitter_seed =
        static_cast<uint64_t>(config.get_int("camera.jitter_seed")) * 2 + (right ? 1 : 0);
    return t;
}

Tvp5150Camera::Tvp5150Camera(sc_core::sc_module_name name, CameraTiming timing,
                             FrameProvider frames)
    : sc_core::sc_module(name), timing_(std::move(timing)), frames_(std::move(frames)) {
    line_bytes_.resize(bt656::kLineBytes);
    SC_METHOD(emit_line);
    sensitive << line_event_;
    dont_initialize();
}

// The first frame is fetched here, not in the constructor, so set_raw_source() can follow
// construction.
void Tvp5150Camera::start_of_simulation() {
    if (load_frame()) {
        batch_last_ = batch_end(line_);
        line_event_.notify(line_start(batch_last_));
    }
}

uint64_t Tvp5150Camera::jitter_of(uint64_t k) const {
    if (timing_.jitter_cycles == 0)
        return 0;
    return splitmix64(timing_.jitter_seed * 0x100000001B3ull ^ k) % (timing_.jitter_cycles + 1);
}

uint64_t Tvp5150Camera::frame_start_cycle(uint64_t k) const {
    uint64_t start = timing_.phase_cycles + jitter_of(0);
    for (uint64_t i = 1; i <= k; ++i) {
        const uint64_t nominal = timing_.phase_cycles + i * kFrameCycles + jitter_of(i);
        start = std::max(nominal, start + kFrameCycles);
    }
    return start;
}

// Prepares frame slot frame_ (already counted up); false once the stream has ended.
bool Tvp5150Camera::load_frame() {
    if (timing_.frames != 0 && frame_ >= timing_.frames)
        return false;
    if (frame_ == 0) {
        frame_start_ = frame_start_cycle(0);
    } else {
        const uint64_t nominal = timing_.phase_cycles + frame_ * kFrameCycles + jitter_of(frame_);
        frame_start_ = std::max(nominal, frame_start_ + kFrameCycles);
    }
    line_ = 1;
    if (timing_.dropped_frames.count(frame_) != 0) {
        frame_valid_ = false;
        ++stats_.frames_dropped;
        return true;
    }
    if (raw_) {
        raw_frame_ = raw_(frame_);
        if (raw_frame_.empty())
            return false;
    } else {
        const cv::Mat image = frames_ ? frames_(frame_) : cv::Mat();
        if (image.empty())
            return false;
        encoded_ = &cache_.get(image);
        fit_ = encoded_->fit;
    }
    frame_valid_ = true;
    ++stats_.frames_delivered;
    stats_.frame_start_times.push_back(clock_.time_of_cycle(frame_start_));
    return true;
}

// Line L may reach the sink late, inside a batch, when it neither starts nor ends a field
// of the stored encoding: it and line L - 1 are both active lines of the same field.
bool Tvp5150Camera::deferrable(int line) const {
    if (line <= 1 || line > bt656::kLinesPerFrame)
        return false;
    const bt656::LineFlags here = bt656::line_flags(line);
    const bt656::LineFlags before = bt656::line_flags(line - 1);
    return !here.v && !before.v && here.f == before.f;
}

int Tvp5150Camera::batch_end(int line) const {
    if (!batch_lines_ || !frame_valid_ || raw_ || filter_ || !deferrable(line))
        return line;
    while (deferrable(line + 1))
        ++line;
    return line;
}

sc_core::sc_time Tvp5150Camera::line_start(int line) const {
    return clock_.time_of_cycle(frame_start_ + static_cast<uint64_t>(line - 1) * bt656::kLineBytes);
}

void Tvp5150Camera::emit_line() {
    // One activation sends lines line_ .. batch_last_ (one line unless batching), each with
    // its own start time; this runs at the start time of the last of them.
    for (;;) {
        const bool last_of_batch = line_ >= batch_last_;
        send_line();
        if (!next_line())
            return;
        if (last_of_batch)
            break;
    }
    batch_last_ = batch_end(line_);
    line_event_.notify(line_start(batch_last_) - sc_core::sc_time_stamp());
}

void Tvp5150Camera::send_line() {
    const size_t raw_begin = static_cast<size_t>(line_ - 1) * bt656::kLineBytes;
    if (frame_valid_ && raw_ && raw_begin >= raw_frame_.size()) {
        line_ = bt656::kLinesPerFrame;  // the capture ended early: rest of the slot silent
    } else if (frame_valid_) {
        const uint8_t* line = nullptr;
        size_t n = bt656::kLineBytes;
        if (raw_) {
            line = raw_frame_.data() + raw_begin;
            n = std::min(bt656::kLineBytes, raw_frame_.size() - raw_begin);
        } else {
            line = encoded_->line(line_);
            // The next line is read next (a line period later, or at once inside a batch);
            // start fetching the stored encoding now so the port's sync search does not wait
            // on memory.
            if (line_ < bt656::kLinesPerFrame) {
                for (size_t b = 0; b < bt656::kLineBytes; b += 64)
                    __builtin_prefetch(line + bt656::kLineBytes + b);
            }
        }
        // Only a filter needs its own copy to change; otherwise the sink reads the stored
        // encoding in place (a 1728-byte copy per line was ~1% of a run).
        if (filter_) {
            line_bytes_.assign(line, line + n);
            filter_(frame_, line_, line_bytes_);
            line = line_bytes_.data();
            n = line_bytes_.size();
        }
        ++stats_.lines_emitted;
        if (sink_ != nullptr)
            sink_->on_line(line, n, line_start(line_));
    } else {
        line_ = bt656::kLinesPerFrame;  // a dropped slot stays silent: skip to the next frame
    }
}

// Moves to the next line, and past line 625 to the next frame slot; false once the stream
// has ended.
bool Tvp5150Camera::next_line() {
    if (++line_ > bt656::kLinesPerFrame) {
        const uint64_t previous_start = frame_start_;
        ++frame_;
        frame_start_ = previous_start;
        if (!load_frame())
            return false;
    }
    return true;
}

}  // namespace dm642
