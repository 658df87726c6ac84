// Feature (edge) pixel selection on the improved-Sobel magnitude; the threshold is documented
// in docs/kernels.md.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

namespace dm642 {

// magnitude CV_16UC1 -> mask CV_8UC1 (255 = feature). Returns the number of features.
// A feature is magnitude >= threshold: threshold <= 0 selects every pixel, > 65535 none.
// mask may be the magnitude object; throws std::invalid_argument on an empty or
// non-CV_16UC1 magnitude.
int64_t select_features(const cv::Mat& magnitude, int threshold, cv::Mat& mask);

// The threshold the pipeline uses when its edge_threshold is 0 (rule and rationale in
// docs/kernels.md): the median magnitude clamped to [kEdgeThresholdFloor,
// kEdgeThresholdTexture]. The cap is the texture level that is enough for SAD to find the
// match (1.5 grey levels per pixel); the median lowers it on low-contrast images so at least
// half the pixels stay features; the floor keeps 8-bit quantisation noise out.
// A ramp of s grey levels per pixel gives an 8-direction response of 8 * s.
constexpr int kEdgeThresholdTexture = 12;
constexpr int kEdgeThresholdFloor = 4;

// magnitude: non-empty CV_16UC1 from sobel_8dir (throws std::invalid_argument otherwise).
// Returns a value in [kEdgeThresholdFloor, kEdgeThresholdTexture].
int default_edge_threshold(const cv::Mat& magnitude);

// The largest t with at least ceil(N / 2) of the N pixels at magnitude >= t (0 if none).
int median_edge_magnitude(const cv::Mat& magnitude);

// Number of pixels with magnitude >= threshold (all of them for threshold <= 0).
int64_t count_at_or_above(const cv::Mat& magnitude, int threshold);

}  // namespace dm642
