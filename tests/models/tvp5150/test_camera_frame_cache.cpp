// Bench: three cameras with the same timing (jitter, a dropped slot), the same source images
// (grey, BGR and BGRA of different sizes, cycled) and the same fault filter, one re-encoding
// every frame, one with the default cache and one with a cache too small for the cycle. Every
// line each sink receives, and the time it arrives, must be identical across the three.
#include <gtest/gtest.h>

#include <systemc>

#include <vector>

#include "models/tvp5150/camera.h"

using namespace dm642;

namespace {

struct Recorder : Bt656Sink {
    std::vector<std::vector<uint8_t>> lines;
    std::vector<sc_core::sc_time> times;
    void on_line(const uint8_t* bytes, size_t n, const sc_core::sc_time& start) override {
        lines.emplace_back(bytes, bytes + n);
        times.push_back(start);
    }
};

cv::Mat noise_image(int rows, int cols, int type, unsigned seed) {
    cv::Mat m(rows, cols, type);
    cv::RNG rng(seed);
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
    return m;
}

// Corrupts the copy a camera hands out: if the cache shared its bytes with the filter, a later
// frame of the same image would carry these flips in the cached cameras only.
void fault(uint64_t frame, int line, std::vector<uint8_t>& bytes) {
    if (line == 40 + static_cast<int>(frame)) {
        bytes[bt656::kSavOffset + 3] ^= 0x03;
        bytes[bt656::kActiveOffset + 100] ^= 0x55;
    }
    if (frame == 3 && line == 100)
        bytes.resize(900);  // a truncated line
}

}  // namespace

TEST(CameraFrameCache, CachedCamerasSendTheLinesOfTheUncachedOne) {
    const std::vector<cv::Mat> images = {noise_image(288, 384, CV_8UC1, 1),
                                         noise_image(300, 400, CV_8UC3, 2),
                                         noise_image(576, 720, CV_8UC4, 3)};
    CameraTiming timing;
    timing.phase_cycles = 777;
    timing.jitter_cycles = 2000;
    timing.jitter_seed = 5;
    timing.dropped_frames = {2};
    timing.frames = 9;
    auto provider = [&images](uint64_t k) { return images[k % images.size()]; };

    Tvp5150Camera uncached("uncached", timing, provider);
    Tvp5150Camera cached("cached", timing, provider);
    Tvp5150Camera small("small", timing, provider);
    uncached.set_frame_cache_capacity(0);
    small.set_frame_cache_capacity(2);
    Recorder r_uncached, r_cached, r_small;
    uncached.bind(r_uncached);
    cached.bind(r_cached);
    small.bind(r_small);
    for (Tvp5150Camera* c : {&uncached, &cached, &small})
        c->set_line_filter(fault);

    sc_core::sc_start(sc_core::sc_time(400, sc_core::SC_MS));

    EXPECT_EQ(uncached.stats().frames_delivered, 8u);
    EXPECT_EQ(uncached.stats().frames_dropped, 1u);
    ASSERT_EQ(r_uncached.lines.size(), 8u * bt656::kLinesPerFrame);
    // Slot 3 is the third delivered frame (slot 2 is dropped).
    EXPECT_EQ(r_uncached.lines[2 * bt656::kLinesPerFrame + 99].size(), 900u);
    for (const Recorder* r : {&r_cached, &r_small}) {
        ASSERT_EQ(r->lines.size(), r_uncached.lines.size());
        for (size_t i = 0; i < r->lines.size(); ++i) {
            ASSERT_EQ(r->lines[i], r_uncached.lines[i]) << "line index " << i;
            ASSERT_EQ(r->times[i], r_uncached.times[i]) << "line index " << i;
        }
    }
    // Delivered slots 0 1 3 4 5 6 7 8 show images 0 1 0 1 2 0 1 2: 5 hits with room for all,
    // 2 (slots 3 and 4) with an LRU of 2, which then evicts on every later frame.
    EXPECT_EQ(cached.frame_cache().hits(), 5u);
    EXPECT_EQ(cached.frame_cache().misses(), 3u);
    EXPECT_EQ(small.frame_cache().hits(), 2u);
    EXPECT_EQ(uncached.frame_cache().hits(), 0u);
    EXPECT_EQ(cached.last_fit().source_width, uncached.last_fit().source_width);
}
