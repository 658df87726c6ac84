// End to end on the assembled Board with the real models: two cameras -> TVP5150 -> VP0/VP1
// -> EDMA (linked PaRAM ring of frame buffers, array-synchronised one threshold block per
// event) -> Bus -> EMIF -> SDRAM, completion interrupts through the selector to a DSP/BIOS
// HWI that reads and clears CIPR over the CPU's bus path. Everything is programmed through
// the board's bus at t = 0, as the firmware's init would. Each field is compared, the moment
// its last TR completes, with the source frame after the documented fit, BT.656 clamping,
// field-1 selection and 1/2 scaling.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <systemc>

#include <algorithm>
#include <array>
#include <bitset>
#include <chrono>
#include <cstdio>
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

constexpr unsigned kLines = bt656::kFieldLines;  // 288 captured lines per field
constexpr unsigned kRing = 3;                    // frame buffers per FIFO
constexpr unsigned kComponents = 3;              // Y, Cb, Cr

const cv::Mat& tsukuba(bool right) {
    static const cv::Mat l =
        cv::imread(std::string(DM642_TEST_DATA) + "/middlebury2001/tsukuba/imL.png");
    static const cv::Mat r =
        cv::imread(std::string(DM642_TEST_DATA) + "/middlebury2001/tsukuba/imR.png");
    return right ? r : l;
}

// Frame k of a camera: every 5th is the real tsukuba view (colour, 384x288, fitted to PAL),
// the others a generated pattern that carries the frame counter in its first pixels.
cv::Mat source_frame(uint64_t k, bool right) {
    if (k % 5 == 0)
        return tsukuba(right);
    cv::Mat m(576, 720, CV_8UC1);
    for (int r = 0; r < m.rows; ++r) {
        uint8_t* p = m.ptr<uint8_t>(r);
        for (int c = 0; c < m.cols; ++c)
            p[c] = static_cast<uint8_t>((r * 7 + c * 3 + k * 13 + (right ? 29 : 0)) ^ (c >> 5));
    }
    for (int d = 0; d < 16; ++d)
        m.at<uint8_t>(0, d) = static_cast<uint8_t>(k >> (d / 8 * 8));
    return m;
}

// What must land in SDRAM for one field: field 1 of the fitted picture, samples limited to
// 1..254 by BT.656, each line 1/2 scaled; destination lines are `pitch[c]` bytes (the VP's
// doubleword-padded FIFO lines: Y 360, Cb/Cr 180 + 4 zero bytes).
struct Field {
    std::array<std::vector<uint8_t>, kComponents> data;
};
Field expected_field(const cv::Mat& src, const std::array<uint32_t, kComponents>& pitch) {
    const bt656::Frame422 f = fit_to_pal(src);
    Field e;
    for (unsigned c = 0; c < kComponents; ++c)
        e.data[c].assign(kLines * pitch[c], 0);
    std::vector<uint8_t> y(720), cb(360), cr(360);
    for (unsigned l = 0; l < kLines; ++l) {
        const unsigned row = 2 * l;  // field 1 carries the even frame rows
        for (int i = 0; i < 720; ++i)
            y[i] = bt656::clamp_sample(f.y[row * 720 + i]);
        for (int i = 0; i < 360; ++i) {
            cb[i] = bt656::clamp_sample(f.cb[row * 360 + i]);
            cr[i] = bt656::clamp_sample(f.cr[row * 360 + i]);
        }
        half_scale_line(y.data(), 720, e.data[0].data() + l * pitch[0]);
        half_scale_line(cb.data(), 360, e.data[1].data() + l * pitch[1]);
        half_scale_line(cr.data(), 360, e.data[2].data() + l * pitch[2]);
    }
    return e;
}

void bus_write32(Board& board, uint64_t address, uint32_t value) {
    tlm::tlm_response_status st = tlm::TLM_INCOMPLETE_RESPONSE;
    board.debug_write(address, &value, 4, &st);
    EXPECT_EQ(st, tlm::TLM_OK_RESPONSE) << std::hex << "0x" << address;
}

// The firmware's capture init (models/board/capture_plan.h), applied through the bus: VP0/VP1
// capture registers (field 1, 1/2 scaling, one scaled line per event), then per FIFO a ring of
// kRing linked PaRAM entries and the channel entry, then CIER and EER for the six channels.
void program_capture(Board& board, const CapturePlan& plan,
                     std::array<uint32_t, kComponents>& pitch) {
    for (unsigned p = 0; p < 2; ++p) {
        const uint64_t base = kVideoPortMap[p].reg_base;
        bus_write32(board, base + vp::kVcathrld, plan.vp_setup.vcathrld);
        bus_write32(board, base + vp::kVcaevtct, plan.vp_setup.vcaevtct);
        bus_write32(board, base + vp::kVpie, plan.vp_setup.vpie);
        bus_write32(board, base + vp::kVcactl, plan.vp_setup.vcactl);
    }
    // The destination pitch is what the port moves per event (its FIFO threshold).
    for (unsigned c = 0; c < kComponents; ++c)
        pitch[c] = board.vport(0).fifo_threshold(static_cast<VpFifo>(c));
    for (const CaptureFifoPlan& f : plan.fifos)
        EXPECT_EQ(f.block_bytes, pitch[f.component]);
    for (const auto& [entry, value] : plan.param_writes) {
        tlm::tlm_response_status st = tlm::TLM_INCOMPLETE_RESPONSE;
        board.debug_write(kEdmaParamBase + edma_entry_offset(entry), &value, sizeof value, &st);
        EXPECT_EQ(st, tlm::TLM_OK_RESPONSE) << "PaRAM entry " << entry;
    }
    const uint64_t channels = plan.channel_mask;
    EXPECT_EQ(channels, (0x7ull << 16) | (0x7ull << 56));
    bus_write32(board, kEdmaParamBase + edma_reg::kCierl, static_cast<uint32_t>(channels));
    bus_write32(board, kEdmaParamBase + edma_reg::kCierh, static_cast<uint32_t>(channels >> 32));
    bus_write32(board, kEdmaParamBase + edma_reg::kEerl, static_cast<uint32_t>(channels));
    bus_write32(board, kEdmaParamBase + edma_reg::kEerh, static_cast<uint32_t>(channels >> 32));
}

CapturePlan stereo_plan(const Config& cfg) {
    CaptureLayout layout;
    layout.ports = 2;
    layout.buffers = kRing;
    CapturePlan plan = plan_capture(cfg, layout);
    // Every buffer inside the 32 MiB SDRAM and disjoint from the others.
    std::vector<std::pair<uint32_t, uint32_t>> spans;
    for (const CaptureFifoPlan& f : plan.fifos) {
        for (uint32_t b : f.buffers)
            spans.emplace_back(b, b + f.field_bytes);
    }
    std::sort(spans.begin(), spans.end());
    for (size_t i = 0; i < spans.size(); ++i) {
        EXPECT_GE(spans[i].first, kSdramBase);
        EXPECT_LE(spans[i].second, kSdramBase + (32u << 20));
        if (i > 0) {
            EXPECT_LE(spans[i - 1].second, spans[i].first);
        }
    }
    return plan;
}

struct CaptureChecker {
    CaptureChecker(Board& b, const CapturePlan& p) : board(b), plan(p) {}
    Board& board;
    const CapturePlan& plan;
    std::array<uint32_t, kComponents> pitch{};
    std::array<std::array<uint64_t, kComponents>, 2> fields{};  // completed per FIFO
    std::array<std::array<uint64_t, kComponents>, 2> bad_bytes{};
    std::array<std::array<uint64_t, kComponents>, 2> bad_fields{};
    std::array<uint64_t, 2> cached_frame{~0ull, ~0ull};
    std::array<Field, 2> cached;

    void on_tr(const EdmaTrRecord& r) {
        if (!r.final || r.error)
            return;
        for (unsigned p = 0; p < 2; ++p) {
            for (unsigned c = 0; c < kComponents; ++c) {
                if (r.channel == kVpEdmaEvent[p][c])
                    check(p, c);
            }
        }
    }
    void check(unsigned p, unsigned c) {
        const uint64_t k = fields[p][c]++;  // field k of this FIFO = camera frame k
        if (cached_frame[p] != k) {
            cached[p] = expected_field(source_frame(k, p == 1), pitch);
            cached_frame[p] = k;
        }
        const std::vector<uint8_t>& want = cached[p].data[c];
        const uint32_t buffer = plan.fifos[p * kComponents + c].buffers[k % kRing];
        const uint8_t* got = board.sdram().data() + (buffer - kSdramBase);
        uint64_t bad = 0;
        for (size_t i = 0; i < want.size(); ++i)
            bad += got[i] != want[i];
        bad_bytes[p][c] += bad;
        bad_fields[p][c] += bad != 0;
    }
};

}  // namespace

TEST(BoardCapture, StereoFieldsLandBitExactInTheSdramRingWithZeroOverruns) {
    ASSERT_FALSE(tsukuba(false).empty());
    ASSERT_FALSE(tsukuba(true).empty());
    constexpr uint64_t kFrames = 100;
    Config cfg;
    cfg.set("run.frames", std::to_string(kFrames), "test");
    // Free-running cameras: each frame starts up to 20 us late (different seeds per camera).
    cfg.set("camera.jitter_us", "20", "test");
    // Background traffic, low priority: a 2 KiB SDRAM read every 200 us, away from the ring.
    Board::Options options;
    uint64_t traffic_bytes = 0;
    for (uint64_t i = 0; i < 40 * kFrames * 5; ++i) {
        TrafficRequest r;
        r.time = sc_core::sc_time(200.0 * static_cast<double>(i), sc_core::SC_US);
        r.bytes = 2048;
        r.is_read = true;
        r.offset = (16u << 20) + (i % 64) * 2048;
        options.traffic.push_back(r);
        traffic_bytes += r.bytes;
    }
    Board board("board", cfg, options);
    for (unsigned cam = 0; cam < 2; ++cam)
        board.set_frame_source(cam, [cam](uint64_t k) { return source_frame(k, cam == 1); });

    const CapturePlan plan = stereo_plan(cfg);
    CaptureChecker checker(board, plan);
    board.edma().add_tr_observer([&](const EdmaTrRecord& r) { checker.on_tr(r); });

    // EDMA_INT reaches INT8 with the reset MUXL; the HWI reads and clears CIPR through the
    // core -> L2 -> Bus path, CSL style.
    uint64_t codes_seen = 0;
    uint64_t isr_bus_errors = 0;
    board.os().bind_hwi(8, "edma_isr", [&](TaskContext& c) {
        tlm::tlm_response_status s1 = tlm::TLM_OK_RESPONSE, s2 = tlm::TLM_OK_RESPONSE;
        const uint32_t lo = c.read32(kEdmaParamBase + edma_reg::kCiprl, &s1);
        const uint32_t hi = c.read32(kEdmaParamBase + edma_reg::kCiprh, &s2);
        isr_bus_errors += (s1 != tlm::TLM_OK_RESPONSE) + (s2 != tlm::TLM_OK_RESPONSE);
        codes_seen += std::bitset<32>(lo).count() + std::bitset<32>(hi).count();
        isr_bus_errors += c.write32(kEdmaParamBase + edma_reg::kCiprl, lo) != tlm::TLM_OK_RESPONSE;
        isr_bus_errors += c.write32(kEdmaParamBase + edma_reg::kCiprh, hi) != tlm::TLM_OK_RESPONSE;
        c.consume(100);
    });

    sc_core::sc_spawn([&] { program_capture(board, plan, checker.pitch); }, "firmware_init");

    // The right camera starts 10 ms late; its last field 1 is complete ~30 ms into its slot.
    const sc_core::sc_time run_for = sc_core::sc_time(40.0 * kFrames + 20.0, sc_core::SC_MS);
    const auto wall0 = std::chrono::steady_clock::now();
    sc_core::sc_start(run_for);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double sim_s = sc_core::sc_time_stamp().to_seconds();
    std::printf(
        "[ speed    ] %.3f s simulated in %.2f s wall (sim/wall %.3f), %llu stereo fields\n", sim_s,
        wall_s, sim_s / wall_s, static_cast<unsigned long long>(checker.fields[1][0]));

    ASSERT_EQ(checker.pitch[0], 360u);
    ASSERT_EQ(checker.pitch[1], 184u);
    uint64_t captured_bytes = 0;
    for (unsigned p = 0; p < 2; ++p) {
        VideoPort& vp = board.vport(p);
        EXPECT_EQ(board.camera(p).stats().frames_delivered, kFrames) << p;
        EXPECT_FALSE(vp.first_overrun().has_value()) << "VP" << p;
        EXPECT_EQ(vp.stats().underflow_bytes, 0u) << p;
        EXPECT_EQ(vp.stats().sync_errors, 0u) << p;
        EXPECT_EQ(vp.stats().fields_captured, kFrames) << p;
        for (unsigned c = 0; c < kComponents; ++c) {
            const unsigned ch = kVpEdmaEvent[p][c];
            const EdmaChannelStats& s = board.edma().channel_stats(ch);
            EXPECT_EQ(checker.fields[p][c], kFrames) << "VP" << p << " fifo " << c;
            EXPECT_EQ(checker.bad_fields[p][c], 0u) << "VP" << p << " fifo " << c;
            EXPECT_EQ(checker.bad_bytes[p][c], 0u) << "VP" << p << " fifo " << c;
            EXPECT_EQ(s.events, kFrames * kLines) << ch;
            EXPECT_EQ(s.missed_events, 0u) << ch;
            EXPECT_EQ(s.link_errors, 0u) << ch;
            EXPECT_EQ(s.bus_errors, 0u) << ch;
            EXPECT_EQ(s.completions, kFrames) << ch;
            EXPECT_EQ(s.bytes, kFrames * kLines * checker.pitch[c]) << ch;
            captured_bytes += s.bytes;
        }
        std::printf(
            "[ vp%u      ] peak fill Y %u / Cb %u / Cr %u B; Y event -> first read max %.3f us\n",
            p, vp.peak_fill(VpFifo::kY), vp.peak_fill(VpFifo::kCb), vp.peak_fill(VpFifo::kCr),
            board.edma().channel_stats(kVpEdmaEvent[p][0]).max_start_latency.to_seconds() * 1e6);
    }
    EXPECT_EQ(captured_bytes, 2 * kFrames * kLines * (360 + 184 + 184));

    // EMIF statistics per master add up: the EDMA wrote exactly the captured bytes and read
    // nothing from SDRAM; no other master touched SDRAM; the busy cycles of all masters are
    // the utilisation the EMIF reports.
    const Emif& emif = board.emif();
    EXPECT_EQ(emif.stats(MasterKind::kEdma).bytes_written, captured_bytes);
    EXPECT_EQ(emif.stats(MasterKind::kEdma).bytes_read, 0u);
    EXPECT_EQ(emif.stats(MasterKind::kEdma).errors, 0u);
    ASSERT_NE(board.traffic(), nullptr);
    EXPECT_EQ(board.traffic()->stats().bytes, traffic_bytes);
    EXPECT_EQ(emif.stats(MasterKind::kTraffic).bytes_read, traffic_bytes);
    EXPECT_EQ(emif.stats(MasterKind::kTraffic).bytes_written, 0u);
    EXPECT_GT(emif.stats(MasterKind::kTraffic).busy_cycles, 0u);
    uint64_t busy = 0;
    for (MasterKind m : {MasterKind::kCpu, MasterKind::kEdma, MasterKind::kL2Cache,
                         MasterKind::kTraffic, MasterKind::kQdma}) {
        busy += emif.stats(m).busy_cycles;
        if (m != MasterKind::kEdma && m != MasterKind::kTraffic) {
            EXPECT_EQ(emif.stats(m).bursts, 0u) << master_kind_name(m);
        }
    }
    EXPECT_GT(busy, 0u);
    EXPECT_LT(busy, emif.elapsed_cycles());
    EXPECT_NEAR(emif.utilization(), static_cast<double>(busy) / emif.elapsed_cycles(), 1e-12);
    std::printf(
        "[ emif     ] EDMA %llu bursts, %llu B written, mean burst latency %.1f ECLK; traffic "
        "%llu bursts, %llu B read, mean latency %.1f ECLK; utilisation %.4f\n",
        static_cast<unsigned long long>(emif.stats(MasterKind::kEdma).bursts),
        static_cast<unsigned long long>(captured_bytes),
        emif.stats(MasterKind::kEdma).mean_latency_cycles(),
        static_cast<unsigned long long>(emif.stats(MasterKind::kTraffic).bursts),
        static_cast<unsigned long long>(traffic_bytes),
        emif.stats(MasterKind::kTraffic).mean_latency_cycles(), emif.utilization());

    // Every completion code reached the HWI: Y, Cb, Cr of each field of both ports.
    for (const auto& t : board.os().threads())
        std::printf("[ os       ] %s runs %llu\n", t->name().c_str(),
                    static_cast<unsigned long long>(t->runs()));
    std::printf("[ cpu      ] interrupts taken %llu, IFR 0x%x IER 0x%x GIE %d\n",
                static_cast<unsigned long long>(board.cpu().interrupts_taken()), board.cpu().ifr(),
                board.cpu().ier(), board.cpu().gie());
    EXPECT_EQ(isr_bus_errors, 0u);
    EXPECT_EQ(codes_seen, 2 * kComponents * kFrames);
    EXPECT_EQ(board.edma().interrupts(), 2 * kComponents * kFrames);
    EXPECT_GT(board.cpu().interrupts_taken(), 0u);
}

TEST(BoardCapture, WithoutTheEdmaTheFirstOverrunComesWhenTheVportPageSays) {
    Config cfg;
    cfg.set("edma.enabled", "false", "test");
    cfg.set("run.frames", "1", "test");
    Board board("board", cfg);
    for (unsigned cam = 0; cam < 2; ++cam)
        board.set_frame_source(cam, [cam](uint64_t k) { return source_frame(k, cam == 1); });
    std::array<uint32_t, kComponents> pitch{};
    const CapturePlan plan = stereo_plan(cfg);
    sc_core::sc_spawn([&] { program_capture(board, plan, pitch); }, "firmware_init");
    sc_core::sc_start(sc_core::sc_time(15, sc_core::SC_MS));

    // docs/models/vport.md "First overrun with no drain": field 1 starts at L0 = 22 x 1728
    // byte clocks after the frame start; the padded Cb FIFO overflows first, at L0 + 12 072,
    // Y at L0 + 12 549.
    constexpr uint64_t kL0 = 22 * 1728;
    constexpr uint64_t kLine = 1728;
    const ClockDomain& video = board.video_clock();
    for (unsigned p = 0; p < 2; ++p) {
        VideoPort& vp = board.vport(p);
        const uint64_t frame0 = board.camera(p).frame_start_cycle(0);
        ASSERT_TRUE(vp.first_overrun().has_value()) << p;
        ASSERT_TRUE(vp.first_overrun(VpFifo::kY).has_value()) << p;
        const auto got = static_cast<int64_t>(video.cycle_at(*vp.first_overrun()));
        const auto got_y = static_cast<int64_t>(video.cycle_at(*vp.first_overrun(VpFifo::kY)));
        const auto want = static_cast<int64_t>(frame0 + kL0 + 12072);
        const auto want_y = static_cast<int64_t>(frame0 + kL0 + 12549);
        std::printf("[ vp%u      ] first overrun %.3f us (doc %.3f us), Y %.3f us (doc %.3f us)\n",
                    p, vp.first_overrun()->to_seconds() * 1e6,
                    video.time_of_cycle(want).to_seconds() * 1e6,
                    vp.first_overrun(VpFifo::kY)->to_seconds() * 1e6,
                    video.time_of_cycle(want_y).to_seconds() * 1e6);
        EXPECT_LE(std::llabs(got - want), static_cast<int64_t>(kLine)) << p;
        EXPECT_LE(std::llabs(got_y - want_y), static_cast<int64_t>(kLine)) << p;
        EXPECT_GT(vp.dropped_bytes(VpFifo::kY), 0u);
        // COVRA is visible to the firmware through the bus, and the port interrupt fired.
        uint32_t vpis = 0;
        board.debug_read(kVideoPortMap[p].reg_base + vp::kVpis, &vpis, 4);
        EXPECT_NE(vpis & vp::kCovra, 0u) << p;
        EXPECT_GE(vp.irq.pulses(), 1u) << p;
        // The EDMA latched the first event of each FIFO and moved nothing.
        for (unsigned c = 0; c < kComponents; ++c) {
            const EdmaChannelStats& s = board.edma().channel_stats(kVpEdmaEvent[p][c]);
            EXPECT_GE(s.events, 1u);
            EXPECT_EQ(s.bytes, 0u);
        }
    }
    // The right camera is camera.right_phase_us (10 ms) later, so is its overrun.
    EXPECT_EQ(board.camera(1).frame_start_cycle(0) - board.camera(0).frame_start_cycle(0),
              270'000u);
    EXPECT_EQ(board.emif().stats(MasterKind::kEdma).bursts, 0u);
    // VINT0/VINT1 reach the selector (not routed to a CPU interrupt at reset).
    EXPECT_GE(board.intc().selector_stats().events_in, 2u);
}
