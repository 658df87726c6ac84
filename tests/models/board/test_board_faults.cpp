// Fault injection on the assembled Board (models/board/fault_injector.h), one fault per TEST
// (each its own process): the capture path of the firmware's init (capture plan: VP0/VP1
// field 1, 1/2 scaling, linked PaRAM rings) runs 6 frames of a flat picture, with the fault,
// and the video-input monitor must record its effect at the right component and time, and
// nothing where there was no fault.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <systemc>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <vector>

#include "models/board/board.h"
#include "models/board/capture_plan.h"
#include "models/core/params.h"
#include "models/tvp5150/bt656.h"

using namespace dm642;

namespace {

constexpr uint64_t kFrames = 6;
constexpr double kRunMs = 40.0 * kFrames + 20.0;
using Kind = VideoIncident::Kind;

double ms(const sc_core::sc_time& t) {
    return t.to_seconds() * 1e3;
}

struct Bench {
    Config cfg;
    Board::Options options;
    std::function<void(Board&)> before_start;

    // Runs the capture with `faults` and returns the board (kept alive for the checks).
    Board& run(std::vector<BoardFault> faults) {
        cfg.set("run.frames", std::to_string(kFrames), "test");
        options.with_os = false;
        options.faults = std::move(faults);
        board_ = std::make_unique<Board>("board", cfg, options);
        const cv::Mat grey(576, 720, CV_8UC3, cv::Scalar(90, 120, 150));
        for (unsigned cam = 0; cam < 2; ++cam)
            board_->set_frame_source(cam, [grey](uint64_t) { return grey; });
        const CapturePlan plan = plan_capture(cfg);
        for (unsigned p = 0; p < 2; ++p)
            board_->vport(p).apply(plan.vp_setup);
        for (const auto& [entry, value] : plan.param_writes)
            board_->edma().set_param(entry, value);
        board_->edma().write_eer(plan.channel_mask);
        if (before_start)
            before_start(*board_);
        sc_core::sc_start(sc_core::sc_time(kRunMs, sc_core::SC_MS));
        return *board_;
    }

    std::vector<VideoIncident> of(Kind kind, unsigned port) const {
        std::vector<VideoIncident> out;
        for (const VideoIncident& i : board_->faults().incidents()) {
            if (i.kind == kind && i.port == port)
                out.push_back(i);
        }
        return out;
    }
    size_t failing(unsigned port) const {
        size_t n = 0;
        for (const VideoIncident& i : board_->faults().incidents())
            n += i.port == port && i.kind != Kind::kCorrectedCode;
        return n;
    }

private:
    std::unique_ptr<Board> board_;
};

BoardFault window(BoardFault::Kind kind, double from_ms, double to_ms) {
    BoardFault f;
    f.kind = kind;
    f.start = sc_core::sc_time(from_ms, sc_core::SC_MS);
    f.end = sc_core::sc_time(to_ms, sc_core::SC_MS);
    return f;
}

}  // namespace

// The control: without faults the monitor records nothing on either port.
TEST(BoardFaults, WithoutFaultsTheMonitorSeesACleanCapture) {
    Bench b;
    Board& board = b.run({});
    for (unsigned p = 0; p < 2; ++p) {
        EXPECT_EQ(b.failing(p), 0u) << "VP" << p;
        EXPECT_EQ(board.faults().corrected_codes(p), 0u);
        EXPECT_FALSE(board.vport(p).first_overrun().has_value());
        EXPECT_GE(board.vport(p).stats().fields_captured, kFrames - 1);
    }
}

TEST(BoardFaults, FifoStallOverrunsOnlyThatPortInsideTheWindow) {
    Bench b;
    BoardFault f = window(BoardFault::Kind::kFifoStall, 100, 103);
    f.port = 1;
    Board& board = b.run({f});
    EXPECT_TRUE(board.faults().injections()[0].applied);
    EXPECT_GT(board.faults().injections()[0].events_held, 0u);
    const auto over = b.of(Kind::kFifoOverrun, 1);
    ASSERT_FALSE(over.empty());
    for (const VideoIncident& i : over) {
        EXPECT_GE(ms(i.start), 100.0);
        EXPECT_LE(ms(i.end), 103.1);  // released at 103 ms: drained within a line
        EXPECT_GT(i.amount, 0u);
    }
    // The Y FIFO (2560 bytes, 5.6 bytes/us at 1/2 scale) is full ~0.5 ms into the stall.
    EXPECT_LT(ms(over.front().start), 101.0);
    EXPECT_TRUE(b.of(Kind::kFifoOverrun, 0).empty());
    EXPECT_FALSE(board.vport(0).first_overrun().has_value());
}

TEST(BoardFaults, EdmaDisabledOverrunsBothPortsAndResumesAfterTheWindow) {
    Bench b;
    // 92..96 ms: both cameras are in their captured field 1 (left 81.5..100, right
    // 91.5..110 ms).
    Board& board = b.run({window(BoardFault::Kind::kEdmaDisabled, 92, 96)});
    for (unsigned p = 0; p < 2; ++p) {
        const auto over = b.of(Kind::kFifoOverrun, p);
        ASSERT_FALSE(over.empty()) << "VP" << p;
        for (const VideoIncident& i : over) {
            EXPECT_GE(ms(i.start), 92.0);
            EXPECT_LE(ms(i.end), 96.1);
        }
    }
    EXPECT_TRUE(board.edma().enabled());
    // The first event of the window waits for the re-enable at 96 ms.
    EXPECT_GT(board.faults().injections()[0].max_capture_wait, sc_core::sc_time(3, sc_core::SC_MS));
    EXPECT_LT(board.faults().injections()[0].max_capture_wait_before,
              sc_core::sc_time(10, sc_core::SC_US));
}

TEST(BoardFaults, EdmaStarvedByUrgentTrafficWaitsLongerAndOverruns) {
    Bench b;
    BoardFault f = window(BoardFault::Kind::kEdmaStarved, 92, 96);
    f.bytes = 4u << 20;
    Board& board = b.run({f});
    const FaultInjection& in = board.faults().injections()[0];
    std::printf(
        "[ starved  ] %llu copies issued, %llu lost, %llu bytes on channel %u; capture "
        "latency max %.3f us in the window, %.3f us before\n",
        static_cast<unsigned long long>(in.copies_issued),
        static_cast<unsigned long long>(in.copies_lost),
        static_cast<unsigned long long>(
            board.edma().channel_stats(FaultInjector::kStarveChannel).bytes),
        FaultInjector::kStarveChannel, in.max_capture_wait.to_seconds() * 1e6,
        in.max_capture_wait_before.to_seconds() * 1e6);
    EXPECT_EQ(in.traffic_bytes, 4u << 20);
    EXPECT_GT(in.max_capture_wait, 10 * in.max_capture_wait_before);
    EXPECT_FALSE(b.of(Kind::kFifoOverrun, 0).empty());
    EXPECT_FALSE(b.of(Kind::kFifoOverrun, 1).empty());
    for (unsigned p = 0; p < 2; ++p) {
        for (const VideoIncident& i : b.of(Kind::kFifoOverrun, p))
            EXPECT_GE(ms(i.start), 92.0);
    }
}

TEST(BoardFaults, EdmaStarvedByALowerQueueLosesToMediumCopiesOnlyInTheWindow) {
    Bench b;
    // Another EDMA user at medium priority, as firmware moving data with the EDMA would be:
    // 64 KiB SDRAM copies on channel 42, retriggered every 50 us from 85 to 110 ms whenever
    // the previous one has been taken. The capture on queue high goes first;
    // moved to low for 92..96 ms it waits behind the copies.
    constexpr unsigned kChannel = 42;
    b.cfg.set("edma.vp_priority", "high", "test");
    b.before_start = [&](Board& board) {
        sc_core::sc_spawn(
            [&board] {
                sc_core::wait(sc_core::sc_time(85, sc_core::SC_MS));
                while (sc_core::sc_time_stamp() < sc_core::sc_time(110, sc_core::SC_MS)) {
                    if (((board.edma().er() >> kChannel) & 1u) == 0 &&
                        board.edma().queue_length(2) < 2) {
                        EdmaOptions opt;
                        opt.priority = 2;
                        opt.sum = EdmaAddressMode::kIncrement;
                        opt.dum = EdmaAddressMode::kIncrement;
                        opt.frame_sync = true;
                        EdmaParam p;
                        p.opt = encode_opt(opt);
                        p.src = kSdramBase + (24u << 20);
                        p.dst = kSdramBase + (25u << 20);
                        p.set_counts(0, 16384);
                        board.edma().set_param(kChannel, p);
                        board.edma().write_esr(1ull << kChannel);
                    }
                    sc_core::wait(sc_core::sc_time(50, sc_core::SC_US));
                }
            },
            "medium_copies");
    };
    BoardFault f = window(BoardFault::Kind::kEdmaStarved, 92, 96);
    f.priority = 3;
    Board& board = b.run({f});
    const FaultInjection& in = board.faults().injections()[0];
    // 6 channels, each with a 3-entry ring: 24 entries; restored to high afterwards.
    EXPECT_EQ(in.entries_changed, 24u);
    EXPECT_EQ(board.edma().param(16).opt >> 29, 1u);
    EXPECT_GT(board.edma().channel_stats(kChannel).bytes, 0u);
    for (unsigned p = 0; p < 2; ++p) {
        const auto over = b.of(Kind::kFifoOverrun, p);
        ASSERT_FALSE(over.empty()) << "VP" << p;
        // Every overrun begins in the window. It can last beyond it: a TR queued on low in
        // the window stays there behind the copies (until 110 ms, or the field's end).
        for (const VideoIncident& i : over) {
            EXPECT_GE(ms(i.start), 92.0);
            EXPECT_LE(ms(i.start), 96.0);
        }
    }
}

TEST(BoardFaults, Bt656SyncErrorIsReportedAtItsFrameAndLine) {
    Bench b;
    BoardFault f;
    f.kind = BoardFault::Kind::kBt656SyncError;
    f.camera = 0;
    f.frame = 2;
    f.line = 100;
    Board& board = b.run({f});
    EXPECT_EQ(board.faults().injections()[0].bits_flipped, 4u);
    const auto errors = b.of(Kind::kSyncError, 0);
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].frame, 2u);
    EXPECT_EQ(errors[0].line, 100);
    // Line 100 of frame 2 starts 99 lines after the frame's first EAV (camera 0 at phase 0).
    const double expect_ms = (2.0 * 1728 * 625 + 99.0 * 1728) / 27e3;
    EXPECT_NEAR(ms(errors[0].start), expect_ms, 1e-6);
    EXPECT_EQ(b.of(Kind::kNoSav, 0).size(), 1u);  // the corrupted SAV: the line is lost
    const auto shorts = b.of(Kind::kShortField, 0);
    ASSERT_EQ(shorts.size(), 1u);
    EXPECT_EQ(shorts[0].amount, 287u);
    EXPECT_EQ(b.failing(1), 0u);
}

TEST(BoardFaults, Bt656BitErrorsAreSeededAndTheCorruptedCodesDetected) {
    Bench b;
    BoardFault f;
    f.kind = BoardFault::Kind::kBt656BitErrors;
    f.camera = 1;
    f.rate = 1e-3;
    f.seed = 7;
    Board& board = b.run({f});
    const FaultInjection& in = board.faults().injections()[0];
    const double bits = static_cast<double>(board.camera(1).stats().lines_emitted) * 1728 * 8;
    // Binomial with n ~ 5e7, p = 1e-3: mean 5e4, sd ~224; 2 % is > 4 sd.
    EXPECT_NEAR(static_cast<double>(in.bits_flipped), bits * 1e-3, bits * 1e-3 * 0.02);
    // 8 of 1728 bytes per line are preamble bytes.
    EXPECT_NEAR(static_cast<double>(in.code_bits_flipped),
                static_cast<double>(in.bits_flipped) * 8 / 1728,
                static_cast<double>(in.bits_flipped) * 8 / 1728 * 0.2);
    EXPECT_GT(board.faults().corrected_codes(1), 0u);
    EXPECT_FALSE(b.of(Kind::kNoSav, 1).empty());
    EXPECT_EQ(b.failing(0), 0u);
    EXPECT_EQ(board.faults().corrected_codes(0), 0u);
}

TEST(BoardFaults, Bt656BitErrorsByCountFlipExactlyThatManyBitsPerFrame) {
    Bench b;
    BoardFault f;
    f.kind = BoardFault::Kind::kBt656BitErrors;
    f.camera = 0;
    f.count = 1000;
    Board& board = b.run({f});
    EXPECT_EQ(board.faults().injections()[0].bits_flipped, 1000u * kFrames);
}

TEST(BoardFaults, CameraSyncLossIsASilentSpanOnItsPort) {
    Bench b;
    BoardFault f = window(BoardFault::Kind::kCameraSyncLoss, 100, 120);
    f.camera = 1;
    Board& board = b.run({f});
    const uint64_t suppressed = board.faults().injections()[0].lines_suppressed;
    EXPECT_NEAR(static_cast<double>(suppressed), 20e-3 * 27e6 / 1728, 1.0);
    const auto gaps = b.of(Kind::kInputSilent, 1);
    ASSERT_EQ(gaps.size(), 1u);
    const double line_ms = 1728 / 27e3;
    EXPECT_NEAR(ms(gaps[0].start), 100.0, line_ms);
    EXPECT_NEAR(ms(gaps[0].end), 120.0, line_ms);
    EXPECT_EQ(gaps[0].amount, suppressed);
    EXPECT_EQ(b.failing(0), 0u);
}

TEST(BoardFaults, DroppedFrameIsAMissingFrameOnItsPort) {
    Bench b;
    CameraTiming t;
    t.frames = kFrames;
    t.dropped_frames = {3};
    b.options.camera_timing[0] = t;
    b.run({});
    const auto missing = b.of(Kind::kFrameMissing, 0);
    ASSERT_EQ(missing.size(), 1u);
    EXPECT_EQ(missing[0].frame, 3u);
    EXPECT_EQ(missing[0].amount, 1u);
    EXPECT_NEAR(ms(missing[0].start), 120.0, 1e-6);
    EXPECT_NEAR(ms(missing[0].end), 160.0, 1e-6);
    EXPECT_TRUE(b.of(Kind::kInputSilent, 0).empty());
    EXPECT_EQ(b.failing(1), 0u);
}

TEST(BoardFaults, SyncLossUntilTheEndIsReportedWhenTheRunFinishes) {
    Bench b;
    BoardFault f = window(BoardFault::Kind::kCameraSyncLoss, 200, 100000);
    f.camera = 0;
    Board& board = b.run({f});
    EXPECT_TRUE(b.of(Kind::kInputSilent, 0).empty());  // no line after it: not seen yet
    board.faults().finish();
    const auto gaps = b.of(Kind::kInputSilent, 0);
    ASSERT_EQ(gaps.size(), 1u);
    EXPECT_FALSE(gaps[0].resumed);
    EXPECT_NEAR(ms(gaps[0].start), 200.0, 1728 / 27e3);
    EXPECT_EQ(gaps[0].amount, board.faults().injections()[0].lines_suppressed);
    EXPECT_GT(gaps[0].amount, 0u);
}
