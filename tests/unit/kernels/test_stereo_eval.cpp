// Middlebury loading and metrics on crafted maps, the aloe mask rule, and the StereoBM runner.
#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>

#include "kernels/errors.h"
#include "kernels/stereo_eval.h"

namespace dm642 {
namespace {

TEST(Metrics, CraftedMap) {
    const cv::Mat gt = (cv::Mat_<float>(1, 5) << 5, 5, 5, 0, 8);
    const cv::Mat d = (cv::Mat_<float>(1, 5) << 5.5f, 7.0f, -1.0f, 3.0f, 11.5f);
    const cv::Mat mask = (cv::Mat_<uint8_t>(1, 5) << 255, 255, 255, 255, 0);
    const DisparityMetrics m = evaluate_disparity(d, gt, mask);
    EXPECT_EQ(m.mask_pixels, 3);  // gt 0 is unknown, pixel 4 is outside the mask
    EXPECT_EQ(m.valued_pixels, 2);
    EXPECT_DOUBLE_EQ(m.density, 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(m.bad1, 0.5);  // |7 - 5| = 2 > 1
    EXPECT_DOUBLE_EQ(m.bad2, 0.0);  // 2 is not > 2
    const DisparityMetrics all = evaluate_disparity(d, gt, cv::Mat());
    EXPECT_EQ(all.mask_pixels, 4);
    EXPECT_DOUBLE_EQ(all.bad2, 1.0 / 3.0);  // 11.5 vs 8
}

TEST(Metrics, AloeMaskKeepsPixelsSeenConsistentlyByBothViews) {
    cv::Mat gl(1, 10, CV_32FC1, cv::Scalar(0));
    cv::Mat gr(1, 10, CV_32FC1, cv::Scalar(0));
    gl.at<float>(0, 6) = 3.0f;  // right(3) = 3.5: kept
    gr.at<float>(0, 3) = 3.5f;
    gl.at<float>(0, 7) = 2.0f;  // right(5) = 0 (unknown): dropped
    gl.at<float>(0, 9) = 4.0f;  // right(5) unknown too
    gl.at<float>(0, 8) = 2.0f;  // right(6) = 6: occluded in the right view, dropped
    gr.at<float>(0, 6) = 6.0f;
    gl.at<float>(0, 1) = 3.0f;  // points outside the right image
    const cv::Mat mask = aloe_nonocc_mask(gl, gr);
    EXPECT_EQ(mask.at<uint8_t>(0, 6), 255);
    EXPECT_EQ(cv::countNonZero(mask), 1);
}

TEST(Loading, TsukubaGroundTruthAndMask) {
    const MiddleburyPair p = load_middlebury_pair(DM642_TEST_DATA, "tsukuba");
    ASSERT_EQ(p.left.size(), cv::Size(384, 288));
    ASSERT_EQ(p.left.type(), CV_8UC1);
    double lo = 0, hi = 0;
    cv::minMaxLoc(p.gt, &lo, &hi, nullptr, nullptr, p.mask);
    // Palette decoded to grey and divided by 16: the scene spans 5..14 px.
    EXPECT_DOUBLE_EQ(lo, 5.0);
    EXPECT_DOUBLE_EQ(hi, 14.0);
    // The 18-pixel unknown border is outside the mask.
    EXPECT_EQ(cv::countNonZero(p.mask(cv::Rect(0, 0, 384, 18))), 0);
    EXPECT_GT(cv::countNonZero(p.mask), 0.7 * 348 * 252);
}

TEST(Loading, VenusAndAloeScales) {
    const MiddleburyPair v = load_middlebury_pair(DM642_TEST_DATA, "venus");
    double lo = 0, hi = 0;
    cv::minMaxLoc(v.gt, &lo, &hi, nullptr, nullptr, v.mask);
    EXPECT_GE(lo, 3.0);
    EXPECT_LE(hi, 19.75);
    const MiddleburyPair a = load_middlebury_pair(DM642_TEST_DATA, "aloe");
    ASSERT_EQ(a.left.size(), cv::Size(427, 370));
    cv::minMaxLoc(a.gt, &lo, &hi, nullptr, nullptr, a.mask);
    EXPECT_GT(lo, 14.0);
    EXPECT_LT(hi, 71.0);
    const double share = cv::countNonZero(a.mask) / static_cast<double>(a.mask.total());
    EXPECT_GT(share, 0.6);
    EXPECT_LT(share, 0.98);
}

TEST(Loading, ErrorsNameTheFile) {
    EXPECT_THROW(load_middlebury_pair(DM642_TEST_DATA, "cones"), InputError);
    try {
        load_middlebury_pair("/nonexistent-dm642-data", "venus");
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(
            std::string(e.what()).find("/nonexistent-dm642-data/middlebury2001/venus/imL.png"),
            std::string::npos);
    }
}

TEST(StereoBM, NumDisparitiesRoundsUpTo16) {
    EXPECT_EQ(stereobm_num_disparities(48), 48);
    EXPECT_EQ(stereobm_num_disparities(80), 80);
    EXPECT_EQ(stereobm_num_disparities(50), 64);
    EXPECT_EQ(stereobm_num_disparities(1), 16);
}

TEST(StereoBM, TsukubaAsPublishedInDesign) {
    const MiddleburyPair p = load_middlebury_pair(DM642_TEST_DATA, "tsukuba");
    const int threads = cv::getNumThreads();
    const cv::Mat d = run_stereobm(p.left, p.right, StereoBMParams{});
    EXPECT_EQ(cv::getNumThreads(), threads);  // single thread only for the call
    ASSERT_EQ(d.type(), CV_32FC1);
    const DisparityMetrics m = evaluate_disparity(d, p.gt, p.mask);
    // DESIGN.md section 8: 4.8% bad-1 at 82% density. Without the /16 it would be ~100% bad.
    EXPECT_NEAR(m.bad1, 0.048, 0.005);
    EXPECT_NEAR(m.density, 0.82, 0.02);
}

}  // namespace
}  // namespace dm642
