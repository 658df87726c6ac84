// Host-side speed of one `dm642tb run` (issue 8): CPU time and SystemC delta cycles of the
// simulation window, and the cost per ranged frame split into the native kernels and the
// platform modelling. Everything here goes to report.json `host`, the one section allowed to
// differ between two runs of the same inputs (DESIGN.md 5.4).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>

#include "kernels/pipeline.h"
#include "models/core/host_process.h"
#include "tb/firmware/ranging_firmware.h"

namespace dm642 {

// Brackets the simulation: CPU seconds, delta cycles (sc_delta_count) and minor page faults
// between start() and stop(). CPU time rather than wall time, so the ratio means "on one
// core" even on a loaded machine.
class HostSpeedProbe {
public:
    void start();
    void stop();
    double cpu_s() const { return cpu_s_; }
    uint64_t delta_cycles() const { return delta_cycles_; }
    uint64_t minor_faults() const { return minor_faults_; }

private:
    double cpu0_ = 0;
    uint64_t delta0_ = 0;
    uint64_t faults0_ = 0;
    double cpu_s_ = 0;
    uint64_t delta_cycles_ = 0;
    uint64_t minor_faults_ = 0;
};

// The native kernels' host CPU inside the simulation, as the firmware measured it
// (RangingFirmware::host_kernel_cpu_s and host_first_pair_kernel_cpu_s).
struct KernelsInRun {
    double cpu_s = 0;
    double first_pair_cpu_s = 0;
};

// Median CPU milliseconds of `runs` native run_pipeline calls on the frame's captured fields
// (the same kernels on the same pixels as the firmware, no platform); none when the frame
// kept no fields (RangingFirmware::Config::keep_stage_frames = 0).
std::optional<double> native_kernel_cpu_ms(const FrameResult& frame, const PipelineParams& params,
                                           int runs = 3);

// report.json host.speed: cpu_s, sim_to_cpu, delta_cycles, delta_cycles_per_cpu_s, and when
// kernel_ms is known the per-frame split {frame_cpu_ms, kernel_ms, platform_ms} and
// modelling_overhead = run CPU time / (ranged frames x kernel_ms) - 1. With `in_run` and a
// ranged frame, also the split measured inside the run: kernel_in_run_ms (per ranged frame),
// kernel_first_pair_ms and platform_in_run_ms = frame_cpu_ms - kernel_in_run_ms.
nlohmann::json host_speed_json(double cpu_s, uint64_t delta_cycles, double sim_s,
                               uint64_t frames_ranged, std::optional<double> kernel_ms,
                               std::optional<KernelsInRun> in_run = std::nullopt);
inline nlohmann::json host_speed_json(const HostSpeedProbe& probe, double sim_s,
                                      uint64_t frames_ranged, std::optional<double> kernel_ms,
                                      std::optional<KernelsInRun> in_run = std::nullopt) {
    nlohmann::json j = host_speed_json(probe.cpu_s(), probe.delta_cycles(), sim_s, frames_ranged,
                                       kernel_ms, in_run);
    j["minor_faults"] = probe.minor_faults();
    return j;
}

}  // namespace dm642
