// Bench: two cameras with the same timing (phase, jitter, a dropped slot) and source images,
// one sending each line at its start time, one batching the lines inside each field
// (set_line_batching, run.fidelity=field). The batched sink must get the same lines with the
// same start times, in the same order; what changes is when they arrive: lines that start or
// end a field, and blanking, on time, the rest late, together with the field's last line.
#include <gtest/gtest.h>

#include <systemc>

#include <vector>

#include "models/tvp5150/camera.h"

using namespace dm642;

namespace {

struct Recorder : Bt656Sink {
    std::vector<std::vector<uint8_t>> lines;
    std::vector<sc_core::sc_time> starts;
    std::vector<sc_core::sc_time> arrivals;
    void on_line(const uint8_t* bytes, size_t n, const sc_core::sc_time& start) override {
        lines.emplace_back(bytes, bytes + n);
        starts.push_back(start);
        arrivals.push_back(sc_core::sc_time_stamp());
    }
};

cv::Mat noise_image(int rows, int cols, unsigned seed) {
    cv::Mat m(rows, cols, CV_8UC1);
    cv::RNG rng(seed);
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
    return m;
}

}  // namespace

TEST(CameraLineBatching, BatchedLinesAreTheSameLinesWithTheSameStartTimes) {
    const std::vector<cv::Mat> images = {noise_image(288, 384, 1), noise_image(288, 384, 2)};
    CameraTiming timing;
    timing.phase_cycles = 12345;
    timing.jitter_cycles = 540;
    timing.jitter_seed = 3;
    timing.dropped_frames = {1};
    timing.frames = 4;
    auto provider = [&images](uint64_t k) { return images[k % images.size()]; };

    Tvp5150Camera on_time("on_time", timing, provider);
    Tvp5150Camera batched("batched", timing, provider);
    batched.set_line_batching(true);
    Recorder r_on_time, r_batched;
    on_time.bind(r_on_time);
    batched.bind(r_batched);

    sc_core::sc_start(sc_core::sc_time(200, sc_core::SC_MS));

    ASSERT_EQ(r_on_time.lines.size(), 3u * bt656::kLinesPerFrame);  // slot 1 dropped
    ASSERT_EQ(r_batched.lines.size(), r_on_time.lines.size());
    EXPECT_EQ(r_batched.starts, r_on_time.starts);
    for (size_t i = 0; i < r_on_time.lines.size(); ++i)
        ASSERT_EQ(r_batched.lines[i], r_on_time.lines[i]) << "line index " << i;
    EXPECT_EQ(r_on_time.arrivals, r_on_time.starts);

    // Per frame: lines 1..23 (blanking, then field 1's first line) on time, 24..310 at the
    // start of line 310, 311..336 on time, 337..623 at the start of line 623, 624..625 on
    // time.
    for (size_t frame = 0; frame < 3; ++frame) {
        const size_t base = frame * bt656::kLinesPerFrame;
        auto at = [&](int line) { return base + static_cast<size_t>(line - 1); };
        for (int line = 1; line <= bt656::kLinesPerFrame; ++line) {
            const bool in_field1 = line > bt656::kField1FirstLine && line <= 310;
            const bool in_field2 = line > bt656::kField2FirstLine && line <= 623;
            const sc_core::sc_time expected = in_field1   ? r_on_time.starts[at(310)]
                                              : in_field2 ? r_on_time.starts[at(623)]
                                                          : r_on_time.starts[at(line)];
            ASSERT_EQ(r_batched.arrivals[at(line)], expected)
                << "frame " << frame << " line " << line;
        }
    }
}

TEST(CameraLineBatching, ALineFilterTurnsBatchingOff) {
    // A filter may change any line, including its timing codes, so which lines start or end
    // a field is no longer known from the stored encoding: every line goes out on time.
    CameraTiming timing;
    timing.frames = 1;
    Tvp5150Camera camera("camera", timing, [](uint64_t) { return noise_image(288, 384, 4); });
    camera.set_line_batching(true);
    camera.set_line_filter([](uint64_t, int, std::vector<uint8_t>&) {});
    Recorder r;
    camera.bind(r);
    sc_core::sc_start(sc_core::sc_time(50, sc_core::SC_MS));
    ASSERT_EQ(r.lines.size(), static_cast<size_t>(bt656::kLinesPerFrame));
    EXPECT_EQ(r.arrivals, r.starts);
}
