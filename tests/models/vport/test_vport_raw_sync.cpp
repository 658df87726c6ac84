// Bench 3: a camera replaying raw BT.656 captures (the scenario's "raw BT.656 per camera"
// input) with injected sync errors. Frame 0 has a single-bit error in one SAV (corrected:
// the field lands bit-exact); frame 1 has an uncorrectable SAV (SERRA, the line is not
// captured, so the following lines of that field arrive one line early in memory).
#include <gtest/gtest.h>

#include <systemc>

#include "models/core/params.h"
#include "models/tvp5150/bt656.h"
#include "models/tvp5150/camera.h"
#include "models/vport/half_scale.h"
#include "models/vport/video_port.h"
#include "tests/models/vport/edma_standin.h"

using namespace dm642;

namespace {

struct IrqCounter : EventReceiver {
    uint64_t count = 0;
    void on_event(unsigned) override { ++count; }
};

bt656::Frame422 pattern(uint64_t k) {
    bt656::Frame422 f = bt656::make_frame();
    for (int r = 0; r < 576; ++r) {
        for (int c = 0; c < 720; ++c) {
            f.y[r * 720 + c] = static_cast<uint8_t>(r * 2 + c + 40 * k);
        }
    }
    return f;
}

// Scaled Y of field-1 row `l` (frame row 2l) of pattern k.
std::vector<uint8_t> scaled_row(uint64_t k, int l) {
    const bt656::Frame422 f = pattern(k);
    std::vector<uint8_t> y(720), out(360);
    for (int i = 0; i < 720; ++i)
        y[i] = bt656::clamp_sample(f.y[2 * l * 720 + i]);
    half_scale_line(y.data(), 720, out.data());
    return out;
}

constexpr int kCorrectedLine = 30;      // frame line, field 1 row (30 - 23)
constexpr int kUncorrectableLine = 40;  // frame line, field 1 row (40 - 23) = 17

}  // namespace

TEST(VportRawSyncBench, CorrectedAndUncorrectableSavErrors) {
    const ClockDomain bus("bus", 150'000'000);
    Config cfg;
    CameraTiming timing;
    timing.phase_cycles = 5000;
    timing.frames = 2;
    Tvp5150Camera camera("camera", timing);
    camera.set_raw_source([](uint64_t k) {
        std::vector<uint8_t> raw = bt656::encode_frame(pattern(k));
        if (k == 0)
            raw[(kCorrectedLine - 1) * bt656::kLineBytes + bt656::kSavOffset + 3] ^= 0x08;
        if (k == 1) {
            raw[(kUncorrectableLine - 1) * bt656::kLineBytes + bt656::kSavOffset + 3] ^= 0x0C;
        }
        return raw;
    });
    VideoPort port("vp0", bus, VideoPort::Settings::from_config(cfg, 0));
    port.program_capture(cfg);
    camera.bind(port);
    test::EdmaStandIn edma("edma", port, sc_core::sc_time(2, sc_core::SC_US), true);
    IrqCounter irq;
    port.irq.bind(irq, 0);

    sc_core::sc_start();

    EXPECT_EQ(port.stats().corrected_codes, 1u);
    EXPECT_EQ(port.stats().sync_errors, 1u);
    EXPECT_NE(port.vpis.value() & vp::kSerra, 0u);
    EXPECT_FALSE(port.first_overrun().has_value());
    ASSERT_EQ(port.stats().events_per_field.size(), 2u);
    EXPECT_EQ(port.stats().events_per_field[0], 288u);
    EXPECT_EQ(port.stats().events_per_field[1], 287u);
    // Interrupts come from newly set VPIS bits; no ISR clears them here, so CCMPA (first
    // field) and SERRA (frame 1) interrupt once each; the second CCMPA finds the bit set.
    EXPECT_EQ(irq.count, 2u);

    const std::vector<uint8_t>& y = edma.destination[0];
    ASSERT_EQ(y.size(), (288u + 287u) * 360u);
    auto line_at = [&](size_t index) {
        return std::vector<uint8_t>(y.begin() + static_cast<long>(index * 360),
                                    y.begin() + static_cast<long>((index + 1) * 360));
    };
    for (int l = 0; l < 288; ++l)
        ASSERT_EQ(line_at(l), scaled_row(0, l)) << "frame 0 row " << l;
    const int lost = kUncorrectableLine - bt656::kField1FirstLine;
    for (int l = 0; l < 287; ++l) {
        const int source_row = l < lost ? l : l + 1;
        ASSERT_EQ(line_at(288 + l), scaled_row(1, source_row)) << "frame 1 slot " << l;
    }
}
