// The run's outputs (docs/report-format.md): report.json, frames.csv, report.md. Built from
// the observations and the check results only, so everything but the "host" section is a
// function of the inputs and two runs of the same scenario give the same bytes.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include <optional>

#include "tb/run/checks.h"

namespace dm642 {

struct RunSummaryInputs {
    // none at run.fidelity=field, which does not model FIFO levels over time
    std::optional<uint64_t> max_fifo_fill_bytes;
    double cpu_load = 0;
    double emif_utilization = 0;
};

struct HostStats {
    double wall_s = 0;
    double sim_s = 0;
    double peak_rss_mb = 0;
    // Merged into report.json "host": host_kernels_json() (Table 3's host column); null = none.
    nlohmann::json kernels;
};

constexpr int kReportSchemaVersion = 1;

// report.json's "frames" list one object at a time, built when asked for: a long run's report
// never holds the whole list as a JSON tree (that was ~8 KB per frame).
class ReportFrames {
public:
    explicit ReportFrames(const RunObservations& obs);
    size_t size() const { return obs_.frames.size(); }
    nlohmann::json at(size_t i) const;

private:
    const RunObservations& obs_;
    std::vector<std::optional<double>> range_errors_pct_;
};

// Every section of report.json but "frames" (ReportFrames has those).
nlohmann::json make_report_json(const RunObservations& obs, const std::vector<CheckResult>& checks,
                                const RunSummaryInputs& totals, const nlohmann::json& config,
                                const nlohmann::json& scenario, const HostStats& host,
                                int exit_code, int expected_exit_code);
// report.json: the report with "frames" in its place, the same bytes as write_json_atomic of
// the whole tree (indent 2), written one frame at a time through an AtomicFileWriter.
void write_report_json(const std::string& path, const nlohmann::json& report,
                       const ReportFrames& frames);
std::string make_frames_csv(const RunObservations& obs);
// Reads everything from the report and its frames, including "figures"
// (write_report_figures) when present; never the "host" section, so the page is the same for
// two runs of the same inputs.
std::string make_report_md(const nlohmann::json& report, const ReportFrames& frames);

}  // namespace dm642
