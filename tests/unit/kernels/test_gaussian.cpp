// The fixed-point Gaussian against the exact sampled Gaussian (taps) and against OpenCV's
// cv::GaussianBlur on real images (pixels).
#include "kernels/gaussian.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/test_images.h"

namespace dm642 {
namespace {

using dm642::testing::load_test_grey;
const auto& kImages = dm642::testing::kMiddleburyLeftViews;

struct SizeSigma {
    int size;
    double sigma;
};
const SizeSigma kKernels[] = {{3, 0.8}, {5, 1.0}, {7, 1.5}, {9, 2.0}, {11, 1.2}};

TEST(GaussianKernel, TapsSumToOneAndAreSymmetric) {
    for (const auto& ks : kKernels) {
        const GaussianKernel k = make_gaussian_kernel(ks.size, ks.sigma);
        ASSERT_EQ(static_cast<int>(k.taps.size()), ks.size);
        EXPECT_EQ(k.shift, 8);
        EXPECT_EQ(std::accumulate(k.taps.begin(), k.taps.end(), 0), 1 << k.shift);
        for (int i = 0; i < ks.size; ++i) {
            EXPECT_EQ(k.taps[i], k.taps[ks.size - 1 - i]);
            EXPECT_GE(k.taps[i], 0);
        }
    }
}

TEST(GaussianKernel, TapsFollowTheSampledGaussian) {
    // Error diffusion keeps every partial sum from the tail within half an LSB of the exact
    // one, so each tap is within one LSB of exact and the centre within one as well.
    for (const auto& ks : kKernels) {
        const GaussianKernel k = make_gaussian_kernel(ks.size, ks.sigma);
        const int r = ks.size / 2;
        std::vector<double> g(ks.size);
        double sum = 0;
        for (int i = 0; i < ks.size; ++i) {
            g[i] = std::exp(-(i - r) * (i - r) / (2 * ks.sigma * ks.sigma));
            sum += g[i];
        }
        double exact_partial = 0;
        int quant_partial = 0;
        for (int i = 0; i < ks.size; ++i) {
            const double exact = g[i] / sum * 256;
            EXPECT_NEAR(k.taps[i], exact, 1.0) << "size " << ks.size << " tap " << i;
            if (i < r) {
                exact_partial += exact;
                quant_partial += k.taps[i];
                EXPECT_NEAR(quant_partial, exact_partial, 0.5 + 1e-9);
            }
        }
    }
}

TEST(GaussianKernel, KnownTaps) {
    // Worked by hand in docs/kernels.md: sigma 1, size 5 -> 13.95, 62.51, 103.07 (x 256).
    const GaussianKernel k = make_gaussian_kernel(5, 1.0);
    EXPECT_EQ(k.taps, (std::vector<int32_t>{14, 62, 104, 62, 14}));
    EXPECT_EQ(make_gaussian_kernel(1, 3.0).taps, (std::vector<int32_t>{256}));
}

TEST(GaussianKernel, BadArgumentsThrow) {
    EXPECT_THROW(make_gaussian_kernel(4, 1.0), std::invalid_argument);
    EXPECT_THROW(make_gaussian_kernel(0, 1.0), std::invalid_argument);
    EXPECT_THROW(make_gaussian_kernel(-3, 1.0), std::invalid_argument);
    EXPECT_THROW(make_gaussian_kernel(kGaussianMaxSize + 2, 1.0), std::invalid_argument);
    EXPECT_THROW(make_gaussian_kernel(5, 0.0), std::invalid_argument);
    EXPECT_THROW(make_gaussian_kernel(5, -1.0), std::invalid_argument);
    EXPECT_THROW(make_gaussian_kernel(5, std::nan("")), std::invalid_argument);
    EXPECT_THROW(make_gaussian_kernel(5, INFINITY), std::invalid_argument);
}

TEST(GaussianBlur, BadArgumentsThrow) {
    const GaussianKernel good = make_gaussian_kernel(5, 1.0);
    cv::Mat dst;
    EXPECT_THROW(gaussian_blur(cv::Mat(), dst, good), std::invalid_argument);
    EXPECT_THROW(gaussian_blur(cv::Mat(8, 8, CV_16UC1, cv::Scalar(0)), dst, good),
                 std::invalid_argument);
    EXPECT_THROW(gaussian_blur(cv::Mat(8, 8, CV_8UC3, cv::Scalar(0)), dst, good),
                 std::invalid_argument);
    const cv::Mat src(8, 8, CV_8UC1, cv::Scalar(7));
    GaussianKernel bad = good;
    bad.taps[2] += 1;  // sum != 256
    EXPECT_THROW(gaussian_blur(src, dst, bad), std::invalid_argument);
    bad = good;
    bad.taps = {10, 236, 10, 0};  // even length
    EXPECT_THROW(gaussian_blur(src, dst, bad), std::invalid_argument);
    bad = good;
    bad.taps = {20, 226, 10};  // asymmetric
    EXPECT_THROW(gaussian_blur(src, dst, bad), std::invalid_argument);
    bad = good;
    bad.shift = 9;  // 255 << 9 would overflow the 16-bit intermediate
    bad.taps = {100, 312, 100};
    EXPECT_THROW(gaussian_blur(src, dst, bad), std::invalid_argument);
    bad = good;
    bad.taps = {-10, 276, -10};
    EXPECT_THROW(gaussian_blur(src, dst, bad), std::invalid_argument);
}

// The acceptance criterion is one grey level; the arithmetic is the same as OpenCV's 8-bit
// path, so the expectation on the count of differing pixels is reported, not assumed.
TEST(GaussianBlur, WithinOneGreyLevelOfOpenCvOnRealImages) {
    for (const char* name : kImages) {
        const cv::Mat src = load_test_grey(name);
        ASSERT_FALSE(src.empty());
        for (const auto& ks : kKernels) {
            cv::Mat ours, ref, diff;
            gaussian_blur(src, ours, make_gaussian_kernel(ks.size, ks.sigma));
            cv::GaussianBlur(src, ref, cv::Size(ks.size, ks.size), ks.sigma, ks.sigma,
                             cv::BORDER_REFLECT_101);
            ASSERT_EQ(ours.type(), CV_8UC1);
            ASSERT_EQ(ours.size(), src.size());
            cv::absdiff(ours, ref, diff);
            double max_diff = 0;
            cv::minMaxLoc(diff, nullptr, &max_diff);
            EXPECT_LE(max_diff, 1.0) << name << " size " << ks.size << " sigma " << ks.sigma;
            RecordProperty(std::string(name) + "_" + std::to_string(ks.size) + "_differing",
                           cv::countNonZero(diff));
        }
    }
}

// An independent float reference: the 2-D convolution with the quantised taps computed in
// double and rounded once. Our result must be that exactly (one rounding, no overflow).
TEST(GaussianBlur, EqualsExactConvolutionWithTheQuantisedTaps) {
    cv::RNG rng(42);
    cv::Mat src(37, 53, CV_8UC1);
    rng.fill(src, cv::RNG::UNIFORM, 0, 256);
    src.at<uint8_t>(0, 0) = 255;
    for (const auto& ks : kKernels) {
        const GaussianKernel k = make_gaussian_kernel(ks.size, ks.sigma);
        cv::Mat ours;
        gaussian_blur(src, ours, k);
        const int r = ks.size / 2;
        for (int y = 0; y < src.rows; ++y) {
            for (int x = 0; x < src.cols; ++x) {
                double s = 0;
                for (int j = -r; j <= r; ++j) {
                    for (int i = -r; i <= r; ++i) {
                        const int yy =
                            cv::borderInterpolate(y + j, src.rows, cv::BORDER_REFLECT_101);
                        const int xx =
                            cv::borderInterpolate(x + i, src.cols, cv::BORDER_REFLECT_101);
                        s += double(k.taps[r + j]) * k.taps[r + i] * src.at<uint8_t>(yy, xx);
                    }
                }
                const int expect = static_cast<int>(std::floor(s / 65536.0 + 0.5));
                ASSERT_EQ(ours.at<uint8_t>(y, x), expect)
                    << "size " << ks.size << " at " << x << "," << y;
            }
        }
    }
}

TEST(GaussianBlur, SaturatedAndFlatImagesStayFlat) {
    for (int v : {0, 1, 128, 254, 255}) {
        const cv::Mat src(20, 31, CV_8UC1, cv::Scalar(v));
        cv::Mat dst;
        gaussian_blur(src, dst, make_gaussian_kernel(7, 1.5));
        EXPECT_EQ(cv::countNonZero(dst != v), 0) << v;
    }
}

TEST(GaussianBlur, InPlaceAndRoiAndTinyImages) {
    const cv::Mat full = load_test_grey(kImages[0]);
    ASSERT_FALSE(full.empty());
    const GaussianKernel k = make_gaussian_kernel(7, 1.5);
    // A non-continuous ROI is processed as an image of its own (its own borders).
    const cv::Mat roi = full(cv::Rect(13, 21, 101, 77));
    cv::Mat ours, ref;
    gaussian_blur(roi, ours, k);
    gaussian_blur(roi.clone(), ref, k);
    EXPECT_EQ(cv::countNonZero(ours != ref), 0);
    cv::Mat inplace = roi.clone();
    gaussian_blur(inplace, inplace, k);
    EXPECT_EQ(cv::countNonZero(inplace != ref), 0);
    // Images smaller than the kernel still reflect like cv::borderInterpolate.
    for (const cv::Size sz : {cv::Size(1, 1), cv::Size(1, 5), cv::Size(2, 3), cv::Size(5, 2)}) {
        cv::Mat tiny(sz, CV_8UC1);
        cv::randu(tiny, 0, 256);
        cv::Mat a, b;
        gaussian_blur(tiny, a, k);
        cv::GaussianBlur(tiny, b, cv::Size(7, 7), 1.5, 1.5, cv::BORDER_REFLECT_101);
        cv::Mat diff;
        cv::absdiff(a, b, diff);
        double max_diff = 0;
        cv::minMaxLoc(diff, nullptr, &max_diff);
        EXPECT_LE(max_diff, 1.0) << sz;
    }
}

TEST(GaussianBlur, SizeOneIsIdentityAndLargeKernelsFollowOpenCv) {
    const cv::Mat src = load_test_grey(kImages[1]);
    ASSERT_FALSE(src.empty());
    cv::Mat same;
    gaussian_blur(src, same, make_gaussian_kernel(1, 0.5));
    EXPECT_EQ(cv::countNonZero(same != src), 0);
    // A radius beyond the compiled ones and a kernel wider than a tiny image.
    cv::Mat ours, ref, diff;
    gaussian_blur(src, ours, make_gaussian_kernel(31, 5.0));
    cv::GaussianBlur(src, ref, cv::Size(31, 31), 5.0, 5.0, cv::BORDER_REFLECT_101);
    cv::absdiff(ours, ref, diff);
    double max_diff = 0;
    cv::minMaxLoc(diff, nullptr, &max_diff);
    EXPECT_LE(max_diff, 1.0);
}

TEST(Reflect101, MatchesOpenCv) {
    for (int len : {1, 2, 3, 7}) {
        for (int p = -15; p < len + 15; ++p) {
            EXPECT_EQ(reflect_101(p, len), cv::borderInterpolate(p, len, cv::BORDER_REFLECT_101))
                << p << " " << len;
        }
    }
}

}  // namespace
}  // namespace dm642
