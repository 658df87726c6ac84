// Feature (edge) pixel selection on the improved-Sobel magnitude; the threshold is documented
// in docs/kernels.md.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

namespace dm642 {

// magnitude CV_16UC1 -> mask CV_8UC1 (255 = feature). Returns the number of features.
int64_t select_features(const cv::Mat& magnitude, int threshold, cv::Mat& mask);

// The threshold the pipeline uses when its edge_threshold is 0 (rule and rationale in
// docs/kernels.md). magnitude: CV_16UC1 from sobel_8dir. Returns a value >= 1.
constexpr int kDefaultEdgeThreshold = 16;
int default_edge_threshold(const cv::Mat& magnitude);

}  // namespace dm642
