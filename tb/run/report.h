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

nlohmann::json make_report_json(const RunObservations& obs, const std::vector<CheckResult>& checks,
                                const RunSummaryInputs& totals, const nlohmann::json& config,
                                const nlohmann::json& scenario, const HostStats& host,
                                int exit_code, int expected_exit_code);
std::string make_frames_csv(const RunObservations& obs);
// Reads everything from the report, including "figures" (write_report_figures) when present;
// never the "host" section, so the page is the same for two runs of the same inputs.
std::string make_report_md(const nlohmann::json& report);

}  // namespace dm642
