// run_pipeline hands out result maps from buffers kept between calls (kernels/pipeline.cpp):
// a kept result must not change when later calls run, and a call on reused buffers must give
// exactly what a first call gives (every map fully rewritten, nothing left from the buffer's
// previous frame).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "kernels/pipeline.h"
#include "kernels/stereo_eval.h"

namespace dm642 {
namespace {

bool same_bits(const cv::Mat& a, const cv::Mat& b) {
    if (a.size() != b.size() || a.type() != b.type())
        return false;
    for (int y = 0; y < a.rows; ++y) {
        if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0)
            return false;
    }
    return true;
}

void expect_same_result(const PipelineResult& a, const PipelineResult& b) {
    EXPECT_TRUE(same_bits(a.disparity, b.disparity));
    EXPECT_TRUE(same_bits(a.raw_disparity, b.raw_disparity));
    EXPECT_TRUE(same_bits(a.after_confidence, b.after_confidence));
    EXPECT_TRUE(same_bits(a.left_filtered, b.left_filtered));
    EXPECT_TRUE(same_bits(a.feature_mask, b.feature_mask));
}

PipelineResult deep_copy(const PipelineResult& r) {
    PipelineResult c = r;
    c.disparity = r.disparity.clone();
    c.raw_disparity = r.raw_disparity.clone();
    c.after_confidence = r.after_confidence.clone();
    c.left_filtered = r.left_filtered.clone();
    c.feature_mask = r.feature_mask.clone();
    return c;
}

TEST(PipelineBuffers, KeptResultSurvivesLaterCalls) {
    const MiddleburyPair pair = load_middlebury_pair(DM642_TEST_DATA, "tsukuba");
    const PipelineResult kept = run_pipeline(pair.left, pair.right, PipelineParams{});
    const PipelineResult copy = deep_copy(kept);
    PipelineParams other;
    other.dense = true;
    other.max_disparity = 20;
    for (int i = 0; i < 3; ++i) {
        const PipelineResult later = run_pipeline(pair.left, pair.right, other);
        EXPECT_NE(later.disparity.data, kept.disparity.data);
        EXPECT_FALSE(same_bits(later.disparity, kept.disparity));  // the calls differ
    }
    expect_same_result(kept, copy);
}

TEST(PipelineBuffers, ReusedBuffersGiveTheFirstCallsResult) {
    const MiddleburyPair pair = load_middlebury_pair(DM642_TEST_DATA, "tsukuba");
    const PipelineResult first = deep_copy(run_pipeline(pair.left, pair.right, PipelineParams{}));
    // Fill the kept buffers with another call's maps, free them, then repeat the first call.
    PipelineParams other;
    other.dense = true;
    other.max_disparity = 20;
    other.confidence_threshold = -1;
    std::vector<const uchar*> filler_buffers;
    {
        const PipelineResult filler = run_pipeline(pair.left, pair.right, other);
        for (const cv::Mat* m : {&filler.disparity, &filler.raw_disparity, &filler.after_confidence,
                                 &filler.left_filtered, &filler.feature_mask})
            filler_buffers.push_back(m->data);
    }
    const PipelineResult again = run_pipeline(pair.left, pair.right, PipelineParams{});
    // Not vacuous: the repeated call did get buffers the filler had written.
    int reused = 0;
    for (const cv::Mat* m : {&again.disparity, &again.raw_disparity, &again.after_confidence,
                             &again.left_filtered, &again.feature_mask})
        reused += std::count(filler_buffers.begin(), filler_buffers.end(), m->data) > 0;
    EXPECT_GE(reused, 3);
    expect_same_result(first, again);
}

}  // namespace
}  // namespace dm642
