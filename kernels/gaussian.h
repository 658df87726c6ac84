// Separable Gaussian smoothing (paper eq. 1-3) in fixed point, as a DSP would run it:
// 8-bit pixels, integer taps in Q(shift) summing to exactly 1 << shift, 16/32-bit sums.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace dm642 {

struct GaussianKernel {
    std::vector<int32_t> taps;  // odd length, symmetric, sum == 1 << shift
    int shift = 0;
};

// size odd >= 1, sigma > 0 (throws std::invalid_argument otherwise).
GaussianKernel make_gaussian_kernel(int size, double sigma);

// src: CV_8UC1. dst: CV_8UC1 of the same size. Borders replicate-101 like cv::GaussianBlur's
// default (BORDER_REFLECT_101).
void gaussian_blur(const cv::Mat& src, cv::Mat& dst, const GaussianKernel& kernel);

}  // namespace dm642
