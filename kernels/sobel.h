// Edge kernels of the paper's 3.2: the classic Sobel pair (eq. 4) and the improved Sobel with
// eight directional 3x3 masks (0, 45, ..., 315 degrees; defined in docs/kernels.md because the
// paper's Fig. 4 did not survive).
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>

namespace dm642 {

// src CV_8UC1 -> gx, gy CV_16SC1, equal to cv::Sobel(src, CV_16S, 1, 0 / 0, 1, 3) with its
// default border (BORDER_REFLECT_101). gx and gy must be distinct objects; either may be src.
// Throws std::invalid_argument on an empty or non-CV_8UC1 src.
void sobel_classic(const cv::Mat& src, cv::Mat& gx, cv::Mat& gy);

// Mask k (k = 0..7) responds most to an edge whose gradient points at k * 45 degrees
// (x to the right, y up in the image, i.e. rows decreasing). Indexed [row][col], row 0 at the
// top, applied as a correlation like cv::filter2D. Mask 0 is the classic Gx, mask k is mask 0
// turned k * 45 degrees counter-clockwise (ring rotation), so mask k + 4 == -mask k.
using DirectionalMask = std::array<std::array<int, 3>, 3>;
const std::array<DirectionalMask, 8>& directional_masks();

// magnitude CV_16UC1: the largest of the 8 mask responses (>= 0); direction CV_8UC1: index
// 0..7 of the mask that gave it, the lowest index on ties (0 on flat regions). Borders and
// errors as sobel_classic; magnitude and direction must be distinct objects.
void sobel_8dir(const cv::Mat& src, cv::Mat& magnitude, cv::Mat& direction);

}  // namespace dm642
