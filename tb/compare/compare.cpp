#include "tb/compare/compare.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>

#include "kernels/errors.h"
#include "kernels/io.h"

namespace dm642 {

namespace {

using nlohmann::json;

// A worse move smaller than this (in % of the baseline) is floating-point noise, so a figure
// exactly at its tolerance passes on every host.
constexpr double kEpsilonPct = 1e-9;

// The summary KPIs in table order: key, kind, higher is worse.
struct KpiSpec {
    const char* key;
    FigureKind kind;
    bool higher_is_worse;
};
constexpr KpiSpec kKpis[] = {
    {"frame_time_ms.mean", FigureKind::kTime, true},
    {"frame_time_ms.max", FigureKind::kTime, true},
    {"frame_time_ms.p99", FigureKind::kTime, true},
    {"frames", FigureKind::kCount, false},
    {"fifo_overruns", FigureKind::kCount, true},
    {"max_fifo_fill_bytes", FigureKind::kCount, true},
    {"frames_dropped", FigureKind::kCount, true},
    {"buffer_races", FigureKind::kCount, true},
    {"range_error_pct", FigureKind::kAccuracy, true},
    {"cpu_load", FigureKind::kUtilization, true},
    {"emif_utilization", FigureKind::kUtilization, true},
};
constexpr const char* kHostKeys[] = {"wall_s", "sim_s", "sim_to_wall", "peak_rss_mb"};

// --- validation -----------------------------------------------------------------------------

class Validator {
public:
    explicit Validator(const std::string& file) : file_(file) {}

    const json& member(const json& parent, const std::string& parent_path,
                       const std::string& key) const {
        const std::string path = join(parent_path, key);
        if (!parent.is_object())
            fail(parent_path, "expected an object");
        const auto it = parent.find(key);
        if (it == parent.end())
            fail(path, "missing key");
        return *it;
    }
    const json& object(const json& parent, const std::string& parent_path,
                       const std::string& key) const {
        const json& v = member(parent, parent_path, key);
        if (!v.is_object())
            fail(join(parent_path, key), "expected an object, got " + type_of(v));
        return v;
    }
    const json& array(const json& parent, const std::string& parent_path,
                      const std::string& key) const {
        const json& v = member(parent, parent_path, key);
        if (!v.is_array())
            fail(join(parent_path, key), "expected an array, got " + type_of(v));
        return v;
    }
    void number(const json& parent, const std::string& parent_path, const std::string& key,
                bool null_allowed = false) const {
        const json& v = member(parent, parent_path, key);
        if (null_allowed && v.is_null())
            return;
        if (!v.is_number())
            fail(join(parent_path, key),
                 std::string(null_allowed ? "expected a number or null" : "expected a number") +
                     ", got " + type_of(v));
        if (!std::isfinite(v.get<double>()) || v.get<double>() < 0)
            fail(join(parent_path, key), "expected a non-negative number, got " + v.dump());
    }
    void boolean(const json& parent, const std::string& parent_path, const std::string& key) const {
        const json& v = member(parent, parent_path, key);
        if (!v.is_boolean())
            fail(join(parent_path, key), "expected true or false, got " + type_of(v));
    }
    void string(const json& parent, const std::string& parent_path, const std::string& key) const {
        const json& v = member(parent, parent_path, key);
        if (!v.is_string())
            fail(join(parent_path, key), "expected a string, got " + type_of(v));
    }
    [[noreturn]] void fail(const std::string& field, const std::string& what) const {
        throw_input_error(file_, field, what);
    }

    static std::string join(const std::string& a, const std::string& b) {
        return a.empty() ? b : a + "." + b;
    }
    static std::string type_of(const json& v) {
        return v.is_null() ? "null" : std::string(v.type_name()) + " " + abbreviate(v.dump());
    }
    static std::string abbreviate(const std::string& s) {
        return s.size() <= 40 ? s : s.substr(0, 37) + "...";
    }

private:
    std::string file_;
};

void validate(const json& r, const std::string& file) {
    const Validator v(file);
    if (!r.is_object())
        v.fail("", "expected a report.json object, got " + Validator::type_of(r));
    const json& version = v.member(r, "", "schema_version");
    if (!version.is_number_integer())
        v.fail("schema_version", "expected an integer, got " + Validator::type_of(version));
    if (version.get<int64_t>() != kCompareSchemaVersion)
        v.fail("schema_version", fmt::format("is {}, this dm642tb compares version {} reports",
                                             version.get<int64_t>(), kCompareSchemaVersion));
    const json& s = v.object(r, "", "summary");
    const json& ft = v.object(s, "summary", "frame_time_ms");
    for (const char* k : {"mean", "max", "p99"})
        v.number(ft, "summary.frame_time_ms", k, true);
    for (const char* k : {"frames", "fifo_overruns", "frames_dropped", "buffer_races", "cpu_load",
                          "emif_utilization"})
        v.number(s, "summary", k);
    v.number(s, "summary", "max_fifo_fill_bytes", true);  // null at run.fidelity=field
    v.number(s, "summary", "range_error_pct", true);
    const json& frames = v.array(r, "", "frames");
    for (size_t i = 0; i < frames.size(); ++i) {
        const std::string fp = fmt::format("frames[{}]", i);
        const json& kernels = v.array(frames[i], fp, "kernels");
        for (size_t k = 0; k < kernels.size(); ++k) {
            const std::string kp = fmt::format("{}.kernels[{}]", fp, k);
            v.string(kernels[k], kp, "name");
            v.number(kernels[k], kp, "cpu_cycles");
            v.number(kernels[k], kp, "stall_cycles");
        }
    }
    const json& checks = v.array(r, "", "checks");
    for (size_t i = 0; i < checks.size(); ++i) {
        const std::string cp = fmt::format("checks[{}]", i);
        v.string(checks[i], cp, "name");
        v.boolean(checks[i], cp, "pass");
    }
    v.object(r, "", "config");
    const json& scenario = v.object(r, "", "scenario");
    v.string(scenario, "scenario", "name");
    // Baselines carry no host section (tb/scripts/update-baselines.sh strips it); when there is
    // one, it is read, so it must be well formed.
    if (r.contains("host")) {
        const json& host = v.object(r, "", "host");
        for (const char* k : kHostKeys)
            v.number(host, "host", k);
    }
}

// --- comparison -----------------------------------------------------------------------------

std::optional<double> value_at(const json& j, const std::string& dotted) {
    const json* node = &j;
    size_t start = 0;
    while (start <= dotted.size()) {
        const size_t dot = dotted.find('.', start);
        const std::string key =
            dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        const auto it = node->find(key);
        if (it == node->end())
            return std::nullopt;
        node = &*it;
        if (dot == std::string::npos)
            break;
        start = dot + 1;
    }
    if (node->is_null())
        return std::nullopt;
    if (node->is_boolean())
        return node->get<bool>() ? 1.0 : 0.0;
    return node->get<double>();
}

void judge(Figure& f) {
    if (f.kind == FigureKind::kUtilization || f.kind == FigureKind::kHost) {
        f.verdict = Verdict::kNotGated;
        return;
    }
    if (!f.baseline && !f.current) {
        f.verdict = Verdict::kNotAvailable;
        return;
    }
    if (!f.current) {
        // The new run lost a figure the baseline had (no frame ranged, a check gone): that is
        // worse, whatever the figure measures.
        f.verdict = f.kind == FigureKind::kCheck ? Verdict::kNotGated : Verdict::kRegression;
        f.note = "missing in the new report";
        return;
    }
    if (!f.baseline) {
        // A check the baseline did not run that fails now (an interrupted run's "completion",
        // a checker added since) is a failure the baseline did not have.
        const bool failing_check = f.kind == FigureKind::kCheck && *f.current == 0;
        f.verdict = failing_check ? Verdict::kRegression : Verdict::kNotGated;
        f.note = failing_check ? "failing, not in the baseline" : "not in the baseline";
        return;
    }
    const double worse = f.higher_is_worse ? *f.current - *f.baseline : *f.baseline - *f.current;
    if (worse == 0) {
        f.verdict = Verdict::kSame;
        return;
    }
    if (worse < 0) {
        f.verdict = Verdict::kBetter;
        return;
    }
    const double base = std::fabs(*f.baseline);
    const double worse_pct = base > 0 ? worse / base * 100.0 : INFINITY;
    f.verdict = worse_pct <= f.tolerance_pct + kEpsilonPct ? Verdict::kWithinTolerance
                                                           : Verdict::kRegression;
}

// Mean over the frames that ran the kernel, of cpu, stall and their sum, keyed by name in
// firmware order.
struct KernelMeans {
    std::vector<std::string> order;
    std::map<std::string, std::array<double, 3>> sums;
    std::map<std::string, size_t> counts;
    double total_sum = 0;
    size_t frames = 0;

    std::optional<double> mean(const std::string& name, size_t i) const {
        const auto it = sums.find(name);
        if (it == sums.end())
            return std::nullopt;
        return it->second[i] / static_cast<double>(counts.at(name));
    }
    std::optional<double> total() const {
        if (frames == 0)
            return std::nullopt;
        return total_sum / static_cast<double>(frames);
    }
};

KernelMeans kernel_means(const json& report) {
    KernelMeans m;
    for (const json& frame : report["frames"]) {
        ++m.frames;
        for (const json& k : frame["kernels"]) {
            const std::string name = k["name"].get<std::string>();
            const double cpu = k["cpu_cycles"].get<double>();
            const double stall = k["stall_cycles"].get<double>();
            if (!m.sums.count(name)) {
                m.order.push_back(name);
                m.sums[name] = {0, 0, 0};
            }
            m.sums[name][0] += cpu;
            m.sums[name][1] += stall;
            m.sums[name][2] += cpu + stall;
            ++m.counts[name];
            m.total_sum += cpu + stall;
        }
    }
    return m;
}

std::string shown(const json& v) {
    // Numbers by value: 600 and 600.0 are the same parameter value (a baseline that went
    // through jq keeps no ".0"), so they print alike.
    const std::string s = v.is_number() ? fmt::format("{}", v.get<double>()) : v.dump();
    return s.size() <= 60 ? s : s.substr(0, 57) + "...";
}

// Path-valued scenario fields hold the path as the run was given it (relative to the working
// directory, or absolute), so the same trace run from elsewhere must still match: equal when
// one is the other with leading directories removed.
bool same_path(const std::string& a, const std::string& b) {
    if (a == b)
        return true;
    const std::string& longer = a.size() > b.size() ? a : b;
    const std::string& shorter = a.size() > b.size() ? b : a;
    const size_t cut = longer.size() - shorter.size();
    if (cut == 0 || shorter.empty())
        return false;
    return longer.compare(cut, std::string::npos, shorter) == 0 && longer[cut - 1] == '/';
}

bool is_path_key(const std::string& key) {
    // "where" is a fault's "FILE:LINE:COLUMN" in the scenario.
    return key == "path" || key == "file" || key == "left" || key == "right" ||
           key == "calibration" || key == "where";
}

void diff_json(const json& base, const json& cur, const std::string& path, const std::string& key,
               std::vector<ReportDifference>& out) {
    if (base.is_object() && cur.is_object()) {
        for (auto it = base.begin(); it != base.end(); ++it) {
            const std::string p = path + "." + it.key();
            if (!cur.contains(it.key()))
                out.push_back({p, shown(it.value()), "(missing)"});
            else
                diff_json(it.value(), cur[it.key()], p, it.key(), out);
        }
        for (auto it = cur.begin(); it != cur.end(); ++it) {
            if (!base.contains(it.key()))
                out.push_back({path + "." + it.key(), "(missing)", shown(it.value())});
        }
        return;
    }
    if (base.is_array() && cur.is_array() && base.size() == cur.size()) {
        for (size_t i = 0; i < base.size(); ++i)
            diff_json(base[i], cur[i], fmt::format("{}[{}]", path, i), key, out);
        return;
    }
    if (is_path_key(key) && base.is_string() && cur.is_string() &&
        same_path(base.get<std::string>(), cur.get<std::string>()))
        return;
    if (base != cur)
        out.push_back({path, shown(base), shown(cur)});
}

}  // namespace

std::optional<double> Figure::delta_pct() const {
    if (!baseline || !current)
        return std::nullopt;
    if (*baseline == 0)
        return *current == 0 ? std::optional<double>(0.0) : std::nullopt;
    return (*current - *baseline) / std::fabs(*baseline) * 100.0;
}

size_t Comparison::regressions() const {
    size_t n = 0;
    for (const Figure& f : figures)
        n += f.verdict == Verdict::kRegression;
    return n;
}

size_t Comparison::improvements() const {
    size_t n = 0;
    for (const Figure& f : figures)
        n += f.verdict == Verdict::kBetter;
    return n;
}

size_t Comparison::gated() const {
    size_t n = 0;
    for (const Figure& f : figures)
        n += f.kind != FigureKind::kUtilization && f.kind != FigureKind::kHost;
    return n;
}

const char* verdict_name(Verdict v) {
    switch (v) {
        case Verdict::kSame:
            return "same";
        case Verdict::kBetter:
            return "better";
        case Verdict::kWithinTolerance:
            return "worse, within tolerance";
        case Verdict::kRegression:
            return "REGRESSION";
        case Verdict::kNotGated:
            return "not gated";
        case Verdict::kNotAvailable:
            return "n/a";
    }
    return "?";
}

nlohmann::json parse_report(const std::string& text, const std::string& file) {
    json r;
    try {
        r = json::parse(text);
    } catch (const json::parse_error& e) {
        // nlohmann's message starts with "[json.exception.parse_error.101] "; the rest says
        // where (line, column) and what.
        std::string what = e.what();
        const size_t close = what.find("] ");
        if (close != std::string::npos)
            what = what.substr(close + 2);
        throw_input_error(file, "", "not valid JSON: " + what);
    }
    validate(r, file);
    return r;
}

nlohmann::json load_report(const std::string& path, std::string* resolved_path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const std::string file =
        fs::is_directory(path, ec) ? (fs::path(path) / "report.json").string() : path;
    if (resolved_path)
        *resolved_path = file;
    return parse_report(read_text_file(file), file);
}

Comparison compare_reports(const nlohmann::json& current, const std::string& current_file,
                           const nlohmann::json& baseline, const std::string& baseline_file,
                           const CompareOptions& options) {
    if (!std::isfinite(options.tolerance_pct) || options.tolerance_pct < 0)
        throw_input_error(
            "", "--tolerance",
            fmt::format("expected a non-negative number of %, got {}", options.tolerance_pct));
    Comparison c;
    c.current_file = current_file;
    c.baseline_file = baseline_file;
    c.tolerance_pct = options.tolerance_pct;
    const std::string name = current["scenario"]["name"].get<std::string>();
    const std::string base_name = baseline["scenario"]["name"].get<std::string>();
    if (name != base_name)
        throw_input_error(current_file, "scenario.name",
                          fmt::format("\"{}\", but {} is a report of \"{}\": reports of different "
                                      "scenarios do not compare",
                                      name, baseline_file, base_name));
    c.scenario = name;

    diff_json(baseline["config"], current["config"], "config", "", c.differences);
    diff_json(baseline["scenario"], current["scenario"], "scenario", "", c.differences);
    if (options.strict_config && !c.differences.empty()) {
        const ReportDifference& d = c.differences.front();
        throw_input_error(
            current_file, d.field,
            fmt::format("{} here, {} in {} (--strict-config; {} difference(s) in all)", d.current,
                        d.baseline, baseline_file, c.differences.size()));
    }

    auto add = [&](const std::string& group, const std::string& fig_name, FigureKind kind,
                   bool higher_is_worse, std::optional<double> base, std::optional<double> cur) {
        Figure f;
        f.group = group;
        f.name = fig_name;
        f.kind = kind;
        f.higher_is_worse = higher_is_worse;
        f.baseline = base;
        f.current = cur;
        f.tolerance_pct =
            kind == FigureKind::kCount || kind == FigureKind::kCheck ? 0.0 : options.tolerance_pct;
        judge(f);
        c.figures.push_back(f);
    };

    for (const KpiSpec& k : kKpis)
        add("kpi", k.key, k.kind, k.higher_is_worse, value_at(baseline["summary"], k.key),
            value_at(current["summary"], k.key));

    // Checks: pass is 1, fail 0, so pass -> fail is the worse direction with no tolerance.
    std::vector<std::string> check_order;
    std::map<std::string, bool> base_checks, cur_checks;
    for (const json& ch : baseline["checks"]) {
        const std::string n = ch["name"].get<std::string>();
        check_order.push_back(n);
        base_checks[n] = ch["pass"].get<bool>();
    }
    for (const json& ch : current["checks"]) {
        const std::string n = ch["name"].get<std::string>();
        if (!base_checks.count(n))
            check_order.push_back(n);
        cur_checks[n] = ch["pass"].get<bool>();
    }
    for (const std::string& n : check_order) {
        auto get = [&](const std::map<std::string, bool>& m) -> std::optional<double> {
            const auto it = m.find(n);
            return it == m.end() ? std::nullopt : std::optional<double>(it->second ? 1 : 0);
        };
        add("check", n, FigureKind::kCheck, false, get(base_checks), get(cur_checks));
    }

    const KernelMeans bk = kernel_means(baseline);
    const KernelMeans ck = kernel_means(current);
    std::vector<std::string> kernels = bk.order;
    for (const std::string& k : ck.order) {
        if (!bk.sums.count(k))
            kernels.push_back(k);
    }
    for (const std::string& k : kernels) {
        add("kernel", k + ".cpu_cycles", FigureKind::kCycles, true, bk.mean(k, 0), ck.mean(k, 0));
        add("kernel", k + ".stall_cycles", FigureKind::kCycles, true, bk.mean(k, 1), ck.mean(k, 1));
    }
    add("kernel", "all kernels.total_cycles", FigureKind::kCycles, true, bk.total(), ck.total());

    for (const char* k : kHostKeys) {
        auto host = [&](const json& r) -> std::optional<double> {
            return r.contains("host") ? value_at(r["host"], k) : std::nullopt;
        };
        add("host", k, FigureKind::kHost, false, host(baseline), host(current));
    }
    return c;
}

}  // namespace dm642
