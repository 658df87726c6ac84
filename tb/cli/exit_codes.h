// The exit codes of DESIGN.md 5.1 and the one-line error, without CLI11: what main.cpp and the
// code that runs a subcommand need, so only the files that register options parse CLI11 (its
// header costs ~4 s of compile time in every file that includes it).
#pragma once

#include <string>

namespace dm642::cli {

enum ExitCode : int {
    kExitPass = 0,  // ran, every check passed
    kExitCheckFailed =
        1,              // ran, a check failed (budget, overrun, drop, race, accuracy, regression)
    kExitBadInput = 2,  // usage, file, format or value error
    kExitInternalError = 3,  // a bug of ours
};

// One line on stderr, "dm642tb: <message>".
void print_error(const std::string& message);

}  // namespace dm642::cli
