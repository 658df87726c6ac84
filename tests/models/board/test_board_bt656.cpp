// Raw BT.656 captures as camera sources: the shipped captures of traces/bt656 are exactly the
// project encoder's output for their source images, and replayed through the board (camera
// raw source -> VP1/VP0 -> EDMA ring -> SDRAM) they land as the field the picture path gives.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <systemc>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "models/board/board.h"
#include "models/board/capture_plan.h"
#include "models/core/params.h"
#include "models/tvp5150/bt656.h"
#include "models/tvp5150/pal_fit.h"
#include "models/vport/half_scale.h"

using namespace dm642;

namespace {

const std::string kTraces = std::string(DM642_SOURCE_DIR) + "/traces/";

std::vector<uint8_t> read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

std::vector<uint8_t> encode(const std::string& image) {
    return bt656::encode_frame(fit_to_pal(cv::imread(image, cv::IMREAD_COLOR)));
}

}  // namespace

TEST(BoardBt656, ShippedCapturesAreTheEncoderOutputOfTheirImages) {
    for (const char* side : {"left", "right"}) {
        const std::vector<uint8_t> shipped = read_file(kTraces + "bt656/" + side + ".bt656");
        ASSERT_EQ(shipped.size(), bt656::kLineBytes * bt656::kLinesPerFrame) << side;
        EXPECT_TRUE(shipped == encode(kTraces + "simple/" + side + "_09.png")) << side;
        EXPECT_TRUE(bt656::decode_frame(shipped.data(), shipped.size()).report.ok()) << side;
    }
}

TEST(BoardBt656, RawCaptureLandsInSdramAsTheFittedPictureField) {
    constexpr uint64_t kFrames = 2;
    Config cfg;
    cfg.set("run.frames", std::to_string(kFrames), "test");
    Board::Options options;
    options.with_os = false;
    Board board("board", cfg, options);
    const std::vector<uint8_t> raw = read_file(kTraces + "bt656/left.bt656");
    ASSERT_FALSE(raw.empty());
    board.camera(0).set_raw_source([&raw](uint64_t) { return raw; });
    const CapturePlan plan = plan_capture(cfg);
    for (unsigned p = 0; p < 2; ++p)
        board.vport(p).apply(plan.vp_setup);
    for (const auto& [entry, value] : plan.param_writes)
        board.edma().set_param(entry, value);
    board.edma().write_eer(plan.channel_mask);
    sc_core::sc_start(sc_core::sc_time(40.0 * kFrames, sc_core::SC_MS));

    EXPECT_EQ(board.vport(0).stats().fields_captured, kFrames);
    EXPECT_EQ(board.vport(0).stats().sync_errors, 0u);
    EXPECT_TRUE(board.faults().incidents().empty());
    // Field 1, Y, 1/2 scaled, in ring slot 0 (frame 0) and 1 (frame 1).
    const bt656::Frame422 pic = fit_to_pal(cv::imread(kTraces + "simple/left_09.png"));
    const CaptureFifoPlan& y = plan.fifos[0];
    ASSERT_EQ(y.port, 0u);
    ASSERT_EQ(y.component, 0u);
    for (uint64_t k = 0; k < kFrames; ++k) {
        const uint8_t* got = board.sdram().data() + (y.buffers[k] - kSdramBase);
        uint64_t bad = 0;
        std::vector<uint8_t> line(720), want(360);
        for (int l = 0; l < bt656::kFieldLines; ++l) {
            for (int i = 0; i < 720; ++i)
                line[i] = bt656::clamp_sample(pic.y[static_cast<size_t>(2 * l) * 720 + i]);
            half_scale_line(line.data(), 720, want.data());
            for (int i = 0; i < 360; ++i)
                bad += got[l * 360 + i] != want[i];
        }
        EXPECT_EQ(bad, 0u) << "frame " << k;
    }
}
