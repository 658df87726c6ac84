// Table 3 of the paper, our side: the same kernels on this host (the "general PC") next to
// their simulated DSP time. The host run happens after the simulation, in the same process,
// on the pair the firmware captured, so both columns process the same pixels.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include "kernels/pipeline.h"
#include "kernels/triangulation.h"
#include "tb/firmware/ranging_firmware.h"

namespace dm642 {

// Host pipeline stage -> the firmware kernels (ranging_costs names) that do its work on the
// DSP. run_pipeline's one "match" sweep is the firmware's match_left, lr_lookup and
// match_right.
struct KernelGroup {
    const char* host;
    std::vector<const char*> dsp;
};
const std::vector<KernelGroup>& table3_kernel_groups();

struct HostKernelTimes {
    uint64_t frame = 0;  // the FrameResult whose fields were re-run
    int runs = 0;
    std::vector<StageTiming> median_ms;  // per host stage, median over the runs
    double total_ms = 0;                 // sum of the medians
};

// Runs run_pipeline `runs` times on the frame's captured fields (plus median_distance when
// there is a geometry) and keeps each stage's median wall time; none when the frame kept no
// right field (RangingFirmware::Config::keep_stage_frames).
std::optional<HostKernelTimes> time_host_kernels(const FrameResult& frame,
                                                 const PipelineParams& params,
                                                 const std::optional<RectifiedGeometry>& geometry,
                                                 int runs = 5);

// report.json host.kernels_ms and friends.
nlohmann::json host_kernels_json(const HostKernelTimes& times);

// The end-of-run stderr table: host ms beside the simulated DSP cycles and ms per group.
std::string host_kernels_table(const HostKernelTimes& times, const FrameResult& frame,
                               double cpu_clock_mhz);

}  // namespace dm642
