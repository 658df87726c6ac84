// What every subcommand's registration shares: the exit codes (exit_codes.h) and the
// registration list.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "tb/cli/exit_codes.h"

namespace dm642::cli {

// A subcommand adds itself to the app and returns the function that runs it.
struct Command {
    CLI::App* app;
    std::function<int()> run;
};

// Every subcommand, in --help order (tb/cli/commands.cpp).
std::vector<Command> add_all_commands(CLI::App& app);

}  // namespace dm642::cli
