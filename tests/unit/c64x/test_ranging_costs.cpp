// The ranging kernels' cycle model: trip counts from the workload drive the cost.
#include <gtest/gtest.h>

#include <cstdio>

#include "models/c64x/ranging_costs.h"

namespace dm642 {
namespace {

TEST(RangingCosts, PrintBreakdown) {
    PipelineParams p;
    for (double f : {0.02, 0.05, 0.10, 0.20, 0.40}) {
        const auto w = synthetic_workload(p, 360, 288, f);
        const auto r = predict_ranging_cost(w, p, CostParams{});
        std::printf("f=%.2f total %lld cpu %lld stall %lld = %.2f ms\n", f,
                    (long long)r.total_cycles(), (long long)r.cpu_cycles(),
                    (long long)r.stall_cycles(), r.total_cycles() / 600e3);
        for (const auto& k : r.kernels) {
            std::printf("   %-14s cpu %10lld stall %9lld", k.name.c_str(),
                        (long long)k.cost.cpu_cycles, (long long)k.cost.stall_cycles);
            for (const auto& l : k.cost.loops)
                std::printf(" [%s II=%d st=%d]", l.name.c_str(), l.ii, l.stages);
            std::printf("\n");
        }
    }
}

}  // namespace
}  // namespace dm642
