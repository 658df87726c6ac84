// `dm642tb sweep` and `dm642tb sweep-merge` (docs/what-if.md): each point is one `dm642tb run`
// in its own process (SystemC elaborates once per process), N at a time.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace dm642 {

struct SweepOptions {
    std::string scenario_path;
    std::vector<std::string> grids;  // "name=v1,v2,..."
    std::vector<std::string> sets;   // "name=value", every point
    std::string design = "full";     // full | ofat
    size_t jobs = 1;
    std::string shard;  // "I/N", empty = every point
    std::string out_dir;
    std::string run_binary;  // the dm642tb to run points with; empty = this process's binary
    // With run_binary empty: runs one point's command line (argv[0] the binary, argv[argc]
    // null) in a child forked from the sweep without exec, and returns its exit code. Such a
    // child skips the process start (dynamic linking of ~146 libraries, their initialisers:
    // ~0.15 s, docs/performance.md "Sweep throughput"). Unset, or the sweep not
    // single-threaded at the fork (a thread would be missing in the child), the point process
    // is exec'ed.
    std::function<int(int argc, char** argv)> run_forked;
};

// 0 = every point of this sweep (or shard) has its report (whatever the points' verdicts: a
// what-if sweep is expected to break things); 1 = interrupted, or some point ended without a
// report; InputError (exit 2) for bad arguments, found before any point runs.
int run_sweep(const SweepOptions& options);

struct MergeOptions {
    std::vector<std::string> inputs;  // shard output folders
    std::string out_dir;
};

// Joins shard outputs: the points are copied into out_dir/points and the results written as
// one unsharded sweep writes them. 0 = every point of the design is there; 1 = some are
// missing or ended without a report; InputError when the inputs are not shards of one sweep.
int merge_sweeps(const MergeOptions& options);

}  // namespace dm642
