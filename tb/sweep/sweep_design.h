// `dm642tb sweep`: what the user asks for (grid axes, fixed --set values, the design) turned
// into a deterministic, numbered list of points, and the shard arithmetic that lets a cluster
// run that list in pieces. Plain C++ (no SystemC, no processes) so it is unit-testable; the
// running lives in sweep_run.h, the reporting in sweep_results.h.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/core/params.h"

namespace dm642 {

// One swept parameter and its levels, in the order given (plots and "where it breaks" walk
// the levels in that order, so users list them from lax to harsh).
struct GridAxis {
    std::string name;
    std::vector<std::string> values;
};

enum class SweepDesign {
    kFull,  // every combination of the levels
    kOfat,  // one factor at a time: the base point (first level of every axis), then each
            // other level of one axis with the rest at their first level
};

struct SweepSpec {
    std::string scenario_path;  // as given on the command line
    std::string scenario_name;  // from the scenario file (merge checks shards agree on it)
    SweepDesign design = SweepDesign::kFull;
    std::vector<GridAxis> axes;
    std::vector<std::string> sets;  // "name=value" applied to every point before the axes
};

struct SweepPoint {
    size_t index = 0;
    std::string id;                        // "p0003": the folder name under points/
    std::vector<size_t> levels;            // level index per axis
    std::vector<std::string> assignments;  // sets, then "axis=value" per axis
};

struct Shard {
    size_t index = 1;  // 1-based, as Slurm's SLURM_ARRAY_TASK_ID
    size_t count = 1;
    bool contains(size_t point_index) const { return point_index % count == index - 1; }
};

// Designs beyond this many points are refused: a typo like 1..100000 in five axes should be
// an input error, not a week of simulation.
constexpr size_t kMaxSweepPoints = 100000;

// "name=v1,v2,..." checked against the schema: unknown names get the --set "did you mean",
// every value is parsed as that parameter would be (range, type, choices), duplicates and
// empty levels are refused. Throws InputError naming "--grid".
GridAxis parse_grid(const std::string& text, const ParamSchema& schema = platform_param_schema());

// "I/N" with 1 <= I <= N. Throws InputError naming "--shard".
Shard parse_shard(const std::string& text);

SweepDesign parse_design(const std::string& text);  // "full" | "ofat"; InputError otherwise
std::string design_name(SweepDesign design);

// Validates the axes together (no parameter twice, none also in --set, the point count within
// kMaxSweepPoints) and every --set value. Throws InputError.
void validate_spec(const SweepSpec& spec, const ParamSchema& schema = platform_param_schema());

// What a sweep's points do differently from a lone `dm642tb run`, added to spec.sets unless
// --set or --grid names the parameter: run.trace=false (timeline.json and waves.vcd are ~6 MB
// per 24-frame point and a point is rerun with `dm642tb run` to look inside it),
// run.figures=false (a point's own plots and Fig. 9 images; the sweep draws its own) and
// run.host_timing=false (the native kernel timings describe the host, not the design point,
// and cost more than a short point's simulation).
void add_sweep_point_defaults(SweepSpec& spec);

// Every point of the design in a fixed order: full factorial with the last axis varying
// fastest; OFAT as described above. Ids are zero-padded to a width fixed by the point count.
std::vector<SweepPoint> generate_points(const SweepSpec& spec);

// The manifest (sweep.json) form. from_json treats the text as untrusted: InputError naming
// `where` and the field on anything unexpected.
nlohmann::json spec_to_json(const SweepSpec& spec);
SweepSpec spec_from_json(const nlohmann::json& json, const std::string& where);

// The command that reproduces the design (no --out, --jobs or --shard: those do not change
// the results), for summary.md.
std::string reproduce_command(const SweepSpec& spec);

}  // namespace dm642
