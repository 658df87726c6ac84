// `dm642tb run SCENARIO.yaml [--set k=v]... [--out DIR]`: the testbench (tb/run/run.h).
#include <memory>

#include "tb/cli/cli_support.h"
#include "tb/run/run.h"

namespace dm642::cli {

Command add_run_command(CLI::App& app) {
    CLI::App* sub = app.add_subcommand("run", "simulate a scenario on the board, check, report");
    auto o = std::make_shared<RunOptions>();
    sub->add_option("scenario", o->scenario_path, "scenario file (docs/scenario-format.md)")
        ->required();
    sub->add_option("--set", o->set_assignments, "parameter override name=value (repeatable)")
        ->take_all();
    sub->add_option("--out", o->out_dir, "output directory (default out/<scenario name>)");
    return {sub, [o]() { return run_scenario(*o); }};
}

}  // namespace dm642::cli
