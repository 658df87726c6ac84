// `dm642tb compare`: a run's report.json against a stored baseline (docs/regression.md). Plain
// C++ over nlohmann::json, no SystemC, so the rules are unit tested on reports built in memory.
//
// Only a move in the worse direction can fail, and only beyond the figure's tolerance: counts
// (overruns, drops, races, FIFO peak, frames ranged) are exact, times and cycles are relative
// (1% unless --tolerance). Improvements are reported, never failed; host wall figures and the
// load/utilisation shares are shown, never gating (their better direction depends on what else
// changed: ranging more pairs raises both).
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace dm642 {

// The report schema this comparison reads (tb/run/report.h kReportSchemaVersion).
constexpr int kCompareSchemaVersion = 1;

// Checks that `text` is a report.json of schema version 1 with every key compare reads, of the
// right type; InputError "FILE: FIELD: what" otherwise. `file` only names the source in errors.
nlohmann::json parse_report(const std::string& text, const std::string& file);
// The same for a file; a directory means DIR/report.json (the --out of a run).
nlohmann::json load_report(const std::string& path, std::string* resolved_path = nullptr);

enum class FigureKind {
    kCount,        // exact: any move in the worse direction fails
    kTime,         // ms of simulated time, relative tolerance
    kCycles,       // mean CPU cycles per frame, relative tolerance
    kAccuracy,     // range error %, relative tolerance
    kCheck,        // a checker's pass (1) / fail (0): pass -> fail fails
    kUtilization,  // 0..1 shares: shown, not gated
    kHost,         // wall-clock figures of the host: shown, not gated
};

enum class Verdict {
    kSame,
    kBetter,
    kWithinTolerance,  // worse, but not beyond the tolerance
    kRegression,
    kNotGated,      // shown only (utilisation, host, a figure only one side has)
    kNotAvailable,  // neither side has a value (e.g. no ground truth)
};

struct Figure {
    std::string group;  // "kpi", "check", "kernel", "host"
    std::string name;   // "frame_time_ms.mean", "gaussian.cpu_cycles", "budget", "wall_s"
    FigureKind kind = FigureKind::kCount;
    bool higher_is_worse = true;
    std::optional<double> baseline;
    std::optional<double> current;
    double tolerance_pct = 0;  // relative, of the baseline
    Verdict verdict = Verdict::kNotAvailable;
    std::string note;  // why a verdict is what it is, when the numbers do not say it

    // (current - baseline) / |baseline| in %, when both exist and the baseline is not 0.
    std::optional<double> delta_pct() const;
};

// A parameter or scenario field whose value differs, or that one report lacks.
struct ReportDifference {
    std::string field;  // "config.cpu.clock_mhz", "scenario.frames.count"
    std::string baseline;
    std::string current;
};

struct CompareOptions {
    double tolerance_pct = 1.0;  // times, cycles and range error
    // Make any config/scenario difference an input error (exit 2) instead of a warning.
    bool strict_config = false;
};

struct Comparison {
    std::string scenario;
    std::string current_file;
    std::string baseline_file;
    double tolerance_pct = 1.0;
    std::vector<Figure> figures;
    std::vector<ReportDifference> differences;

    size_t regressions() const;
    size_t improvements() const;
    size_t gated() const;  // figures that can fail
};

// The comparison of `current` against `baseline` (both as parse_report returns them). Throws
// InputError when they are reports of different scenarios (scenario.name), and with
// strict_config when any parameter or scenario field differs.
Comparison compare_reports(const nlohmann::json& current, const std::string& current_file,
                           const nlohmann::json& baseline, const std::string& baseline_file,
                           const CompareOptions& options);

// For people and CI logs: verdict line, KPI, check, kernel and host tables, differences.
std::string comparison_markdown(const Comparison& c);
// JUnit XML: one testsuite per comparison, one testcase per KPI, check and kernel, a <failure>
// per regression; host figures and differences in the suite's <system-out>.
std::string comparison_junit(const Comparison& c);
// One line per regression, "REGRESSION name: baseline -> new (+x% > tol%)", for stderr.
std::vector<std::string> regression_lines(const Comparison& c);

const char* verdict_name(Verdict v);

}  // namespace dm642
