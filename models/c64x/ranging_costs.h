// The project's ranging kernels (kernels/pipeline.h) described as a C64x implementation would be
// structured, with trip counts from what the kernel actually processed in this frame
// (PipelineWorkload), so the modelled frame time depends on the scene. docs/fidelity.md gives
// each description, its choices and its assumptions.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kernels/pipeline.h"
#include "models/c64x/cost_model.h"

namespace dm642 {

struct RangingKernelCost {
    std::string name;        // "gaussian", "prefilter", "sobel", "features", "match_left", ...
    int64_t trips = 0;       // the workload count that drives it (pixels, searches, points...)
    std::string trip_basis;  // what `trips` counts
    KernelCost cost;
};

struct RangingCost {
    std::vector<RangingKernelCost> kernels;  // in firmware order
    int64_t cpu_cycles() const;
    int64_t stall_cycles() const;
    int64_t total_cycles() const { return cpu_cycles() + stall_cycles(); }
    // nullptr when there is no kernel of that name
    const RangingKernelCost* find(const std::string& name) const;
};

// The loop-nest description of each ranging kernel for this workload, in firmware order.
// Throws std::invalid_argument on an inconsistent workload (negative counts, zero size).
std::vector<KernelDesc> describe_ranging(const PipelineWorkload& workload,
                                         const PipelineParams& params, const CostParams& cost);

RangingCost predict_ranging_cost(const PipelineWorkload& workload, const PipelineParams& params,
                                 const CostParams& cost);
// One kernel of predict_ranging_cost (the same numbers) without predicting the others: the
// firmware charges kernel by kernel as the workload becomes known. nullopt for an unknown name.
std::optional<RangingKernelCost> predict_ranging_kernel(const PipelineWorkload& workload,
                                                        const PipelineParams& params,
                                                        const CostParams& cost,
                                                        const std::string& name);

// A synthetic workload at the paper's parameters (paper 4.1: 360x288, 15x15, 0..48) with
// `feature_fraction` of the pixels as features. The downstream ratios (matches, survivors)
// are documented assumptions for `dm642tb costmodel --breakdown` (docs/fidelity.md).
struct SyntheticRatios {
    double match_per_search = 0.8;      // uniqueness / border rejection
    double confident_per_search = 0.6;  // after the eq. 11 filter
    double right_per_confident = 1.0;   // right searches per left disparity looked up
    double lr_valid_per_search = 0.5;   // after eq. 13
};
PipelineWorkload synthetic_workload(const PipelineParams& params, int width, int height,
                                    double feature_fraction, const SyntheticRatios& ratios = {});

}  // namespace dm642
