#include "tb/run/host_kernels.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

namespace dm642 {

const std::vector<KernelGroup>& table3_kernel_groups() {
    static const std::vector<KernelGroup> groups = {
        {"gaussian", {"gaussian"}},
        {"prefilter", {"prefilter"}},
        {"sobel", {"sobel"}},
        {"features", {"features"}},
        {"match", {"match_left", "lr_lookup", "match_right"}},
        {"confidence", {"confidence"}},
        {"left_right", {"left_right"}},
        {"triangulation", {"triangulation"}},
    };
    return groups;
}

std::optional<HostKernelTimes> time_host_kernels(const FrameResult& frame,
                                                 const PipelineParams& params,
                                                 const std::optional<RectifiedGeometry>& geometry,
                                                 int runs) {
    if (frame.left.empty() || frame.right.empty() || runs < 1)
        return std::nullopt;
    std::vector<std::vector<StageTiming>> all;
    for (int r = 0; r < runs; ++r) {
        PipelineResult result = run_pipeline(frame.left, frame.right, params);
        const auto t0 = std::chrono::steady_clock::now();
        if (geometry) {
            const RangeEstimate range =
                median_distance(result.disparity, *geometry,
                                cv::Rect(0, 0, result.disparity.cols, result.disparity.rows));
            (void)range;
        }
        const double tri_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        result.timing.push_back({"triangulation", geometry ? tri_ms : 0.0});
        all.push_back(std::move(result.timing));
    }
    HostKernelTimes out;
    out.frame = frame.index;
    out.runs = runs;
    for (size_t s = 0; s < all.front().size(); ++s) {
        std::vector<double> v;
        for (const auto& t : all)
            v.push_back(s < t.size() ? t[s].ms : 0.0);
        std::sort(v.begin(), v.end());
        const double median =
            v.size() % 2 == 1 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
        out.median_ms.push_back({all.front()[s].name, median});
        out.total_ms += median;
    }
    return out;
}

nlohmann::json host_kernels_json(const HostKernelTimes& times) {
    nlohmann::json kernels = nlohmann::json::object();
    for (const StageTiming& t : times.median_ms)
        kernels[t.name] = t.ms;
    return {{"kernels_ms", kernels},
            {"kernels_total_ms", times.total_ms},
            {"kernels_frame", times.frame},
            {"kernels_runs", times.runs}};
}

std::string host_kernels_table(const HostKernelTimes& times, const FrameResult& frame,
                               double cpu_clock_mhz) {
    std::string out = fmt::format("dm642tb: Table 3, frame {}: {:<13} {:>10} {:>12} {:>10}\n",
                                  times.frame, "kernel", "host ms", "DSP cycles", "DSP ms");
    int64_t dsp_total = 0;
    for (const KernelGroup& g : table3_kernel_groups()) {
        int64_t cycles = 0;
        for (const KernelCycles& k : frame.kernels) {
            if (std::find_if(g.dsp.begin(), g.dsp.end(),
                             [&](const char* n) { return k.name == n; }) != g.dsp.end())
                cycles += k.cpu_cycles + k.stall_cycles;
        }
        dsp_total += cycles;
        double host = 0;
        for (const StageTiming& t : times.median_ms) {
            if (t.name == g.host)
                host = t.ms;
        }
        out += fmt::format("dm642tb: Table 3, frame {}: {:<13} {:>10.3f} {:>12} {:>10.3f}\n",
                           times.frame, g.host, host, cycles,
                           static_cast<double>(cycles) / (cpu_clock_mhz * 1e3));
    }
    out += fmt::format(
        "dm642tb: Table 3, frame {}: {:<13} {:>10.3f} {:>12} {:>10.3f} (ranging {:.3f} ms)\n",
        times.frame, "total", times.total_ms, dsp_total,
        static_cast<double>(dsp_total) / (cpu_clock_mhz * 1e3), frame.ranging_ms);
    return out;
}

}  // namespace dm642
