// The ranging firmware (tb/firmware) on the assembled Board: tsukuba fitted to PAL travels
// camera -> TVP5150 -> VP0/VP1 -> EDMA -> SDRAM, the EDMA ISR and the ranging task run under
// the DSP/BIOS model, and each published result is checked against the same pipeline run
// natively on the image the documented capture path must deliver.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <systemc>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "kernels/pipeline.h"
#include "models/board/board.h"
#include "models/core/params.h"
#include "models/tvp5150/bt656.h"
#include "models/tvp5150/pal_fit.h"
#include "models/vport/half_scale.h"
#include "tb/firmware/ranging_firmware.h"

using namespace dm642;

namespace {

const cv::Mat& tsukuba(bool right) {
    static const cv::Mat l =
        cv::imread(std::string(DM642_TEST_DATA) + "/middlebury2001/tsukuba/imL.png");
    static const cv::Mat r =
        cv::imread(std::string(DM642_TEST_DATA) + "/middlebury2001/tsukuba/imR.png");
    return right ? r : l;
}

// The Y field the capture path must put in SDRAM (tests/models/board/test_board_capture.cpp):
// field 1 (even frame rows) of the PAL-fitted picture, BT.656-limited, each line 1/2 scaled.
cv::Mat expected_y(const cv::Mat& src) {
    const bt656::Frame422 f = fit_to_pal(src);
    cv::Mat out(bt656::kFieldLines, 360, CV_8UC1);
    std::vector<uint8_t> y(720);
    for (int l = 0; l < out.rows; ++l) {
        const int row = 2 * l;
        for (int i = 0; i < 720; ++i)
            y[i] = bt656::clamp_sample(f.y[row * 720 + i]);
        half_scale_line(y.data(), 720, out.ptr<uint8_t>(l));
    }
    return out;
}

bool same_bits(const cv::Mat& a, const cv::Mat& b) {
    if (a.size() != b.size() || a.type() != b.type())
        return false;
    for (int r = 0; r < a.rows; ++r) {
        if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0)
            return false;
    }
    return true;
}

struct Bench {
    dm642::Config cfg;
    std::unique_ptr<Board> board;
    std::unique_ptr<RangingFirmware> fw;
    std::vector<FrameResult> results;
    std::vector<uint64_t> task_cycles;  // the task's cpu + stall cycles at each publication
    double wall_s = 0;

    // `overrides`: platform parameters set before the board is built (NAME, VALUE).
    Bench(uint64_t frames, unsigned ring, bool keep_maps, Board::Options options = {},
          const std::vector<std::pair<std::string, std::string>>& overrides = {},
          bool run_ahead = true, std::function<double()> host_cpu_clock = {}) {
        cfg.set("run.frames", std::to_string(frames), "test");
        for (const auto& [name, value] : overrides)
            cfg.set(name, value, "test");
        board = std::make_unique<Board>("board", cfg, options);
        for (unsigned cam = 0; cam < 2; ++cam)
            board->set_frame_source(cam, [cam](uint64_t) { return tsukuba(cam == 1); });
        RangingFirmware::Config fc = RangingFirmware::config_from(cfg);
        fc.ring_buffers = ring;
        fc.keep_maps = keep_maps;
        fc.run_ahead = run_ahead;
        fc.host_cpu_clock = std::move(host_cpu_clock);
        RectifiedGeometry g;
        g.fx = g.fy = 400;
        g.cx_left = g.cx_right = 180;
        g.cy = 144;
        g.baseline_mm = 100;
        fw = std::make_unique<RangingFirmware>(*board, cfg, fc, g, [this](const FrameResult& r) {
            results.push_back(r);
            const ContextStats& st = fw->task().stats();
            task_cycles.push_back(st.cpu_cycles + st.stall_cycles);
        });
    }
    // The right camera is 10 ms late; leave room for the last pair's ranging.
    void run(uint64_t frames) {
        const auto w0 = std::chrono::steady_clock::now();
        sc_core::sc_start(
            sc_core::sc_time(40.0 * static_cast<double>(frames) + 150.0, sc_core::SC_MS));
        wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        const double sim_s = sc_core::sc_time_stamp().to_seconds();
        std::printf("[ speed    ] %.3f s simulated in %.2f s wall (sim/wall %.4f), %zu results\n",
                    sim_s, wall_s, sim_s / wall_s, results.size());
        for (const FrameResult& r : results) {
            std::printf(
                "[ frame %2llu ] pair %llu buf %u/%u captured %.3f/%.3f ms start %.3f end %.3f ms"
                " ticks %u = %.3f ms, charged %lld + isr %llu cycles, features %lld valid %lld"
                " dist %.0f mm dropped %llu\n",
                static_cast<unsigned long long>(r.index),
                static_cast<unsigned long long>(r.field[0]), r.buffer[0], r.buffer[1],
                r.capture_time[0].to_seconds() * 1e3, r.capture_time[1].to_seconds() * 1e3,
                r.start_time.to_seconds() * 1e3, r.end_time.to_seconds() * 1e3, r.htime_ticks,
                r.ranging_ms, static_cast<long long>(r.charged_cycles),
                static_cast<unsigned long long>(r.preempted_cycles),
                static_cast<long long>(r.features), static_cast<long long>(r.valid_points),
                r.distance_mm, static_cast<unsigned long long>(r.dropped_before));
        }
        for (size_t i = 0; i < fw->buffer_races().size() && i < 3; ++i) {
            const BufferRace& r = fw->buffer_races()[i];
            std::printf("[ race     ] camera %u buffer %u channel %u at %.3f ms\n", r.camera,
                        r.buffer, r.channel, r.time.to_seconds() * 1e3);
        }
        std::printf("[ firmware ] published %llu dropped %llu races %llu debug reads %llu\n",
                    static_cast<unsigned long long>(fw->frames_published()),
                    static_cast<unsigned long long>(fw->frames_dropped()),
                    static_cast<unsigned long long>(fw->buffer_race_count()),
                    static_cast<unsigned long long>(fw->debug_reads()));
    }
};

std::string serialize(const std::vector<FrameResult>& results) {
    std::ostringstream o;
    for (const FrameResult& r : results) {
        o << r.index << ' ' << r.field[0] << ' ' << r.field[1] << ' ' << r.buffer[0] << ' '
          << r.buffer[1] << ' ' << r.capture_time[0].value() << ' ' << r.capture_time[1].value()
          << ' ' << r.start_time.value() << ' ' << r.end_time.value() << ' ' << r.htime_ticks << ' '
          << r.ranging_ms << ' ' << r.charged_cycles << ' ' << r.preempted_cycles << ' '
          << r.features << ' ' << r.valid_points << ' ' << r.has_distance << ' ' << r.distance_mm
          << ' ' << r.dropped_before;
        for (const KernelCycles& k : r.kernels)
            o << ' ' << k.name << ':' << k.cpu_cycles << '/' << k.stall_cycles;
        o << '\n';
    }
    return o.str();
}

}  // namespace

TEST(Firmware, TsukubaThroughTheWholePathMatchesTheNativePipelineWithoutRacesInA4Ring) {
    ASSERT_FALSE(tsukuba(false).empty());
    constexpr uint64_t kFrames = 8;
    // At the defaults the ranging takes ~63.6 ms, so by the rule of docs/firmware.md
    // (ring >= (ranging + 68.4 ms) / 40 ms) the ring needs 4 buffers; with 3 the EDMA refills
    // the left buffer of a pair taken late (measured: first race at 281.47 ms).
    Bench b(kFrames, 4, true);
    b.run(kFrames);
    RangingFirmware& fw = *b.fw;

    EXPECT_TRUE(fw.init_done());
    EXPECT_EQ(fw.init_bus_errors(), 0u);
    EXPECT_EQ(fw.isr_bus_errors(), 0u);
    EXPECT_EQ(fw.read_errors(), 0u);
    for (unsigned p = 0; p < 2; ++p) {
        EXPECT_EQ(fw.fields_completed(p), kFrames) << p;
        EXPECT_FALSE(b.board->vport(p).first_overrun().has_value()) << p;
    }
    ASSERT_FALSE(b.results.empty());
    // Every complete pair is either ranged or counted as dropped.
    EXPECT_EQ(fw.frames_published() + fw.frames_dropped(), kFrames);
    EXPECT_TRUE(fw.buffer_races().empty());

    const cv::Mat want_l = expected_y(tsukuba(false));
    const cv::Mat want_r = expected_y(tsukuba(true));
    const PipelineResult native =
        run_pipeline(want_l, want_r, RangingFirmware::config_from(b.cfg).pipeline);
    const double cycles_per_tick = 8.0;  // CLK_gethtime counts CPU/8
    for (const FrameResult& r : b.results) {
        SCOPED_TRACE("frame " + std::to_string(r.index));
        EXPECT_GT(r.features, 0);
        EXPECT_GT(r.valid_points, 0);
        EXPECT_TRUE(same_bits(r.left, want_l));
        EXPECT_TRUE(same_bits(r.disparity, native.disparity));
        EXPECT_EQ(r.features, native.workload.feature_pixels);
        EXPECT_EQ(r.valid_points, native.workload.valid_after_lr);
        EXPECT_TRUE(r.has_distance);
        EXPECT_GT(r.distance_mm, 0);
        ASSERT_EQ(r.kernels.size(), 10u);
        int64_t sum = 0;
        for (const KernelCycles& k : r.kernels)
            sum += k.cpu_cycles + k.stall_cycles;
        EXPECT_EQ(sum, r.charged_cycles);
        // The measured window is the charged kernel cycles plus the HWIs that preempted it
        // (CLK ticks, EDMA ISR, their entry/exit), to the timer's CPU/8 resolution.
        const double measured = r.htime_ticks * cycles_per_tick;
        const double accounted = static_cast<double>(r.charged_cycles + r.preempted_cycles);
        EXPECT_NEAR(measured, accounted, cycles_per_tick);
        EXPECT_GT(r.preempted_cycles, 0u);  // at least the 1 ms CLK tick
        EXPECT_DOUBLE_EQ(r.ranging_ms, r.htime_ticks / 75000.0);
        // The pair was complete before the task started on it.
        EXPECT_LE(r.capture_time[0], r.start_time);
        EXPECT_LE(r.capture_time[1], r.start_time);
        EXPECT_NEAR((r.end_time - r.start_time).to_seconds() * 1e3, r.ranging_ms, 1e-4);
    }
    // Between two publications the task spent exactly the next frame's charged kernel cycles
    // on the CPU (its SEM and switch costs are overhead cycles, the ISRs are other threads).
    ASSERT_EQ(b.task_cycles.size(), b.results.size());
    for (size_t i = 1; i < b.results.size(); ++i)
        EXPECT_EQ(b.task_cycles[i] - b.task_cycles[i - 1],
                  static_cast<uint64_t>(b.results[i].charged_cycles))
            << i;
    for (const OwnershipInterval& o : fw.ownership())
        EXPECT_LT(o.begin, o.end);
}

namespace {

// SystemC elaborates once per process, so a run that must be compared with another is a
// forked child that sends its text back through a pipe.
std::string run_in_child(const std::function<std::string()>& body) {
    int fd[2];
    if (pipe(fd) != 0)
        return "pipe failed";
    const pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        const std::string text = body();
        const ssize_t n = write(fd[1], text.data(), text.size());
        close(fd[1]);
        _exit(n == static_cast<ssize_t>(text.size()) ? 0 : 1);
    }
    close(fd[1]);
    std::string text;
    char buf[4096];
    ssize_t n;
    while ((n = read(fd[0], buf, sizeof buf)) > 0)
        text.append(buf, static_cast<size_t>(n));
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return "child failed";
    return text;
}

// Urgent 2 KiB background reads every 400 us (800 of them): they leave gaps to run ahead in
// and keep the EMIF busy at other times, so work issued at another instant would show.
Board::Options with_urgent_background_reads() {
    Board::Options options;
    for (int i = 0; i < 800; ++i) {
        options.traffic.push_back({sc_core::sc_time(400.0 * i, sc_core::SC_US), 2048, true,
                                   static_cast<uint64_t>(0x01000000 + (i % 64) * 2048)});
    }
    options.traffic_priority = 0;
    return options;
}

// Lines of `other` that differ from the same line of `reference` (one line per stop).
int differing_lines(const std::string& reference, const std::string& other) {
    std::istringstream a(reference), b(other);
    int n = 0;
    for (std::string x, y; std::getline(a, x) && std::getline(b, y);)
        n += x != y;
    return n;
}

// The stop tests: one line of `what` per stop, from runs that wait, that run ahead within the
// caller's limit and that run ahead without it. With the limit every stop matches the waiting
// run; without it some stops come after work issued beyond them, which is what the limit is
// for (if SystemC ever showed an sc_start's end as pending activity, that count would be 0).
void expect_the_limit_matters(const char* what, int stops, const std::string& waiting,
                              const std::string& limited, const std::string& unlimited) {
    std::printf(
        "[ stop     ] stops where %s differ from waiting: limited %d, unlimited %d of %d; "
        "first %s, last %s\n",
        what, differing_lines(waiting, limited), differing_lines(waiting, unlimited), stops,
        waiting.substr(0, waiting.find('\n')).c_str(),
        waiting.substr(waiting.rfind('\n', waiting.size() - 2) + 1).c_str());
    ASSERT_NE(waiting, "child failed");
    EXPECT_EQ(limited, waiting);
    EXPECT_GT(differing_lines(waiting, unlimited), 0);
}

}  // namespace

TEST(Firmware, TwoRunsGiveIdenticalResults) {
    auto run = [] {
        Bench b(4, 3, false);
        b.run(4);
        return serialize(b.results);
    };
    const std::string a = run_in_child(run);
    const std::string b = run_in_child(run);
    std::printf("%s", a.c_str());
    EXPECT_NE(a.find("gaussian:"), std::string::npos);
    EXPECT_EQ(a, b);
}

// The host CPU split of report.json host.speed: the firmware reads the host clock around its
// native kernels only. With simulated time standing in for the clock, the kernels (which take
// no simulated time) must measure exactly 0 while the charges between them advance the clock
// by the whole ranging; with a clock that ticks once per reading, each pair measures one tick
// per charged stage.
TEST(Firmware, HostKernelCpuIsReadAroundTheNativeKernelsOnly) {
    auto run = [](bool simulated_clock) {
        return run_in_child([simulated_clock] {
            double ticks = 0;
            std::function<double()> clock =
                simulated_clock
                    ? std::function<double()>([] { return sc_core::sc_time_stamp().to_seconds(); })
                    : std::function<double()>([&ticks] { return ++ticks; });
            Bench b(3, 4, false, {}, {}, true, clock);
            b.run(3);
            std::ostringstream o;
            o << b.results.size() << ' ' << (b.results.empty() ? 0 : b.results[0].kernels.size())
              << ' ' << b.fw->host_kernel_cpu_s() << ' ' << b.fw->host_first_pair_kernel_cpu_s();
            return o.str();
        });
    };
    std::istringstream simulated(run(true));
    size_t frames = 0, stages = 0;
    double total = -1, first = -1;
    simulated >> frames >> stages >> total >> first;
    ASSERT_GE(frames, 2u);
    EXPECT_EQ(total, 0.0);
    EXPECT_EQ(first, 0.0);

    std::istringstream ticking(run(false));
    ticking >> frames >> stages >> total >> first;
    ASSERT_GE(frames, 2u);
    ASSERT_GT(stages, 0u);
    EXPECT_EQ(first, static_cast<double>(stages));
    EXPECT_EQ(total, static_cast<double>(stages * frames));
}

TEST(Firmware, WithoutAHostClockNothingIsMeasured) {
    Bench b(2, 4, false);
    b.run(2);
    ASSERT_GE(b.results.size(), 1u);
    EXPECT_EQ(b.fw->host_kernel_cpu_s(), 0.0);
    EXPECT_EQ(b.fw->host_first_pair_kernel_cpu_s(), 0.0);
}

// The kernels' external L2 line fills are real EMIF reads (master kL2Cache), so they queue
// behind other masters: urgent background traffic must lengthen the stall per line fill.
TEST(Firmware, KernelLineFillsAreEmifReadsThatCompeteWithOtherMasters) {
    auto run = [](bool traffic) {
        return run_in_child([traffic] {
            Board::Options options;
            if (traffic) {
                // 2 KiB urgent reads every 4 us (512 MB/s) for the whole run.
                for (int i = 0; i < 80000; ++i) {
                    options.traffic.push_back(
                        {sc_core::sc_time(4.0 * i, sc_core::SC_US), 2048, true,
                         static_cast<uint64_t>(0x01000000 + (i % 64) * 2048)});
                }
                options.traffic_priority = 0;
            }
            Bench b(4, 4, false, options);
            b.run(4);
            int64_t fills = 0;
            int64_t fill_stall = 0;
            for (const FrameResult& r : b.results) {
                for (const KernelCycles& k : r.kernels) {
                    fills += k.line_fills;
                    if (k.line_fills > 0)
                        fill_stall += k.stall_cycles;
                }
            }
            const uint64_t l2_bytes = b.board->emif().stats(MasterKind::kL2Cache).bytes_read;
            std::ostringstream o;
            o << b.results.size() << ' ' << fills << ' ' << fill_stall << ' ' << l2_bytes << ' '
              << b.fw->fill_errors();
            return o.str();
        });
    };
    std::istringstream quiet(run(false)), busy(run(true));
    int64_t n_q = 0, fills_q = 0, stall_q = 0, errors_q = 0;
    int64_t n_b = 0, fills_b = 0, stall_b = 0, errors_b = 0;
    uint64_t bytes_q = 0, bytes_b = 0;
    quiet >> n_q >> fills_q >> stall_q >> bytes_q >> errors_q;
    busy >> n_b >> fills_b >> stall_b >> bytes_b >> errors_b;
    std::printf("[ fills    ] quiet: %lld results, %lld fills, %lld stall cycles\n",
                static_cast<long long>(n_q), static_cast<long long>(fills_q),
                static_cast<long long>(stall_q));
    std::printf("[ fills    ] busy:  %lld results, %lld fills, %lld stall cycles\n",
                static_cast<long long>(n_b), static_cast<long long>(fills_b),
                static_cast<long long>(stall_b));
    ASSERT_GT(n_q, 0);
    ASSERT_GT(n_b, 0);
    ASSERT_GT(fills_q, 0);
    EXPECT_EQ(errors_q, 0);
    EXPECT_EQ(errors_b, 0);
    // Every fill is one 128-byte line read at the EMIF as the L2 controller's master.
    EXPECT_EQ(bytes_q, static_cast<uint64_t>(fills_q) * 128);
    EXPECT_EQ(bytes_b, static_cast<uint64_t>(fills_b) * 128);
    // Same work per frame, so the stall per fill is what the traffic changes: the fills wait
    // for traffic bursts already on the bus (measured: 162.6 -> 172.7 CPU cycles per fill).
    // Charging the idle-bus estimate instead would leave the two equal.
    EXPECT_EQ(fills_b, fills_q);
    EXPECT_GT(static_cast<double>(stall_b) / fills_b, static_cast<double>(stall_q) / fills_q);
}

// c64x.l2_fill_batch trades fidelity for speed: the same fills go to the EMIF in longer
// back-to-back runs, so the firmware waits less often (fewer delta cycles) while the frame
// times move only by how the EDMA's bursts now fall between the runs.
TEST(Firmware, LargerLineFillBatchesIssueTheSameFillsWithFewerWaits) {
    auto run = [](unsigned batch) {
        return run_in_child([batch] {
            Bench b(4, 4, false, {}, {{"c64x.l2_fill_batch", std::to_string(batch)}});
            b.run(4);
            int64_t fills = 0;
            double ranging_ms = 0;
            for (const FrameResult& r : b.results) {
                ranging_ms += r.ranging_ms;
                for (const KernelCycles& k : r.kernels)
                    fills += k.line_fills;
            }
            std::ostringstream o;
            o << b.results.size() << ' ' << fills << ' ' << ranging_ms << ' '
              << sc_core::sc_delta_count() << ' '
              << b.board->emif().stats(MasterKind::kL2Cache).bytes_read;
            return o.str();
        });
    };
    std::istringstream small(run(4)), large(run(64));
    size_t n_s = 0, n_l = 0;
    int64_t fills_s = 0, fills_l = 0;
    double ms_s = 0, ms_l = 0;
    uint64_t deltas_s = 0, deltas_l = 0, bytes_s = 0, bytes_l = 0;
    small >> n_s >> fills_s >> ms_s >> deltas_s >> bytes_s;
    large >> n_l >> fills_l >> ms_l >> deltas_l >> bytes_l;
    std::printf("[ batch    ] 4: %zu results, %lld fills, %.4f ms ranging, %llu deltas\n", n_s,
                static_cast<long long>(fills_s), ms_s, static_cast<unsigned long long>(deltas_s));
    std::printf("[ batch    ] 64: %zu results, %lld fills, %.4f ms ranging, %llu deltas\n", n_l,
                static_cast<long long>(fills_l), ms_l, static_cast<unsigned long long>(deltas_l));
    ASSERT_GT(n_s, 0u);
    EXPECT_EQ(n_l, n_s);
    ASSERT_GT(fills_s, 0);
    EXPECT_EQ(fills_l, fills_s);
    EXPECT_EQ(bytes_l, bytes_s);
    EXPECT_LT(deltas_l, deltas_s);
    // docs/firmware.md's table: batch sizes move the frame time by well under 1%.
    EXPECT_NEAR(ms_l / ms_s, 1.0, 0.01);
    EXPECT_NE(ms_l, ms_s);  // the batch really reached the firmware
}

// The run-ahead of charge() skips only waits in which nothing else would have happened, so
// with it on and off every result, stall, race and EMIF count is the same, with fewer delta
// cycles. Urgent background reads every 400 us leave gaps to run ahead in and keep the EMIF
// busy at other times, so the fills' stalls depend on exactly when they are issued.
TEST(Firmware, RunningSlicesAheadChangesNothingButTheNumberOfWaits) {
    auto run = [](bool run_ahead) {
        return run_in_child([run_ahead] {
            Board::Options options = with_urgent_background_reads();
            Bench b(4, 3, false, options, {}, run_ahead);
            b.run(4);
            std::ostringstream o;
            o << serialize(b.results) << "races " << b.fw->buffer_race_count();
            for (const MasterKind m :
                 {MasterKind::kL2Cache, MasterKind::kEdma, MasterKind::kTraffic}) {
                const EmifMasterStats& st = b.board->emif().stats(m);
                o << " | " << st.bursts << ' ' << st.bytes_read << ' ' << st.bytes_written << ' '
                  << st.busy_cycles << ' ' << st.latency_sum_cycles << ' ' << st.latency_max_cycles;
            }
            o << "\ndeltas " << sc_core::sc_delta_count() << '\n';
            return o.str();
        });
    };
    const std::string ahead = run(true), waiting = run(false);
    const auto cut = [](const std::string& s) { return s.substr(0, s.rfind("deltas ")); };
    const auto deltas = [](const std::string& s) {
        return std::stoull(s.substr(s.rfind("deltas ") + 7));
    };
    std::printf("%s", ahead.c_str());
    std::printf("[ waiting  ] %s", waiting.substr(waiting.rfind("deltas ")).c_str());
    ASSERT_NE(ahead.find("gaussian:"), std::string::npos);
    EXPECT_EQ(cut(ahead), cut(waiting));
    EXPECT_LT(deltas(ahead), deltas(waiting) * 9 / 10);
}

// A simulation that stops in the middle of a kernel (an interrupted run) must have issued
// the same line fills with the run-ahead as without it: the caller tells the firmware where
// its sc_start ends, since SystemC does not show that end as pending activity. The first
// pair's ranging starts at ~29.84 ms with the Gaussian, Sobel and feature kernels, whose
// short slices mostly run ahead; the runs stop every 250 ns from 29.9 to 31.9 ms and record
// the L2 controller's EMIF bytes at each stop.
TEST(Firmware, RunAheadStopsWhereTheCallersSimulationStops) {
    constexpr int kStops = 8000;
    constexpr double kStepNs = 250;
    auto run = [](bool run_ahead, bool limit) {
        return run_in_child([run_ahead, limit] {
            Bench b(4, 4, false, {}, {}, run_ahead);
            std::ostringstream o;
            const sc_core::sc_time first(29.9, sc_core::SC_MS);
            if (limit)
                b.fw->limit_run_ahead(first);
            sc_core::sc_start(first);
            for (int step = 0; step < kStops; ++step) {
                const sc_core::sc_time d(kStepNs, sc_core::SC_NS);
                if (limit)
                    b.fw->limit_run_ahead(sc_core::sc_time_stamp() + d);
                sc_core::sc_start(d);
                o << b.board->emif().stats(MasterKind::kL2Cache).bytes_read << '\n';
            }
            return o.str();
        });
    };
    const std::string waiting = run(false, false);
    const std::string limited = run(true, true);
    const std::string unlimited = run(true, false);
    expect_the_limit_matters("the L2 controller's EMIF bytes", kStops, waiting, limited, unlimited);
}

// The EDMA's run-ahead (EdmaConfig::run_ahead) keeps only burst waits in which nothing else
// would have happened, so every result, race, EMIF, EDMA and video-port count, and every FIFO
// level sample with its time, is the same with it on and off, with fewer delta cycles. The
// urgent background reads of the test above and the kernels' line fills compete with the
// capture bursts at the EMIF, so a burst issued at another instant would show.
TEST(Firmware, RunningBurstsAheadChangesNothingButTheNumberOfWaits) {
    auto run = [](bool edma_run_ahead) {
        return run_in_child([edma_run_ahead] {
            Board::Options options = with_urgent_background_reads();
            options.edma_run_ahead = edma_run_ahead;
            Bench b(4, 3, false, options);
            std::ostringstream fills;
            for (unsigned p = 0; p < 2; ++p) {
                b.board->vport(p).add_fill_observer([&fills, p](VpFifo f, const sc_core::sc_time& t,
                                                                uint32_t before, uint32_t after) {
                    fills << p << static_cast<int>(f) << ' ' << t.value() << ' ' << before << ' '
                          << after << '\n';
                });
            }
            b.run(4);
            std::ostringstream o;
            o << serialize(b.results) << "races " << b.fw->buffer_race_count();
            for (const MasterKind m :
                 {MasterKind::kL2Cache, MasterKind::kEdma, MasterKind::kTraffic}) {
                const EmifMasterStats& st = b.board->emif().stats(m);
                o << " | " << st.bursts << ' ' << st.bytes_read << ' ' << st.bytes_written << ' '
                  << st.busy_cycles << ' ' << st.latency_sum_cycles << ' ' << st.latency_max_cycles;
            }
            o << '\n' << b.board->edma().stats_json().dump() << '\n';
            for (unsigned p = 0; p < 2; ++p) {
                const VideoPort::Stats& v = b.board->vport(p).stats();
                o << "vp" << p << ' ' << v.events[0] << ' ' << v.events[1] << ' ' << v.events[2]
                  << ' ' << v.underflow_bytes << ' ' << v.fields_captured << '\n';
            }
            const std::string samples = fills.str();
            o << "fill samples " << std::count(samples.begin(), samples.end(), '\n') << '\n'
              << samples << "deltas " << sc_core::sc_delta_count() << '\n';
            return o.str();
        });
    };
    const std::string ahead = run(true), waiting = run(false);
    const auto cut = [](const std::string& s) { return s.substr(0, s.rfind("deltas ")); };
    const auto deltas = [](const std::string& s) {
        return std::stoull(s.substr(s.rfind("deltas ") + 7));
    };
    const auto head = [](const std::string& s) { return s.substr(0, s.find("fill samples")); };
    std::printf("%s%s", head(ahead).c_str(), ahead.substr(ahead.rfind("deltas ")).c_str());
    std::printf("[ waiting  ] %s", waiting.substr(waiting.rfind("deltas ")).c_str());
    ASSERT_NE(ahead.find("gaussian:"), std::string::npos);
    ASSERT_NE(ahead.find("\"bursts\""), std::string::npos);
    EXPECT_EQ(head(ahead), head(waiting));
    // The fill samples are too long to print: the first line that differs.
    const std::string a = cut(ahead), w = cut(waiting);
    const size_t at = std::mismatch(a.begin(), a.end(), w.begin(), w.end()).first - a.begin();
    const size_t line = a.rfind('\n', at) == std::string::npos ? 0 : a.rfind('\n', at) + 1;
    EXPECT_TRUE(a == w) << "first difference: " << a.substr(line, 60) << " vs "
                        << w.substr(line, 60);
    EXPECT_LT(deltas(ahead), deltas(waiting) * 9 / 10);
}

// As for the line fills: a simulation that stops in the middle of a transfer must have moved
// the same bytes with the EDMA's run-ahead as without it, which needs the caller to say where
// its sc_start ends (Edma::limit_run_ahead). Stops every 40 ns through 0.2 ms of capture
// (both cameras' lines), recording the EDMA's EMIF bytes and the SDRAM's busy cycles.
TEST(Firmware, BurstRunAheadStopsWhereTheCallersSimulationStops) {
    constexpr int kStops = 5000;
    constexpr double kStepNs = 40;
    auto run = [](bool edma_run_ahead, bool limit) {
        return run_in_child([edma_run_ahead, limit] {
            Board::Options options;
            options.edma_run_ahead = edma_run_ahead;
            Bench b(2, 3, false, options);
            std::ostringstream o;
            const sc_core::sc_time first(25.0, sc_core::SC_MS);
            b.fw->limit_run_ahead(first);
            if (limit)
                b.board->edma().limit_run_ahead(first);
            sc_core::sc_start(first);
            for (int step = 0; step < kStops; ++step) {
                const sc_core::sc_time d(kStepNs, sc_core::SC_NS);
                b.fw->limit_run_ahead(sc_core::sc_time_stamp() + d);
                if (limit)
                    b.board->edma().limit_run_ahead(sc_core::sc_time_stamp() + d);
                sc_core::sc_start(d);
                o << b.board->emif().stats(MasterKind::kEdma).bytes_written << ' '
                  << b.board->emif().sdram().stats().busy_cycles << '\n';
            }
            return o.str();
        });
    };
    const std::string waiting = run(false, false);
    const std::string limited = run(true, true);
    const std::string unlimited = run(true, false);
    expect_the_limit_matters("the EDMA's EMIF bytes and the SDRAM's busy cycles", kStops, waiting,
                             limited, unlimited);
}

TEST(Firmware, AOneBufferRingIsCaughtAsABufferRace) {
    constexpr uint64_t kFrames = 4;
    Bench b(kFrames, 1, false);
    std::vector<BufferRace> observed;
    b.fw->add_race_observer([&observed](const BufferRace& r) { observed.push_back(r); });
    b.run(kFrames);
    const RangingFirmware& fw = *b.fw;
    ASSERT_FALSE(b.results.empty());
    ASSERT_FALSE(fw.buffer_races().empty());
    const BufferRace& first = fw.buffer_races().front();
    std::printf("[ race     ] first: camera %u buffer %u channel %u at %.3f ms, %llu in all\n",
                first.camera, first.buffer, first.channel, first.time.to_seconds() * 1e3,
                static_cast<unsigned long long>(fw.buffer_race_count()));
    EXPECT_EQ(first.buffer, 0u);
    // The observer sees every race as it is found; the firmware keeps the first ones in full.
    EXPECT_EQ(observed.size(), fw.buffer_race_count());
    ASSERT_EQ(fw.buffer_races().size(),
              std::min<size_t>(observed.size(), RangingFirmware::kKeptRaces));
    for (size_t i = 0; i < fw.buffer_races().size(); ++i) {
        EXPECT_EQ(fw.buffer_races()[i].time, observed[i].time);
        EXPECT_EQ(fw.buffer_races()[i].channel, observed[i].channel);
    }
    // Each race lies inside an ownership interval of its camera and buffer.
    for (const BufferRace& r : fw.buffer_races()) {
        bool inside = false;
        for (const OwnershipInterval& o : fw.ownership())
            inside |= o.camera == r.camera && o.buffer == r.buffer && o.begin <= r.time &&
                      r.time <= o.end;
        EXPECT_TRUE(inside) << r.time;
    }
}
