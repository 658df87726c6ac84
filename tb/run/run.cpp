#include "tb/run/run.h"

#include <fmt/format.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <systemc>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "kernels/errors.h"
#include "kernels/io.h"
#include "kernels/triangulation.h"
#include "models/board/board.h"
#include "models/core/host_allocator.h"
#include "models/core/host_process.h"
#include "models/tvp5150/frame_cache.h"
#include "tb/firmware/ranging_firmware.h"
#include "tb/run/checks.h"
#include "tb/run/fault_checks.h"
#include "tb/run/figures.h"
#include "tb/run/host_kernels.h"
#include "tb/run/host_speed.h"
#include "tb/run/interrupt.h"
#include "tb/run/raw_source.h"
#include "tb/run/report.h"
#include "tb/run/trace_recorder.h"
#include "tb/scenario/scenario.h"

namespace dm642 {

namespace {

constexpr double kFramePeriodMs = 40.0;  // 25 frames/s: two PAL fields per frame
// After the last frame: the right camera's phase, then the last pair's ranging (~64 ms at the
// defaults) and its publication must fit.
constexpr double kTailMarginMs = 150.0;
// Beyond that, while the firmware still has a pair to finish: steps and their limit.
constexpr double kExtraStepMs = 10.0;
constexpr double kMaxExtraMs = 5000.0;
// sc_start runs in slices of this much simulated time so that a SIGINT/SIGTERM is seen within
// about one frame of wall time; slicing does not change what is simulated.
constexpr double kSliceMs = 40.0;
// Memory is sampled here and at the end (host.rss_mb): the soak check compares the two.
constexpr size_t kRssSampleFrame = 100;

const char* fifo_name(unsigned f) {
    static const char* names[] = {"Y", "Cb", "Cr"};
    return names[f];
}

}  // namespace

namespace {

// The faults that act on FIFO and EDMA timing have nothing to act on at field level; the
// camera-side ones (BT.656 errors, sync loss, frame drops) still apply.
void refuse_timing_faults_at_field_level(const Scenario& scenario) {
    for (const Fault& f : scenario.faults) {
        if (f.type == FaultType::kFifoStall || f.type == FaultType::kEdmaDisabled ||
            f.type == FaultType::kEdmaStarved) {
            throw InputError(scenario.path + ": faults: " + fault_type_name(f.type) + " at " +
                             f.where +
                             " acts on FIFO and EDMA timing, which run.fidelity=field does not "
                             "model (use run.fidelity=burst)");
        }
    }
}

}  // namespace

std::vector<std::array<cv::Mat, 2>> decode_frame_images(const Scenario& scenario) {
    std::vector<std::array<cv::Mat, 2>> images;
    for (const ImagePair& p : scenario.frames.pairs) {
        std::array<cv::Mat, 2> pair = {read_image_shared(p.left, cv::IMREAD_COLOR),
                                       read_image_shared(p.right, cv::IMREAD_COLOR)};
        for (unsigned cam = 0; cam < 2; ++cam) {
            if (pair[cam].empty())
                throw InputError((cam == 0 ? p.left : p.right) +
                                 ": frames.pairs: cannot read the image");
        }
        images.push_back(pair);
    }
    return images;
}

void prepare_images_for_forked_runs(const Scenario& scenario) {
    for (const std::array<cv::Mat, 2>& pair : decode_frame_images(scenario)) {
        for (const cv::Mat& image : pair)
            EncodedFrameCache::share(image);
    }
}

int run_scenario(const RunOptions& options) {
    // The kernel's banner would go to stdout on first use; the run's output is its files.
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
    // One simulation is one core (a sweep runs --jobs of them side by side), and OpenCV's
    // worker threads made the run's own work depend on the host's scheduling: the callgrind
    // speed guard, which counts the simulating thread, moved by 0.6% between runs.
    cv::setNumThreads(1);
    // A run touches tens of MiB of heap; fault it in per huge page (host_allocator.h).
    back_heap_growth_with_huge_pages();
    const Scenario scenario = load_scenario(options.scenario_path);
    const Config config = make_run_config(scenario, options.set_assignments);

    const bool field_level = config.get_string("run.fidelity") == "field";
    if (field_level)
        refuse_timing_faults_at_field_level(scenario);
    const int64_t run_frames = config.get_int("run.frames");
    const uint64_t frames =
        run_frames > 0 ? static_cast<uint64_t>(run_frames) : scenario.frames.count;
    const std::string out_dir = options.out_dir.empty() ? "out/" + scenario.name : options.out_dir;
    {
        std::error_code ec;
        std::filesystem::create_directories(out_dir, ec);
        if (ec)
            throw InputError(out_dir + ": --out: cannot create the directory (" + ec.message() +
                             ")");
    }

    // Each distinct pair is decoded once; the cameras cycle through them.
    const std::vector<std::array<cv::Mat, 2>> images = decode_frame_images(scenario);

    Board::Options board_options;
    double max_phase_ms = 0;
    for (unsigned cam = 0; cam < Board::kCameras; ++cam) {
        board_options.camera_timing[cam] = scenario_camera_timing(scenario, config, cam);
        max_phase_ms = std::max(max_phase_ms, scenario.timing.camera[cam].phase_us / 1000.0);
    }
    board_options.traffic = scenario.traffic.requests;
    board_options.traffic_priority = scenario.traffic.priority;
    board_options.faults = board_faults(scenario);
    Board board("board", config, board_options);
    for (unsigned cam = 0; cam < Board::kCameras; ++cam) {
        if (scenario.frames.kind == ScenarioFrames::Kind::kBt656) {
            board.camera(cam).set_raw_source(raw_capture_source(scenario, cam));
            continue;
        }
        board.set_frame_source(
            cam, [&images, cam](uint64_t k) -> cv::Mat { return images[k % images.size()][cam]; });
    }

    std::optional<RectifiedGeometry> geometry;
    if (scenario.calibration)
        geometry = geometry_from_rectified(*scenario.calibration);

    RunObservations obs;
    const auto wall0 = std::chrono::steady_clock::now();
    auto wall_s = [&wall0]() {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    };
    // Progress from the result sink: at most one line per 0.5 s simulated or per 5 frames.
    double last_progress_s = 0;
    uint64_t since_progress = 0;
    auto progress = [&](const char* what) {
        const double sim = sc_core::sc_time_stamp().to_seconds();
        const double wall = wall_s();
        // ETA from the share of the planned simulated time still ahead at the speed so far.
        const double planned_s =
            (kFramePeriodMs * static_cast<double>(frames) + max_phase_ms + kTailMarginMs) / 1e3;
        const double eta_s = sim > 0 && sim < planned_s ? wall * (planned_s - sim) / sim : 0.0;
        std::cerr << fmt::format(
            "dm642tb: {} {}/{} frames ranged, {:.3f} s simulated, sim/wall {:.3f}, ETA {:.0f} s\n",
            what, obs.frames.size(), frames, sim, wall > 0 ? sim / wall : 0.0, eta_s);
    };
    double rss_at_sample_mb = -1;
    RangingFirmware::Config fw_config = RangingFirmware::config_from(config);
    fw_config.keep_stage_frames = 1;  // Fig. 9, the GT comparison and the host re-run
    fw_config.distance_roi = scenario.ground_truth.roi;
    fw_config.host_cpu_clock = process_cpu_s;  // host.speed's kernel/platform split
    {
        const CaptureGeometry field{1, config.get_bool("vp.scale_half")};
        const cv::Rect roi = scenario.ground_truth.roi;
        if (!roi.empty() && (roi & cv::Rect(0, 0, field.width(), field.height())) != roi)
            throw InputError(fmt::format(
                "{}: ground_truth.roi: [{}, {}, {}, {}] is not inside the {}x{} captured field",
                scenario.path, roi.x, roi.y, roi.width, roi.height, field.width(), field.height()));
    }
    // The capture plan rejects parameter combinations (vp.threshold_bytes against the field
    // size, the ring against the PaRAM): those are bad input, not internal errors.
    try {
        CaptureLayout layout;
        layout.ports = Board::kCameras;
        layout.buffers = fw_config.ring_buffers;
        layout.sdram_address = fw_config.sdram_address;
        (void)plan_capture(config, layout);
    } catch (const std::invalid_argument& e) {
        throw InputError(scenario.path + ": platform/--set: " + e.what());
    }
    RangingFirmware firmware(board, config, fw_config, geometry, [&](const FrameResult& r) {
        obs.frames.push_back(r);
        if (obs.frames.size() == kRssSampleFrame)
            rss_at_sample_mb = process_resident_mb();
        ++since_progress;
        const double sim = sc_core::sc_time_stamp().to_seconds();
        if (since_progress >= 5 || sim - last_progress_s >= 0.5) {
            progress("run:");
            since_progress = 0;
            last_progress_s = sim;
        }
    });

    // A bad algo.* value (from the scenario or --set) would otherwise only surface inside the
    // ranging task, as a SystemC process exception (exit 3) after the first capture.
    {
        const CaptureFifoPlan& y = firmware.plan().fifos.at(0);
        try {
            validate_pipeline_params(fw_config.pipeline, static_cast<int>(y.block_bytes),
                                     static_cast<int>(y.events_per_field));
        } catch (const InputError& e) {
            throw InputError(scenario.path + ": platform/--set: " + e.what() + " (the capture is " +
                             std::to_string(y.block_bytes) + "x" +
                             std::to_string(y.events_per_field) + ")");
        }
    }

    // At field level the FIFOs hold whole fields and have no level over time to plot.
    FifoFillLog fill_log;
    if (!field_level)
        fill_log.attach(board, Board::kCameras);

    // timeline.json and waves.vcd: listens to the board and the firmware from t = 0.
    TraceRecorder trace(board, firmware, config);

    // CPU time and delta cycles of the simulation only (host.speed in report.json).
    HostSpeedProbe speed;
    speed.start();
    const double sim_ms =
        kFramePeriodMs * static_cast<double>(frames) + max_phase_ms + kTailMarginMs;
    const InterruptGuard interrupt_guard;
    // The firmware's line-fill run-ahead (docs/firmware.md) and the EDMA's burst run-ahead
    // (docs/models/edma.md) must not pass the end of an sc_start, which SystemC does not show
    // them: a run that stops mid-kernel or mid-transfer (interrupted, or a task still busy at
    // the end) then counts the EMIF traffic of a run that waited.
    auto simulate = [&firmware, &board](const sc_core::sc_time& duration) {
        firmware.limit_run_ahead(sc_core::sc_time_stamp() + duration);
        board.edma().limit_run_ahead(sc_core::sc_time_stamp() + duration);
        sc_core::sc_start(duration);
    };
    for (double done_ms = 0; done_ms < sim_ms && InterruptGuard::signal_number() == 0;
         done_ms += kSliceMs)
        simulate(sc_core::sc_time(std::min(kSliceMs, sim_ms - done_ms), sc_core::SC_MS));
    // A slow ranging (an overloaded bus) can still be running, or a captured pair waiting:
    // every completed pair is either published or dropped once the task is done, so keep
    // going in short steps until it is, bounded so a stuck task cannot hang the run.
    auto pending = [&firmware]() {
        const uint64_t pairs = std::min(firmware.fields_completed(0), firmware.fields_completed(1));
        return firmware.frames_published() + firmware.frames_dropped() < pairs;
    };
    for (double extra_ms = 0;
         InterruptGuard::signal_number() == 0 && pending() && extra_ms < kMaxExtraMs;
         extra_ms += kExtraStepMs)
        simulate(sc_core::sc_time(kExtraStepMs, sc_core::SC_MS));
    const std::string interrupted_by = InterruptGuard::signal_name();
    if (interrupted_by.empty() && pending())
        std::cerr << fmt::format(
            "dm642tb: warning: the ranging task still had work {:.0f} ms after the last frame\n",
            kTailMarginMs + kMaxExtraMs);
    progress("done:");
    speed.stop();
    const double wall = wall_s();
    // Before the checkers and the report JSON are built, so it measures the simulation.
    const double rss_end_mb = process_resident_mb();

    // --- Observations for the checkers
    obs.budget_ms = config.get_double("budget.frame_ms");
    obs.fifo_levels_modelled = !field_level;
    uint64_t max_fill = 0;
    for (unsigned p = 0; p < Board::kVideoPorts; ++p) {
        VideoPort& vp = board.vport(p);
        for (unsigned f = 0; f < 3; ++f) {
            const VpFifo fifo = static_cast<VpFifo>(f);
            max_fill = std::max<uint64_t>(max_fill, vp.peak_fill(fifo));
            const auto first = vp.first_overrun(fifo);
            if (first || vp.dropped_bytes(fifo) > 0)
                obs.overruns.push_back({p, fifo_name(f), vp.dropped_bytes(fifo),
                                        first ? *first : sc_core::SC_ZERO_TIME});
        }
    }
    obs.frames_dropped = firmware.frames_dropped();
    obs.races = firmware.buffer_races();
    obs.race_count = firmware.buffer_race_count();
    for (const FrameResult& f : obs.frames) {
        // The left camera's field number is the sequence frame the pair shows (one captured
        // field per frame).
        obs.truth_cm.push_back(
            scenario.ground_truth.has_distance()
                ? std::optional<double>(scenario.ground_truth.distance_for_frame(f.field[0]))
                : std::nullopt);
    }
    for (const FrameResult& f : obs.frames)
        obs.reference_cm.push_back(
            scenario.ground_truth.reference_cm.empty()
                ? std::nullopt
                : std::optional<double>(scenario.ground_truth.reference_for_frame(f.field[0])));
    if (scenario.ground_truth.has_disparity()) {
        const CaptureGeometry capture{config.get_string("vp.capture_field") == "field2" ? 2 : 1,
                                      config.get_bool("vp.scale_half")};
        for (const FrameResult& f : obs.frames) {
            if (f.disparity.empty())
                continue;
            // Every frame shows pair field % distinct; the GT is of the first pair's left view.
            if (f.field[0] % scenario.frames.distinct != 0)
                break;
            obs.disparity_accuracy = disparity_accuracy(
                f.disparity, gt_to_capture(scenario.ground_truth.disparity, capture));
            obs.disparity_accuracy->frame = f.index;
            break;
        }
    }
    obs.max_overruns = scenario.expect.max_overruns;
    obs.max_races = scenario.expect.max_races;
    obs.max_drops = scenario.expect.max_drops;
    obs.accuracy_pct = scenario.expect.accuracy_pct;

    std::vector<CheckResult> checks = run_checks(obs);
    const FaultReport fault_report = check_faults(scenario, board);
    checks.push_back(fault_report.check);
    if (!interrupted_by.empty()) {
        // The run cannot claim a pass for frames it never simulated: exit 1 (a check failed),
        // with the reports of everything that did finish.
        CheckResult completion;
        completion.name = "completion";
        completion.pass = false;
        completion.failures.push_back(fmt::format(
            "completion: interrupted by {} at {:.3f} s simulated, {} of {} frames ranged",
            interrupted_by, sc_core::sc_time_stamp().to_seconds(), obs.frames.size(), frames));
        checks.push_back(completion);
    }
    int exit_code = 0;
    for (const CheckResult& c : checks) {
        if (!c.pass) {
            exit_code = 1;
            // The first few occurrences name component and time; report.json lists more
            // (kMaxFailureLines per check) and the detail has the totals.
            constexpr size_t kShown = 3;
            for (size_t i = 0; i < c.failures.size() && i < kShown; ++i)
                std::cerr << "dm642tb: FAIL " << c.failures[i] << "\n";
            if (c.failures.size() > kShown) {
                std::cerr << "dm642tb: FAIL " << c.name << ": " << c.detail
                          << "; more in report.json checks[].failures\n";
            }
        }
    }

    RunSummaryInputs totals;
    if (obs.fifo_levels_modelled)
        totals.max_fifo_fill_bytes = max_fill;
    totals.cpu_load = board.cpu().load();
    totals.emif_utilization = board.emif().utilization();
    // Both native timings below only describe this host; a sweep point skips them
    // (run.host_timing), since they cost more CPU than a short point's simulation.
    const bool host_timing = config.get_bool("run.host_timing") && !obs.frames.empty();
    // The native kernels on the first ranged pair, for the cost split per frame.
    const std::optional<double> kernel_ms =
        host_timing ? native_kernel_cpu_ms(obs.frames.front(), fw_config.pipeline) : std::nullopt;
    HostStats host{wall, sc_core::sc_time_stamp().to_seconds(), process_peak_rss_mb(), nullptr};
    // Table 3's host column: the same kernels natively on the first ranged pair, after the
    // simulation so its wall time is not in host.wall_s.
    if (host_timing) {
        if (const auto times =
                time_host_kernels(obs.frames.front(), fw_config.pipeline, geometry)) {
            host.kernels = host_kernels_json(*times);
            std::cerr << host_kernels_table(*times, obs.frames.front(),
                                            config.get_double("cpu.clock_mhz"));
        }
    }
    nlohmann::json report =
        make_report_json(obs, checks, totals, config.to_json(), scenario_to_json(scenario), host,
                         exit_code, scenario.expect.exit_code);
    report["host"]["speed"] = host_speed_json(
        speed, host.sim_s, static_cast<uint64_t>(obs.frames.size()), kernel_ms,
        KernelsInRun{firmware.host_kernel_cpu_s(), firmware.host_first_pair_kernel_cpu_s()});
    report["faults"] = fault_report.json;
    report["verdict"]["interrupted"] = !interrupted_by.empty();
    if (!interrupted_by.empty())
        report["verdict"]["signal"] = interrupted_by;
    report["host"]["rss_mb"] = {
        {"after_frame_" + std::to_string(kRssSampleFrame),
         rss_at_sample_mb >= 0 ? nlohmann::json(rss_at_sample_mb) : nlohmann::json()},
        {"end", rss_end_mb}};
    const std::filesystem::path dir(out_dir);
    {
        FigureInputs figure_inputs{out_dir, obs.budget_ms, fw_config.pipeline.max_disparity, 0,
                                   config.get_bool("run.figures")};
        const auto& ref_dsp = scenario.ground_truth.reference_dsp_ms;
        for (double t : ref_dsp)
            figure_inputs.reference_frame_ms += t / static_cast<double>(ref_dsp.size());
        report["figures"] = write_report_figures(figure_inputs, obs, fill_log);
        if (figure_inputs.draw && report["figures"]["plots_note"].is_string())
            std::cerr << "dm642tb: warning: no plots: "
                      << report["figures"]["plots_note"].get<std::string>() << "\n";
    }
    write_text_atomic((dir / "frames.csv").string(), make_frames_csv(obs));
    const ReportFrames report_frames(obs);
    write_text_atomic((dir / "report.md").string(), make_report_md(report, report_frames));
    trace.finish(obs.frames);
    trace.write(out_dir);
    // report.json last: its presence means the run finished and the other files are complete.
    write_report_json((dir / "report.json").string(), report, report_frames);
    unwind_suspended_threads();
    std::cerr << fmt::format("dm642tb: {}: {} (report in {})\n", scenario.name,
                             exit_code == 0 ? "PASS" : "FAIL", out_dir);
    return exit_code;
}

}  // namespace dm642
