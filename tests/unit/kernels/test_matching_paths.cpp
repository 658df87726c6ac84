// The fused sweep's two vector paths (kernels/matching.h MatchVectorPath): the 16-lane AVX2
// selection must give the portable SSE2 path's maps and counts bit for bit, on real pairs and
// on random images across the parameters that change its lane logic (disparity range and
// offset, uniqueness, sub-pixel, widths that leave a partial block, sparse masks).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include <opencv2/imgproc.hpp>

#include "kernels/matching.h"
#include "kernels/pipeline.h"
#include "kernels/stereo_eval.h"
#include "tests/support/test_images.h"

namespace dm642 {
namespace {

using dm642::testing::random_image;
using dm642::testing::random_mask;

// Bitwise, so that -0.0f against 0.0f or any other float difference shows.
int differing_pixels(const cv::Mat& a, const cv::Mat& b) {
    EXPECT_EQ(a.size(), b.size());
    EXPECT_EQ(a.type(), CV_32FC1);
    int n = 0;
    for (int y = 0; y < a.rows; ++y)
        for (int x = 0; x < a.cols; ++x)
            n += std::memcmp(&a.at<float>(y, x), &b.at<float>(y, x), sizeof(float)) != 0;
    return n;
}

struct PathRun {
    cv::Mat left, right;
    MatchStats left_stats, right_stats;
};

PathRun run(MatchVectorPath path, const cv::Mat& l, const cv::Mat& r, const cv::Mat& mask,
            const MatchParams& p) {
    set_match_vector_path(path);
    PathRun out;
    out.left_stats = match_sad_both(l, r, mask, p, out.left, out.right, &out.right_stats);
    set_match_vector_path(MatchVectorPath::kAuto);
    return out;
}

void expect_paths_agree(const cv::Mat& l, const cv::Mat& r, const cv::Mat& mask,
                        const MatchParams& p) {
    const PathRun fast = run(MatchVectorPath::kAuto, l, r, mask, p);
    const PathRun portable = run(MatchVectorPath::kPortable, l, r, mask, p);
    EXPECT_EQ(differing_pixels(fast.left, portable.left), 0) << "left view";
    EXPECT_EQ(differing_pixels(fast.right, portable.right), 0) << "right view";
    EXPECT_EQ(fast.left_stats.searches, portable.left_stats.searches);
    EXPECT_EQ(fast.left_stats.matches, portable.left_stats.matches);
    EXPECT_EQ(fast.right_stats.searches, portable.right_stats.searches);
    EXPECT_EQ(fast.right_stats.matches, portable.right_stats.matches);
    // Not vacuous: the run found disparities in both views.
    EXPECT_GT(portable.left_stats.matches, 0);
    EXPECT_GT(portable.right_stats.matches, 0);
}

bool avx2_present() {
    set_match_vector_path(MatchVectorPath::kAuto);
    return std::string(match_vector_path()) == "avx2";
}

TEST(MatchingPaths, PortableSwitchSelectsSse2) {
    set_match_vector_path(MatchVectorPath::kPortable);
    const std::string forced = match_vector_path();
    set_match_vector_path(MatchVectorPath::kAuto);
    EXPECT_NE(forced, "avx2");
}

TEST(MatchingPaths, Avx2EqualsPortableOnTheMiddleburyPairs) {
    if (!avx2_present())
        GTEST_SKIP() << "this CPU has no AVX2: only the portable path exists here";
    for (const char* name : {"tsukuba", "venus", "aloe"}) {
        SCOPED_TRACE(name);
        const MiddleburyPair pair = load_middlebury_pair(DM642_TEST_DATA, name);
        PipelineParams pp;
        cv::Mat gl, gr;
        cv::GaussianBlur(pair.left, gl, cv::Size(5, 5), 1.0);
        cv::GaussianBlur(pair.right, gr, cv::Size(5, 5), 1.0);
        cv::Mat ml, mr;
        pipeline_prefilter(gl, pp, ml);
        pipeline_prefilter(gr, pp, mr);
        for (int max_d : {48, 80}) {
            SCOPED_TRACE(max_d);
            pp.max_disparity = max_d;
            expect_paths_agree(ml, mr, cv::Mat(), pipeline_match_params(pp));
            expect_paths_agree(ml, mr, random_mask(ml.cols, ml.rows, 0.3, 7),
                               pipeline_match_params(pp));
        }
    }
}

TEST(MatchingPaths, Avx2EqualsPortableAcrossParameters) {
    if (!avx2_present())
        GTEST_SKIP() << "this CPU has no AVX2: only the portable path exists here";
    struct Case {
        int w, h, window, min_d, max_d, uniqueness;
        bool subpixel;
        double mask_share;
    };
    const Case cases[] = {
        {160, 40, 15, 0, 48, 15, true, 1.0}, {173, 37, 15, 0, 48, 15, true, 0.5},
        {181, 30, 9, 3, 20, 0, true, 1.0},   {200, 25, 5, 5, 64, 200, false, 0.2},
        {97, 21, 7, 0, 7, 15, true, 1.0},    {130, 30, 15, 10, 47, 15, true, 0.05},
        {250, 24, 3, 0, 120, 60, true, 0.7}, {64, 20, 11, 0, 40, 15, false, 1.0},
    };
    uint32_t seed = 1;
    for (const Case& c : cases) {
        SCOPED_TRACE(std::to_string(c.w) + "x" + std::to_string(c.h) + " window " +
                     std::to_string(c.window) + " d " + std::to_string(c.min_d) + ".." +
                     std::to_string(c.max_d) + " u " + std::to_string(c.uniqueness));
        // Low-contrast noise (values <= 60) keeps 15x15 sums in 15 bits, the path under test.
        const cv::Mat l = random_image(c.w, c.h, 60, seed++);
        cv::Mat r;
        const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -(c.min_d + 4), 0, 1, 0);
        cv::warpAffine(l, r, shift, l.size(), cv::INTER_NEAREST, cv::BORDER_REFLECT_101);
        cv::Mat noise = random_image(c.w, c.h, 3, seed++);
        r = r + noise;
        MatchParams p;
        p.window = c.window;
        p.min_disparity = c.min_d;
        p.max_disparity = c.max_d;
        p.uniqueness_pct = c.uniqueness;
        p.subpixel = c.subpixel;
        const cv::Mat mask =
            c.mask_share >= 1.0 ? cv::Mat() : random_mask(c.w, c.h, c.mask_share, seed++);
        expect_paths_agree(l, r, mask, p);
    }
}

}  // namespace
}  // namespace dm642
