#include "tb/run/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace dm642 {

namespace {

double ms(const sc_core::sc_time& t) {
    return t.to_seconds() * 1e3;
}

nlohmann::json optional_json(const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json make_report_json(const RunObservations& obs, const std::vector<CheckResult>& checks,
                                const RunSummaryInputs& totals, const nlohmann::json& config,
                                const nlohmann::json& scenario, const HostStats& host,
                                int exit_code, int expected_exit_code) {
    using nlohmann::json;
    std::vector<double> times;
    for (const FrameResult& f : obs.frames)
        times.push_back(f.ranging_ms);
    json frame_time = {{"mean", nullptr}, {"max", nullptr}, {"p99", nullptr}};
    if (!times.empty()) {
        std::vector<double> sorted = times;
        std::sort(sorted.begin(), sorted.end());
        double sum = 0;
        for (double t : times)
            sum += t;
        // Nearest-rank percentile: an observed frame time, not an interpolation.
        const size_t rank =
            static_cast<size_t>(std::ceil(0.99 * static_cast<double>(sorted.size())));
        frame_time = {{"mean", sum / static_cast<double>(times.size())},
                      {"max", sorted.back()},
                      {"p99", sorted[std::max<size_t>(rank, 1) - 1]}};
    }
    const std::vector<std::optional<double>> errors = range_errors_pct(obs);
    std::optional<double> mean_error;
    {
        double sum = 0;
        size_t n = 0;
        for (const auto& e : errors) {
            if (e) {
                sum += *e;
                ++n;
            }
        }
        if (n > 0)
            mean_error = sum / static_cast<double>(n);
    }
    bool budget_pass = true;
    for (const CheckResult& c : checks) {
        if (c.name == "budget")
            budget_pass = c.pass;
    }
    json summary = {{"frames", obs.frames.size()},
                    {"frame_time_ms", frame_time},
                    {"budget_ms", obs.budget_ms},
                    {"budget_pass", budget_pass},
                    {"fifo_overruns", obs.overruns.size()},
                    {"max_fifo_fill_bytes", totals.max_fifo_fill_bytes},
                    {"frames_dropped", obs.frames_dropped},
                    {"buffer_races", obs.races.size()},
                    {"range_error_pct", optional_json(mean_error)},
                    {"cpu_load", totals.cpu_load},
                    {"emif_utilization", totals.emif_utilization}};
    json frames = json::array();
    for (size_t i = 0; i < obs.frames.size(); ++i) {
        const FrameResult& f = obs.frames[i];
        json kernels = json::array();
        for (const KernelCycles& k : f.kernels)
            kernels.push_back(
                {{"name", k.name}, {"cpu_cycles", k.cpu_cycles}, {"stall_cycles", k.stall_cycles}});
        frames.push_back(
            {{"index", f.index},
             {"field", {f.field[0], f.field[1]}},
             {"capture_ms", {ms(f.capture_time[0]), ms(f.capture_time[1])}},
             {"start_ms", ms(f.start_time)},
             {"end_ms", ms(f.end_time)},
             {"ranging_ms", f.ranging_ms},
             {"kernels", kernels},
             {"features", f.features},
             {"valid_points", f.valid_points},
             {"distance_cm", f.has_distance ? json(f.distance_mm / 10.0) : json(nullptr)},
             {"truth_cm", i < obs.truth_cm.size() ? optional_json(obs.truth_cm[i]) : json(nullptr)},
             {"range_error_pct", optional_json(errors[i])},
             {"dropped_before", f.dropped_before}});
    }
    json check_list = json::array();
    for (const CheckResult& c : checks) {
        json failures = c.failures;
        check_list.push_back(
            {{"name", c.name}, {"pass", c.pass}, {"detail", c.detail}, {"failures", failures}});
    }
    return {{"schema_version", kReportSchemaVersion},
            {"verdict",
             {{"pass", exit_code == 0},
              {"exit_code", exit_code},
              {"scenario_expects_exit_code", expected_exit_code}}},
            {"summary", summary},
            {"frames", frames},
            {"checks", check_list},
            {"config", config},
            {"scenario", scenario},
            {"host",
             {{"wall_s", host.wall_s},
              {"sim_s", host.sim_s},
              {"sim_to_wall", host.wall_s > 0 ? host.sim_s / host.wall_s : 0.0},
              {"peak_rss_mb", host.peak_rss_mb}}}};
}

std::string make_frames_csv(const RunObservations& obs) {
    std::string out =
        "index,field_left,field_right,capture_left_ms,capture_right_ms,start_ms,end_ms,"
        "ranging_ms,charged_cycles,features,valid_points,distance_cm,truth_cm,dropped_before";
    // Kernel columns follow the firmware's order, which is the same for every frame.
    std::vector<std::string> kernel_names;
    if (!obs.frames.empty()) {
        for (const KernelCycles& k : obs.frames.front().kernels)
            kernel_names.push_back(k.name);
    }
    for (const std::string& k : kernel_names)
        out += "," + k + "_cpu_cycles," + k + "_stall_cycles";
    out += "\n";
    for (size_t i = 0; i < obs.frames.size(); ++i) {
        const FrameResult& f = obs.frames[i];
        out += fmt::format(
            "{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{},{},{},{},{},{}", f.index, f.field[0],
            f.field[1], ms(f.capture_time[0]), ms(f.capture_time[1]), ms(f.start_time),
            ms(f.end_time), f.ranging_ms, f.charged_cycles, f.features, f.valid_points,
            f.has_distance ? fmt::format("{:.3f}", f.distance_mm / 10.0) : "",
            i < obs.truth_cm.size() && obs.truth_cm[i] ? fmt::format("{:.3f}", *obs.truth_cm[i])
                                                       : "",
            f.dropped_before);
        for (size_t k = 0; k < kernel_names.size(); ++k) {
            if (k < f.kernels.size())
                out += fmt::format(",{},{}", f.kernels[k].cpu_cycles, f.kernels[k].stall_cycles);
            else
                out += ",,";
        }
        out += "\n";
    }
    return out;
}

std::string make_report_md(const nlohmann::json& r) {
    const auto& s = r["summary"];
    auto num = [](const nlohmann::json& v, const char* f) {
        return v.is_null() ? std::string("n/a") : fmt::format(fmt::runtime(f), v.get<double>());
    };
    std::string md = fmt::format("# dm642tb run: {}\n\n", r["scenario"].value("name", ""));
    md += fmt::format("**Verdict: {}** (exit code {}; the scenario expects {})\n\n",
                      r["verdict"]["pass"].get<bool>() ? "PASS" : "FAIL",
                      r["verdict"]["exit_code"].get<int>(),
                      r["verdict"]["scenario_expects_exit_code"].get<int>());
    md += "## Checks\n\n| check | pass | detail |\n|---|---|---|\n";
    for (const auto& c : r["checks"])
        md += fmt::format("| {} | {} | {} |\n", c["name"].get<std::string>(),
                          c["pass"].get<bool>() ? "yes" : "**no**", c["detail"].get<std::string>());
    md += "\n## Summary\n\n| quantity | value |\n|---|---|\n";
    md += fmt::format("| frames ranged | {} |\n", s["frames"].get<uint64_t>());
    md += fmt::format("| frame time mean / max / p99 (ms) | {} / {} / {} |\n",
                      num(s["frame_time_ms"]["mean"], "{:.3f}"),
                      num(s["frame_time_ms"]["max"], "{:.3f}"),
                      num(s["frame_time_ms"]["p99"], "{:.3f}"));
    md += fmt::format("| budget (ms) | {:.3f} ({}) |\n", s["budget_ms"].get<double>(),
                      s["budget_pass"].get<bool>() ? "met" : "exceeded");
    md += fmt::format("| FIFO overruns | {} |\n", s["fifo_overruns"].get<uint64_t>());
    md += fmt::format("| max FIFO fill (bytes) | {} |\n", s["max_fifo_fill_bytes"].get<uint64_t>());
    md += fmt::format("| stereo pairs dropped | {} |\n", s["frames_dropped"].get<uint64_t>());
    md += fmt::format("| buffer races | {} |\n", s["buffer_races"].get<uint64_t>());
    md += fmt::format("| range error (%) | {} |\n", num(s["range_error_pct"], "{:.3f}"));
    md += fmt::format("| CPU load | {:.3f} |\n", s["cpu_load"].get<double>());
    md += fmt::format("| EMIF utilization | {:.3f} |\n", s["emif_utilization"].get<double>());
    md +=
        "\n## Frames\n\n| frame | fields L/R | start (ms) | ranging (ms) | features | valid "
        "points | distance (cm) | dropped before |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& f : r["frames"])
        md += fmt::format("| {} | {}/{} | {:.3f} | {:.3f} | {} | {} | {} | {} |\n",
                          f["index"].get<uint64_t>(), f["field"][0].get<uint64_t>(),
                          f["field"][1].get<uint64_t>(), f["start_ms"].get<double>(),
                          f["ranging_ms"].get<double>(), f["features"].get<int64_t>(),
                          f["valid_points"].get<int64_t>(), num(f["distance_cm"], "{:.1f}"),
                          f["dropped_before"].get<uint64_t>());
    // A text bar per frame until the plots exist: one '#' per 2 ms, '|' marks the budget.
    md +=
        "\n## Frame time vs budget\n\nOne `#` per 2 ms; `|` is the budget. (Plots are not "
        "produced yet.)\n\n```\n";
    const double budget = s["budget_ms"].get<double>();
    const int budget_col = static_cast<int>(budget / 2.0);
    for (const auto& f : r["frames"]) {
        const double t = f["ranging_ms"].get<double>();
        const int bars = static_cast<int>(t / 2.0);
        std::string line;
        for (int i = 0; i < std::max(bars, budget_col + 1); ++i)
            line += i == budget_col ? '|' : (i < bars ? '#' : ' ');
        md += fmt::format("{:4} {:8.3f} ms {}\n", f["index"].get<uint64_t>(), t, line);
    }
    md += "```\n";
    return md;
}

}  // namespace dm642
