// The post-filters of the paper's 3.4: the confidence filter (eq. 11) and the left-right
// consistency filter (eq. 12-13). Exact definitions in docs/matching.md.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

namespace dm642 {

struct ConfidenceParams {
    int region = 15;          // side of the non-overlapping square regions (tiles), >= 1
    double threshold = 20.0;  // f(R) below this removes the region's disparities
    double delta = 0.01;      // eq. 11 delta, > 0
};

struct ConfidenceStats {
    int64_t regions = 0;          // tiles evaluated (every tile of the image)
    int64_t regions_removed = 0;  // tiles with at least one disparity whose f was too low
    int64_t survivors = 0;        // disparities left
};

// f(R) = Var(grey over every pixel of R) / (Var(disparity over the valued pixels of R) + delta).
// grey: CV_8UC1 (the Gaussian-filtered reference image). disparity: CV_32FC1 with
// kNoDisparity; out: a copy with every disparity of a tile with f < threshold removed.
// Tiles start at (0, 0); the last row/column of tiles may be smaller than region.
ConfidenceStats confidence_filter(const cv::Mat& grey, const cv::Mat& disparity,
                                  const ConfidenceParams& params, cv::Mat& out);

// f of one tile (exposed so tests and the cycle model can check it directly); returns a
// negative number when the tile has no valued pixel.
double confidence_score(const cv::Mat& grey, const cv::Mat& disparity, const cv::Rect& tile,
                        double delta);

struct LeftRightStats {
    int64_t checked = 0;    // left disparities looked up in the right map
    int64_t survivors = 0;  // kept
};

// Eq. 12-13 in the left view: for a left disparity d2 = left(x, y), d1 = right(x - round(d2), y);
// out(x, y) = (d1 + d2) / 2 when both exist and |d1 - d2| <= max_diff, else kNoDisparity.
LeftRightStats left_right_filter(const cv::Mat& left_disparity, const cv::Mat& right_disparity,
                                 double max_diff, cv::Mat& out);

// CV_8UC1 mask of the right-view pixels the left-right filter will read for this left map
// (x - round(d), y for every valued left pixel): the only places the right-reference search has
// to run.
cv::Mat left_right_lookup_mask(const cv::Mat& left_disparity);

}  // namespace dm642
