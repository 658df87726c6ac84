// Strict reading of YAML documents with errors a user can act on: every failure is an
// InputError "FILE:LINE:COL: FIELD: what was expected" (1-based, as editors count). Shared by
// the calibration loader and the scenario loader so both word their errors alike.
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

namespace dm642 {

// "file:line:col" of a node, or just "file" when the node has no mark.
std::string yaml_where(const std::string& file, const YAML::Node& node);

// Parses a whole document; a syntax error becomes one printable line naming file:line:col.
YAML::Node parse_yaml_document(const std::string& text, const std::string& file);

class YamlReader {
public:
    explicit YamlReader(std::string file) : file_(std::move(file)) {}

    const std::string& file() const { return file_; }

    [[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                           const std::string& what) const;

    void require_map(const YAML::Node& node, const std::string& field) const;

    // Strict: a misspelt key would otherwise silently fall back to a default. Lists every
    // allowed key.
    void check_keys(const YAML::Node& map, const std::string& field,
                    const std::set<std::string>& allowed) const;
    // The same, but names the nearest allowed key ("did you mean"), for long key sets.
    void check_keys_suggest(const YAML::Node& map, const std::string& field,
                            const std::set<std::string>& allowed) const;

    YAML::Node required(const YAML::Node& map, const std::string& parent,
                        const std::string& key) const;

    double number(const YAML::Node& node, const std::string& field) const;
    double positive(const YAML::Node& node, const std::string& field) const;
    // A number in [min, max], with the range and unit in the message.
    double number_in(const YAML::Node& node, const std::string& field, double min, double max,
                     const std::string& unit = "") const;
    int positive_int(const YAML::Node& node, const std::string& field) const;
    // An integer (no fraction, no exponent) in [min, max].
    long long integer_in(const YAML::Node& node, const std::string& field, long long min,
                         long long max) const;
    bool boolean(const YAML::Node& node, const std::string& field) const;
    // A non-empty scalar.
    std::string text(const YAML::Node& node, const std::string& field) const;
    // A scalar that is one of `choices`.
    std::string choice(const YAML::Node& node, const std::string& field,
                       const std::vector<std::string>& choices) const;

    // A flat list of n numbers, or (rows x cols = n) as a list of rows.
    std::vector<double> numbers(const YAML::Node& node, const std::string& field, size_t rows,
                                size_t cols) const;

    static std::string join(const std::string& parent, const std::string& key) {
        return parent.empty() ? key : parent + "." + key;
    }

    // Levenshtein distance, for suggestions.
    static size_t edit_distance(const std::string& a, const std::string& b);

private:
    std::string file_;
};

}  // namespace dm642
