// Camera slot timing (no sc_start): phase, bounded jitter, no overlapping frames, and the
// parameter mapping.
#include <gtest/gtest.h>

#include <systemc>

#include "models/core/params.h"
#include "models/tvp5150/camera.h"

using dm642::CameraTiming;
using dm642::Tvp5150Camera;

TEST(CameraTiming, JitterIsBoundedDeterministicAndFramesNeverOverlap) {
    CameraTiming t;
    t.phase_cycles = 1234;
    t.jitter_cycles = 500;
    t.jitter_seed = 9;
    Tvp5150Camera cam("cam", t, [](uint64_t) { return cv::Mat(); });
    Tvp5150Camera twin("twin", t, [](uint64_t) { return cv::Mat(); });
    const uint64_t frame = Tvp5150Camera::kFrameCycles;
    EXPECT_EQ(frame, 1'080'000u);  // 40 ms at 27 MHz
    bool any_late = false;
    uint64_t previous = 0;
    for (uint64_t k = 0; k < 200; ++k) {
        const uint64_t s = cam.frame_start_cycle(k);
        EXPECT_EQ(s, twin.frame_start_cycle(k));
        const uint64_t nominal = t.phase_cycles + k * frame;
        EXPECT_GE(s, nominal);
        // Late by its own jitter, or pushed by the previous frame's (both <= jitter).
        EXPECT_LE(s, nominal + t.jitter_cycles);
        if (k > 0) {
            EXPECT_GE(s, previous + frame);
        }
        any_late |= s != nominal;
        previous = s;
    }
    EXPECT_TRUE(any_late);
}

TEST(CameraTiming, NoJitterMeansExactSlots) {
    CameraTiming t;
    t.phase_cycles = 270'000;
    Tvp5150Camera cam("cam", t, [](uint64_t) { return cv::Mat(); });
    EXPECT_EQ(cam.frame_start_cycle(0), 270'000u);
    EXPECT_EQ(cam.frame_start_cycle(10), 270'000u + 10 * Tvp5150Camera::kFrameCycles);
    EXPECT_EQ(cam.byte_clock().time_of_cycle(cam.frame_start_cycle(25)),
              sc_core::sc_time(1.010, sc_core::SC_SEC));
}

TEST(CameraTiming, ParametersMapToByteClocks) {
    dm642::Config cfg;
    cfg.set("camera.right_phase_us", "12.5", "test");
    cfg.set("camera.jitter_us", "2", "test");
    const CameraTiming left = dm642::camera_timing_from(cfg, false);
    const CameraTiming right = dm642::camera_timing_from(cfg, true);
    EXPECT_EQ(left.phase_cycles, 0u);
    EXPECT_EQ(right.phase_cycles, 338u);  // 12.5 us * 27 MHz = 337.5 -> 338
    EXPECT_EQ(right.jitter_cycles, 54u);
    EXPECT_NE(left.jitter_seed, right.jitter_seed);
}
