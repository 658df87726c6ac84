// Each subcommand lives in its own cmd_<name>.cpp and provides one add_<name>_command().
#pragma once

#include "tb/cli/cli_support.h"

namespace dm642::cli {

// The list main.cpp registers, in --help order.
std::vector<Command> add_all_commands(CLI::App& app);

}  // namespace dm642::cli
