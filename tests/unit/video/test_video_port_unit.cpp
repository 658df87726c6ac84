// Video port driven by direct calls (no sc_start): lines handed to on_line with their start
// times, FIFO reads through the data window with a local delay that places them in time.
#include <gtest/gtest.h>

#include <systemc>

#include "models/core/params.h"
#include "models/tvp5150/bt656.h"
#include "models/vport/half_scale.h"
#include "models/vport/video_port.h"

namespace bt = dm642::bt656;
using dm642::VideoPort;
using dm642::VpFifo;
namespace vp = dm642::vp;

namespace {

const dm642::ClockDomain kBus("bus", 150'000'000);
const dm642::ClockDomain kPix("pix", 27'000'000);

struct Rig {
    VideoPort port{sc_core::sc_gen_unique_name("vp"), kBus, VideoPort::Settings{}};
    bt::Frame422 frame = bt::make_frame();
    std::vector<uint8_t> line = std::vector<uint8_t>(bt::kLineBytes);

    explicit Rig(bool scale = true, const char* field = "field1") {
        dm642::Config cfg;
        cfg.set("vp.scale_half", scale ? "true" : "false", "test");
        cfg.set("vp.capture_field", field, "test");
        port.program_capture(cfg);
        for (size_t i = 0; i < frame.y.size(); ++i)
            frame.y[i] = static_cast<uint8_t>(i * 7 + 3);
    }
    // Frame line `l` starting at byte clock `cycle`.
    void feed(int l, uint64_t cycle) {
        bt::encode_line(frame, l, line.data());
        port.on_line(line.data(), line.size(), kPix.time_of_cycle(cycle));
    }
    tlm::tlm_response_status read(uint64_t offset, uint8_t* out, unsigned n, uint64_t at_cycle,
                                  tlm::tlm_command cmd = tlm::TLM_READ_COMMAND) {
        tlm::tlm_generic_payload tx;
        tx.set_command(cmd);
        tx.set_address(offset);
        tx.set_data_ptr(out);
        tx.set_data_length(n);
        tx.set_streaming_width(8);
        sc_core::sc_time delay = kPix.time_of_cycle(at_cycle);
        port.fifo_transport(tx, delay);
        return tx.get_response_status();
    }
};

}  // namespace

TEST(VideoPortUnit, RegisterMapAndWriteOneToClear) {
    Rig rig;
    uint32_t v = 0;
    for (uint32_t off : {vp::kVpctl, vp::kVpstat, vp::kVpie, vp::kVpis, vp::kVcastat, vp::kVcactl,
                         vp::kVcastrt1, vp::kVcastop1, vp::kVcastrt2, vp::kVcastop2, vp::kVcavint,
                         vp::kVcathrld, vp::kVcaevtct}) {
        EXPECT_EQ(rig.port.debug_read32(off, v), tlm::TLM_OK_RESPONSE) << off;
    }
    EXPECT_EQ(rig.port.debug_read32(0x124, v), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    rig.port.vpis.set(vp::kCovra | vp::kSerra);
    rig.port.debug_write32(vp::kVpis, vp::kCovra);
    EXPECT_EQ(rig.port.vpis.value(), vp::kSerra);
    // Defaults: 360-byte threshold = 45 doublewords; Cb/Cr 23 DW; FIFO 2560/1280/1280.
    EXPECT_EQ(rig.port.vcathrld.value() & 0x3FF, 45u);
    EXPECT_EQ(rig.port.fifo_threshold(VpFifo::kY), 360u);
    EXPECT_EQ(rig.port.fifo_threshold(VpFifo::kCb), 184u);
    EXPECT_EQ(rig.port.fifo_capacity(VpFifo::kY), 2560u);
    EXPECT_EQ(rig.port.fifo_capacity(VpFifo::kCr), 1280u);
    EXPECT_EQ(rig.port.vcaevtct.value() & 0xFFF, 288u);
    rig.port.debug_write32(vp::kVcactl, rig.port.vcactl.value() | vp::kRstch);
    EXPECT_EQ(rig.port.vcactl.value() & vp::kRstch, 0u);
}

TEST(VideoPortUnit, DataWindowErrors) {
    Rig rig;
    uint8_t buf[8];
    EXPECT_EQ(rig.read(0x18, buf, 8, 0), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(rig.read(0x0, buf, 8, 0, tlm::TLM_WRITE_COMMAND), tlm::TLM_COMMAND_ERROR_RESPONSE);
    EXPECT_EQ(rig.read(0x0, buf, 8, 0), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(rig.port.stats().underflow_bytes, 8u);
}

TEST(VideoPortUnit, FillLevelFollowsThePixelClockWithinALine) {
    Rig rig;
    rig.feed(23, 0);  // first active line of field 1
    const uint64_t a0 = bt::kActiveOffset;
    auto level = [&](VpFifo f, uint64_t c) {
        return rig.port.fill_level(f, kPix.time_of_cycle(c));
    };
    // Scaled Y output j enters at a0 + 4j + 5 (its last input Y[2j+2] is byte 4j+5).
    EXPECT_EQ(level(VpFifo::kY, a0 + 4), 0u);
    EXPECT_EQ(level(VpFifo::kY, a0 + 5), 1u);
    EXPECT_EQ(level(VpFifo::kY, a0 + 5 + 4 * 99), 100u);
    EXPECT_EQ(level(VpFifo::kY, a0 + 5 + 4 * 99 + 3), 100u);
    EXPECT_EQ(level(VpFifo::kY, a0 + 1439), 360u);
    // Cb: 180 outputs, padded to 184 bytes (doubleword-aligned lines).
    EXPECT_EQ(level(VpFifo::kCb, a0 + 8 + 8 * 99), 100u);
    EXPECT_EQ(level(VpFifo::kCb, a0 + 1436), 184u);
    EXPECT_EQ(level(VpFifo::kCr, a0 + 1438), 184u);
}

TEST(VideoPortUnit, UnscaledYArrivesAt13Point5MBps) {
    Rig rig(false);
    rig.feed(23, 1000);
    const uint64_t a0 = 1000 + bt::kActiveOffset;
    EXPECT_EQ(rig.port.fill_level(VpFifo::kY, kPix.time_of_cycle(a0)), 0u);
    EXPECT_EQ(rig.port.fill_level(VpFifo::kY, kPix.time_of_cycle(a0 + 1)), 1u);
    EXPECT_EQ(rig.port.fill_level(VpFifo::kY, kPix.time_of_cycle(a0 + 1 + 2 * 500)), 501u);
    EXPECT_EQ(rig.port.fill_level(VpFifo::kY, kPix.time_of_cycle(a0 + 1439)), 720u);
}

TEST(VideoPortUnit, ScaledDataExactAndReadsNeverRaiseEventsThemselves) {
    Rig rig;
    rig.feed(23, 0);
    rig.feed(24, bt::kLineBytes);
    std::vector<uint8_t> got(360);
    // Read at the end of line 2. Blocks completed by that read's time are announced by the
    // port's own process (not inside the read, so the EDMA is never re-entered): without a
    // running kernel no event appears. The event protocol is checked in the benches.
    ASSERT_EQ(rig.read(vp::kYsrca, got.data(), 360, 2 * bt::kLineBytes), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(rig.port.edma_event[0].pulses(), 0u);
    std::vector<uint8_t> y(720), expect(360);
    for (int i = 0; i < 720; ++i)
        y[i] = bt::clamp_sample(rig.frame.y[i]);  // row 0
    dm642::half_scale_line(y.data(), 720, expect.data());
    EXPECT_EQ(got, expect);
    ASSERT_EQ(rig.read(vp::kYsrca, got.data(), 360, 2 * bt::kLineBytes), tlm::TLM_OK_RESPONSE);
    for (int i = 0; i < 720; ++i)
        y[i] = bt::clamp_sample(rig.frame.y[2 * 720 + i]);  // row 2
    dm642::half_scale_line(y.data(), 720, expect.data());
    EXPECT_EQ(got, expect);
    EXPECT_EQ(rig.port.stats().underflow_bytes, 0u);
    EXPECT_EQ(rig.port.fill_level(VpFifo::kY, kPix.time_of_cycle(2 * bt::kLineBytes)), 0u);
}

TEST(VideoPortUnit, OverrunDropsBytesAndTimesTheFirstDrop) {
    Rig rig;
    for (int k = 0; k < 8; ++k)
        rig.feed(23 + k, static_cast<uint64_t>(k) * bt::kLineBytes);
    // 2560 Y bytes fit; byte index 2560 is line 7 (0-based), output 40.
    const uint64_t expect = 7 * bt::kLineBytes + bt::kActiveOffset + 4 * 40 + 5;
    EXPECT_EQ(rig.port.fill_level(VpFifo::kY, kPix.time_of_cycle(8 * bt::kLineBytes)), 2560u);
    uint8_t b[8];
    rig.read(vp::kCrsrca, b, 8, 8 * bt::kLineBytes);  // processes arrivals up to that time
    ASSERT_TRUE(rig.port.first_overrun(VpFifo::kY).has_value());
    EXPECT_EQ(*rig.port.first_overrun(VpFifo::kY), kPix.time_of_cycle(expect));
    EXPECT_EQ(rig.port.dropped_bytes(VpFifo::kY), 8u * 360u - 2560u);
    EXPECT_NE(rig.port.vpis.value() & vp::kCovra, 0u);
    EXPECT_EQ(rig.port.peak_fill(VpFifo::kY), 2560u);
}

TEST(VideoPortUnit, UncorrectableSavSetsSerrAndSkipsTheLine) {
    Rig rig;
    bt::encode_line(rig.frame, 23, rig.line.data());
    rig.line[bt::kSavOffset + 3] ^= 0x03;
    rig.port.on_line(rig.line.data(), rig.line.size(), sc_core::SC_ZERO_TIME);
    EXPECT_NE(rig.port.vpis.value() & vp::kSerra, 0u);
    EXPECT_EQ(rig.port.stats().sync_errors, 1u);
    EXPECT_EQ(rig.port.stats().lines_captured, 0u);
    // A single-bit error is corrected: the line is captured and SERR stays clear.
    Rig rig2;
    bt::encode_line(rig2.frame, 23, rig2.line.data());
    rig2.line[bt::kSavOffset + 3] ^= 0x10;
    rig2.port.on_line(rig2.line.data(), rig2.line.size(), sc_core::SC_ZERO_TIME);
    EXPECT_EQ(rig2.port.vpis.value() & vp::kSerra, 0u);
    EXPECT_EQ(rig2.port.stats().corrected_codes, 1u);
    EXPECT_EQ(rig2.port.stats().lines_captured, 1u);
}

TEST(VideoPortUnit, FieldSelectionSkipsField2AndCompletesField1) {
    Rig rig;
    uint64_t c = 0;
    for (int l = 23; l <= 312; ++l, c += bt::kLineBytes)
        rig.feed(l, c);  // through line 311 (V=1)
    EXPECT_EQ(rig.port.stats().lines_captured, 288u);
    EXPECT_EQ(rig.port.stats().fields_captured, 1u);
    EXPECT_NE(rig.port.vcastat.value() & vp::kF1c, 0u);
    EXPECT_NE(rig.port.vpis.value() & vp::kCcmpa, 0u);
    for (int l = 336; l <= 340; ++l, c += bt::kLineBytes)
        rig.feed(l, c);
    EXPECT_EQ(rig.port.stats().lines_captured, 288u);  // field 2 not captured
}

TEST(VideoPortUnit, FrameModeCapturesBothFieldsAndSetsFrmc) {
    Rig rig(true, "frame");
    uint64_t c = 0;
    for (int l = 23; l <= 624; ++l, c += bt::kLineBytes)
        rig.feed(l, c);
    EXPECT_EQ(rig.port.stats().lines_captured, 576u);
    EXPECT_EQ(rig.port.stats().fields_captured, 2u);
    EXPECT_EQ(rig.port.stats().frames_captured, 1u);
    const uint32_t st = rig.port.vcastat.value();
    EXPECT_NE(st & vp::kFrmc, 0u);
    EXPECT_NE(st & vp::kF1c, 0u);
    EXPECT_NE(st & vp::kF2c, 0u);
    // Only CCMPA at the frame end: without sc_start no arrival is processed, so no COVRA.
    EXPECT_EQ(rig.port.irq.pulses(), 1u);
}

TEST(VideoPortUnit, FrameModeSkipsAnOrphanField2) {
    Rig rig(true, "frame");
    uint64_t c = 0;
    for (int l = 336; l <= 624; ++l, c += bt::kLineBytes)
        rig.feed(l, c);
    EXPECT_EQ(rig.port.stats().lines_captured, 0u);
}

TEST(VideoPortUnit, OneShotCaptureWaitsForTheIsrToClearF1c) {
    Rig rig;
    rig.port.debug_write32(vp::kVcactl, rig.port.vcactl.value() & ~vp::kCon);
    uint64_t c = 0;
    auto field1 = [&] {
        for (int l = 23; l <= 311; ++l, c += bt::kLineBytes)
            rig.feed(l, c);
    };
    field1();
    EXPECT_EQ(rig.port.stats().lines_captured, 288u);
    field1();
    EXPECT_EQ(rig.port.stats().lines_captured, 288u);  // F1C still set: not captured
    rig.port.debug_write32(vp::kVcastat, vp::kF1c);
    EXPECT_EQ(rig.port.vcastat.value() & vp::kF1c, 0u);
    field1();
    EXPECT_EQ(rig.port.stats().lines_captured, 576u);
    EXPECT_EQ(rig.port.stats().fields_captured, 2u);
}

TEST(VideoPortUnit, ShortLineIsPaddedBlackAndCounted) {
    Rig rig(false);
    bt::encode_line(rig.frame, 23, rig.line.data());
    rig.port.on_line(rig.line.data(), bt::kActiveOffset + 100, sc_core::SC_ZERO_TIME);
    EXPECT_EQ(rig.port.stats().short_lines, 1u);
    std::vector<uint8_t> got(720);
    ASSERT_EQ(rig.read(vp::kYsrca, got.data(), 720, bt::kLineBytes), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(got[0], bt::clamp_sample(rig.frame.y[0]));
    EXPECT_EQ(got[49], bt::clamp_sample(rig.frame.y[49]));
    EXPECT_EQ(got[50], bt::kBlankY);
    EXPECT_EQ(got[719], bt::kBlankY);
}

TEST(VideoPortUnit, UnscaledOverrunTimeMatchesTheDocumentedFormula) {
    Rig rig(false);
    for (int k = 0; k < 4; ++k)
        rig.feed(23 + k, static_cast<uint64_t>(k) * bt::kLineBytes);
    uint8_t b[8];
    rig.read(vp::kYsrca, b, 8, 4 * bt::kLineBytes);
    // 2560 = 3 * 720 + 400: sample 400 of line 3 is byte 2 * 400 + 1 of the active area.
    ASSERT_TRUE(rig.port.first_overrun(VpFifo::kY).has_value());
    EXPECT_EQ(*rig.port.first_overrun(VpFifo::kY),
              kPix.time_of_cycle(3 * bt::kLineBytes + bt::kActiveOffset + 801));
    // Cb: 1280 = 3 * 360 + 200 -> byte 4 * 200 of line 3, one clock before Y.
    EXPECT_EQ(*rig.port.first_overrun(VpFifo::kCb),
              kPix.time_of_cycle(3 * bt::kLineBytes + bt::kActiveOffset + 800));
}
