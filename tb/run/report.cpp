#include "tb/run/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "kernels/io.h"
#include "tb/run/host_kernels.h"

namespace dm642 {

namespace {

double ms(const sc_core::sc_time& t) {
    return t.to_seconds() * 1e3;
}

nlohmann::json optional_json(const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

ReportFrames::ReportFrames(const RunObservations& obs)
    : obs_(obs), range_errors_pct_(range_errors_pct(obs)) {}

nlohmann::json ReportFrames::at(size_t i) const {
    using nlohmann::json;
    const FrameResult& f = obs_.frames[i];
    json kernels = json::array();
    for (const KernelCycles& k : f.kernels)
        kernels.push_back(
            {{"name", k.name}, {"cpu_cycles", k.cpu_cycles}, {"stall_cycles", k.stall_cycles}});
    return {
        {"index", f.index},
        {"field", {f.field[0], f.field[1]}},
        {"capture_ms", {ms(f.capture_time[0]), ms(f.capture_time[1])}},
        {"start_ms", ms(f.start_time)},
        {"end_ms", ms(f.end_time)},
        {"ranging_ms", f.ranging_ms},
        {"kernels", kernels},
        {"features", f.features},
        {"valid_points", f.valid_points},
        {"distance_cm", f.has_distance ? json(f.distance_mm / 10.0) : json(nullptr)},
        {"truth_cm", i < obs_.truth_cm.size() ? optional_json(obs_.truth_cm[i]) : json(nullptr)},
        {"range_error_pct", optional_json(range_errors_pct_[i])},
        {"reference_cm",
         i < obs_.reference_cm.size() ? optional_json(obs_.reference_cm[i]) : json(nullptr)},
        {"dropped_before", f.dropped_before}};
}

void write_report_json(const std::string& path, const nlohmann::json& report,
                       const ReportFrames& frames) {
    // The tree is dumped with a marker where the list goes; the list is dumped a frame at a
    // time, each frame's lines indented to its depth (2 levels of 2 spaces), as dump(2) of the
    // whole tree would. A raw newline cannot occur inside a dumped string, so the marker line
    // is found only where the top-level key is.
    static const std::string kMarker = "@@dm642tb-report-frames@@";
    nlohmann::json tree = report;
    tree["frames"] = kMarker;
    const std::string text = tree.dump(2);
    const std::string key = "\n  \"frames\": \"" + kMarker + "\"";
    const size_t at = text.find(key);
    if (at == std::string::npos)
        throw std::logic_error("write_report_json: the frames marker is missing");
    const size_t value = at + key.size() - kMarker.size() - 2;
    AtomicFileWriter out(path);
    out.write(std::string_view(text).substr(0, value));
    if (frames.size() == 0) {
        out.write("[]");
    } else {
        out.write("[\n");
        std::string frame;
        for (size_t i = 0; i < frames.size(); ++i) {
            frame = i == 0 ? "    " : ",\n    ";
            for (const char c : frames.at(i).dump(2)) {
                frame += c;
                if (c == '\n')
                    frame += "    ";
            }
            out.write(frame);
        }
        out.write("\n  ]");
    }
    out.write(std::string_view(text).substr(at + key.size()));
    out.write("\n");
    out.commit();
}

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
    std::optional<double> reference_error;
    {
        double sum = 0;
        size_t n = 0;
        for (const auto& e : reference_errors_pct(obs)) {
            if (e) {
                sum += *e;
                ++n;
            }
        }
        if (n > 0)
            reference_error = sum / static_cast<double>(n);
    }
    json disparity_accuracy = nullptr;
    if (obs.disparity_accuracy) {
        const DisparityAccuracy& a = *obs.disparity_accuracy;
        disparity_accuracy = {{"frame", a.frame},
                              {"gt_pixels", a.gt_pixels},
                              {"valued_pixels", a.valued_pixels},
                              {"density", a.density},
                              {"bad1", a.bad1},
                              {"bad2", a.bad2},
                              {"mean_abs_error_px", a.mean_abs_error_px}};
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
                    {"max_fifo_fill_bytes", optional_json(totals.max_fifo_fill_bytes)},
                    {"frames_dropped", obs.frames_dropped},
                    {"buffer_races", obs.race_count},
                    {"range_error_pct", optional_json(mean_error)},
                    {"reference_error_pct", optional_json(reference_error)},
                    {"disparity_accuracy", disparity_accuracy},
                    {"cpu_load", totals.cpu_load},
                    {"emif_utilization", totals.emif_utilization}};
    json check_list = json::array();
    for (const CheckResult& c : checks) {
        json failures = c.failures;
        check_list.push_back({{"name", c.name},
                              {"pass", c.pass},
                              {"evaluated", c.evaluated},
                              {"detail", c.detail},
                              {"failures", failures}});
    }
    json host_json = {{"wall_s", host.wall_s},
                      {"sim_s", host.sim_s},
                      {"sim_to_wall", host.wall_s > 0 ? host.sim_s / host.wall_s : 0.0},
                      {"peak_rss_mb", host.peak_rss_mb}};
    if (host.kernels.is_object())
        host_json.update(host.kernels);
    return {{"schema_version", kReportSchemaVersion},
            {"verdict",
             {{"pass", exit_code == 0},
              {"exit_code", exit_code},
              {"scenario_expects_exit_code", expected_exit_code}}},
            {"summary", summary},
            {"checks", check_list},
            {"config", config},
            {"scenario", scenario},
            {"host", host_json}};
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

std::string make_report_md(const nlohmann::json& r, const ReportFrames& frames) {
    using nlohmann::json;
    const auto& s = r["summary"];
    auto num = [](const json& v, const char* f) {
        return v.is_null() ? std::string("n/a") : fmt::format(fmt::runtime(f), v.get<double>());
    };
    const json no_figures = json::object();
    const json& figures = r.contains("figures") ? r["figures"] : no_figures;
    const json& plots = figures.contains("plots") ? figures["plots"] : no_figures;
    auto plot_or_note = [&](const char* key, const char* alt) {
        if (plots.contains(key))
            return fmt::format("![{}]({})\n\n", alt, plots[key].get<std::string>());
        if (figures.contains("plots_note") && figures["plots_note"].is_string())
            return fmt::format("No plot: {}.\n\n", figures["plots_note"].get<std::string>());
        return std::string("No plot (nothing to draw).\n\n");
    };

    std::string md = fmt::format("# dm642tb run: {}\n\n", r["scenario"].value("name", ""));
    md += fmt::format("**Verdict: {}** (exit code {}; the scenario expects {})\n\n",
                      r["verdict"]["pass"].get<bool>() ? "PASS" : "FAIL",
                      r["verdict"]["exit_code"].get<int>(),
                      r["verdict"]["scenario_expects_exit_code"].get<int>());
    md += "## Checks\n\n| check | pass | detail |\n|---|---|---|\n";
    for (const auto& c : r["checks"]) {
        const char* pass = !c.value("evaluated", true) ? "not evaluated"
                           : c["pass"].get<bool>()     ? "yes"
                                                       : "**no**";
        md += fmt::format("| {} | {} | {} |\n", c["name"].get<std::string>(), pass,
                          c["detail"].get<std::string>());
    }
    md += "\n## Summary\n\n| quantity | value |\n|---|---|\n";
    md += fmt::format("| frames ranged | {} |\n", s["frames"].get<uint64_t>());
    md += fmt::format("| frame time mean / max / p99 (ms) | {} / {} / {} |\n",
                      num(s["frame_time_ms"]["mean"], "{:.3f}"),
                      num(s["frame_time_ms"]["max"], "{:.3f}"),
                      num(s["frame_time_ms"]["p99"], "{:.3f}"));
    md += fmt::format("| budget (ms) | {:.3f} ({}) |\n", s["budget_ms"].get<double>(),
                      s["budget_pass"].get<bool>() ? "met" : "exceeded");
    md += fmt::format("| FIFO overruns | {} |\n",
                      s["max_fifo_fill_bytes"].is_null()
                          ? std::string("not modelled (run.fidelity=field)")
                          : std::to_string(s["fifo_overruns"].get<uint64_t>()));
    md += fmt::format("| max FIFO fill (bytes) | {} |\n",
                      s["max_fifo_fill_bytes"].is_null()
                          ? std::string("not modelled (run.fidelity=field)")
                          : std::to_string(s["max_fifo_fill_bytes"].get<uint64_t>()));
    md += fmt::format("| stereo pairs dropped | {} |\n", s["frames_dropped"].get<uint64_t>());
    md += fmt::format("| buffer races | {} |\n", s["buffer_races"].get<uint64_t>());
    md += fmt::format("| range error (%) | {} |\n", num(s["range_error_pct"], "{:.3f}"));
    if (s.contains("reference_error_pct") && !s["reference_error_pct"].is_null())
        md += fmt::format("| reference's range error (%) | {} |\n",
                          num(s["reference_error_pct"], "{:.3f}"));
    if (s.contains("disparity_accuracy") && !s["disparity_accuracy"].is_null()) {
        const json& a = s["disparity_accuracy"];
        md += fmt::format(
            "| disparity vs GT, frame {}: bad-1 / bad-2 (%), mean abs error (px), density (%) | "
            "{:.2f} / {:.2f}, {:.3f}, {:.2f} |\n",
            a["frame"].get<uint64_t>(), 100 * a["bad1"].get<double>(),
            100 * a["bad2"].get<double>(), a["mean_abs_error_px"].get<double>(),
            100 * a["density"].get<double>());
    }
    md += fmt::format("| CPU load | {:.3f} |\n", s["cpu_load"].get<double>());
    md += fmt::format("| EMIF utilization | {:.3f} |\n", s["emif_utilization"].get<double>());

    md += "\n## Frame time vs budget\n\n";
    md += plot_or_note("frame_time", "ranging time per frame against the budget");
    if (!plots.contains("frame_time")) {
        // The same information without gnuplot: one '#' per 2 ms, '|' marks the budget.
        md += "One `#` per 2 ms; `|` is the budget.\n\n```\n";
        const double budget = s["budget_ms"].get<double>();
        const int budget_col = static_cast<int>(budget / 2.0);
        for (size_t i = 0; i < frames.size(); ++i) {
            const json f = frames.at(i);
            const double t = f["ranging_ms"].get<double>();
            const int bars = static_cast<int>(t / 2.0);
            std::string line;
            for (int i = 0; i < std::max(bars, budget_col + 1); ++i)
                line += i == budget_col ? '|' : (i < bars ? '#' : ' ');
            md += fmt::format("{:4} {:8.3f} ms {}\n", f["index"].get<uint64_t>(), t, line);
        }
        md += "```\n\n";
    }
    md += "## FIFO fill over time\n\n";
    md += plot_or_note("fifo_fill", "video-port FIFO fill over time");

    if (figures.contains("fig9") && figures["fig9"].is_object()) {
        const json& f9 = figures["fig9"];
        const json& valid = f9["valid_pixels"];
        md += fmt::format(
            "## Fig. 9: disparity post-processing, frame {}\n\n"
            "The paper's Fig. 9 steps on the first ranged frame, as the firmware computed them "
            "from the captured fields. Colour: disparity 0..{} px (captured pixels) on one "
            "scale for the three maps, black = no disparity.\n\n"
            "| captured left field | (b) matching only | (c) after the confidence filter | (d) "
            "after the left-right filter |\n|---|---|---|---|\n"
            "| ![left]({}) | ![raw]({}) | ![confidence]({}) | ![final]({}) |\n"
            "| | {} disparities | {} | {} |\n\n![scale]({})\n\n",
            f9["frame"].get<uint64_t>(), f9["max_disparity"].get<int>(),
            f9.value("left", std::string()), f9["raw"].get<std::string>(),
            f9["confidence"].get<std::string>(), f9["final"].get<std::string>(),
            valid["raw"].get<int64_t>(), valid["confidence"].get<int64_t>(),
            valid["final"].get<int64_t>(), f9["scale"].get<std::string>());
    }

    // Table 2: only when some frame has a ground-truth distance.
    bool any_truth = false;
    for (size_t i = 0; i < frames.size() && !any_truth; ++i)
        any_truth = !frames.at(i)["truth_cm"].is_null();
    if (any_truth) {
        md +=
            "## Table 2: range finding in the simple scenario\n\n"
            "Accuracy = 100 - |measured - actual| / actual x 100 %. The reference columns are "
            "the scenario's `ground_truth.reference_cm` (for traces/simple: the paper's "
            "Table 2).\n\n| frame | field | actual (cm) | reference measured (cm) | reference "
            "accuracy (%) | ours (cm) | our accuracy (%) |\n|---|---|---|---|---|---|---|\n";
        double ref_sum = 0, our_sum = 0;
        size_t ref_n = 0, our_n = 0;
        for (size_t i = 0; i < frames.size(); ++i) {
            const json f = frames.at(i);
            if (f["truth_cm"].is_null())
                continue;
            const double truth = f["truth_cm"].get<double>();
            auto accuracy = [&](const json& v, double& sum, size_t& n) {
                if (v.is_null())
                    return std::string("n/a");
                const double a = 100.0 - std::abs(v.get<double>() - truth) / truth * 100.0;
                sum += a;
                ++n;
                return fmt::format("{:.2f}", a);
            };
            const json ref = f.contains("reference_cm") ? f["reference_cm"] : json(nullptr);
            const std::string ref_acc = accuracy(ref, ref_sum, ref_n);
            const std::string our_acc = accuracy(f["distance_cm"], our_sum, our_n);
            md +=
                fmt::format("| {} | {} | {:.2f} | {} | {} | {} | {} |\n",
                            f["index"].get<uint64_t>(), f["field"][0].get<uint64_t>(), truth,
                            num(ref, "{:.2f}"), ref_acc, num(f["distance_cm"], "{:.2f}"), our_acc);
        }
        auto mean = [](double sum, size_t n) {
            return n > 0 ? fmt::format("{:.2f}", sum / static_cast<double>(n)) : std::string("n/a");
        };
        md += fmt::format("| **mean** | | | | {} | | {} |\n\n", mean(ref_sum, ref_n),
                          mean(our_sum, our_n));
        md += fmt::format("Mean relative error: ours {} %, reference {} %.\n\n",
                          num(s["range_error_pct"], "{:.3f}"),
                          num(s.value("reference_error_pct", json(nullptr)), "{:.3f}"));
    }

    // Table 3: the simulated DSP time per kernel of the first frame, deterministic; the host
    // column differs between runs, so it lives in report.json "host" only.
    if (frames.size() > 0) {
        const json f0 = frames.at(0);
        const double clock_mhz = r["config"].value("cpu.clock_mhz", 600.0);
        md += fmt::format(
            "## Table 3: general PC against the DSP, per kernel (frame {})\n\n"
            "Simulated DSP time = charged cycles (CPU + stall) / {:.0f} MHz. The host (\"general "
            "PC\") time of the same kernels on the same captured pair is measured after the "
            "simulation and differs between runs, so it is not on this page: see report.json "
            "`host.kernels_ms` (median of `host.kernels_runs` runs) and the `Table 3` lines "
            "dm642tb prints on stderr at the end of the run.\n\n"
            "| kernel | firmware kernels | DSP cycles | DSP ms |\n|---|---|---|---|\n",
            f0["index"].get<uint64_t>(), clock_mhz);
        int64_t total = 0;
        for (const KernelGroup& g : table3_kernel_groups()) {
            int64_t cycles = 0;
            std::string names;
            for (const char* n : g.dsp) {
                for (const auto& k : f0["kernels"]) {
                    if (k["name"].get<std::string>() == n)
                        cycles += k["cpu_cycles"].get<int64_t>() + k["stall_cycles"].get<int64_t>();
                }
                names += (names.empty() ? "" : ", ") + std::string(n);
            }
            total += cycles;
            md += fmt::format("| {} | {} | {} | {:.3f} |\n", g.host, names, cycles,
                              static_cast<double>(cycles) / (clock_mhz * 1e3));
        }
        md += fmt::format(
            "| **total** | | {} | {:.3f} (CLK_gethtime: {:.3f}, with interrupts) |\n\n", total,
            static_cast<double>(total) / (clock_mhz * 1e3), f0["ranging_ms"].get<double>());
        const json& gt =
            r["scenario"].contains("ground_truth") ? r["scenario"]["ground_truth"] : no_figures;
        auto stats = [](const json& list) {
            double sum = 0, lo = 1e300, hi = -1e300;
            for (const auto& v : list) {
                const double x = v.get<double>();
                sum += x;
                lo = std::min(lo, x);
                hi = std::max(hi, x);
            }
            return fmt::format("{:.2f} ({:.2f}..{:.2f}, {} runs)",
                               sum / static_cast<double>(list.size()), lo, hi, list.size());
        };
        md += fmt::format(
            "| ranging time (ms) | DSP/BIOS | general PC |\n|---|---|---|\n"
            "| ours: mean over {} frames | {} (simulated) | report.json `host.kernels_total_ms` "
            "|\n",
            s["frames"].get<uint64_t>(), num(s["frame_time_ms"]["mean"], "{:.3f}"));
        if (gt.contains("reference_ms")) {
            const json& ref = gt["reference_ms"];
            md += fmt::format(
                "| reference (`ground_truth.reference_ms`): mean (min..max) | {} | "
                "{} |\n",
                ref.contains("dsp") ? stats(ref["dsp"]) : "n/a",
                ref.contains("pc") ? stats(ref["pc"]) : "n/a");
        }
        md += "\n";
    }

    md +=
        "## Frames\n\n| frame | fields L/R | start (ms) | ranging (ms) | features | valid "
        "points | distance (cm) | dropped before |\n|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < frames.size(); ++i) {
        const json f = frames.at(i);
        md += fmt::format("| {} | {}/{} | {:.3f} | {:.3f} | {} | {} | {} | {} |\n",
                          f["index"].get<uint64_t>(), f["field"][0].get<uint64_t>(),
                          f["field"][1].get<uint64_t>(), f["start_ms"].get<double>(),
                          f["ranging_ms"].get<double>(), f["features"].get<int64_t>(),
                          f["valid_points"].get<int64_t>(), num(f["distance_cm"], "{:.1f}"),
                          f["dropped_before"].get<uint64_t>());
    }
    return md;
}

}  // namespace dm642
