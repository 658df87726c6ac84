// Structural checks of the run's timeline.json (Chrome trace event format) and waves.vcd,
// shared by the writers' unit tests (hand-made data) and the system test (a real run). Each
// returns the problems found, one line each, so a test prints what is wrong; empty = valid.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace dm642::testing {

// Every event has ph/ts/pid/tid; X events have dur >= 0 and, per (pid, tid), either follow
// or nest inside each other (no partial overlap); every X/i track is named by a thread_name;
// counters ("C") are >= 0 and <= the capacity of the FIFO their name starts with
// ("VP0 Y fill" -> capacities["VP0 Y"]), and every counter has a known capacity.
inline std::vector<std::string> check_timeline(const nlohmann::json& j,
                                               const std::map<std::string, double>& capacities) {
    std::vector<std::string> errors;
    if (!j.is_object() || !j.contains("traceEvents") || !j["traceEvents"].is_array())
        return {"no traceEvents array"};
    struct Interval {
        double begin, end;
        size_t index;
    };
    std::map<std::pair<int64_t, int64_t>, std::vector<Interval>> tracks;
    std::set<std::pair<int64_t, int64_t>> named, used;
    const nlohmann::json& events = j["traceEvents"];
    for (size_t i = 0; i < events.size(); ++i) {
        const nlohmann::json& e = events[i];
        const std::string where = "event " + std::to_string(i);
        if (!e.contains("ph") || !e["ph"].is_string() || !e.contains("ts") ||
            !e["ts"].is_number() || !e.contains("pid") || !e["pid"].is_number_integer() ||
            !e.contains("tid") || !e["tid"].is_number_integer()) {
            errors.push_back(where + ": missing ph/ts/pid/tid");
            continue;
        }
        const std::string ph = e["ph"];
        const auto key = std::make_pair(e["pid"].get<int64_t>(), e["tid"].get<int64_t>());
        const double ts = e["ts"].get<double>();
        if (ts < 0)
            errors.push_back(where + ": negative ts");
        if (ph == "M") {
            if (e.value("name", "") == "thread_name")
                named.insert(key);
        } else if (ph == "X") {
            if (!e.contains("dur") || !e["dur"].is_number() || e["dur"].get<double>() < 0) {
                errors.push_back(where + ": X without a dur >= 0");
                continue;
            }
            tracks[key].push_back({ts, ts + e["dur"].get<double>(), i});
            used.insert(key);
        } else if (ph == "i") {
            used.insert(key);
        } else if (ph == "C") {
            const std::string name = e.value("name", "");
            const size_t cut = name.rfind(" fill");
            const auto cap = capacities.find(name.substr(0, cut));
            if (cut == std::string::npos || cap == capacities.end()) {
                errors.push_back(where + ": counter " + name + " has no known capacity");
                continue;
            }
            if (!e.contains("args") || !e["args"].is_object() || e["args"].empty()) {
                errors.push_back(where + ": counter without args");
                continue;
            }
            for (const auto& [k, v] : e["args"].items()) {
                if (!v.is_number() || v.get<double>() < 0 || v.get<double>() > cap->second)
                    errors.push_back(where + ": counter " + name + "." + k + " = " + v.dump() +
                                     " outside 0.." + std::to_string(cap->second));
            }
        } else {
            errors.push_back(where + ": unexpected ph " + ph);
        }
    }
    for (const auto& key : used) {
        if (named.count(key) == 0)
            errors.push_back("track tid " + std::to_string(key.second) + " has no thread_name");
    }
    // Timestamps are printed to 1 ps (1e-6 us); compare with that slack.
    constexpr double kEps = 5e-7;
    for (auto& [key, spans] : tracks) {
        std::stable_sort(spans.begin(), spans.end(), [](const Interval& a, const Interval& b) {
            return a.begin < b.begin || (a.begin == b.begin && a.end > b.end);
        });
        std::vector<Interval> open;
        for (const Interval& s : spans) {
            while (!open.empty() && open.back().end <= s.begin + kEps)
                open.pop_back();
            if (!open.empty() && s.end > open.back().end + kEps) {
                errors.push_back("tid " + std::to_string(key.second) + ": event " +
                                 std::to_string(s.index) + " overlaps event " +
                                 std::to_string(open.back().index) + " without nesting");
            }
            open.push_back(s);
        }
    }
    return errors;
}

struct VcdSummary {
    std::string timescale;
    std::map<std::string, std::string> names;  // id -> scope.name
    std::map<std::string, unsigned> widths;    // id -> width
    std::map<std::string, std::string> types;  // id -> wire / event / ...
    std::map<std::string, size_t> changes;     // id -> value changes after $dumpvars
    std::map<std::string, std::string> last;   // id -> last value written ("0", "1", bits)
    uint64_t last_time = 0;
    size_t times = 0;
    std::vector<std::string> errors;
};

// Header ($timescale, $scope/$var/$upscope, $enddefinitions), unique $var ids, then #times
// strictly increasing and every value change naming a declared id with a value that fits.
inline VcdSummary check_vcd(const std::string& text) {
    VcdSummary s;
    std::istringstream in(text);
    std::vector<std::string> tokens;
    for (std::string t; in >> t;)
        tokens.push_back(t);
    size_t i = 0;
    std::vector<std::string> scopes;
    bool defs_done = false;
    auto read_until_end = [&](std::vector<std::string>& out) {
        for (++i; i < tokens.size() && tokens[i] != "$end"; ++i)
            out.push_back(tokens[i]);
        if (i >= tokens.size())
            s.errors.push_back("unterminated section");
        ++i;
    };
    while (i < tokens.size() && !defs_done) {
        const std::string t = tokens[i];
        std::vector<std::string> body;
        if (t == "$enddefinitions") {
            read_until_end(body);
            defs_done = true;
        } else if (t == "$timescale") {
            read_until_end(body);
            for (const auto& b : body)
                s.timescale += b;
        } else if (t == "$scope") {
            read_until_end(body);
            if (body.size() != 2)
                s.errors.push_back("bad $scope");
            else
                scopes.push_back(body[1]);
        } else if (t == "$upscope") {
            read_until_end(body);
            if (scopes.empty())
                s.errors.push_back("$upscope without $scope");
            else
                scopes.pop_back();
        } else if (t == "$var") {
            read_until_end(body);
            if (body.size() != 4) {
                s.errors.push_back("bad $var");
                continue;
            }
            const std::string& id = body[2];
            if (s.names.count(id) != 0)
                s.errors.push_back("duplicate $var id " + id);
            if (scopes.empty())
                s.errors.push_back("$var outside a scope: " + body[3]);
            std::string path;
            for (const auto& sc : scopes)
                path += sc + ".";
            s.names[id] = path + body[3];
            s.widths[id] = static_cast<unsigned>(std::stoul(body[1]));
            s.types[id] = body[0];
        } else if (t == "$version" || t == "$comment" || t == "$date") {
            read_until_end(body);
        } else {
            s.errors.push_back("unexpected token in the header: " + t);
            ++i;
        }
    }
    if (!defs_done)
        s.errors.push_back("no $enddefinitions");
    if (s.timescale.empty())
        s.errors.push_back("no $timescale");
    if (!scopes.empty())
        s.errors.push_back("unclosed $scope");
    bool in_dumpvars = false;
    bool have_time = false;
    auto change = [&](const std::string& id, const std::string& value) {
        if (s.names.count(id) == 0) {
            s.errors.push_back("value change of undeclared id " + id);
            return;
        }
        if (!have_time)
            s.errors.push_back("value change before the first #time");
        if (value.size() > s.widths[id])
            s.errors.push_back("value " + value + " wider than " + s.names[id]);
        if (!in_dumpvars)
            ++s.changes[id];
        s.last[id] = value;
    };
    for (; i < tokens.size(); ++i) {
        const std::string& t = tokens[i];
        if (t == "$dumpvars") {
            in_dumpvars = true;
        } else if (t == "$end") {
            in_dumpvars = false;
        } else if (t[0] == '#') {
            const uint64_t time = std::stoull(t.substr(1));
            if (have_time && time <= s.last_time)
                s.errors.push_back("time " + t + " not after #" + std::to_string(s.last_time));
            s.last_time = time;
            have_time = true;
            ++s.times;
        } else if (t[0] == 'b' || t[0] == 'B') {
            const std::string bits = t.substr(1);
            if (bits.empty() || bits.find_first_not_of("01xzXZ") != std::string::npos)
                s.errors.push_back("bad vector value " + t);
            if (i + 1 >= tokens.size()) {
                s.errors.push_back("vector value without an id");
                break;
            }
            change(tokens[++i], bits);
        } else if (std::string("01xzXZ").find(t[0]) != std::string::npos && t.size() > 1) {
            change(t.substr(1), t.substr(0, 1));
        } else {
            s.errors.push_back("unexpected token " + t);
        }
    }
    return s;
}

}  // namespace dm642::testing
