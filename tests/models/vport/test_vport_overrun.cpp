// Bench 1: one camera, VP0 capturing field 1 with 1/2 scaling, EDMA disabled (no drain).
// The first overrun must come exactly when the FIFO is full at the pixel rate
// (docs/models/vport.md, "First overrun with no drain").
#include <gtest/gtest.h>

#include <systemc>

#include "models/core/params.h"
#include "models/tvp5150/camera.h"
#include "models/vport/video_port.h"
#include "tests/models/vport/edma_standin.h"

using namespace dm642;

namespace {

struct IrqCounter : EventReceiver {
    uint64_t count = 0;
    sc_core::sc_time first;
    void on_event(unsigned) override {
        if (count++ == 0)
            first = sc_core::sc_time_stamp();
    }
};

}  // namespace

TEST(VportOverrunBench, FirstOverrunWhenFifoFullAtPixelRate) {
    const ClockDomain bus("bus", 150'000'000);
    const ClockDomain pix("pix", 27'000'000);
    Config cfg;
    CameraTiming timing;
    timing.frames = 1;
    Tvp5150Camera camera("camera", timing, [](uint64_t) {
        cv::Mat m(576, 720, CV_8UC1);
        for (int r = 0; r < m.rows; ++r)
            for (int c = 0; c < m.cols; ++c)
                m.at<uint8_t>(r, c) = static_cast<uint8_t>(r + c);
        return m;
    });
    VideoPort::Settings settings{0, static_cast<uint32_t>(cfg.get_int("vp.fifo_bytes"))};
    settings.check_wake_cache = true;  // every read also checks the cached wake-ups
    VideoPort port("vp0", bus, settings);
    port.program_capture(cfg);
    camera.bind(port);
    test::EdmaStandIn edma("edma", port, sc_core::sc_time(1, sc_core::SC_US), false);
    IrqCounter irq;
    port.irq.bind(irq, 0);

    sc_core::sc_start();

    // Independent derivation: field 1's first active line is frame line 23, starting at
    // byte clock 22 * 1728; each captured line puts 360 scaled Y bytes into the FIFO,
    // output j of a line entering when its last filter input (byte 4j + 5 of the active
    // area, which begins 288 bytes into the line) is sampled.
    const uint64_t line = 1728, active = 288, l0 = 22 * line;
    const uint64_t y_cap = static_cast<uint64_t>(cfg.get_int("vp.fifo_bytes")) / 2;  // 2560
    const uint64_t y_line = 360;
    const uint64_t y_full_lines = y_cap / y_line, y_rem = y_cap % y_line;  // 7, 40
    const uint64_t y_cycle = l0 + y_full_lines * line + active + 4 * y_rem + 5;
    ASSERT_TRUE(port.first_overrun(VpFifo::kY).has_value());
    EXPECT_EQ(*port.first_overrun(VpFifo::kY), pix.time_of_cycle(y_cycle));
    // Rate-only estimate (bytes / average scaled rate of 360 B per 64 us line) agrees
    // within one line.
    const double t_rate_us = (l0 + active) / 27.0 + y_cap * 64.0 / y_line;
    const double t_model_us = port.first_overrun(VpFifo::kY)->to_seconds() * 1e6;
    EXPECT_LT(std::abs(t_model_us - t_rate_us), 64.0);

    // Cb/Cr lines are 180 bytes padded to 184 (doubleword-aligned lines), so they fill
    // first: 1280 = 6 * 184 + 176; Cb output m enters at byte 8m + 8, Cr at 8m + 10.
    const uint64_t c_cap = y_cap / 2, c_line = 184;
    const uint64_t cb_cycle = l0 + (c_cap / c_line) * line + active + 8 * (c_cap % c_line) + 8;
    ASSERT_TRUE(port.first_overrun(VpFifo::kCb).has_value());
    EXPECT_EQ(*port.first_overrun(VpFifo::kCb), pix.time_of_cycle(cb_cycle));
    EXPECT_EQ(*port.first_overrun(VpFifo::kCr), pix.time_of_cycle(cb_cycle + 2));
    EXPECT_EQ(*port.first_overrun(), pix.time_of_cycle(cb_cycle));

    EXPECT_NE(port.vpis.value() & vp::kCovra, 0u);
    EXPECT_GE(irq.count, 1u);
    EXPECT_EQ(irq.first, pix.time_of_cycle(cb_cycle));  // COVRA interrupt at the first drop
    EXPECT_EQ(port.peak_fill(VpFifo::kY), y_cap);
    EXPECT_EQ(port.dropped_bytes(VpFifo::kY), 288 * y_line - y_cap);
    EXPECT_EQ(port.dropped_bytes(VpFifo::kCb), 288 * c_line - c_cap);
    // No service ever began, so exactly one event per FIFO.
    EXPECT_EQ(edma.events_seen[0], 1u);
    EXPECT_EQ(edma.events_seen[1], 1u);
    EXPECT_EQ(port.stats().fields_captured, 1u);
    EXPECT_EQ(port.stats().lines_captured, 288u);
    EXPECT_EQ(camera.stats().lines_emitted, 625u);
}
