// Error types shared by every layer. The CLI maps them to the exit codes of DESIGN.md 5.1:
// InputError -> 2 (bad input: usage, file, format, value), anything else -> 3 (internal).
#pragma once

#include <stdexcept>
#include <string>

namespace dm642 {

// A problem with what the user gave us. The message is one line and names the file and the
// field or line, e.g. "traces/x/scenario.yaml:12:3: frames.rate: expected a positive number".
class InputError : public std::runtime_error {
public:
    explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// "FILE: FIELD: WHAT" with empty parts left out, so every loader words its errors alike.
std::string input_error_text(const std::string& file, const std::string& field,
                             const std::string& what);

[[noreturn]] void throw_input_error(const std::string& file, const std::string& field,
                                    const std::string& what);

}  // namespace dm642
