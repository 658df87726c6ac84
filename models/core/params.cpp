#include "models/core/params.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "kernels/errors.h"
#include "kernels/yaml_reader.h"

namespace dm642 {

namespace {

std::string trim(const std::string& s) {
    const auto first = s.find_first_not_of(" \t\r\n");
    if (first == std::string::npos)
        return "";
    const auto last = s.find_last_not_of(" \t\r\n");
    return s.substr(first, last - first + 1);
}

std::string format_number(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

std::string describe_range(const ParamSpec& spec) {
    if (!spec.choices.empty()) {
        std::string text = "one of ";
        for (size_t i = 0; i < spec.choices.size(); ++i) {
            text += (i ? "|" : "") + spec.choices[i];
        }
        return text;
    }
    const char* kind = spec.type == ParamType::kInt ? "an integer" : "a number";
    return std::string(kind) + " in [" + format_number(spec.min) + ", " + format_number(spec.max) +
           "]" + (spec.unit.empty() ? "" : " " + spec.unit);
}

}  // namespace

void ParamSchema::add(ParamSpec spec) {
    if (index_.count(spec.name))
        throw std::logic_error("duplicate parameter " + spec.name);
    index_[spec.name] = specs_.size();
    specs_.push_back(std::move(spec));
}

const ParamSpec* ParamSchema::find(const std::string& name) const {
    auto it = index_.find(name);
    return it == index_.end() ? nullptr : &specs_[it->second];
}

std::string ParamSchema::nearest(const std::string& name) const {
    std::string best;
    size_t best_distance = SIZE_MAX;
    for (const ParamSpec& spec : specs_) {
        // Matching the last component alone catches "--set window=15" for "algo.window".
        const auto dot = spec.name.rfind('.');
        const std::string leaf = dot == std::string::npos ? spec.name : spec.name.substr(dot + 1);
        const size_t d = std::min(YamlReader::edit_distance(name, spec.name),
                                  YamlReader::edit_distance(name, leaf) + 1);
        if (d < best_distance) {
            best_distance = d;
            best = spec.name;
        }
    }
    return best;
}

Config::Config(const ParamSchema& schema) : schema_(schema) {
    for (const ParamSpec& spec : schema_.specs()) {
        values_[spec.name] = parse(spec, spec.default_value, "default of " + spec.name);
        overridden_[spec.name] = false;
    }
}

const ParamSpec& Config::spec_or_throw(const std::string& name, const std::string& origin) const {
    const ParamSpec* spec = schema_.find(name);
    if (spec == nullptr) {
        throw InputError(input_error_text(
            origin, name, "unknown parameter; did you mean '" + schema_.nearest(name) + "'?"));
    }
    return *spec;
}

ParamValue Config::parse(const ParamSpec& spec, const std::string& raw,
                         const std::string& origin) const {
    const std::string text = trim(raw);
    auto fail = [&](const std::string& expected) -> ParamValue {
        throw InputError(input_error_text(origin, spec.name,
                                          "'" + text + "' is not valid: expected " + expected));
    };
    switch (spec.type) {
        case ParamType::kBool: {
            if (text == "true" || text == "1" || text == "yes" || text == "on")
                return true;
            if (text == "false" || text == "0" || text == "no" || text == "off")
                return false;
            return fail("true or false");
        }
        case ParamType::kChoice: {
            if (std::find(spec.choices.begin(), spec.choices.end(), text) == spec.choices.end()) {
                return fail(describe_range(spec));
            }
            return text;
        }
        case ParamType::kInt: {
            if (text.empty())
                return fail(describe_range(spec));
            char* end = nullptr;
            errno = 0;
            const long long v = std::strtoll(text.c_str(), &end, 0);
            if (errno != 0 || end == text.c_str() || *end != '\0')
                return fail(describe_range(spec));
            if (!spec.choices.empty()) {
                if (std::find(spec.choices.begin(), spec.choices.end(), std::to_string(v)) ==
                    spec.choices.end()) {
                    return fail(describe_range(spec));
                }
            } else if (static_cast<double>(v) < spec.min || static_cast<double>(v) > spec.max) {
                return fail(describe_range(spec));
            }
            return static_cast<int64_t>(v);
        }
        case ParamType::kDouble: {
            if (text.empty())
                return fail(describe_range(spec));
            char* end = nullptr;
            errno = 0;
            const double v = std::strtod(text.c_str(), &end);
            if (errno != 0 || end == text.c_str() || *end != '\0' || !std::isfinite(v) ||
                v < spec.min || v > spec.max) {
                return fail(describe_range(spec));
            }
            return v;
        }
    }
    return fail("a value");
}

void Config::set(const std::string& name, const std::string& value, const std::string& origin) {
    const ParamSpec& spec = spec_or_throw(name, origin);
    values_[name] = parse(spec, value, origin);
    overridden_[name] = true;
}

void Config::set_assignment(const std::string& assignment, const std::string& origin) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) {
        throw InputError(input_error_text(origin, assignment, "expected NAME=VALUE"));
    }
    set(trim(assignment.substr(0, eq)), assignment.substr(eq + 1), origin);
}

void Config::load_yaml(const YAML::Node& node, const std::string& where,
                       const std::string& prefix) {
    auto location = [&](const YAML::Node& n) {
        const YAML::Mark mark = n.Mark();
        if (mark.line < 0)
            return where;
        return where + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
    };
    if (!node.IsMap()) {
        throw InputError(input_error_text(location(node), prefix.empty() ? "(top)" : prefix,
                                          "expected a mapping of parameter names"));
    }
    for (const auto& entry : node) {
        const std::string key = entry.first.as<std::string>();
        const std::string name = prefix.empty() ? key : prefix + "." + key;
        const YAML::Node& value = entry.second;
        if (value.IsMap()) {
            load_yaml(value, where, name);
        } else if (value.IsScalar()) {
            spec_or_throw(name, location(entry.first));
            set(name, value.Scalar(), location(value));
        } else {
            throw InputError(input_error_text(location(value), name, "expected a single value"));
        }
    }
}

const ParamValue& Config::value(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end())
        throw std::logic_error("parameter not declared: " + name);
    return it->second;
}

int64_t Config::get_int(const std::string& name) const {
    const ParamValue& v = value(name);
    if (auto p = std::get_if<int64_t>(&v))
        return *p;
    throw std::logic_error("parameter is not an integer: " + name);
}

double Config::get_double(const std::string& name) const {
    const ParamValue& v = value(name);
    if (auto p = std::get_if<double>(&v))
        return *p;
    if (auto p = std::get_if<int64_t>(&v))
        return static_cast<double>(*p);
    throw std::logic_error("parameter is not a number: " + name);
}

bool Config::get_bool(const std::string& name) const {
    const ParamValue& v = value(name);
    if (auto p = std::get_if<bool>(&v))
        return *p;
    throw std::logic_error("parameter is not a boolean: " + name);
}

std::string Config::get_string(const std::string& name) const {
    const ParamValue& v = value(name);
    if (auto p = std::get_if<std::string>(&v))
        return *p;
    if (auto p = std::get_if<int64_t>(&v))
        return std::to_string(*p);
    if (auto p = std::get_if<bool>(&v))
        return *p ? "true" : "false";
    return format_number(std::get<double>(v));
}

bool Config::is_default(const std::string& name) const {
    auto it = overridden_.find(name);
    return it == overridden_.end() || !it->second;
}

nlohmann::json Config::to_json() const {
    nlohmann::json out = nlohmann::json::object();
    for (const ParamSpec& spec : schema_.specs()) {
        std::visit([&](const auto& v) { out[spec.name] = v; }, value(spec.name));
    }
    return out;
}

}  // namespace dm642
