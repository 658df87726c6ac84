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

// The tap precision. The horizontal pass keeps its sum unrounded in 16 bits, so
// 255 * (1 << shift) must fit in uint16: shift <= 8 (255 * 256 = 65280 <= 65535).
constexpr int kGaussianShift = 8;
// Largest accepted kernel side; far beyond any useful sigma for 8-bit images, it only bounds
// the work a bad parameter can ask for.
constexpr int kGaussianMaxSize = 255;

// size odd >= 1, sigma > 0 (throws std::invalid_argument otherwise).
GaussianKernel make_gaussian_kernel(int size, double sigma);

// src: CV_8UC1. dst: CV_8UC1 of the same size. Borders replicate-101 like cv::GaussianBlur's
// default (BORDER_REFLECT_101). dst may be src (in place). Throws std::invalid_argument on an
// empty or non-CV_8UC1 src or a kernel that breaks the GaussianKernel invariants.
void gaussian_blur(const cv::Mat& src, cv::Mat& dst, const GaussianKernel& kernel);

// Index of the source sample that BORDER_REFLECT_101 places at position p of a line of len
// samples (len >= 1), the same as cv::borderInterpolate(p, len, cv::BORDER_REFLECT_101).
inline int reflect_101(int p, int len) {
    if (len == 1)
        return 0;
    while (p < 0 || p >= len) {
        if (p < 0)
            p = -p;
        if (p >= len)
            p = 2 * len - 2 - p;
    }
    return p;
}

}  // namespace dm642
