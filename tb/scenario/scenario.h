// A scenario trace file (DESIGN.md 5.5, schema in docs/scenario-format.md): the frames two
// cameras replay, their timing, calibration, ground truth, background EMIF traffic, fault
// injections, platform overrides and the expected verdict. load_scenario validates every field
// up front, so a run never starts on input that would fail half-way: each problem is one
// InputError "FILE:LINE:COL: FIELD: what was expected". Paths are relative to the scenario file.
#pragma once

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "kernels/calibration.h"
#include "models/core/params.h"
#include "models/emif/traffic.h"
#include "models/tvp5150/camera.h"

namespace dm642 {

constexpr unsigned kScenarioCameras = 2;  // 0 = left, 1 = right
// One PAL frame slot of raw BT.656: 1728 bytes per line x 625 lines.
constexpr uint64_t kBt656FrameBytes = 1728ull * 625ull;

struct ImagePair {
    std::string left;  // paths as resolved against the scenario's folder
    std::string right;
    cv::Size size;  // both images have it (checked)
};

struct ScenarioFrames {
    enum class Kind { kImages, kBt656 };
    Kind kind = Kind::kImages;
    std::vector<ImagePair> pairs;  // kImages: one cycle of the sequence
    // kBt656: per camera the capture files in order; each holds size / kBt656FrameBytes frames.
    std::array<std::vector<std::string>, kScenarioCameras> bt656_files;
    uint64_t distinct = 0;  // pairs.size(), or frames per camera in the captures
    uint64_t count = 0;     // frames in the sequence: frame k shows item k % distinct

    // The image pair shown in frame k (kImages only).
    const ImagePair& pair_for_frame(uint64_t k) const { return pairs.at(k % distinct); }
};

struct CameraSchedule {
    double phase_us = 0;
    double jitter_us = 0;
    std::set<uint64_t> dropped_frames;  // from timing.drops and frame_drop faults
};

struct ScenarioTiming {
    double field_rate_hz = 50;
    uint64_t seed = 1;
    std::array<CameraSchedule, kScenarioCameras> camera;
};

struct GroundTruth {
    // Distance of the target from the baseline midpoint per frame (cm); empty = none. Either
    // one value per frame of the sequence, or one per distinct frame (cycled), or one value.
    std::vector<double> distance_cm;
    // Left-view disparity map in source-image pixels: value / scale, 0 = unknown.
    std::string disparity_file;  // empty = none
    double disparity_scale = 0;
    cv::Mat disparity;  // CV_32FC1, -1 where unknown

    // Another measurement of the same frames to show beside ours (the paper's Table 2
    // "measured distance"), same per-frame rules as distance_cm; reported, never gated.
    std::vector<double> reference_cm;
    // Another system's ranging times (the paper's Table 3: DSP/BIOS and general-PC columns,
    // ms per run); reported beside ours, never gated.
    std::vector<double> reference_dsp_ms;
    std::vector<double> reference_pc_ms;
    // Where the target of distance_cm is: the captured left-view rectangle the firmware's
    // distance is the median of; empty = the whole view.
    cv::Rect roi;

    bool has_distance() const { return !distance_cm.empty(); }
    bool has_disparity() const { return !disparity_file.empty(); }
    // The distance of frame k (has_distance() only).
    double distance_for_frame(uint64_t k) const {
        return distance_cm.size() == 1 ? distance_cm[0] : distance_cm[k % distance_cm.size()];
    }
    // reference_cm of frame k (non-empty reference_cm only).
    double reference_for_frame(uint64_t k) const {
        return reference_cm.size() == 1 ? reference_cm[0] : reference_cm[k % reference_cm.size()];
    }
};

struct ScenarioTraffic {
    std::string file;      // empty = no background traffic
    uint8_t priority = 3;  // 0 = urgent .. 3 = low (Board::Options::traffic_priority)
    std::vector<TrafficRequest> requests;
};

enum class FaultType {
    kFifoStall,
    kEdmaDisabled,
    kEdmaStarved,
    kBt656SyncError,
    kBt656BitErrors,
    kCameraSyncLoss,
    kFrameDrop,
};

const char* fault_type_name(FaultType type);

struct Fault {
    FaultType type = FaultType::kFifoStall;
    std::string where;  // file:line:col of the entry, for the reports
    int camera = -1;    // 0 = left, 1 = right (bt656_*, camera_sync_loss, frame_drop)
    int port = -1;      // video port 0..2 (fifo_stall)
    double at_ms = 0;   // window start (fifo_stall, edma_*, camera_sync_loss)
    double duration_ms = 0;
    uint64_t frame = 0;  // bt656_sync_error, frame_drop
    int line = 0;        // bt656_sync_error: PAL line 1..625
    uint64_t bytes = 0;  // edma_starved: competing urgent traffic in the window (0 = unused)
    int priority = -1;   // edma_starved: capture queue in the window, 0..3 (-1 = unused)
    double rate = 0;     // bt656_bit_errors: probability per bit (0 = unused)
    uint64_t count = 0;  // bt656_bit_errors: flipped bits per frame (0 = unused)
    uint64_t seed = 1;   // bt656_bit_errors
};

struct ScenarioExpect {
    std::optional<double> budget_ms;  // sets budget.frame_ms (platform and --set may override)
    uint64_t max_overruns = 0;
    std::optional<uint64_t> max_drops;  // none = drops are reported, not gated
    uint64_t max_races = 0;
    std::optional<double> accuracy_pct;  // needs ground truth
    int exit_code = 0;                   // 0 = every check passes, 1 = a check fails
};

struct Scenario {
    std::string path;  // the scenario file as given
    std::string dir;   // its folder; relative paths inside resolve against it
    std::string name;
    std::string description;
    ScenarioFrames frames;
    ScenarioTiming timing;
    std::string calibration_file;  // empty = none
    std::optional<StereoCalibration> calibration;
    GroundTruth ground_truth;
    ScenarioTraffic traffic;
    std::vector<Fault> faults;
    YAML::Node platform;  // the overrides as written (validated); null = none
    ScenarioExpect expect;
};

// Reads and validates everything (images are opened to check them, raw captures are sized,
// the calibration, ground truth and traffic are loaded). Throws InputError.
Scenario load_scenario(const std::string& path);

// defaults -> scenario (timing, expect.budget_ms, then platform) -> --set assignments in order.
// Also checks what depends on the final values (calibration image size against the capture
// geometry, traffic addresses against the SDRAM size). Throws InputError.
Config make_run_config(const Scenario& scenario, const std::vector<std::string>& set_assignments);

// Board::Options::camera_timing for camera 0/1: phase and seed from the config; jitter per
// camera from the scenario unless camera.jitter_us differs from what make_run_config wrote
// (a --set then sets both cameras); drops and frame count from the scenario (run.frames > 0
// shortens the run).
CameraTiming scenario_camera_timing(const Scenario& scenario, const Config& config,
                                    unsigned camera);

// Background traffic CSV: "time_us,bytes,read|write[,offset]" per line; '#' comments, blank
// lines and one optional header line are skipped; times must not decrease. Errors are
// "FILE:LINE: COLUMN: what".
std::vector<TrafficRequest> parse_traffic_csv(const std::string& text, const std::string& file);

// The scenario as loaded, for report.json (paths as resolved, no pixel data).
nlohmann::json scenario_to_json(const Scenario& scenario);

}  // namespace dm642
