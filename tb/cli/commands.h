// Each subcommand lives in its own cmd_<name>.cpp and provides one add_<name>_command().
#pragma once

#include "tb/cli/cli_support.h"

namespace dm642::cli {

// The list main.cpp registers, in --help order.
std::vector<Command> add_all_commands(CLI::App& app);

// The whole command line of dm642tb (argv[0] the program name): parses, runs the subcommand,
// and returns the exit code, an error printed as one line (tb/cli/dispatch.cpp).
int run_command_line(int argc, char** argv);

}  // namespace dm642::cli
