#include "tb/run/host_speed.h"

#include <systemc>

#include <algorithm>
#include <vector>

namespace dm642 {

void HostSpeedProbe::start() {
    faults0_ = process_minor_faults();
    delta0_ = sc_core::sc_delta_count();
    cpu0_ = process_cpu_s();
}

void HostSpeedProbe::stop() {
    cpu_s_ = process_cpu_s() - cpu0_;
    delta_cycles_ = sc_core::sc_delta_count() - delta0_;
    minor_faults_ = process_minor_faults() - faults0_;
}

std::optional<double> native_kernel_cpu_ms(const FrameResult& frame, const PipelineParams& params,
                                           int runs) {
    if (frame.left.empty() || frame.right.empty() || runs <= 0)
        return std::nullopt;
    std::vector<double> ms;
    for (int i = 0; i < runs; ++i) {
        const double t0 = process_cpu_s();
        const PipelineResult r = run_pipeline(frame.left, frame.right, params);
        ms.push_back((process_cpu_s() - t0) * 1e3);
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

nlohmann::json host_speed_json(double cpu_s, uint64_t delta_cycles, double sim_s,
                               uint64_t frames_ranged, std::optional<double> kernel_ms,
                               std::optional<KernelsInRun> in_run) {
    const double cpu = cpu_s;
    nlohmann::json j = {
        {"cpu_s", cpu},
        {"sim_to_cpu", cpu > 0 ? sim_s / cpu : 0.0},
        {"delta_cycles", delta_cycles},
        {"delta_cycles_per_cpu_s", cpu > 0 ? static_cast<double>(delta_cycles) / cpu : 0.0},
    };
    if (frames_ranged > 0) {
        const double frame_ms = cpu * 1e3 / static_cast<double>(frames_ranged);
        j["frame_cpu_ms"] = frame_ms;
        if (kernel_ms && *kernel_ms > 0) {
            j["kernel_ms"] = *kernel_ms;
            j["platform_ms"] = frame_ms - *kernel_ms;
            j["modelling_overhead"] = frame_ms / *kernel_ms - 1.0;
        }
        if (in_run) {
            const double kernel_in_run_ms =
                in_run->cpu_s * 1e3 / static_cast<double>(frames_ranged);
            j["kernel_in_run_ms"] = kernel_in_run_ms;
            j["kernel_first_pair_ms"] = in_run->first_pair_cpu_s * 1e3;
            j["platform_in_run_ms"] = frame_ms - kernel_in_run_ms;
        }
    }
    return j;
}

}  // namespace dm642
