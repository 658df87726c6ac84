// Bench 2: two unsynchronised cameras (different phases, jitter on the right one, one
// dropped frame slot) feed VP0 and VP1; an EDMA stand-in drains each FIFO 1 us after every
// event. 100 captured stereo frames must land in the destination bit-exactly equal to the
// sources after the documented fit, BT.656 sample clamping, field-1 selection and 1/2
// scaling, with no overrun. Source frames: a generated pattern carrying the frame counter,
// and every 10th frame a real Middlebury pair (colour, 384x288, fitted to PAL).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <systemc>

#include <algorithm>
#include <iostream>

#include "models/core/params.h"
#include "models/tvp5150/camera.h"
#include "models/tvp5150/pal_fit.h"
#include "models/vport/half_scale.h"
#include "models/vport/video_port.h"
#include "tests/models/vport/edma_standin.h"

using namespace dm642;

namespace {

constexpr uint64_t kFrames = 100;
constexpr uint64_t kRightDroppedSlot = 50;

cv::Mat real_image(bool right) {
    static const cv::Mat left_img =
        cv::imread(std::string(DM642_TEST_DATA) + "/middlebury2001/tsukuba/imL.png");
    static const cv::Mat right_img =
        cv::imread(std::string(DM642_TEST_DATA) + "/middlebury2001/tsukuba/imR.png");
    return right ? right_img : left_img;
}

// Source frame k of one camera (k counts delivered frames, not slots).
cv::Mat source_frame(uint64_t k, bool right) {
    if (k % 10 == 0)
        return real_image(right);
    cv::Mat m(576, 720, CV_8UC1);
    for (int r = 0; r < m.rows; ++r) {
        uint8_t* p = m.ptr<uint8_t>(r);
        for (int c = 0; c < m.cols; ++c) {
            p[c] = static_cast<uint8_t>((r * 3 + c * 5 + k * 7 + (right ? 11 : 0)) ^ (c >> 4));
        }
    }
    // Frame counter in the first pixels of row 0 (field 1), one digit per two pixels so
    // the 1/2 scaler's smoothing keeps it decodable by eye in a dump.
    for (int d = 0; d < 8; ++d)
        m.at<uint8_t>(0, d) = static_cast<uint8_t>(k + d * 16);
    return m;
}

// What the video port must deliver for a source: field 1 of the fitted PAL picture, each
// sample limited to 1..254 by BT.656, each line 1/2 scaled; Cb/Cr lines padded to 184 bytes.
struct Expected {
    std::vector<uint8_t> y, cb, cr;
};
Expected expected_capture(const cv::Mat& src) {
    const bt656::Frame422 f = fit_to_pal(src);
    Expected e;
    e.y.resize(288 * 360);
    e.cb.assign(288 * 184, 0);
    e.cr.assign(288 * 184, 0);
    std::vector<uint8_t> y(720), cb(360), cr(360);
    for (int l = 0; l < 288; ++l) {
        const int row = 2 * l;
        for (int i = 0; i < 720; ++i)
            y[i] = bt656::clamp_sample(f.y[row * 720 + i]);
        for (int i = 0; i < 360; ++i) {
            cb[i] = bt656::clamp_sample(f.cb[row * 360 + i]);
            cr[i] = bt656::clamp_sample(f.cr[row * 360 + i]);
        }
        half_scale_line(y.data(), 720, e.y.data() + l * 360);
        half_scale_line(cb.data(), 360, e.cb.data() + l * 184);
        half_scale_line(cr.data(), 360, e.cr.data() + l * 184);
    }
    return e;
}

size_t mismatches(const std::vector<uint8_t>& got, size_t offset,
                  const std::vector<uint8_t>& want) {
    if (got.size() < offset + want.size())
        return want.size();
    size_t bad = 0;
    for (size_t i = 0; i < want.size(); ++i)
        bad += got[offset + i] != want[i];
    return bad;
}

}  // namespace

TEST(VportStereoBench, HundredStereoFramesLandBitExactWithoutOverrun) {
    ASSERT_FALSE(real_image(false).empty());
    ASSERT_FALSE(real_image(true).empty());
    const ClockDomain bus("bus", 150'000'000);
    Config cfg;
    const auto fifo_bytes = static_cast<uint32_t>(cfg.get_int("vp.fifo_bytes"));

    CameraTiming left_timing;
    left_timing.phase_cycles = 0;
    left_timing.frames = kFrames;
    CameraTiming right_timing;
    right_timing.phase_cycles = 270'000 + 12'345;  // 10 ms + 12345 byte clocks later
    right_timing.jitter_cycles = 200;
    right_timing.jitter_seed = 7;
    right_timing.frames = kFrames + 1;
    right_timing.dropped_frames = {kRightDroppedSlot};

    Tvp5150Camera left("left", left_timing,
                       [](uint64_t slot) { return source_frame(slot, false); });
    // Slots after the dropped one carry the next delivered frame number.
    Tvp5150Camera right("right", right_timing, [](uint64_t slot) {
        return source_frame(slot > kRightDroppedSlot ? slot - 1 : slot, true);
    });
    VideoPort::Settings s0{0, fifo_bytes}, s1{1, fifo_bytes};
    s0.check_wake_cache = s1.check_wake_cache = true;  // reads also check the cached wake-ups
    VideoPort vp0("vp0", bus, s0);
    VideoPort vp1("vp1", bus, s1);
    vp0.program_capture(cfg);
    vp1.program_capture(cfg);
    left.bind(vp0);
    right.bind(vp1);
    const sc_core::sc_time latency(1, sc_core::SC_US);
    test::EdmaStandIn edma0("edma0", vp0, latency, true);
    test::EdmaStandIn edma1("edma1", vp1, latency, true);

    uint32_t max_level_at_reads = 0;
    vp0.set_fill_observer([&](VpFifo f, const sc_core::sc_time&, uint32_t level_before, uint32_t) {
        if (f == VpFifo::kY)
            max_level_at_reads = std::max(max_level_at_reads, level_before);
    });

    sc_core::sc_start();

    std::cout << "[ sim      ] " << sc_core::sc_time_stamp().to_seconds()
              << " s simulated; vp0 Y peak " << vp0.peak_fill(VpFifo::kY) << " B, vp1 Y peak "
              << vp1.peak_fill(VpFifo::kY) << " B, Cb peak " << vp0.peak_fill(VpFifo::kCb)
              << " B, EDMA events "
              << edma0.events_seen[0] + edma0.events_seen[1] + edma0.events_seen[2] << " + "
              << edma1.events_seen[0] + edma1.events_seen[1] + edma1.events_seen[2] << "\n";
    EXPECT_EQ(max_level_at_reads, vp0.peak_fill(VpFifo::kY));

    EXPECT_EQ(left.stats().frames_delivered, kFrames);
    EXPECT_EQ(right.stats().frames_delivered, kFrames);
    EXPECT_EQ(right.stats().frames_dropped, 1u);
    // The dropped slot leaves a 40 ms hole in the right camera's frame start times.
    ASSERT_EQ(right.stats().frame_start_times.size(), kFrames);
    const double gap = (right.stats().frame_start_times[kRightDroppedSlot] -
                        right.stats().frame_start_times[kRightDroppedSlot - 1])
                           .to_seconds();
    EXPECT_NEAR(gap, 0.080, 0.0001);

    for (VideoPort* port : {&vp0, &vp1}) {
        SCOPED_TRACE(port->name());
        EXPECT_FALSE(port->first_overrun().has_value());
        EXPECT_EQ(port->vpis.value() & vp::kCovra, 0u);
        EXPECT_EQ(port->stats().underflow_bytes, 0u);
        EXPECT_EQ(port->stats().sync_errors, 0u);
        EXPECT_EQ(port->stats().fields_captured, kFrames);
        ASSERT_EQ(port->stats().events_per_field.size(), kFrames);
        for (uint32_t n : port->stats().events_per_field)
            EXPECT_EQ(n, 288u);
        // Prompt drain keeps the Y FIFO at most one line plus the bytes that arrive during
        // the 1 us service latency.
        EXPECT_LE(port->peak_fill(VpFifo::kY), 360u + 27u / 4u + 1u);
    }
    for (test::EdmaStandIn* e : {&edma0, &edma1}) {
        EXPECT_EQ(e->errors, 0u);
        EXPECT_EQ(e->destination[0].size(), kFrames * 288 * 360);
        EXPECT_EQ(e->destination[1].size(), kFrames * 288 * 184);
    }

    size_t bad_frames = 0;
    for (uint64_t k = 0; k < kFrames; ++k) {
        for (int side = 0; side < 2; ++side) {
            const Expected want = expected_capture(source_frame(k, side == 1));
            const test::EdmaStandIn& e = side == 0 ? edma0 : edma1;
            const size_t bad = mismatches(e.destination[0], k * want.y.size(), want.y) +
                               mismatches(e.destination[1], k * want.cb.size(), want.cb) +
                               mismatches(e.destination[2], k * want.cr.size(), want.cr);
            if (bad != 0) {
                ++bad_frames;
                ADD_FAILURE() << "frame " << k << " side " << side << ": " << bad
                              << " bytes differ";
            }
            if (bad_frames > 5)
                return;
        }
    }
    // The real images are colour: their chroma must not be flat (the colour path ran).
    const Expected real = expected_capture(real_image(false));
    EXPECT_NE(std::count(real.cb.begin(), real.cb.end(), 128), static_cast<long>(real.cb.size()));
}
