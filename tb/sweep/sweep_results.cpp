#include "tb/sweep/sweep_results.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "kernels/io.h"

namespace dm642 {

namespace fs = std::filesystem;
using nlohmann::json;

// Missing or malformed files are "not finished", never an error: a point folder can be left
// half-way by a killed run, and the answer to that is to run the point again.
std::optional<json> read_json_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    json j = json::parse(text.str(), nullptr, false);
    if (j.is_discarded())
        return std::nullopt;
    return j;
}

namespace {

std::optional<double> number_at(const json& j, const std::string& dotted) {
    const json* node = &j;
    size_t start = 0;
    while (true) {
        const size_t dot = dotted.find('.', start);
        const std::string key = dotted.substr(start, dot - start);
        if (!node->is_object() || !node->contains(key))
            return std::nullopt;
        node = &node->at(key);
        if (dot == std::string::npos)
            break;
        start = dot + 1;
    }
    if (node->is_number())
        return node->get<double>();
    if (node->is_boolean())
        return node->get<bool>() ? 1.0 : 0.0;
    return std::nullopt;
}

void flatten(const json& j, const std::string& prefix,
             std::vector<std::pair<std::string, json>>& out) {
    if (j.is_object()) {
        for (const auto& item : j.items())
            flatten(item.value(), prefix.empty() ? item.key() : prefix + "." + item.key(), out);
    } else {
        out.emplace_back(prefix, j);
    }
}

std::string csv_escape(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos)
        return s;
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

// Shortest text that reads back as the same double, so the CSV loses nothing.
std::string cell(const json& v) {
    switch (v.type()) {
        case json::value_t::null:
            return "";
        case json::value_t::boolean:
            return v.get<bool>() ? "true" : "false";
        case json::value_t::number_integer:
        case json::value_t::number_unsigned:
            return v.dump();
        case json::value_t::number_float:
            return fmt::format("{}", v.get<double>());
        case json::value_t::string:
            return csv_escape(v.get<std::string>());
        default:
            return csv_escape(v.dump());
    }
}

std::string fixed(const std::optional<double>& v, int decimals) {
    return v ? fmt::format("{:.{}f}", *v, decimals) : std::string("-");
}

bool completed(const PointRecord& r) {
    return r.state == PointRecord::State::kCompleted;
}

double summary_number(const PointRecord& r, const char* key) {
    return number_at(r.summary, key).value_or(0);
}

// A run that ranged no frame (everything dropped or overrun) has not met the budget. The run's
// own budget check fails it too; the frame count also covers results.jsonl lines written by
// binaries older than that rule, which passed such a run vacuously.
bool meets_budget(const PointRecord& r) {
    return r.summary.value("budget_pass", false) && summary_number(r, "frames") > 0;
}

std::string point_label(const SweepSpec& spec, const PointRecord& r) {
    std::string text;
    for (size_t a = 0; a < spec.axes.size(); ++a)
        text += (a ? ", " : "") + spec.axes[a].name + "=" + spec.axes[a].values[r.point.levels[a]];
    return r.point.id + " (" + text + ")";
}

// The points a level of an axis is judged on: all points at that level (full design), or
// those with every other axis at its base level (OFAT, where the rest are other axes' points).
bool in_group(const SweepSpec& spec, const PointRecord& r, size_t axis, size_t level) {
    if (r.point.levels[axis] != level)
        return false;
    if (spec.design == SweepDesign::kFull)
        return true;
    for (size_t a = 0; a < spec.axes.size(); ++a) {
        if (a != axis && r.point.levels[a] != 0)
            return false;
    }
    return true;
}

std::optional<double> mean_of(const SweepSpec& spec, const std::vector<PointRecord>& records,
                              size_t axis, size_t level,
                              const std::function<std::optional<double>(const PointRecord&)>& kpi) {
    double sum = 0;
    size_t n = 0;
    for (const PointRecord& r : records) {
        if (!completed(r) || !in_group(spec, r, axis, level))
            continue;
        if (const auto v = kpi(r)) {
            sum += *v;
            ++n;
        }
    }
    if (n == 0)
        return std::nullopt;
    return sum / static_cast<double>(n);
}

std::optional<double> budget_ms(const PointRecord& r) {
    return number_at(r.summary, "budget_ms");
}

std::optional<double> fifo_peak_bytes(const PointRecord& r) {
    return number_at(r.summary, "max_fifo_fill_bytes");
}

// The Y FIFO is half of vp.fifo_bytes and fills twice as fast as Cb/Cr (4:2:2), so its
// capacity is the one max_fifo_fill_bytes is measured against.
std::optional<double> fifo_capacity_bytes(const PointRecord& r) {
    // Parameter names contain dots, so this is one key, not a path.
    if (!r.config.is_object() || !r.config.contains("vp.fifo_bytes") ||
        !r.config["vp.fifo_bytes"].is_number())
        return std::nullopt;
    return static_cast<double>(r.config["vp.fifo_bytes"].get<int64_t>() / 2);
}

}  // namespace

std::optional<double> frame_time_ms(const PointRecord& r) {
    return completed(r) ? number_at(r.summary, "frame_time_ms.max") : std::nullopt;
}

std::optional<double> fifo_margin_bytes(const PointRecord& r) {
    const auto peak = completed(r) ? fifo_peak_bytes(r) : std::nullopt;
    const auto capacity = fifo_capacity_bytes(r);
    if (!peak || !capacity)
        return std::nullopt;
    return *capacity - *peak;
}

bool is_finished_report(const json& report, const json& config) {
    if (!report.is_object() || report.value("config", json()) != config ||
        !report.value("summary", json()).is_object())
        return false;
    const json verdict = report.value("verdict", json());
    return !(verdict.is_object() && verdict.value("interrupted", false));
}

PointRecord load_point(const fs::path& dir, const SweepPoint& point, const json* expected) {
    PointRecord r;
    r.point = point;
    const auto pj = read_json_file(dir / "point.json");
    if (!pj || !pj->is_object() || !pj->contains("config") || !(*pj)["config"].is_object())
        return r;
    const json assignments = point.assignments;
    if (pj->value("assignments", json()) != assignments)
        return r;
    if (expected != nullptr && (*pj)["config"] != *expected)
        return r;
    const json exit_code = pj->value("exit_code", json());
    if (!exit_code.is_number_integer())
        return r;
    r.config = (*pj)["config"];
    r.exit_code = exit_code.get<int>();
    r.error = pj->value("error", json("")).is_string() ? pj->value("error", std::string()) : "";
    const auto report = read_json_file(dir / "report.json");
    if (report && is_finished_report(*report, r.config)) {
        r.state = PointRecord::State::kCompleted;
        r.summary = (*report)["summary"];
        r.host = report->value("host", json::object());
        if (!r.host.is_object())
            r.host = json::object();
        r.host["process_wall_s"] = pj->value("process_wall_s", json());
        // The report's verdict is the run's own word on its exit code, also for resumed points.
        const json verdict = report->value("verdict", json());
        if (verdict.is_object() && verdict.value("exit_code", json()).is_number_integer())
            r.exit_code = verdict["exit_code"].get<int>();
        return r;
    }
    // Exit 0 or 1 promise a report: without one the result was lost, so the point is run again.
    if (r.exit_code == 0 || r.exit_code == 1) {
        r.exit_code = -1;
        return r;
    }
    r.state = PointRecord::State::kFailed;
    r.host = {{"process_wall_s", pj->value("process_wall_s", json())}};
    return r;
}

json point_json(const PointRecord& r) {
    return {
        {"id", r.point.id},
        {"index", r.point.index},
        {"assignments", r.point.assignments},
        {"config", r.config},
        {"exit_code", r.exit_code},
        {"error", r.error},
        {"process_wall_s", r.host.is_object() ? r.host.value("process_wall_s", json()) : json()}};
}

std::string make_results_csv(const SweepSpec& spec, const std::vector<PointRecord>& records) {
    std::vector<std::string> kpis;
    std::set<std::string> seen;
    std::vector<std::string> params;
    std::set<std::string> swept;
    for (const GridAxis& a : spec.axes)
        swept.insert(a.name);
    std::set<std::string> seen_params;
    for (const PointRecord& r : records) {
        if (r.state == PointRecord::State::kNotRun)
            continue;
        std::vector<std::pair<std::string, json>> flat;
        flatten(r.summary, "", flat);
        for (const auto& kv : flat) {
            if (seen.insert(kv.first).second)
                kpis.push_back(kv.first);
        }
        for (const auto& item : r.config.items()) {
            if (!swept.count(item.key()) && seen_params.insert(item.key()).second)
                params.push_back(item.key());
        }
    }
    std::string out = "point,exit_code";
    for (const GridAxis& a : spec.axes)
        out += "," + csv_escape(a.name);
    for (const std::string& k : kpis)
        out += "," + csv_escape(k);
    out += ",budget_margin_ms,fifo_margin_bytes";
    for (const std::string& p : params)
        out += "," + csv_escape(p);
    out += "\n";
    for (const PointRecord& r : records) {
        if (r.state == PointRecord::State::kNotRun)
            continue;
        out += r.point.id + "," + std::to_string(r.exit_code);
        for (const GridAxis& a : spec.axes)
            out += "," + cell(r.config.value(a.name, json()));
        std::vector<std::pair<std::string, json>> flat;
        flatten(r.summary, "", flat);
        std::map<std::string, json> by_key(flat.begin(), flat.end());
        for (const std::string& k : kpis)
            out += "," + (by_key.count(k) ? cell(by_key[k]) : std::string());
        const auto ft = frame_time_ms(r);
        const auto budget = budget_ms(r);
        out += "," + (ft && budget ? cell(json(*budget - *ft)) : std::string());
        const auto margin = fifo_margin_bytes(r);
        out += "," + (margin ? cell(json(static_cast<int64_t>(*margin))) : std::string());
        for (const std::string& p : params)
            out += "," + cell(r.config.value(p, json()));
        out += "\n";
    }
    return out;
}

std::string make_host_csv(const std::vector<PointRecord>& records) {
    std::string out = "point,exit_code,process_wall_s,wall_s,sim_s,sim_to_wall,peak_rss_mb\n";
    for (const PointRecord& r : records) {
        if (r.state == PointRecord::State::kNotRun)
            continue;
        out += r.point.id + "," + std::to_string(r.exit_code);
        for (const char* key : {"process_wall_s", "wall_s", "sim_s", "sim_to_wall", "peak_rss_mb"})
            out += "," + cell(r.host.is_object() ? r.host.value(key, json()) : json());
        out += "\n";
    }
    return out;
}

std::vector<Sensitivity> rank_sensitivity(
    const SweepSpec& spec, const std::vector<PointRecord>& records,
    const std::function<std::optional<double>(const PointRecord&)>& kpi) {
    std::vector<Sensitivity> ranked;
    for (size_t a = 0; a < spec.axes.size(); ++a) {
        Sensitivity s;
        s.axis = a;
        std::optional<double> lo, hi;
        for (size_t v = 0; v < spec.axes[a].values.size(); ++v) {
            const auto m = mean_of(spec, records, a, v, kpi);
            s.level_mean.push_back(m);
            if (m) {
                lo = lo ? std::min(*lo, *m) : *m;
                hi = hi ? std::max(*hi, *m) : *m;
            }
        }
        s.effect = lo && hi ? *hi - *lo : 0;
        ranked.push_back(std::move(s));
    }
    std::stable_sort(ranked.begin(), ranked.end(), [](const Sensitivity& x, const Sensitivity& y) {
        return x.effect > y.effect;
    });
    return ranked;
}

std::string make_summary_md(const SweepSpec& spec, const std::vector<PointRecord>& records,
                            const SweepStatus& status, const std::vector<std::string>& plots) {
    size_t done = 0, failed = 0, pass = 0;
    for (const PointRecord& r : records) {
        done += completed(r);
        failed += r.state == PointRecord::State::kFailed;
        pass += completed(r) && r.exit_code == 0;
    }
    const size_t not_run = status.assigned_points - done - failed;
    std::string md = "# Sweep of " + spec.scenario_name + "\n\n";
    if (status.interrupted) {
        md += fmt::format(
            "**INTERRUPTED**: {} of {} points finished; run the same command again to resume "
            "(finished points are kept and skipped).\n\n",
            done + failed, status.assigned_points);
    } else if (not_run > 0) {
        md += fmt::format(
            "**INCOMPLETE**: {} of {} points have no result (a shard missing or not finished).\n\n",
            not_run, status.assigned_points);
    }
    md += "Reproduce: `" + reproduce_command(spec) + "`\n\n";
    std::string shape;
    for (size_t a = 0; a < spec.axes.size(); ++a)
        shape += (a ? " x " : "") + std::to_string(spec.axes[a].values.size());
    md += fmt::format("Design: {} ({}), {} points",
                      spec.design == SweepDesign::kFull ? "full factorial"
                                                        : "one factor at a time from the first "
                                                          "level of every axis",
                      shape, status.design_points);
    if (status.shard)
        md += fmt::format("; this is shard {}/{} with {} of them", status.shard->index,
                          status.shard->count, status.assigned_points);
    md += fmt::format(
        ".\n\nResults: {} completed ({} passed every check, {} failed a check), {} ended "
        "without a report, {} not run. Frame time = the worst ranging of a run "
        "(summary.frame_time_ms.max); FIFO margin = Y FIFO capacity (vp.fifo_bytes / 2) - "
        "max_fifo_fill_bytes; a run that ranged no frame has not met the budget.\n\n",
        done, pass, done - pass, failed, not_run);

    // --- Findings
    md += "## Findings\n\n";
    const PointRecord* best = nullptr;
    const PointRecord* worst = nullptr;
    const PointRecord* tightest = nullptr;
    const PointRecord* first_budget_fail = nullptr;
    const PointRecord* first_budget_pass = nullptr;
    const PointRecord* first_overrun = nullptr;
    const PointRecord* first_drop = nullptr;
    const PointRecord* first_race = nullptr;
    size_t budget_met = 0, overrun_points = 0;
    for (const PointRecord& r : records) {
        if (!completed(r))
            continue;
        if (const auto ft = frame_time_ms(r)) {
            if (!best || *ft < *frame_time_ms(*best))
                best = &r;
            if (!worst || *ft > *frame_time_ms(*worst))
                worst = &r;
        }
        if (const auto m = fifo_margin_bytes(r)) {
            if (!tightest || *m < *fifo_margin_bytes(*tightest))
                tightest = &r;
        }
        const bool met = meets_budget(r);
        budget_met += met;
        if (!met && !first_budget_fail)
            first_budget_fail = &r;
        if (met && !first_budget_pass)
            first_budget_pass = &r;
        if (summary_number(r, "fifo_overruns") > 0) {
            ++overrun_points;
            if (!first_overrun)
                first_overrun = &r;
        }
        if (summary_number(r, "frames_dropped") > 0 && !first_drop)
            first_drop = &r;
        if (summary_number(r, "buffer_races") > 0 && !first_race)
            first_race = &r;
    }
    if (done == 0) {
        md += "- No point completed.\n";
    } else {
        if (best && worst)
            md += fmt::format("- Frame time from {:.3f} ms at {} to {:.3f} ms at {}.\n",
                              *frame_time_ms(*best), point_label(spec, *best),
                              *frame_time_ms(*worst), point_label(spec, *worst));
        md += fmt::format("- Budget met at {} of {} completed points.", budget_met, done);
        if (first_budget_fail)
            md += " First point that misses it: " + point_label(spec, *first_budget_fail) + ".";
        if (first_budget_pass)
            md += " First point that meets it: " + point_label(spec, *first_budget_pass) + ".";
        md += "\n";
        md += fmt::format("- FIFO overruns at {} of {} completed points.", overrun_points, done);
        if (first_overrun)
            md += " First: " + point_label(spec, *first_overrun) + ".";
        if (tightest)
            md += fmt::format(" Smallest FIFO margin {:.0f} bytes at {}.",
                              *fifo_margin_bytes(*tightest), point_label(spec, *tightest));
        md += "\n";
        md += "- First point that drops a frame: " +
              (first_drop ? point_label(spec, *first_drop) : std::string("none")) +
              "; first with a buffer race: " +
              (first_race ? point_label(spec, *first_race) : std::string("none")) + ".\n";
    }
    md += "\n";

    // --- Sensitivity
    auto sensitivity_table =
        [&](const char* title, const char* unit, int decimals,
            const std::function<std::optional<double>(const PointRecord&)>& kpi) {
            md += fmt::format("## Sensitivity: {}\n\n", title);
            md += fmt::format("| rank | parameter | effect ({}) | mean per level |\n", unit);
            md += "|---:|---|---:|---|\n";
            size_t rank = 1;
            for (const Sensitivity& s : rank_sensitivity(spec, records, kpi)) {
                const GridAxis& axis = spec.axes[s.axis];
                std::string levels;
                for (size_t v = 0; v < axis.values.size(); ++v)
                    levels +=
                        (v ? "; " : "") + axis.values[v] + ": " + fixed(s.level_mean[v], decimals);
                md += fmt::format("| {} | {} | {:.{}f} | {} |\n", rank++, axis.name, s.effect,
                                  decimals, levels);
            }
            md += "\n";
        };
    sensitivity_table("frame time", "ms, max - min of the level means", 3, frame_time_ms);
    sensitivity_table("FIFO margin", "bytes, max - min of the level means", 0, fifo_margin_bytes);

    // --- Where it breaks, level by level
    md += "## Where it breaks, per parameter level\n\n";
    md += spec.design == SweepDesign::kFull
              ? "Each row counts every completed point at that level.\n\n"
              : "Each row counts the completed points at that level with every other axis at its "
                "first level.\n\n";
    md +=
        "| parameter | level | points | budget met | with overruns | with drops | with races | "
        "frame time (ms, mean) | min FIFO margin (bytes) |\n";
    md += "|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (size_t a = 0; a < spec.axes.size(); ++a) {
        for (size_t v = 0; v < spec.axes[a].values.size(); ++v) {
            size_t n = 0, met = 0, ov = 0, dr = 0, ra = 0;
            std::optional<double> min_margin;
            for (const PointRecord& r : records) {
                if (!completed(r) || !in_group(spec, r, a, v))
                    continue;
                ++n;
                met += meets_budget(r);
                ov += summary_number(r, "fifo_overruns") > 0;
                dr += summary_number(r, "frames_dropped") > 0;
                ra += summary_number(r, "buffer_races") > 0;
                if (const auto m = fifo_margin_bytes(r))
                    min_margin = min_margin ? std::min(*min_margin, *m) : *m;
            }
            md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", spec.axes[a].name,
                              spec.axes[a].values[v], n, met, ov, dr, ra,
                              fixed(mean_of(spec, records, a, v, frame_time_ms), 3),
                              fixed(min_margin, 0));
        }
    }
    md += "\n";

    // --- Every point
    md += "## Points\n\n| point |";
    for (const GridAxis& a : spec.axes)
        md += " " + a.name + " |";
    md +=
        " exit | frames | frame time mean / max (ms) | budget | FIFO peak / margin (bytes) | "
        "overruns | drops | races | cpu load |\n|---|";
    for (size_t a = 0; a < spec.axes.size(); ++a)
        md += "---|";
    md += "---:|---:|---:|---|---:|---:|---:|---:|---:|\n";
    for (const PointRecord& r : records) {
        if (r.state == PointRecord::State::kNotRun)
            continue;
        md += "| " + r.point.id + " |";
        for (size_t a = 0; a < spec.axes.size(); ++a)
            md += " " + spec.axes[a].values[r.point.levels[a]] + " |";
        if (!completed(r)) {
            md += fmt::format(" {} | - | - | - | - | - | - | - | - |\n", r.exit_code);
            continue;
        }
        md += fmt::format(
            " {} | {} | {} / {} | {} | {} / {} | {:.0f} | {:.0f} | {:.0f} | {} |\n", r.exit_code,
            summary_number(r, "frames"), fixed(number_at(r.summary, "frame_time_ms.mean"), 3),
            fixed(frame_time_ms(r), 3), meets_budget(r) ? "met" : "MISSED",
            fixed(fifo_peak_bytes(r), 0), fixed(fifo_margin_bytes(r), 0),
            summary_number(r, "fifo_overruns"), summary_number(r, "frames_dropped"),
            summary_number(r, "buffer_races"), fixed(number_at(r.summary, "cpu_load"), 3));
    }
    md += "\n";
    if (failed > 0) {
        md += "## Points that ended without a report\n\n";
        for (const PointRecord& r : records) {
            if (r.state == PointRecord::State::kFailed)
                md += fmt::format("- {}: exit {}: {}\n", point_label(spec, r), r.exit_code,
                                  r.error.empty() ? "(no message)" : r.error);
        }
        md += "\n";
    }
    if (!plots.empty()) {
        md += "## Plots\n\n";
        for (const std::string& p : plots)
            md += "![" + p + "](" + p + ")\n";
        md += "\n";
    }
    md +=
        "Files: results.csv (one row per point: every KPI and every parameter), "
        "points/<id>/ (each run's outputs), host.csv (host timings, the only columns that "
        "differ between two sweeps of the same inputs).\n";
    std::string left_out;
    for (const auto& [set, what] :
         {std::pair{"run.trace=false", "traces"}, std::pair{"run.figures=false", "figures"}}) {
        if (std::find(spec.sets.begin(), spec.sets.end(), set) != spec.sets.end())
            left_out += fmt::format("{}{} ({})", left_out.empty() ? "" : " or ", what, set);
    }
    if (!left_out.empty()) {
        md += fmt::format(
            "\nThe points wrote no {}; to look inside one, run it alone: `dm642tb run {} --set "
            "NAME=VALUE... --out DIR` with the point's levels from the table above and the "
            "sweep's other --set values.\n",
            left_out, spec.scenario_path);
    }
    return md;
}

namespace {

// gnuplot reads the script with the plots folder as its working directory; outputs go to
// *.svg.tmp and are renamed only after gnuplot succeeded.
bool run_gnuplot(const fs::path& plots_dir, const std::string& script) {
    const std::string dir = plots_dir.string();
    const pid_t pid = fork();
    if (pid < 0)
        return false;
    if (pid == 0) {
        if (chdir(dir.c_str()) != 0)
            _exit(126);
        const int null_fd = open("/dev/null", O_RDWR);
        if (null_fd >= 0) {
            dup2(null_fd, 0);
            dup2(null_fd, 1);
        }
        execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR)
            return false;
    }
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string gp_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("''") : std::string(1, c);
    return q + "'";
}

}  // namespace

std::vector<std::string> write_plots(const fs::path& dir, const SweepSpec& spec,
                                     const std::vector<PointRecord>& records) {
    const fs::path plots_dir = dir / "plots";
    make_directories(plots_dir.string());
    struct Plot {
        std::string file, title, ylabel, line_title;
        std::function<std::optional<double>(const PointRecord&)> value, line;
    };
    const std::vector<Plot> kinds = {
        {"frame_time", "frame time (worst ranging of a run)", "ms", "budget (budget.frame_ms)",
         frame_time_ms, budget_ms},
        {"fifo_peak", "FIFO peak fill (max_fifo_fill_bytes)", "bytes",
         "Y FIFO capacity (vp.fifo_bytes / 2)", fifo_peak_bytes, fifo_capacity_bytes}};
    std::string script;
    std::vector<std::string> outputs;
    size_t block = 0;
    for (size_t a = 0; a < spec.axes.size(); ++a) {
        const GridAxis& axis = spec.axes[a];
        for (const Plot& k : kinds) {
            std::string points_block, levels_block;
            for (const PointRecord& r : records) {
                if (!completed(r))
                    continue;
                for (size_t v = 0; v < axis.values.size(); ++v) {
                    if (!in_group(spec, r, a, v))
                        continue;
                    if (const auto y = k.value(r))
                        points_block += fmt::format("{}\t{}\n", v, *y);
                }
            }
            for (size_t v = 0; v < axis.values.size(); ++v) {
                const auto m = mean_of(spec, records, a, v, k.value);
                const auto line = mean_of(spec, records, a, v, k.line);
                levels_block += fmt::format("{}\t\"{}\"\t{}\t{}\n", v, axis.values[v],
                                            m ? fmt::format("{}", *m) : "NaN",
                                            line ? fmt::format("{}", *line) : "NaN");
            }
            if (points_block.empty())
                continue;
            const std::string name = k.file + "-" + axis.name + ".svg";
            const std::string pts = fmt::format("$p{}", block);
            const std::string lvl = fmt::format("$l{}", block++);
            script += pts + " << EOD\n" + points_block + "EOD\n";
            script += lvl + " << EOD\n" + levels_block + "EOD\n";
            script += "set output " + gp_quote(name + ".tmp") + "\n";
            script += "set title " + gp_quote(k.title + " against " + axis.name) + " noenhanced\n";
            script += "set xlabel " + gp_quote(axis.name) + " noenhanced\n";
            script += "set ylabel " + gp_quote(k.ylabel) + "\n";
            script += fmt::format("set xrange [-0.5:{}]\n", axis.values.size() - 0.5);
            script += "plot " + pts + " using 1:2 with points pt 7 ps 0.6 lc rgb '#7f7f7f' " +
                      "title 'points', " + lvl +
                      " using 1:3:xtic(2) with linespoints lw 2 pt 5 lc rgb '#1f77b4' " +
                      "title 'mean per level', " + lvl +
                      " using 1:4 with lines dt 2 lw 2 lc rgb '#d62728' title " +
                      gp_quote(k.line_title) + "\n";
            outputs.push_back(name);
        }
    }
    if (outputs.empty())
        return {};
    const std::string header =
        "# Written by dm642tb sweep; `gnuplot plots.gp` in this folder redraws the plots.\n"
        "set terminal svg size 760,440 font 'sans,11' noenhanced\n"
        "set key outside right top\nset grid\nset yrange [0:*]\n";
    write_text_atomic((plots_dir / "plots.gp").string(), header + script);
    const bool ok = run_gnuplot(plots_dir, "plots.gp");
    std::vector<std::string> written;
    for (const std::string& name : outputs) {
        const fs::path tmp = plots_dir / (name + ".tmp");
        std::error_code ec;
        if (ok && fs::exists(tmp)) {
            fs::rename(tmp, plots_dir / name, ec);
            if (!ec)
                written.push_back("plots/" + name);
        } else {
            fs::remove(tmp, ec);
        }
    }
    if (!ok)
        std::cerr << "dm642tb: warning: gnuplot failed or is missing (tb/scripts/setup.sh "
                     "installs gnuplot-nox); no plots written\n";
    return written;
}

void write_sweep_outputs(const fs::path& dir, const SweepSpec& spec,
                         const std::vector<PointRecord>& records, const SweepStatus& status) {
    write_text_atomic((dir / "results.csv").string(), make_results_csv(spec, records));
    write_text_atomic((dir / "host.csv").string(), make_host_csv(records));
    const std::vector<std::string> plots = write_plots(dir, spec, records);
    write_text_atomic((dir / "summary.md").string(), make_summary_md(spec, records, status, plots));
}

}  // namespace dm642
