// The entry point of dm642tb's command line, free of CLI11. Each subcommand lives in its own
// cmd_<name>.cpp and provides one add_<name>_command() (cli_support.h).
#pragma once

#include "tb/cli/exit_codes.h"

namespace dm642::cli {

// The whole command line of dm642tb (argv[0] the program name): parses, runs the subcommand,
// and returns the exit code, an error printed as one line (tb/cli/dispatch.cpp).
int run_command_line(int argc, char** argv);

}  // namespace dm642::cli
