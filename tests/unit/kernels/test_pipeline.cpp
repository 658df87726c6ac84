// The host pipeline end to end on Middlebury Tsukuba against its ground truth, with and without
// a camera gain/offset mismatch; the stage-by-stage sequence of the firmware gives the same
// map; and every bad parameter is an InputError naming it.
#include <gtest/gtest.h>

#include <string>

#include "kernels/errors.h"
#include "kernels/features.h"
#include "kernels/gaussian.h"
#include "kernels/pipeline.h"
#include "kernels/sobel.h"
#include "kernels/stereo_eval.h"

namespace dm642 {
namespace {

std::string error_of(const PipelineParams& p, int w, int h) {
    try {
        validate_pipeline_params(p, w, h);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(PipelineParams, DefaultsAreThePapers) {
    const PipelineParams p;
    EXPECT_EQ(p.window, 15);
    EXPECT_EQ(p.min_disparity, 0);
    EXPECT_EQ(p.max_disparity, 48);
    EXPECT_DOUBLE_EQ(p.confidence_delta, 0.01);
    EXPECT_EQ(p.lr_max_diff, 1);
    EXPECT_EQ(error_of(p, 384, 288), "");
}

TEST(PipelineParams, BadValuesNameTheParameter) {
    PipelineParams p;
    p.window = 14;
    EXPECT_EQ(error_of(p, 384, 288), "algo.window: 14 is even; expected an odd window");
    p.window = 1;
    EXPECT_NE(error_of(p, 384, 288).find("algo.window: 1 is below 3"), std::string::npos);
    p.window = 15;
    EXPECT_NE(error_of(p, 100, 10).find("algo.window: 15 is larger than the 100x10 image"),
              std::string::npos);
    p = PipelineParams{};
    p.min_disparity = 20;
    p.max_disparity = 10;
    EXPECT_NE(error_of(p, 384, 288).find("algo.min_disparity: 20 is above algo.max_disparity 10"),
              std::string::npos);
    p = PipelineParams{};
    p.max_disparity = 384;
    EXPECT_NE(error_of(p, 384, 288).find("algo.max_disparity: 384 is not below the image width"),
              std::string::npos);
    p = PipelineParams{};
    p.min_disparity = -1;
    EXPECT_NE(error_of(p, 384, 288).find("algo.min_disparity"), std::string::npos);
    p = PipelineParams{};
    p.gauss_size = 4;
    EXPECT_NE(error_of(p, 384, 288).find("algo.gauss_size"), std::string::npos);
    p = PipelineParams{};
    p.confidence_delta = 0;
    EXPECT_NE(error_of(p, 384, 288).find("algo.confidence_delta"), std::string::npos);
    p = PipelineParams{};
    p.prefilter_cap = 200;
    EXPECT_NE(error_of(p, 384, 288).find("algo.prefilter_cap"), std::string::npos);
}

TEST(Pipeline, MismatchedImagesAreAnInputError) {
    cv::Mat a(40, 60, CV_8UC1, cv::Scalar(1));
    cv::Mat b(40, 61, CV_8UC1, cv::Scalar(1));
    EXPECT_THROW(run_pipeline(a, b, PipelineParams{}), InputError);
    cv::Mat colour(40, 60, CV_8UC3);
    EXPECT_THROW(run_pipeline(colour, colour, PipelineParams{}), InputError);
}

class PipelineTsukuba : public ::testing::Test {
protected:
    void SetUp() override { pair_ = load_middlebury_pair(DM642_TEST_DATA, "tsukuba"); }
    MiddleburyPair pair_;
};

TEST_F(PipelineTsukuba, AccurateAgainstGroundTruth) {
    const PipelineResult r = run_pipeline(pair_.left, pair_.right, PipelineParams{});
    const DisparityMetrics m = evaluate_disparity(r.disparity, pair_.gt, pair_.mask);
    // Measured 4.21% bad-1 at 63.6% density (docs/accuracy.md); StereoBM is 4.85%.
    EXPECT_LT(m.bad1, 0.05);
    EXPECT_GT(m.density, 0.55);
    // Each filter removes something and never adds.
    const DisparityMetrics raw = evaluate_disparity(r.raw_disparity, pair_.gt, pair_.mask);
    EXPECT_LT(m.bad1, raw.bad1);
    const int raw_n = cv::countNonZero(r.raw_disparity >= 0);
    const int conf_n = cv::countNonZero(r.after_confidence >= 0);
    const int final_n = cv::countNonZero(r.disparity >= 0);
    EXPECT_LE(conf_n, raw_n);
    EXPECT_LT(final_n, conf_n);
    EXPECT_EQ(cv::countNonZero((r.after_confidence >= 0) & (r.raw_disparity < 0)), 0);
    EXPECT_EQ(cv::countNonZero((r.disparity >= 0) & (r.after_confidence < 0)), 0);
    // The workload the cycle model reads is what the maps say.
    const PipelineWorkload& w = r.workload;
    EXPECT_EQ(w.left_matches, raw_n);
    EXPECT_EQ(w.valid_after_confidence, conf_n);
    EXPECT_EQ(w.valid_after_lr, final_n);
    EXPECT_EQ(w.feature_pixels, cv::countNonZero(r.feature_mask));
    EXPECT_EQ(w.disparities, 49);
    EXPECT_EQ(w.confidence_regions, 26 * 20);  // ceil(384/15) x ceil(288/15)
    EXPECT_GT(w.right_searches, 0);
    EXPECT_LE(w.left_searches, w.feature_pixels);
    // Matching ran at features only.
    EXPECT_EQ(cv::countNonZero((r.raw_disparity >= 0) & (r.feature_mask == 0)), 0);
    std::vector<std::string> names;
    for (const StageTiming& t : r.timing)
        names.push_back(t.name);
    EXPECT_EQ(names, (std::vector<std::string>{"gaussian", "prefilter", "sobel", "features",
                                               "match", "confidence", "left_right"}));
}

TEST_F(PipelineTsukuba, GainAndOffsetMismatchDoesNotCollapse) {
    cv::Mat dimmer;
    pair_.right.convertTo(dimmer, CV_8UC1, 0.8, 20.0);
    const PipelineResult r = run_pipeline(pair_.left, dimmer, PipelineParams{});
    const DisparityMetrics m = evaluate_disparity(r.disparity, pair_.gt, pair_.mask);
    // Measured 4.38% at 62.8% (matching on raw Gaussian grey gives 13.0% at 31.1%).
    EXPECT_LT(m.bad1, 0.055);
    EXPECT_GT(m.density, 0.50);
}

TEST_F(PipelineTsukuba, StageByStageEqualsRunPipeline) {
    // The firmware runs the stages one at a time, with the right search after the confidence
    // filter; run_pipeline fuses both searches into one sweep and must give the same map.
    const PipelineParams p;
    const PipelineResult whole = run_pipeline(pair_.left, pair_.right, p);
    const GaussianKernel k = make_gaussian_kernel(p.gauss_size, p.gauss_sigma);
    cv::Mat gl, gr, ml, mr, mag, dir, features, raw, conf, right, final_map;
    gaussian_blur(pair_.left, gl, k);
    gaussian_blur(pair_.right, gr, k);
    pipeline_prefilter(gl, p, ml);
    pipeline_prefilter(gr, p, mr);
    sobel_8dir(gl, mag, dir);
    select_features(mag, pipeline_edge_threshold(mag, p), features);
    const MatchParams mp = pipeline_match_params(p);
    match_sad(ml, mr, features, mp, MatchReference::kLeft, raw);
    confidence_filter(gl, raw, pipeline_confidence_params(p), conf);
    match_sad(ml, mr, left_right_lookup_mask(conf), mp, MatchReference::kRight, right);
    left_right_filter(conf, right, p.lr_max_diff, final_map);
    EXPECT_EQ(cv::countNonZero(raw != whole.raw_disparity), 0);
    EXPECT_EQ(cv::countNonZero(conf != whole.after_confidence), 0);
    EXPECT_EQ(cv::countNonZero(final_map != whole.disparity), 0);
}

TEST_F(PipelineTsukuba, DenseModeMatchesEveryPixel) {
    PipelineParams p;
    p.dense = true;
    p.confidence_threshold = -1;  // off
    p.lr_max_diff = -1;           // off
    const PipelineResult r = run_pipeline(pair_.left, pair_.right, p);
    EXPECT_EQ(r.workload.left_searches, (384 - 14) * (288 - 14));
    EXPECT_EQ(cv::countNonZero(r.disparity != r.raw_disparity), 0);
    EXPECT_EQ(r.workload.right_searches, 0);
}

}  // namespace
}  // namespace dm642
