#include "kernels/yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "kernels/errors.h"

namespace dm642 {

namespace {

std::string format_number(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

}  // namespace

std::string yaml_where(const std::string& file, const YAML::Node& node) {
    const YAML::Mark mark = node.Mark();
    if (mark.line < 0)
        return file;
    return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

YAML::Node parse_yaml_document(const std::string& text, const std::string& file) {
    try {
        return YAML::Load(text);
    } catch (const YAML::Exception& e) {
        // Keep the message one printable line whatever bytes the parser quotes.
        std::string msg = e.msg;
        for (char& c : msg) {
            if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
                c = '?';
            }
        }
        throw_input_error(
            file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1),
            "", "YAML syntax error: " + msg);
    }
}

void YamlReader::fail(const YAML::Node& node, const std::string& field,
                      const std::string& what) const {
    throw_input_error(yaml_where(file_, node), field, what);
}

void YamlReader::require_map(const YAML::Node& node, const std::string& field) const {
    if (!node.IsMap())
        fail(node, field, "expected a mapping of fields");
}

void YamlReader::check_keys(const YAML::Node& map, const std::string& field,
                            const std::set<std::string>& allowed) const {
    for (const auto& entry : map) {
        const std::string key = entry.first.Scalar();
        if (allowed.count(key) == 0) {
            std::string list;
            std::string best;
            size_t best_distance = std::numeric_limits<size_t>::max();
            for (const auto& a : allowed) {
                list += (list.empty() ? "" : ", ") + a;
                const size_t d = edit_distance(key, a);
                if (d < best_distance) {
                    best_distance = d;
                    best = a;
                }
            }
            fail(entry.first, join(field, key),
                 "unknown field; did you mean '" + best + "'? (expected one of: " + list + ")");
        }
    }
}

void YamlReader::check_keys_suggest(const YAML::Node& map, const std::string& field,
                                    const std::set<std::string>& allowed) const {
    std::set<std::string> seen;
    for (const auto& entry : map) {
        if (!entry.first.IsScalar())
            fail(entry.first, field, "expected a plain field name as key");
        const std::string key = entry.first.Scalar();
        // YAML would keep only one of the two values, silently.
        if (!seen.insert(key).second)
            fail(entry.first, join(field, key), "duplicate field");
        if (allowed.count(key) != 0)
            continue;
        std::string best;
        size_t best_distance = std::numeric_limits<size_t>::max();
        for (const auto& a : allowed) {
            const size_t d = edit_distance(key, a);
            if (d < best_distance) {
                best_distance = d;
                best = a;
            }
        }
        fail(entry.first, join(field, key), "unknown field; did you mean '" + best + "'?");
    }
}

YAML::Node YamlReader::required(const YAML::Node& map, const std::string& parent,
                                const std::string& key) const {
    YAML::Node child = map[key];
    if (!child)
        fail(map, join(parent, key), "missing required field");
    return child;
}

double YamlReader::number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar())
        fail(node, field, "expected a number");
    double value = 0;
    try {
        value = node.as<double>();
    } catch (const YAML::Exception&) {
        fail(node, field, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(value))
        fail(node, field, "expected a finite number, got " + node.Scalar());
    return value;
}

double YamlReader::positive(const YAML::Node& node, const std::string& field) const {
    const double value = number(node, field);
    if (value <= 0)
        fail(node, field, "expected a positive number, got " + node.Scalar());
    return value;
}

double YamlReader::number_in(const YAML::Node& node, const std::string& field, double min,
                             double max, const std::string& unit) const {
    const double value = number(node, field);
    if (value < min || value > max) {
        fail(node, field,
             "expected a number in [" + format_number(min) + ", " + format_number(max) + "]" +
                 (unit.empty() ? "" : " " + unit) + ", got " + node.Scalar());
    }
    return value;
}

int YamlReader::positive_int(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar())
        fail(node, field, "expected a positive integer");
    long long value = 0;
    try {
        value = node.as<long long>();
    } catch (const YAML::Exception&) {
        fail(node, field, "expected a positive integer, got '" + node.Scalar() + "'");
    }
    if (value <= 0 || value > std::numeric_limits<int>::max()) {
        fail(node, field, "expected a positive integer, got " + node.Scalar());
    }
    return static_cast<int>(value);
}

long long YamlReader::integer_in(const YAML::Node& node, const std::string& field, long long min,
                                 long long max) const {
    const std::string range =
        "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    if (!node.IsScalar())
        fail(node, field, "expected " + range);
    long long value = 0;
    try {
        value = node.as<long long>();
    } catch (const YAML::Exception&) {
        fail(node, field, "expected " + range + ", got '" + node.Scalar() + "'");
    }
    if (value < min || value > max)
        fail(node, field, "expected " + range + ", got " + node.Scalar());
    return value;
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar())
        fail(node, field, "expected true or false");
    try {
        return node.as<bool>();
    } catch (const YAML::Exception&) {
        fail(node, field, "expected true or false, got '" + node.Scalar() + "'");
    }
}

std::string YamlReader::text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar() || node.Scalar().empty())
        fail(node, field, "expected a non-empty text");
    return node.Scalar();
}

std::string YamlReader::choice(const YAML::Node& node, const std::string& field,
                               const std::vector<std::string>& choices) const {
    std::string list;
    for (const auto& c : choices)
        list += (list.empty() ? "" : "|") + c;
    if (!node.IsScalar())
        fail(node, field, "expected one of " + list);
    const std::string value = node.Scalar();
    if (std::find(choices.begin(), choices.end(), value) == choices.end())
        fail(node, field, "expected one of " + list + ", got '" + value + "'");
    return value;
}

std::vector<double> YamlReader::numbers(const YAML::Node& node, const std::string& field,
                                        size_t rows, size_t cols) const {
    const size_t n = rows * cols;
    const std::string shape = rows == 1 ? std::to_string(n) + " numbers"
                                        : std::to_string(n) + " numbers (flat, or " +
                                              std::to_string(rows) + " rows of " +
                                              std::to_string(cols) + ")";
    if (!node.IsSequence())
        fail(node, field, "expected a list of " + shape);
    std::vector<double> values;
    const bool nested = node.size() > 0 && node[0].IsSequence();
    if (nested && rows > 1) {
        if (node.size() != rows) {
            fail(node, field,
                 "expected " + shape + ", got " + std::to_string(node.size()) + " rows");
        }
        for (size_t r = 0; r < rows; ++r) {
            const YAML::Node row = node[r];
            const std::string row_field = field + "[" + std::to_string(r) + "]";
            if (!row.IsSequence() || row.size() != cols) {
                fail(row, row_field, "expected a row of " + std::to_string(cols) + " numbers");
            }
            for (size_t c = 0; c < cols; ++c) {
                values.push_back(number(row[c], row_field + "[" + std::to_string(c) + "]"));
            }
        }
        return values;
    }
    if (node.size() != n) {
        fail(node, field, "expected " + shape + ", got " + std::to_string(node.size()));
    }
    for (size_t i = 0; i < n; ++i) {
        values.push_back(number(node[i], field + "[" + std::to_string(i) + "]"));
    }
    return values;
}

size_t YamlReader::edit_distance(const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j)
        prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

}  // namespace dm642
