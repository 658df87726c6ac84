// The strict parameter layer: every tunable of the platform, the firmware and the algorithm
// has one declared name (DESIGN.md 5.2), a type, a unit, a default, a range and a source.
// Values come from defaults, then scenario/config YAML, then --set k=v; an unknown name is an
// error that suggests the nearest valid one. There is no CCI package in Debian, so this is
// the project's own, deliberately small, broker.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

namespace YAML {
class Node;
}

namespace dm642 {

enum class ParamType { kInt, kDouble, kBool, kChoice };

struct ParamSpec {
    std::string name;  // dotted, e.g. "emif.clock_mhz"
    ParamType type;
    std::string default_value;  // in the same text form a user would write
    std::string unit;           // "MHz", "cycles", "bytes", "" for none
    double min = 0;             // inclusive bounds for numbers (ignored for bool/choice)
    double max = 0;
    std::vector<std::string> choices;  // allowed values for kChoice (and for ints listed here)
    std::string description;
    std::string source;  // "dm642-facts.md S6 ...", "paper 4.1", or "assumption: ..."
};

class ParamSchema {
public:
    void add(ParamSpec spec);  // throws std::logic_error on a duplicate name or bad default
    const ParamSpec* find(const std::string& name) const;
    const std::vector<ParamSpec>& specs() const { return specs_; }
    // The valid name closest to `name` (edit distance), for "did you mean" messages.
    std::string nearest(const std::string& name) const;

private:
    std::vector<ParamSpec> specs_;
    std::map<std::string, size_t> index_;
};

// All parameters of the testbench; models, firmware and algorithm read their values here.
const ParamSchema& platform_param_schema();

using ParamValue = std::variant<int64_t, double, bool, std::string>;

class Config {
public:
    explicit Config(const ParamSchema& schema = platform_param_schema());

    // Flattens nested maps into dotted names. `where` names the file for error messages.
    // Throws InputError naming file:line:column and the field.
    void load_yaml(const YAML::Node& node, const std::string& where,
                   const std::string& prefix = "");
    // "name=value"; `origin` is "--set" or a file name, for messages.
    void set_assignment(const std::string& assignment, const std::string& origin = "--set");
    void set(const std::string& name, const std::string& value, const std::string& origin);

    int64_t get_int(const std::string& name) const;
    double get_double(const std::string& name) const;  // ints are widened
    bool get_bool(const std::string& name) const;
    std::string get_string(const std::string& name) const;  // choices, or any value as text
    bool is_default(const std::string& name) const;

    // Every parameter's value, typed, as a flat {"name": value} object (report.json config).
    nlohmann::json to_json() const;
    const ParamSchema& schema() const { return schema_; }

private:
    const ParamSpec& spec_or_throw(const std::string& name, const std::string& origin) const;
    ParamValue parse(const ParamSpec& spec, const std::string& text,
                     const std::string& origin) const;
    const ParamValue& value(const std::string& name) const;

    const ParamSchema& schema_;
    std::map<std::string, ParamValue> values_;
    std::map<std::string, bool> overridden_;
};

}  // namespace dm642
