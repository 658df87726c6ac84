// Middlebury-style evaluation of a disparity map against ground truth, and OpenCV StereoBM as
// the peer to compare with (docs/accuracy.md). Definitions in docs/matching.md.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace dm642 {

// One evaluation pair of tests/data, ready to match.
struct MiddleburyPair {
    std::string name;  // "tsukuba", "venus", "aloe"
    cv::Mat left;      // CV_8UC1 grey
    cv::Mat right;     // CV_8UC1 grey
    cv::Mat gt;        // CV_32FC1 left-view disparity in px; 0 = unknown
    cv::Mat mask;      // CV_8UC1, 255 = evaluated (non-occluded with GT)
};

// The pairs evaluate/bench run, in report order.
const std::vector<std::string>& middlebury_pair_names();

// data_dir: a copy of tests/data. tsukuba, venus: middlebury2001/<name>/ imL, imR,
// groundtruth.png (scale 16 / 8), nonocc.png. aloe: middlebury2006_third/aloe/ view1, view5,
// disp1.png (scale 3) and a mask derived from disp1/disp5 (aloe_nonocc_mask). InputError
// naming the file when one is missing or malformed, or when name is unknown.
MiddleburyPair load_middlebury_pair(const std::string& data_dir, const std::string& name);

// GT as disparity in px from a Middlebury integer-coded PNG (grey / scale, 0 = unknown).
cv::Mat load_gt_disparity(const std::string& path, double scale);

// Aloe third-size has no nonocc mask: a pixel counts when its left GT is known and the right GT
// at x - round(d_left) is known and within max_diff px of it (it is seen by both cameras).
cv::Mat aloe_nonocc_mask(const cv::Mat& gt_left, const cv::Mat& gt_right, double max_diff = 1.0);

struct DisparityMetrics {
    int64_t mask_pixels = 0;    // pixels in the mask with GT
    int64_t valued_pixels = 0;  // of those, pixels with a disparity (>= 0)
    double density = 0;         // valued / mask
    double bad1 = 0;            // share of valued pixels with |d - gt| > 1
    double bad2 = 0;            // share of valued pixels with |d - gt| > 2
};

// disparity: CV_32FC1, negative = no value. gt: CV_32FC1 (0 = unknown, not counted).
// mask: CV_8UC1 (non-zero = evaluated) or empty = everywhere.
DisparityMetrics evaluate_disparity(const cv::Mat& disparity, const cv::Mat& gt,
                                    const cv::Mat& mask);

struct StereoBMParams {
    int window = 15;           // blockSize
    int num_disparities = 48;  // 0..num-1, a multiple of 16
    int disp12_max_diff = 1;   // its left-right check
};

// StereoBM's numDisparities for our inclusive max: the smallest multiple of 16 >= max
// (48 -> 48 = 0..47, 80 -> 80).
int stereobm_num_disparities(int max_disparity);

// OpenCV StereoBM, single thread (the caller's cv::setNumThreads is restored), otherwise its
// defaults. Returns CV_32FC1 disparity (its fixed point / 16), negative = no value.
cv::Mat run_stereobm(const cv::Mat& left, const cv::Mat& right, const StereoBMParams& params);

}  // namespace dm642
