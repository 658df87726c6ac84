// Fixed-point separable Gaussian. Horizontal pass: uint8 x Q8 taps -> uint16 kept unrounded
// (Q8), vertical pass: uint16 x Q8 taps -> uint32 (Q16), one rounding at the end. That is the
// same arithmetic as OpenCV's bit-exact 8-bit GaussianBlur, so only the tap quantisation can
// make the two differ. Loops run tap-outer, pixel-inner so every inner loop is a plain
// element-wise array expression that GCC vectorises with SSE2.
#include "kernels/gaussian.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dm642 {

GaussianKernel make_gaussian_kernel(int size, double sigma) {
    if (size < 1 || size % 2 == 0 || size > kGaussianMaxSize) {
        throw std::invalid_argument("gaussian kernel size must be odd in 1.." +
                                    std::to_string(kGaussianMaxSize) + ", got " +
                                    std::to_string(size));
    }
    if (!(sigma > 0) || !std::isfinite(sigma)) {
        throw std::invalid_argument("gaussian sigma must be a finite number > 0, got " +
                                    std::to_string(sigma));
    }
    const int radius = size / 2;
    std::vector<double> g(size);
    double sum = 0;
    for (int i = 0; i < size; ++i) {
        const double x = i - radius;
        g[i] = std::exp(-x * x / (2 * sigma * sigma));
        sum += g[i];
    }
    GaussianKernel k;
    k.shift = kGaussianShift;
    const int one = 1 << k.shift;
    k.taps.resize(size);
    // Rounded from the tails inward with error diffusion: each tap takes the rounding error of
    // the one outside it, so every partial sum from a tail stays within half an LSB of the
    // exact one. The centre tap takes the residue, which keeps the kernel symmetric and its
    // sum exactly one (flat regions stay flat). This is also OpenCV's quantisation of its
    // bit-exact 8-bit GaussianBlur kernel, which is what lets the tests compare pixel for pixel.
    double err = 0;
    int32_t tails = 0;
    for (int i = 0; i < radius; ++i) {
        const double want = g[i] / sum * one + err;
        const auto tap = static_cast<int32_t>(std::lround(want));
        err = want - tap;
        k.taps[i] = k.taps[size - 1 - i] = tap;
        tails += 2 * tap;
    }
    k.taps[radius] = one - tails;
    return k;
}

namespace {

void check_kernel(const GaussianKernel& k) {
    const int n = static_cast<int>(k.taps.size());
    if (n < 1 || n % 2 == 0 || n > kGaussianMaxSize) {
        throw std::invalid_argument("gaussian_blur: kernel length must be odd in 1..255");
    }
    if (k.shift < 0 || k.shift > kGaussianShift) {
        throw std::invalid_argument("gaussian_blur: kernel shift must be in 0..8");
    }
    int64_t sum = 0;
    for (int i = 0; i < n; ++i) {
        if (k.taps[i] < 0 || k.taps[i] != k.taps[n - 1 - i]) {
            throw std::invalid_argument("gaussian_blur: taps must be non-negative and symmetric");
        }
        sum += k.taps[i];
    }
    if (sum != (int64_t{1} << k.shift)) {
        throw std::invalid_argument("gaussian_blur: taps must sum to 1 << shift");
    }
}

}  // namespace

void gaussian_blur(const cv::Mat& src, cv::Mat& dst, const GaussianKernel& kernel) {
    if (src.empty() || src.type() != CV_8UC1) {
        throw std::invalid_argument("gaussian_blur: src must be a non-empty CV_8UC1 image");
    }
    check_kernel(kernel);
    const int w = src.cols;
    const int h = src.rows;
    const int r = static_cast<int>(kernel.taps.size()) / 2;
    // Taps as uint16 so the multiplies stay in 16 bits in the horizontal pass.
    std::vector<uint16_t> taps(r + 1);
    for (int k = 0; k <= r; ++k)
        taps[k] = static_cast<uint16_t>(kernel.taps[r + k]);

    // Horizontal pass over the whole image first: the vertical pass then reads only tmp, which
    // is what makes dst == src safe.
    cv::Mat tmp(h, w, CV_16UC1);
    std::vector<uint8_t> pad(w + 2 * r);
    for (int y = 0; y < h; ++y) {
        const uint8_t* s = src.ptr<uint8_t>(y);
        for (int x = 0; x < w; ++x)
            pad[r + x] = s[x];
        for (int i = 1; i <= r; ++i) {
            pad[r - i] = s[reflect_101(-i, w)];
            pad[r + w - 1 + i] = s[reflect_101(w - 1 + i, w)];
        }
        uint16_t* t = tmp.ptr<uint16_t>(y);
        const uint8_t* c = pad.data() + r;
        const uint16_t t0 = taps[0];
        for (int x = 0; x < w; ++x)
            t[x] = static_cast<uint16_t>(t0 * c[x]);
        // A symmetric pair first adds its two pixels (<= 510) and multiplies once; no partial
        // sum can exceed the final one, 255 << shift <= 65280.
        for (int k = 1; k <= r; ++k) {
            const uint16_t tk = taps[k];
            const uint8_t* lo = c - k;
            const uint8_t* hi = c + k;
            for (int x = 0; x < w; ++x) {
                t[x] = static_cast<uint16_t>(t[x] + tk * static_cast<uint16_t>(lo[x] + hi[x]));
            }
        }
    }

    dst.create(h, w, CV_8UC1);
    const int out_shift = 2 * kernel.shift;
    const uint32_t half = out_shift > 0 ? (uint32_t{1} << (out_shift - 1)) : 0;
    std::vector<uint32_t> acc(w);
    std::vector<const uint16_t*> rows(2 * r + 1);
    for (int y = 0; y < h; ++y) {
        for (int i = -r; i <= r; ++i)
            rows[r + i] = tmp.ptr<uint16_t>(reflect_101(y + i, h));
        const uint16_t* c = rows[r];
        const uint32_t t0 = taps[0];
        uint32_t* a = acc.data();
        for (int x = 0; x < w; ++x)
            a[x] = half + t0 * c[x];
        for (int k = 1; k <= r; ++k) {
            const uint32_t tk = taps[k];
            const uint16_t* lo = rows[r - k];
            const uint16_t* hi = rows[r + k];
            for (int x = 0; x < w; ++x)
                a[x] += tk * (uint32_t{lo[x]} + hi[x]);
        }
        uint8_t* d = dst.ptr<uint8_t>(y);
        // The sum is at most 255 << out_shift plus the rounding half, so no clamp is needed.
        for (int x = 0; x < w; ++x)
            d[x] = static_cast<uint8_t>(a[x] >> out_shift);
    }
}

}  // namespace dm642
