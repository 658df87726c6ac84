// What a sweep's points produced, read back from DIR/points/<id>/ (point.json written by the
// sweep, report.json by `dm642tb run`), and the sweep's own outputs made from it: results.csv,
// summary.md (findings, sensitivity, where it breaks), plots/*.svg, host.csv. Everything
// except host.csv and host.json is a function of the points' reports only, so a sweep run in
// shards and merged gives the same bytes as one run (report.json's `host` section, the only
// part of a run that varies, goes to host.csv alone).
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tb/sweep/sweep_design.h"

namespace dm642 {

// The JSON in `path`, or none when the file is missing or not valid JSON (a point a killed run
// left half-way is unfinished, not an error).
std::optional<nlohmann::json> read_json_file(const std::filesystem::path& path);

struct PointRecord {
    enum class State { kNotRun, kCompleted, kFailed };
    SweepPoint point;
    State state = State::kNotRun;
    nlohmann::json config;   // every parameter of the point (make_run_config)
    int exit_code = -1;      // of its `dm642tb run`; -1 when not run
    nlohmann::json summary;  // report.json summary (completed points)
    nlohmann::json host;     // report.json host, plus process_wall_s (host.csv only)
    std::string error;       // last line the run printed, for points that ended without a report
};

// The point's folder holds a finished result: point.json and report.json both present, readable,
// and with the same config (and equal to `expected` when given). Anything else (missing,
// truncated, hand-edited, another sweep's point under the same id) reads as not finished.
PointRecord load_point(const std::filesystem::path& point_dir, const SweepPoint& point,
                       const nlohmann::json* expected_config);

// A report.json that is this configuration's finished result: its config equals `config`,
// it has a summary, and the run was not interrupted (verdict.interrupted: an interrupted run
// writes complete files of what it simulated, which is not the point's result).
bool is_finished_report(const nlohmann::json& report, const nlohmann::json& config);

// point.json: written by the sweep once the point's process has ended.
nlohmann::json point_json(const PointRecord& record);

struct SweepStatus {
    size_t design_points = 0;    // points of the whole design
    std::optional<Shard> shard;  // set for a shard's own outputs
    size_t assigned_points = 0;  // points this output is responsible for (design or shard)
    bool interrupted = false;
};

// One row per point that ran (completed or failed), in point order: point, exit_code, the swept
// parameters, every KPI of report.json summary (flattened, "frame_time_ms.max"), the derived
// margins, then every other parameter.
std::string make_results_csv(const SweepSpec& spec, const std::vector<PointRecord>& records);
// Host timing per point (never compared: it is the part of a run that varies).
std::string make_host_csv(const std::vector<PointRecord>& records);
std::string make_summary_md(const SweepSpec& spec, const std::vector<PointRecord>& records,
                            const SweepStatus& status, const std::vector<std::string>& plots);

// Per swept parameter: frame time and FIFO peak fill against its levels, with the budget and
// the FIFO capacity, as SVG through gnuplot. Returns the files written (relative to `dir`);
// without gnuplot it warns once on stderr and returns none.
std::vector<std::string> write_plots(const std::filesystem::path& dir, const SweepSpec& spec,
                                     const std::vector<PointRecord>& records);

// Writes results.csv, host.csv, plots/ and summary.md into dir (atomically, file by file).
void write_sweep_outputs(const std::filesystem::path& dir, const SweepSpec& spec,
                         const std::vector<PointRecord>& records, const SweepStatus& status);

// Frame time and FIFO margin of a completed point (the KPIs the sensitivity ranks by).
std::optional<double> frame_time_ms(const PointRecord& record);
std::optional<double> fifo_margin_bytes(const PointRecord& record);

struct Sensitivity {
    size_t axis = 0;
    std::vector<std::optional<double>> level_mean;  // per level; none when no point has data
    double effect = 0;                              // max - min of the level means
};

// Main effects: per axis, the KPI's mean at each level (full design: over all points at that
// level; OFAT: over the points with every other axis at its first level), ranked by effect,
// largest first (ties keep the axis order).
std::vector<Sensitivity> rank_sensitivity(
    const SweepSpec& spec, const std::vector<PointRecord>& records,
    const std::function<std::optional<double>(const PointRecord&)>& kpi);

}  // namespace dm642
