// What every subcommand shares: the exit codes of DESIGN.md 5.1 and the registration list.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace dm642::cli {

enum ExitCode : int {
    kExitPass = 0,  // ran, every check passed
    kExitCheckFailed =
        1,              // ran, a check failed (budget, overrun, drop, race, accuracy, regression)
    kExitBadInput = 2,  // usage, file, format or value error
    kExitInternalError = 3,  // a bug of ours
};

// A subcommand adds itself to the app and returns the function that runs it.
struct Command {
    CLI::App* app;
    std::function<int()> run;
};

// One line on stderr, "dm642tb: <message>".
void print_error(const std::string& message);

}  // namespace dm642::cli
