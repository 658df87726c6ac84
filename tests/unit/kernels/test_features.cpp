// Feature selection and the default threshold rule on crafted magnitudes with known counts.
#include "kernels/features.h"

#include "kernels/gaussian.h"
#include "kernels/sobel.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dm642 {
namespace {

// Row y holds the value y * cols + x: every value 0..N-1 once.
cv::Mat ramp(int rows, int cols) {
    cv::Mat m(rows, cols, CV_16UC1);
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x)
            m.at<uint16_t>(y, x) = static_cast<uint16_t>(y * cols + x);
    return m;
}

TEST(SelectFeatures, CountsAndMarksMagnitudesAtOrAboveThreshold) {
    const cv::Mat m = ramp(10, 30);  // values 0..299
    for (int t : {-5, 0, 1, 100, 299, 300, 70000}) {
        cv::Mat mask;
        const int64_t n = select_features(m, t, mask);
        const int64_t expect = t <= 0 ? 300 : t >= 300 ? 0 : 300 - t;
        EXPECT_EQ(n, expect) << t;
        ASSERT_EQ(mask.type(), CV_8UC1);
        ASSERT_EQ(mask.size(), m.size());
        EXPECT_EQ(cv::countNonZero(mask), expect) << t;
        for (int y = 0; y < m.rows; ++y)
            for (int x = 0; x < m.cols; ++x)
                ASSERT_EQ(mask.at<uint8_t>(y, x), m.at<uint16_t>(y, x) >= t ? 255 : 0);
    }
}

TEST(SelectFeatures, RoiLargeValuesAndBadInput) {
    cv::Mat m(5, 7, CV_16UC1, cv::Scalar(65535));
    m.at<uint16_t>(2, 3) = 0;
    cv::Mat mask;
    EXPECT_EQ(select_features(m, 65535, mask), 34);
    EXPECT_EQ(select_features(m(cv::Rect(2, 1, 3, 3)), 1, mask), 8);
    EXPECT_EQ(mask.at<uint8_t>(1, 1), 0);
    EXPECT_THROW(select_features(cv::Mat(), 1, mask), std::invalid_argument);
    EXPECT_THROW(select_features(cv::Mat(3, 3, CV_16SC1, cv::Scalar(0)), 1, mask),
                 std::invalid_argument);
    EXPECT_THROW(default_edge_threshold(cv::Mat(3, 3, CV_8UC1, cv::Scalar(0))),
                 std::invalid_argument);
}

TEST(SelectFeatures, MaskMayBeTheMagnitudeObject) {
    cv::Mat m = ramp(4, 5);  // 0..19
    const int64_t n = select_features(m, 15, m);
    EXPECT_EQ(n, 5);
    ASSERT_EQ(m.type(), CV_8UC1);
    EXPECT_EQ(cv::countNonZero(m), 5);
    EXPECT_EQ(m.at<uint8_t>(3, 4), 255);
    EXPECT_EQ(m.at<uint8_t>(2, 4), 0);  // value 14
}

TEST(DefaultEdgeThreshold, MedianRule) {
    // 300 values 0..299: the largest t with >= 150 pixels at or above it is 150.
    EXPECT_EQ(median_edge_magnitude(ramp(10, 30)), 150);
    // 7 values 0..6: need 4 at or above -> 3.
    EXPECT_EQ(median_edge_magnitude(ramp(1, 7)), 3);
    // Textured image (median 150): capped at the texture level.
    EXPECT_EQ(default_edge_threshold(ramp(10, 30)), kEdgeThresholdTexture);
    // Low contrast: half the pixels at 9, half at 2 -> median 9 lies inside the clamp.
    cv::Mat low(4, 4, CV_16UC1, cv::Scalar(2));
    low(cv::Rect(0, 0, 4, 2)).setTo(9);
    EXPECT_EQ(median_edge_magnitude(low), 9);
    EXPECT_EQ(default_edge_threshold(low), 9);
    cv::Mat mask;
    EXPECT_EQ(select_features(low, default_edge_threshold(low), mask), 8);
    // Flat (noise-free) image: never below the floor, so nothing is selected.
    const cv::Mat flat(8, 8, CV_16UC1, cv::Scalar(0));
    EXPECT_EQ(median_edge_magnitude(flat), 0);
    EXPECT_EQ(default_edge_threshold(flat), kEdgeThresholdFloor);
    EXPECT_EQ(select_features(flat, default_edge_threshold(flat), mask), 0);
    // Values past the histogram's range still count.
    EXPECT_EQ(median_edge_magnitude(cv::Mat(3, 3, CV_16UC1, cv::Scalar(5000))), 1023);
}

TEST(DefaultEdgeThreshold, EqualsClampedMedianOnRandomMagnitudes) {
    // The fast search must agree with the histogram definition whatever the distribution:
    // medians below, inside and above the clamp range.
    cv::RNG rng(5);
    for (int i = 0; i < 200; ++i) {
        const int rows = 1 + rng.uniform(0, 40), cols = 1 + rng.uniform(0, 40);
        cv::Mat m(rows, cols, CV_16UC1);
        rng.fill(m, cv::RNG::UNIFORM, 0, 1 + rng.uniform(0, 30));
        const int expect =
            std::clamp(median_edge_magnitude(m), kEdgeThresholdFloor, kEdgeThresholdTexture);
        ASSERT_EQ(default_edge_threshold(m), expect) << rows << "x" << cols << " case " << i;
        const int t = rng.uniform(-2, 35);
        cv::Mat mask;
        ASSERT_EQ(count_at_or_above(m, t), select_features(m, t, mask));
    }
}

// On the Middlebury pairs the matching stage needs at least 25 % of the pixels as features
// with texture; the rule must keep well above that and never the flat majority.
TEST(DefaultEdgeThreshold, KeepsEnoughTexturedPixelsOnMiddlebury) {
    for (const char* name : {"middlebury2001/tsukuba/imL.png", "middlebury2001/venus/imL.png"}) {
        const cv::Mat src =
            cv::imread(std::string(DM642_TEST_DATA) + "/" + name, cv::IMREAD_GRAYSCALE);
        ASSERT_FALSE(src.empty()) << name;
        cv::Mat smooth, mag, dir, mask;
        gaussian_blur(src, smooth, make_gaussian_kernel(5, 1.0));
        sobel_8dir(smooth, mag, dir);
        const int t = default_edge_threshold(mag);
        const double share = double(select_features(mag, t, mask)) / double(mag.total());
        EXPECT_GE(share, 0.5) << name;
        EXPECT_LT(share, 0.95) << name;
        RecordProperty(std::string(name) + "_threshold", t);
    }
}

}  // namespace
}  // namespace dm642
