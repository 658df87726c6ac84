// Fixed-point separable Gaussian. Horizontal pass: uint8 x Q8 taps -> uint16 kept unrounded
// (Q8), vertical pass: uint16 x Q8 taps -> uint32 (Q16), one rounding at the end. That is the
// same arithmetic as OpenCV's bit-exact 8-bit GaussianBlur, so only the tap quantisation can
// make the two differ. Every inner loop is a plain element-wise array expression that GCC
// vectorises with SSE2; for Q8 taps the vertical pass runs in 16-bit lanes (byte split, see
// vertical_row) with the same exact result.
#include "kernels/gaussian.h"

#include <algorithm>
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

namespace {

// Horizontal pass of one padded row c (c[-r..w-1+r] valid): t = sum of taps x pixels,
// unrounded Q(shift) in 16 bits. A symmetric pair first adds its two pixels (<= 510) and
// multiplies once; no partial sum can exceed the final one, 255 << shift <= 65280.
// R > 0 fixes the radius at compile time, so the tap loop unrolls into the pixel loop and
// each output is written once; R == 0 is the any-radius version (tap-outer loops).
template <int R>
void horizontal_row(const uint8_t* __restrict c, int w, int r, const uint16_t* __restrict taps,
                    uint16_t* __restrict t) {
    if constexpr (R > 0) {
        uint16_t tk[R + 1];
        for (int k = 0; k <= R; ++k)
            tk[k] = taps[k];
        for (int x = 0; x < w; ++x) {
            uint16_t acc = static_cast<uint16_t>(tk[0] * c[x]);
            for (int k = 1; k <= R; ++k)
                acc =
                    static_cast<uint16_t>(acc + tk[k] * static_cast<uint16_t>(c[x - k] + c[x + k]));
            t[x] = acc;
        }
    } else {
        const uint16_t t0 = taps[0];
        for (int x = 0; x < w; ++x)
            t[x] = static_cast<uint16_t>(t0 * c[x]);
        for (int k = 1; k <= r; ++k) {
            const uint16_t tk = taps[k];
            const uint8_t* lo = c - k;
            const uint8_t* hi = c + k;
            for (int x = 0; x < w; ++x)
                t[x] = static_cast<uint16_t>(t[x] + tk * static_cast<uint16_t>(lo[x] + hi[x]));
        }
    }
}

// Vertical pass of one output row from the 2r+1 horizontal rows around it (rows[r] is the
// centre): 32-bit sums, one rounding. R as for horizontal_row; acc is scratch for R == 0.
template <int R>
void vertical_row(const uint16_t* const* rows, int w, int r, const uint16_t* taps, uint32_t half,
                  int shift, uint32_t* __restrict acc, uint8_t* __restrict d) {
    if constexpr (R > 0) {
        uint32_t tk[R + 1];
        for (int k = 0; k <= R; ++k)
            tk[k] = taps[k];
        const uint16_t* __restrict row[2 * R + 1];
        for (int i = 0; i <= 2 * R; ++i)
            row[i] = rows[i];
        if (shift == 16) {
            // Q8 x Q8 in 16-bit lanes (twice as many per register as 32-bit): split each
            // horizontal sum H = 256 hi + lo into bytes, so A = sum t hi and B = sum t lo are
            // each at most 255 * 256 and fit uint16. Then V = 256 A + B and
            // (V + 2^15) >> 16 = (A + (B >> 8) + 128) >> 8 exactly, where A + (B >> 8) <= 65280
            // because the result is at most 255.
            uint16_t t16[R + 1];
            for (int k = 0; k <= R; ++k)
                t16[k] = static_cast<uint16_t>(taps[k]);
            for (int x = 0; x < w; ++x) {
                const uint16_t c = row[R][x];
                uint16_t hi = static_cast<uint16_t>(t16[0] * (c >> 8));
                uint16_t lo = static_cast<uint16_t>(t16[0] * (c & 0xFF));
                for (int k = 1; k <= R; ++k) {
                    const uint16_t m = row[R - k][x], p = row[R + k][x];
                    hi = static_cast<uint16_t>(hi +
                                               t16[k] * static_cast<uint16_t>((m >> 8) + (p >> 8)));
                    lo = static_cast<uint16_t>(
                        lo + t16[k] * static_cast<uint16_t>((m & 0xFF) + (p & 0xFF)));
                }
                d[x] = static_cast<uint8_t>(static_cast<uint16_t>(hi + (lo >> 8) + 128) >> 8);
            }
            return;
        }
        for (int x = 0; x < w; ++x) {
            uint32_t a = half + tk[0] * row[R][x];
            for (int k = 1; k <= R; ++k)
                a += tk[k] * (uint32_t{row[R - k][x]} + row[R + k][x]);
            // At most 255 << shift plus the rounding half, so no clamp is needed.
            d[x] = static_cast<uint8_t>(a >> shift);
        }
    } else {
        const uint16_t* c = rows[r];
        const uint32_t t0 = taps[0];
        for (int x = 0; x < w; ++x)
            acc[x] = half + t0 * c[x];
        for (int k = 1; k <= r; ++k) {
            const uint32_t tk = taps[k];
            const uint16_t* lo = rows[r - k];
            const uint16_t* hi = rows[r + k];
            for (int x = 0; x < w; ++x)
                acc[x] += tk * (uint32_t{lo[x]} + hi[x]);
        }
        for (int x = 0; x < w; ++x)
            d[x] = static_cast<uint8_t>(acc[x] >> shift);
    }
}

template <int R>
void blur(const cv::Mat& src, cv::Mat& dst, const std::vector<uint16_t>& taps, int shift) {
    const int w = src.cols;
    const int h = src.rows;
    const int r = static_cast<int>(taps.size()) - 1;
    // The horizontal results live in a ring of 2r+1 rows (what a DSP keeps in on-chip memory):
    // output row y needs exactly the rows y-r..y+r, reflected into the image, and every
    // reflected index lies in that same window, so distinct rows never share a slot. Source
    // row j is consumed before output row j - r is written, which is what makes dst == src
    // (in place) safe.
    const int ring = 2 * r + 1;
    std::vector<uint16_t> tmp(static_cast<size_t>(ring) * w);
    std::vector<uint8_t> pad(w + 2 * r);
    auto slot = [&](int row) { return tmp.data() + static_cast<size_t>(row % ring) * w; };
    const int out_shift = 2 * shift;
    const uint32_t half = out_shift > 0 ? (uint32_t{1} << (out_shift - 1)) : 0;
    std::vector<uint32_t> acc(w);
    std::vector<const uint16_t*> rows(ring);
    int done = 0;  // horizontal rows computed so far
    for (int y = 0; y < h; ++y) {
        for (; done <= std::min(y + r, h - 1); ++done) {
            const uint8_t* s = src.ptr<uint8_t>(done);
            std::copy(s, s + w, pad.begin() + r);
            for (int i = 1; i <= r; ++i) {
                pad[r - i] = s[reflect_101(-i, w)];
                pad[r + w - 1 + i] = s[reflect_101(w - 1 + i, w)];
            }
            horizontal_row<R>(pad.data() + r, w, r, taps.data(), slot(done));
        }
        for (int i = -r; i <= r; ++i)
            rows[r + i] = slot(reflect_101(y + i, h));
        vertical_row<R>(rows.data(), w, r, taps.data(), half, out_shift, acc.data(),
                        dst.ptr<uint8_t>(y));
    }
}

}  // namespace

void gaussian_blur(const cv::Mat& src_in, cv::Mat& dst, const GaussianKernel& kernel) {
    if (src_in.empty() || src_in.type() != CV_8UC1) {
        throw std::invalid_argument("gaussian_blur: src must be a non-empty CV_8UC1 image");
    }
    check_kernel(kernel);
    // A local header keeps the source alive when dst is the same cv::Mat and gets reallocated.
    const cv::Mat src = src_in;
    const int w = src.cols;
    const int h = src.rows;
    const int r = static_cast<int>(kernel.taps.size()) / 2;
    // Taps as uint16 so the multiplies stay in 16 bits in the horizontal pass.
    std::vector<uint16_t> taps(r + 1);
    for (int k = 0; k <= r; ++k)
        taps[k] = static_cast<uint16_t>(kernel.taps[r + k]);

    dst.create(h, w, CV_8UC1);
    switch (r) {
        case 1:
            blur<1>(src, dst, taps, kernel.shift);
            break;
        case 2:
            blur<2>(src, dst, taps, kernel.shift);
            break;
        case 3:
            blur<3>(src, dst, taps, kernel.shift);
            break;
        case 4:
            blur<4>(src, dst, taps, kernel.shift);
            break;
        default:
            blur<0>(src, dst, taps, kernel.shift);
            break;
    }
}

}  // namespace dm642
