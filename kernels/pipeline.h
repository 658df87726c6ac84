// The host ("general PC") ranging pipeline of the paper: Gaussian -> improved Sobel -> feature
// selection -> SAD matching (left and right reference) -> confidence filter (eq. 11) ->
// left-right consistency (eq. 12-13). Triangulation is separate (kernels/triangulation.h)
// because it needs a calibration. Each stage is also callable on its own, which is how the
// firmware on the modelled C64x runs it (one kernel at a time, charged by the cycle model).
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "kernels/matching.h"
#include "kernels/postfilter.h"

namespace dm642 {

struct PipelineParams {
    int gauss_size = 5;
    double gauss_sigma = 1.0;
    int window = 15;  // SAD window side, odd
    int min_disparity = 0;
    int max_disparity = 48;  // inclusive
    int edge_threshold = 0;  // 0 = the documented default for the image (see docs/kernels.md)
    bool dense = false;      // match every pixel, not only features
    bool subpixel = true;    // parabola fit on the SAD minimum
    int uniqueness_pct = 15;
    int confidence_region = 0;        // side of the eq. 11 regions; 0 = documented default
    double confidence_threshold = 0;  // 0 = documented default
    double confidence_delta = 0.01;   // eq. 11 delta
    int lr_max_diff = 1;              // eq. 13; < 0 = no left-right check
    // Matching pre-filter on the Gaussian output: clip(x-Sobel, -cap, cap) + cap (StereoBM's
    // idea, see docs/matching.md); 0 = match on the Gaussian grey levels themselves.
    int prefilter_cap = 31;
};

// What confidence_region / confidence_threshold == 0 stand for (docs/matching.md).
constexpr double kDefaultConfidenceThreshold = 20.0;

// What each stage processed in this frame: the C64x cycle model takes its trip counts here.
struct PipelineWorkload {
    int width = 0;
    int height = 0;
    int gauss_taps = 0;
    int window = 0;
    int disparities = 0;               // max - min + 1
    int64_t feature_pixels = 0;        // features selected in the left image
    int64_t right_feature_pixels = 0;  // features selected in the right image
    int64_t left_searches = 0;         // pixels where the left-reference search ran
    int64_t right_searches = 0;        // pixels where the right-reference search ran
    int64_t left_matches = 0;          // pixels with a left-reference disparity
    int64_t right_matches = 0;         // pixels with a right-reference disparity
    int64_t confidence_regions = 0;
    int64_t valid_after_confidence = 0;
    int64_t valid_after_lr = 0;
};

struct StageTiming {
    std::string name;  // "gaussian", "sobel", "features", "match_left", "match_right",
                       // "confidence", "left_right", ...
    double ms = 0;
};

// Disparity maps are CV_32FC1, left view, with kNoDisparity where there is none.
constexpr float kNoDisparity = -1.0f;

struct PipelineResult {
    cv::Mat disparity;         // final (after both filters)
    cv::Mat raw_disparity;     // matching only (paper Fig. 9b)
    cv::Mat after_confidence;  // after the confidence filter (Fig. 9c)
    cv::Mat left_filtered;     // Gaussian output, left (Fig. 9a)
    cv::Mat feature_mask;      // CV_8UC1, 255 = feature (left)
    std::vector<StageTiming> timing;
    PipelineWorkload workload;
};

// left, right: CV_8UC1 of the same size (throws InputError on mismatch, bad params).
PipelineResult run_pipeline(const cv::Mat& left, const cv::Mat& right,
                            const PipelineParams& params);

// Throws InputError naming the parameter when params cannot run on an image of this size
// (even window, window larger than the image, disparity range beyond the width, ...).
void validate_pipeline_params(const PipelineParams& params, int width, int height);

// The stages one by one, as the firmware runs them (run_pipeline is exactly this sequence):
//   gaussian_blur (kernels/gaussian.h) on both images -> pipeline_prefilter on both ->
//   sobel_8dir + select_features (threshold pipeline_edge_threshold) on the left ->
//   match_sad left reference at the features (kernels/matching.h) -> confidence_filter on the
//   left Gaussian image (kernels/postfilter.h) -> match_sad right reference at
//   left_right_lookup_mask(after_confidence) -> left_right_filter.
MatchParams pipeline_match_params(const PipelineParams& params);
ConfidenceParams pipeline_confidence_params(const PipelineParams& params);
// The matching image for one Gaussian-filtered view (a copy of it when prefilter_cap == 0).
void pipeline_prefilter(const cv::Mat& gaussian, const PipelineParams& params, cv::Mat& dst);
int pipeline_edge_threshold(const cv::Mat& magnitude, const PipelineParams& params);

}  // namespace dm642
