#include "tb/sweep/sweep_design.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <set>

#include "kernels/errors.h"

namespace dm642 {

namespace {

std::string trim(const std::string& s) {
    const auto first = s.find_first_not_of(" \t\r\n");
    if (first == std::string::npos)
        return "";
    const auto last = s.find_last_not_of(" \t\r\n");
    return s.substr(first, last - first + 1);
}

std::vector<std::string> split(const std::string& text, char sep) {
    std::vector<std::string> parts;
    size_t start = 0;
    while (true) {
        const size_t end = text.find(sep, start);
        parts.push_back(trim(text.substr(start, end - start)));
        if (end == std::string::npos)
            return parts;
        start = end + 1;
    }
}

// Strict decimal size_t: no sign, no spaces, no trailing text, no overflow.
bool parse_count(const std::string& text, size_t& out) {
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
        return false;
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
    if (errno != 0 || *end != '\0')
        return false;
    out = static_cast<size_t>(v);
    return true;
}

std::string name_of_assignment(const std::string& assignment) {
    return trim(assignment.substr(0, assignment.find('=')));
}

}  // namespace

GridAxis parse_grid(const std::string& text, const ParamSchema& schema) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || trim(text.substr(0, eq)).empty())
        throw_input_error("--grid", text, "expected NAME=V1,V2,...");
    GridAxis axis;
    axis.name = trim(text.substr(0, eq));
    if (schema.find(axis.name) == nullptr)
        throw_input_error("--grid", axis.name,
                          "unknown parameter; did you mean '" + schema.nearest(axis.name) + "'?");
    // Levels are compared by the value they parse to, so 600 and 600.0 are one level.
    Config probe(schema);
    std::set<std::string> seen;
    for (const std::string& value : split(text.substr(eq + 1), ',')) {
        if (value.empty())
            throw_input_error("--grid", axis.name,
                              "empty level in '" + text.substr(eq + 1) + "' (expected V1,V2,...)");
        probe.set(axis.name, value, "--grid");
        const std::string canonical = probe.to_json()[axis.name].dump();
        if (!seen.insert(canonical).second)
            throw_input_error("--grid", axis.name, "level '" + value + "' is given twice");
        axis.values.push_back(value);
    }
    return axis;
}

Shard parse_shard(const std::string& text) {
    const auto slash = text.find('/');
    Shard shard;
    if (slash == std::string::npos || !parse_count(text.substr(0, slash), shard.index) ||
        !parse_count(text.substr(slash + 1), shard.count) || shard.count == 0 || shard.index == 0 ||
        shard.index > shard.count || shard.count > kMaxSweepPoints) {
        throw_input_error("--shard", text, "expected I/N with 1 <= I <= N (e.g. 2/4)");
    }
    return shard;
}

SweepDesign parse_design(const std::string& text) {
    if (text == "full")
        return SweepDesign::kFull;
    if (text == "ofat")
        return SweepDesign::kOfat;
    throw_input_error("--design", text, "expected full or ofat");
}

std::string design_name(SweepDesign design) {
    return design == SweepDesign::kFull ? "full" : "ofat";
}

void validate_spec(const SweepSpec& spec, const ParamSchema& schema) {
    if (spec.axes.empty())
        throw_input_error("--grid", "", "at least one --grid NAME=V1,V2,... is needed");
    std::set<std::string> fixed;
    Config probe(schema);
    for (const std::string& assignment : spec.sets) {
        probe.set_assignment(assignment, "--set");
        fixed.insert(name_of_assignment(assignment));
    }
    std::set<std::string> swept;
    size_t points = 1;
    for (const GridAxis& axis : spec.axes) {
        if (!swept.insert(axis.name).second)
            throw_input_error("--grid", axis.name, "parameter is swept twice");
        if (fixed.count(axis.name))
            throw_input_error("--grid", axis.name,
                              "parameter is also fixed with --set; give it in one place");
        if (axis.values.empty())
            throw_input_error("--grid", axis.name, "no levels");
        if (spec.design == SweepDesign::kFull) {
            if (points > kMaxSweepPoints / axis.values.size())
                throw_input_error(
                    "--grid", "",
                    fmt::format("the design has more than {} points", kMaxSweepPoints));
            points *= axis.values.size();
        } else {
            points += axis.values.size() - 1;
            if (points > kMaxSweepPoints)
                throw_input_error(
                    "--grid", "",
                    fmt::format("the design has more than {} points", kMaxSweepPoints));
        }
    }
}

void add_sweep_point_defaults(SweepSpec& spec) {
    for (const char* const assignment :
         {"run.trace=false", "run.figures=false", "run.host_timing=false"}) {
        const std::string name = name_of_assignment(assignment);
        const bool named =
            std::any_of(spec.sets.begin(), spec.sets.end(),
                        [&](const std::string& s) { return name_of_assignment(s) == name; }) ||
            std::any_of(spec.axes.begin(), spec.axes.end(),
                        [&](const GridAxis& axis) { return axis.name == name; });
        if (!named)
            spec.sets.push_back(assignment);
    }
}

std::vector<SweepPoint> generate_points(const SweepSpec& spec) {
    std::vector<std::vector<size_t>> level_sets;
    const size_t axes = spec.axes.size();
    if (spec.design == SweepDesign::kFull) {
        // An odometer: the last axis turns fastest, a carry out of the first one ends it.
        std::vector<size_t> levels(axes, 0);
        bool wrapped = false;
        while (!wrapped) {
            level_sets.push_back(levels);
            wrapped = true;
            for (size_t a = axes; a-- > 0;) {
                if (++levels[a] < spec.axes[a].values.size()) {
                    wrapped = false;
                    break;
                }
                levels[a] = 0;
            }
        }
    } else {
        level_sets.push_back(std::vector<size_t>(axes, 0));
        for (size_t a = 0; a < axes; ++a) {
            for (size_t v = 1; v < spec.axes[a].values.size(); ++v) {
                std::vector<size_t> levels(axes, 0);
                levels[a] = v;
                level_sets.push_back(levels);
            }
        }
    }
    const size_t width = std::max<size_t>(4, std::to_string(level_sets.size() - 1).size());
    std::vector<SweepPoint> points;
    for (size_t i = 0; i < level_sets.size(); ++i) {
        SweepPoint p;
        p.index = i;
        p.id = fmt::format("p{:0{}}", i, width);
        p.levels = level_sets[i];
        p.assignments = spec.sets;
        for (size_t a = 0; a < axes; ++a)
            p.assignments.push_back(spec.axes[a].name + "=" + spec.axes[a].values[p.levels[a]]);
        points.push_back(std::move(p));
    }
    return points;
}

nlohmann::json spec_to_json(const SweepSpec& spec) {
    nlohmann::json axes = nlohmann::json::array();
    for (const GridAxis& a : spec.axes)
        axes.push_back({{"name", a.name}, {"values", a.values}});
    return {{"scenario", spec.scenario_path},
            {"scenario_name", spec.scenario_name},
            {"design", design_name(spec.design)},
            {"axes", axes},
            {"sets", spec.sets}};
}

SweepSpec spec_from_json(const nlohmann::json& json, const std::string& where) {
    auto field = [&](const nlohmann::json& parent, const char* key,
                     nlohmann::json::value_t type) -> const nlohmann::json& {
        if (!parent.is_object() || !parent.contains(key) || parent.at(key).type() != type)
            throw_input_error(where, key, "missing or of the wrong type");
        return parent.at(key);
    };
    using T = nlohmann::json::value_t;
    auto strings = [&](const nlohmann::json& array, const char* key) {
        std::vector<std::string> out;
        for (const auto& v : array) {
            if (!v.is_string())
                throw_input_error(where, key, "expected an array of strings");
            out.push_back(v.get<std::string>());
        }
        return out;
    };
    SweepSpec spec;
    spec.scenario_path = field(json, "scenario", T::string).get<std::string>();
    spec.scenario_name = field(json, "scenario_name", T::string).get<std::string>();
    spec.design = parse_design(field(json, "design", T::string).get<std::string>());
    spec.sets = strings(field(json, "sets", T::array), "sets");
    for (const auto& a : field(json, "axes", T::array)) {
        GridAxis axis;
        axis.name = field(a, "name", T::string).get<std::string>();
        axis.values = strings(field(a, "values", T::array), "axes.values");
        spec.axes.push_back(std::move(axis));
    }
    // The same checks as the command line: a hand-edited manifest gets the same messages.
    try {
        for (GridAxis& axis : spec.axes) {
            std::string text = axis.name + "=";
            for (size_t i = 0; i < axis.values.size(); ++i)
                text += (i ? "," : "") + axis.values[i];
            axis = parse_grid(text);
        }
        validate_spec(spec);
    } catch (const InputError& e) {
        throw_input_error(where, "", e.what());
    }
    return spec;
}

std::string reproduce_command(const SweepSpec& spec) {
    std::string command = "dm642tb sweep " + spec.scenario_path;
    for (const GridAxis& axis : spec.axes) {
        command += " --grid " + axis.name + "=";
        for (size_t i = 0; i < axis.values.size(); ++i)
            command += (i ? "," : "") + axis.values[i];
    }
    for (const std::string& s : spec.sets)
        command += " --set " + s;
    command += " --design " + design_name(spec.design) + " --out DIR";
    return command;
}

}  // namespace dm642
