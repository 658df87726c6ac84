// Bench 4: an EDMA that starts each service 70 us after its event, longer than a 64 us
// line. The next block is then already complete when the service begins, so its event must
// come exactly at that first read ("further DMA events are disabled until service of the
// previous event(s) begins"), the lag grows by 70 - 64 us per line, and the FIFO finally
// overruns: a late EDMA turns directly into FIFO fill.
#include <gtest/gtest.h>

#include <systemc>

#include <algorithm>

#include "models/core/params.h"
#include "models/tvp5150/camera.h"
#include "models/vport/video_port.h"
#include "tests/models/vport/edma_standin.h"

using namespace dm642;

TEST(VportSlowServiceBench, PendingBlockEventsFireAtTheFirstReadThenOverrun) {
    const ClockDomain bus("bus", 150'000'000);
    const ClockDomain pix("pix", 27'000'000);
    Config cfg;
    CameraTiming timing;
    timing.frames = 1;
    Tvp5150Camera camera("camera", timing,
                         [](uint64_t) { return cv::Mat(576, 720, CV_8UC1, cv::Scalar(77)); });
    VideoPort::Settings settings = VideoPort::Settings::from_config(cfg, 0);
    settings.check_wake_cache = true;  // every read also checks the cached wake-ups
    VideoPort port("vp0", bus, settings);
    port.program_capture(cfg);
    camera.bind(port);
    const sc_core::sc_time latency(70, sc_core::SC_US);
    test::EdmaStandIn edma("edma", port, latency, true);

    sc_core::sc_start();

    const uint64_t l0 = 22 * 1728;
    const auto& ev = edma.event_times[0];
    const auto& rd = edma.read_times[0];
    ASSERT_GE(ev.size(), 10u);
    ASSERT_TRUE(port.first_overrun(VpFifo::kY).has_value());
    const sc_core::sc_time y_overrun = *port.first_overrun(VpFifo::kY);
    // Y block k (1-based) is complete at the last active byte of captured line k - 1, as long
    // as nothing has been dropped yet.
    size_t checked = 0;
    for (size_t k = 1; k <= ev.size(); ++k) {
        const sc_core::sc_time done = pix.time_of_cycle(l0 + (k - 1) * 1728 + 1727);
        if (done >= y_overrun)
            break;
        const sc_core::sc_time expect = k == 1 ? done : std::max(done, rd[k - 2]);
        ASSERT_EQ(ev[k - 1], expect) << "event " << k;
        if (k > 1 && rd[k - 2] > done)
            ++checked;  // this event waited for the service
        ASSERT_EQ(rd[k - 1], ev[k - 1] + latency);
    }
    EXPECT_GT(checked, 20u);
    // The lag grows by 70 - 64 us per line; the Y FIFO holds 2560 / 360 = 7.1 lines, so it
    // overruns once about 6 lines are queued, i.e. after roughly 6 * 64 / 6 = 64 lines.
    const double lines_to_overrun = (y_overrun.to_seconds() * 27e6 - l0) / 1728.0;
    EXPECT_GT(lines_to_overrun, 40.0);
    EXPECT_LT(lines_to_overrun, 90.0);
    EXPECT_NE(port.vpis.value() & vp::kCovra, 0u);
    EXPECT_GT(port.dropped_bytes(VpFifo::kY), 0u);
    EXPECT_EQ(port.stats().underflow_bytes, 0u);
}
