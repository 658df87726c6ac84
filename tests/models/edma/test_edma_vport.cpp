// The capture path with the real models: a TVP5150 camera feeds VP0; VP0's Y/Cb/Cr
// threshold events (16/17/18) drive three EDMA channels programmed like the DM642 capture
// example (S14: fixed FIFO source, 2D destination, one line per event, TCINT) that drain
// the FIFO windows through the Bus into SDRAM, linked through a ring of two field buffers.
// Three frames: buffer A ends with frame 2, buffer B with frame 1, bit-exact against the
// video port's documented processing; no overrun, no underflow, no missed EDMA event.
// The same bench at run.fidelity=field: the same bytes in the same buffers, each field one
// transfer raised when the field completes.
#include <gtest/gtest.h>

#include <tlm_utils/simple_initiator_socket.h>
#include <opencv2/core.hpp>
#include <systemc>

#include "models/core/params.h"
#include "models/tvp5150/bt656.h"
#include "models/tvp5150/camera.h"
#include "models/tvp5150/pal_fit.h"
#include "models/vport/half_scale.h"
#include "models/vport/video_port.h"
#include "tests/models/edma/edma_bench.h"

using namespace dm642;

namespace {

constexpr uint64_t kFrames = 3;
constexpr unsigned kLines = 288;

cv::Mat source_frame(uint64_t k) {
    cv::Mat m(576, 720, CV_8UC1);
    for (int r = 0; r < m.rows; ++r) {
        for (int c = 0; c < m.cols; ++c) {
            m.at<uint8_t>(r, c) = static_cast<uint8_t>((r * 5 + c * 3 + k * 41) ^ (c >> 3));
        }
    }
    return m;
}

// Field 1, BT.656 sample clamping, 1/2 scaling; chroma lines padded to `c_pitch` bytes (the
// video port's FIFO line packing).
void expected_field(const cv::Mat& src, uint32_t c_pitch, std::vector<uint8_t>& y,
                    std::vector<uint8_t>& cb, std::vector<uint8_t>& cr) {
    const bt656::Frame422 f = fit_to_pal(src);
    y.assign(kLines * 360, 0);
    cb.assign(kLines * c_pitch, 0);
    cr.assign(kLines * c_pitch, 0);
    std::vector<uint8_t> ly(720), lcb(360), lcr(360);
    for (unsigned l = 0; l < kLines; ++l) {
        const unsigned row = 2 * l;
        for (int i = 0; i < 720; ++i)
            ly[i] = bt656::clamp_sample(f.y[row * 720 + i]);
        for (int i = 0; i < 360; ++i) {
            lcb[i] = bt656::clamp_sample(f.cb[row * 360 + i]);
            lcr[i] = bt656::clamp_sample(f.cr[row * 360 + i]);
        }
        half_scale_line(ly.data(), 720, y.data() + l * 360);
        half_scale_line(lcb.data(), 360, cb.data() + l * c_pitch);
        half_scale_line(lcr.data(), 360, cr.data() + l * c_pitch);
    }
}

class RegisterPorts : public sc_core::sc_module {
public:
    tlm_utils::simple_initiator_socket<RegisterPorts> vp_regs{"vp_regs"};
    explicit RegisterPorts(sc_core::sc_module_name name) : sc_module(name) {}
};

}  // namespace

namespace {

void capture_three_frames(const std::string& fidelity) {
    Config cfg;
    cfg.set("run.fidelity", fidelity, "test");
    const bool field_level = fidelity == "field";
    const ClockDomain bus_clock("bus", 150'000'000);
    const EdmaConfig ecfg = EdmaConfig::from_config(cfg);
    ASSERT_EQ(ecfg.merge_requests, field_level);
    const ClockDomain edma_clock("edma", ecfg.clock_hz);
    const ClockDomain sdram_clock("sdram", 133'000'000);
    Bus bus("bus");
    Edma edma("edma", edma_clock, ecfg);
    VideoPort::Settings vp_settings = VideoPort::Settings::from_config(cfg, 0);
    vp_settings.check_wake_cache = true;  // every read also checks the cached wake-ups
    ASSERT_EQ(vp_settings.field_level, field_level);
    VideoPort vp0("vp0", bus_clock, vp_settings);
    vp0.program_capture(cfg);
    test::ByteMemory sdram("sdram", 4u << 20, sdram_clock, 5, 8);
    RegisterPorts regs("regs");
    CameraTiming timing;
    timing.frames = kFrames;
    Tvp5150Camera camera("camera", timing,
                         Tvp5150Camera::FrameProvider([](uint64_t k) { return source_frame(k); }));
    camera.bind(vp0);

    edma.out.bind(bus.in);
    bus.out.bind(vp0.fifo_in);
    bus.out.bind(sdram.in);
    bus.out.bind(edma.in);
    bus.out.bind(edma.qdma.in);
    regs.vp_regs.bind(vp0.in);
    bus.map(kVideoPortMap[0].fifo_base_a, vp::kFifoWindowBytes, 0, "vp0.fifo");
    bus.map(test::kSdramBase, 4u << 20, 1, "sdram");
    bus.map(kEdmaParamBase, edma_reg::kWindowBytes, 2, "edma");
    bus.map(kQdmaBase, edma_reg::kQdmaWindowBytes, 3, "qdma");
    test::IrqProbe irq;
    edma.irq.bind(irq, 8);
    for (unsigned i = 0; i < 3; ++i)
        vp0.edma_event[i].bind(edma, kVideoPortMap[0].edma_event_y + i);

    // Channel entries 16..18 start as link entries A (70..72); A links B (73..75), B links A.
    const uint32_t fifo_reg[3] = {vp::kYsrca, vp::kCbsrca, vp::kCrsrca};
    uint32_t pitch[3];
    uint32_t buffer[2][3];
    const auto priority = *edma_priority_from_name(cfg.get_string("edma.vp_priority"));
    for (unsigned i = 0; i < 3; ++i) {
        pitch[i] = vp0.fifo_threshold(static_cast<VpFifo>(i));  // one line per event
        ASSERT_EQ(pitch[i] % 4, 0u);
        buffer[0][i] = static_cast<uint32_t>(test::kSdramBase) + 0x100000 * i;
        buffer[1][i] = buffer[0][i] + 0x80000;
    }
    ASSERT_EQ(pitch[0], 360u);
    for (unsigned i = 0; i < 3; ++i) {
        EdmaOptions o;
        o.priority = priority;
        o.esize = EdmaElementSize::k32Bit;
        o.sum = EdmaAddressMode::kFixed;
        o.dst_2d = true;
        o.dum = EdmaAddressMode::kIncrement;
        o.tcint = true;
        o.tcc = kVideoPortMap[0].edma_event_y + i;
        o.link = true;
        for (unsigned b = 0; b < 2; ++b) {
            const unsigned entry = 70 + 3 * b + i;
            const unsigned next = 70 + 3 * (1 - b) + i;
            edma.set_param(
                entry, test::make_param(o, kVideoPortMap[0].fifo_base_a + fifo_reg[i], buffer[b][i],
                                        kLines - 1, pitch[i] / 4, static_cast<int32_t>(pitch[i]), 0,
                                        0, edma_link_to(next)));
        }
        edma.set_param(kVideoPortMap[0].edma_event_y + i, edma.param(70 + i));
    }
    edma.write_eer(0x7ull << 16);
    edma.write_cier(0x7ull << 16);
    irq.isr = [&] { edma.clear_cipr(edma.cipr()); };

    sc_core::sc_start();

    EXPECT_FALSE(vp0.first_overrun().has_value());
    EXPECT_EQ(vp0.stats().underflow_bytes, 0u);
    EXPECT_EQ(vp0.stats().fields_captured, kFrames);
    for (unsigned i = 0; i < 3; ++i) {
        const EdmaChannelStats& s = edma.channel_stats(16 + i);
        EXPECT_EQ(s.events, kFrames * kLines) << i;
        EXPECT_EQ(s.missed_events, 0u) << i;
        EXPECT_EQ(s.completions, kFrames) << i;
        EXPECT_EQ(s.bytes, kFrames * kLines * pitch[i]) << i;
    }
    EXPECT_EQ(irq.times.size(), 3 * kFrames);
    // Frame 2 (the third) wrapped into buffer A; frame 1 is in buffer B.
    for (unsigned b = 0; b < 2; ++b) {
        const uint64_t frame = b == 0 ? 2 : 1;
        std::vector<uint8_t> want[3];
        expected_field(source_frame(frame), pitch[1], want[0], want[1], want[2]);
        for (unsigned i = 0; i < 3; ++i) {
            const uint64_t at = buffer[b][i] - test::kSdramBase;
            size_t bad = 0;
            for (size_t j = 0; j < want[i].size(); ++j)
                bad += sdram.bytes[at + j] != want[i][j];
            EXPECT_EQ(bad, 0u) << "buffer " << b << " fifo " << i;
        }
    }
    if (field_level) {
        // One TR per field and FIFO, completing after the field's last line: its events were
        // all raised then, as one batch (Edma::on_events).
        for (unsigned i = 0; i < 3; ++i)
            EXPECT_EQ(edma.channel_stats(16 + i).requests, kFrames) << i;
        const std::vector<sc_core::sc_time>& done = vp0.stats().field_complete_times;
        ASSERT_EQ(done.size(), kFrames);
        for (uint64_t k = 0; k < kFrames; ++k) {
            EXPECT_GE(irq.times[3 * k], done[k]) << k;
            EXPECT_GT(done[k], vp0.stats().field_start_times[k]) << k;
        }
        return;
    }
    const double max_start_us = edma.channel_stats(16).max_start_latency.to_seconds() * 1e6;
    std::printf("VP0 capture: Y event -> first FIFO read max %.3f us, peak Y FIFO fill %u B\n",
                max_start_us, vp0.peak_fill(VpFifo::kY));
    EXPECT_LT(max_start_us, 5.0);
    for (unsigned i = 0; i < 3; ++i)
        EXPECT_EQ(edma.channel_stats(16 + i).requests, kFrames * kLines) << i;
}

}  // namespace

TEST(EdmaVport, ThreeFramesCaptureThroughLinkedChannelsIntoARingOfTwoBuffers) {
    capture_three_frames("burst");
}

TEST(EdmaVport, AtFieldLevelEachFieldIsOneTransferOfTheSameBytes) {
    capture_three_frames("field");
}
