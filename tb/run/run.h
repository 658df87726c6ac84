// `dm642tb run`: one scenario simulated on the Board with the ranging firmware, checked and
// reported (DESIGN.md 3, 5.4). One run per process, since SystemC elaborates once.
#pragma once

#include <string>
#include <vector>

namespace dm642 {

struct RunOptions {
    std::string scenario_path;
    std::vector<std::string> set_assignments;  // "name=value", applied after the scenario
    std::string out_dir;                       // empty = out/<scenario name>
};

// Returns the exit code (0 every check passed, 1 a check failed). Throws InputError for bad
// input (exit 2).
int run_scenario(const RunOptions& options);

}  // namespace dm642
