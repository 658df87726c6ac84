// `dm642tb sweep SCENARIO.yaml --grid k=v1,v2,... [--grid ...] [--set k=v]... [--design
// full|ofat] [--jobs N] [--shard I/N] --out DIR` and `dm642tb sweep-merge DIR... --out DIR`
// (tb/sweep/sweep_run.h, docs/what-if.md).
#include <memory>
#include <thread>

#include "tb/cli/cli_support.h"
#include "tb/cli/commands.h"
#include "tb/sweep/sweep_run.h"

namespace dm642::cli {

Command add_sweep_command(CLI::App& app) {
    CLI::App* sub = app.add_subcommand(
        "sweep", "what-if experiments: one `run` per point of a parameter grid, N at a time");
    auto o = std::make_shared<SweepOptions>();
    o->jobs = std::max(1u, std::thread::hardware_concurrency());
    sub->add_option("scenario", o->scenario_path, "scenario file (docs/scenario-format.md)")
        ->required();
    // One value per occurrence, so `--grid k=a,b SCENARIO` leaves the scenario positional.
    sub->add_option("--grid", o->grids, "swept parameter name=v1,v2,... (repeatable)")
        ->required()
        ->allow_extra_args(false);
    sub->add_option("--set", o->sets,
                    "parameter fixed for every point, name=value (repeatable); unless named "
                    "here or in --grid, points run with run.trace, run.figures and "
                    "run.host_timing false")
        ->allow_extra_args(false);
    sub->add_option("--design", o->design,
                    "full (every combination) or ofat (one factor at a time from the first "
                    "levels)")
        ->capture_default_str();
    sub->add_option("--jobs", o->jobs, "points run at the same time (default: CPU count)")
        ->check(CLI::Range(size_t{1}, size_t{1024}));
    sub->add_option("--shard", o->shard, "run only share I of N (points with index % N == I-1)");
    sub->add_option("--out", o->out_dir, "output folder (rerunning into it resumes)")->required();
    o->run_forked = run_command_line;
    return {sub, [o]() { return run_sweep(*o); }};
}

Command add_sweep_merge_command(CLI::App& app) {
    CLI::App* sub = app.add_subcommand(
        "sweep-merge", "join `sweep --shard` outputs into the results of one unsharded sweep");
    auto o = std::make_shared<MergeOptions>();
    sub->add_option("inputs", o->inputs, "shard output folders")->required();
    sub->add_option("--out", o->out_dir, "output folder")->required();
    return {sub, [o]() { return merge_sweeps(*o); }};
}

}  // namespace dm642::cli
