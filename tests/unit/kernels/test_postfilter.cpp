// Post-filters on inputs whose answer is known by construction, and the left-right check on
// the Venus ground truth of both views.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <random>

#include "kernels/errors.h"
#include "kernels/pipeline.h"
#include "kernels/postfilter.h"

namespace dm642 {
namespace {

TEST(Confidence, ScoreOfAHandComputedTile) {
    cv::Mat grey = (cv::Mat_<uint8_t>(2, 2) << 0, 2, 0, 2);  // mean 1, variance 1
    cv::Mat disp = (cv::Mat_<float>(2, 2) << 1, 3, kNoDisparity, 1);
    // Valued disparities 1, 3, 1: mean 5/3, variance (2 * 4/9 + 16/9) / 3 = 8/9.
    EXPECT_NEAR(confidence_score(grey, disp, cv::Rect(0, 0, 2, 2), 0.01), 1.0 / (8.0 / 9 + 0.01),
                1e-9);
    cv::Mat none(2, 2, CV_32FC1, cv::Scalar(kNoDisparity));
    EXPECT_LT(confidence_score(grey, none, cv::Rect(0, 0, 2, 2), 0.01), 0);
}

TEST(Confidence, FlatRegionWithNoisyDisparityIsRemovedTexturedKept) {
    // Left 30 columns: random texture with a constant disparity (a good match); right 30: one
    // grey level with disparities all over the range (what SAD gives on no texture).
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> grey_dist(0, 255);
    std::uniform_real_distribution<float> disp_dist(0.0f, 48.0f);
    cv::Mat grey(30, 60, CV_8UC1, cv::Scalar(128));
    cv::Mat disp(30, 60, CV_32FC1);
    for (int y = 0; y < 30; ++y) {
        for (int x = 0; x < 60; ++x) {
            if (x < 30) {
                grey.at<uint8_t>(y, x) = static_cast<uint8_t>(grey_dist(rng));
                disp.at<float>(y, x) = 12.0f + (x % 2) * 0.5f;
            } else {
                disp.at<float>(y, x) = disp_dist(rng);
            }
        }
    }
    ConfidenceParams p;
    p.region = 15;
    p.threshold = 2.0;
    cv::Mat out;
    const ConfidenceStats s = confidence_filter(grey, disp, p, out);
    EXPECT_EQ(s.regions, 8);
    EXPECT_EQ(s.regions_removed, 4);
    EXPECT_EQ(s.survivors, 30 * 30);
    EXPECT_EQ(cv::countNonZero(out(cv::Rect(0, 0, 30, 30)) != disp(cv::Rect(0, 0, 30, 30))), 0);
    EXPECT_EQ(cv::countNonZero(out(cv::Rect(30, 0, 30, 30)) >= 0), 0);
}

TEST(Confidence, PartialTilesAtTheBorderAndBadParameters) {
    cv::Mat grey(10, 17, CV_8UC1, cv::Scalar(7));
    cv::Mat disp(10, 17, CV_32FC1, cv::Scalar(3.0f));
    ConfidenceParams p;
    p.region = 8;
    cv::Mat out;
    // Tiles 8x8, 8x8, 1x8, and the 2-row strip below: 6 tiles, all flat grey -> f = 0, removed.
    const ConfidenceStats s = confidence_filter(grey, disp, p, out);
    EXPECT_EQ(s.regions, 6);
    EXPECT_EQ(s.survivors, 0);
    p.region = 0;
    EXPECT_THROW(confidence_filter(grey, disp, p, out), InputError);
    p.region = 8;
    p.delta = 0;
    EXPECT_THROW(confidence_filter(grey, disp, p, out), InputError);
}

TEST(LeftRight, ConsistentPairsAreAveragedInconsistentRemoved) {
    cv::Mat left(1, 20, CV_32FC1, cv::Scalar(kNoDisparity));
    cv::Mat right(1, 20, CV_32FC1, cv::Scalar(kNoDisparity));
    left.at<float>(0, 10) = 4.0f;   // reads right(6)
    right.at<float>(0, 6) = 4.5f;   // consistent: kept as 4.25
    left.at<float>(0, 15) = 3.6f;   // round(3.6) = 4: reads right(11)
    right.at<float>(0, 11) = 5.0f;  // |5 - 3.6| > 1: removed
    right.at<float>(0, 12) = 3.6f;  // would be consistent if we truncated instead of rounding
    left.at<float>(0, 2) = 5.0f;    // points outside the image: removed
    left.at<float>(0, 18) = 1.0f;   // right(17) has no value: removed
    left.at<float>(0, 8) = 2.0f;    // reads right(6) = 4.5: |4.5 - 2| > 1, removed
    cv::Mat out;
    const LeftRightStats s = left_right_filter(left, right, 1.0, out);
    EXPECT_EQ(s.checked, 5);
    EXPECT_EQ(s.survivors, 1);
    EXPECT_FLOAT_EQ(out.at<float>(0, 10), 4.25f);
    EXPECT_EQ(cv::countNonZero(out >= 0), 1);

    const cv::Mat lookup = left_right_lookup_mask(left);
    EXPECT_EQ(lookup.at<uint8_t>(0, 6), 255);
    EXPECT_EQ(lookup.at<uint8_t>(0, 11), 255);
    EXPECT_EQ(lookup.at<uint8_t>(0, 17), 255);
    EXPECT_EQ(cv::countNonZero(lookup), 3);  // 10 and 8 both read 6; 2 points outside
}

TEST(LeftRight, BoundIsInclusive) {
    cv::Mat left(1, 10, CV_32FC1, cv::Scalar(kNoDisparity));
    cv::Mat right(1, 10, CV_32FC1, cv::Scalar(kNoDisparity));
    left.at<float>(0, 5) = 2.0f;
    right.at<float>(0, 3) = 3.0f;
    cv::Mat out;
    EXPECT_EQ(left_right_filter(left, right, 1.0, out).survivors, 1);
    EXPECT_EQ(left_right_filter(left, right, 0.5, out).survivors, 0);
}

TEST(LeftRight, VenusGroundTruthOfBothViewsIsConsistent) {
    const std::string dir = std::string(DM642_TEST_DATA) + "/middlebury2001/venus/";
    cv::Mat gl, gr;
    cv::imread(dir + "groundtruth.png", cv::IMREAD_GRAYSCALE).convertTo(gl, CV_32FC1, 1.0 / 8);
    cv::imread(dir + "disp6.pgm", cv::IMREAD_GRAYSCALE).convertTo(gr, CV_32FC1, 1.0 / 8);
    const cv::Mat nonocc = cv::imread(dir + "nonocc.png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gl.empty());
    ASSERT_FALSE(gr.empty());
    cv::Mat out;
    left_right_filter(gl, gr, 1.0, out);
    // Non-occluded pixels are seen by both cameras, so their true disparities agree.
    const int nonocc_pixels = cv::countNonZero(nonocc);
    const int kept = cv::countNonZero((out >= 0) & (nonocc > 0));
    EXPECT_GT(kept, 0.97 * nonocc_pixels);
    // And the kept value is the mean of the two views, within the GT's own 1/8 px steps.
    cv::Mat diff;
    cv::absdiff(out, gl, diff);
    double worst = 0;
    cv::minMaxLoc(diff, nullptr, &worst, nullptr, nullptr, (out >= 0) & (nonocc > 0));
    EXPECT_LE(worst, 0.5);
}

}  // namespace
}  // namespace dm642
