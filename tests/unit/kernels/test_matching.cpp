// The fast SAD matcher against its brute-force reference (exact integer costs and disparities),
// plus cases whose answer is known by construction: a pure shift, a periodic pattern the
// uniqueness test must reject, the borders, the parabola and the pre-filter.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "kernels/errors.h"
#include "kernels/matching.h"
#include "kernels/pipeline.h"
#include "kernels/postfilter.h"
#include "tests/support/test_images.h"

namespace dm642 {
namespace {

using dm642::testing::random_image;
using dm642::testing::random_mask;

// Exact equality, kNoDisparity included (both maps are written by the same decision code, so
// identical integer costs must give bit-identical floats).
void expect_same_map(const cv::Mat& a, const cv::Mat& b) {
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.type(), b.type());
    int differences = 0;
    for (int y = 0; y < a.rows; ++y) {
        for (int x = 0; x < a.cols; ++x) {
            const bool same = a.type() == CV_32FC1 ? a.at<float>(y, x) == b.at<float>(y, x)
                                                   : a.at<int32_t>(y, x) == b.at<int32_t>(y, x);
            if (!same && ++differences <= 5) {
                ADD_FAILURE() << "differs at (" << x << ", " << y << ")";
            }
        }
    }
    EXPECT_EQ(differences, 0);
}

void expect_fast_equals_reference(const cv::Mat& left, const cv::Mat& right, const cv::Mat& mask,
                                  const MatchParams& p) {
    for (MatchReference ref : {MatchReference::kLeft, MatchReference::kRight}) {
        SCOPED_TRACE(ref == MatchReference::kLeft ? "left reference" : "right reference");
        cv::Mat fast_d, fast_c, slow_d, slow_c;
        const MatchStats fs = match_sad(left, right, mask, p, ref, fast_d, &fast_c);
        const MatchStats ss = match_sad_reference(left, right, mask, p, ref, slow_d, &slow_c);
        EXPECT_EQ(fs.searches, ss.searches);
        EXPECT_EQ(fs.matches, ss.matches);
        EXPECT_GT(ss.matches, 0);
        expect_same_map(fast_c, slow_c);
        expect_same_map(fast_d, slow_d);
    }
}

cv::Mat tsukuba_crop(const char* file, int x, int y, int w, int h) {
    const cv::Mat full = cv::imread(
        std::string(DM642_TEST_DATA) + "/middlebury2001/tsukuba/" + file, cv::IMREAD_GRAYSCALE);
    EXPECT_FALSE(full.empty());
    return full(cv::Rect(x, y, w, h)).clone();
}

TEST(Matching, FastEqualsReferenceOnRandomImagesDense) {
    // 15-bit sums (window 5 over 0..255), the signed SSE2 path.
    const cv::Mat l = random_image(41, 23, 255, 1);
    const cv::Mat r = random_image(41, 23, 255, 2);
    MatchParams p;
    p.window = 5;
    p.min_disparity = 0;
    p.max_disparity = 12;
    p.uniqueness_pct = 0;
    expect_fast_equals_reference(l, r, cv::Mat(), p);
    p.uniqueness_pct = 15;
    p.min_disparity = 3;
    expect_fast_equals_reference(l, r, cv::Mat(), p);
    // 64 disparities fill the SSE2 selection's lane mask exactly; 71 take the generic path.
    const cv::Mat wl = random_image(110, 12, 255, 13);
    const cv::Mat wr = random_image(110, 12, 255, 14);
    p.min_disparity = 0;
    for (int max_d : {63, 70}) {
        SCOPED_TRACE(max_d);
        p.max_disparity = max_d;
        expect_fast_equals_reference(wl, wr, cv::Mat(), p);
    }
}

TEST(Matching, FastEqualsReferenceAtEverySumWidth) {
    // Window 15 over 0..255 needs 16-bit unsigned sums, window 17 needs 32 bits.
    for (int window : {15, 17}) {
        SCOPED_TRACE(window);
        const cv::Mat l = random_image(60, 30, 255, 3);
        const cv::Mat r = random_image(60, 30, 255, 4);
        MatchParams p;
        p.window = window;
        p.max_disparity = 20;
        p.uniqueness_pct = 5;
        expect_fast_equals_reference(l, r, random_mask(60, 30, 0.5, 5), p);
    }
}

TEST(Matching, FastEqualsReferenceOnRealImagesFeatureAndDense) {
    cv::Mat l, r;
    prefilter_xsobel(tsukuba_crop("imL.png", 100, 100, 90, 40), 31, l);
    prefilter_xsobel(tsukuba_crop("imR.png", 100, 100, 90, 40), 31, r);
    MatchParams p;
    p.max_disparity = 20;
    expect_fast_equals_reference(l, r, cv::Mat(), p);
    expect_fast_equals_reference(l, r, random_mask(90, 40, 0.3, 6), p);
    p.subpixel = false;
    p.uniqueness_pct = 0;
    expect_fast_equals_reference(l, r, random_mask(90, 40, 0.3, 7), p);
}

TEST(Matching, BothViewsInOneSweepEqualSeparateSearches) {
    cv::Mat l, r;
    prefilter_xsobel(tsukuba_crop("imL.png", 40, 60, 160, 50), 31, l);
    prefilter_xsobel(tsukuba_crop("imR.png", 40, 60, 160, 50), 31, r);
    const cv::Mat mask = random_mask(160, 50, 0.6, 8);
    MatchParams p;
    p.max_disparity = 24;
    cv::Mat both_l, both_r, sep_l, sep_r;
    MatchStats right_stats;
    const MatchStats ls = match_sad_both(l, r, mask, p, both_l, both_r, &right_stats);
    match_sad(l, r, mask, p, MatchReference::kLeft, sep_l);
    const MatchStats rs =
        match_sad(l, r, left_right_lookup_mask(sep_l), p, MatchReference::kRight, sep_r);
    expect_same_map(both_l, sep_l);
    expect_same_map(both_r, sep_r);
    EXPECT_EQ(right_stats.searches, rs.searches);
    EXPECT_EQ(right_stats.matches, rs.matches);
    EXPECT_GT(ls.matches, 1000);
}

TEST(Matching, BothViewsEqualSeparateSearchesAcrossParameters) {
    // The fused sweep's SSE2 path (15-bit sums) selects 8 pixels at a time from a
    // disparity-major table: widths that end mid-block, ranges that are not a multiple of 8,
    // min_disparity > 0, the border-clipped ranges, uniqueness and sub-pixel on and off.
    struct Case {
        int w, h, window, min_d, max_d, uniq;
        bool subpixel;
        double share;
    };
    const Case cases[] = {{77, 31, 5, 0, 12, 15, true, 1.0},
                          {93, 29, 7, 3, 30, 0, false, 0.5},
                          {61, 20, 3, 0, 47, 25, true, 0.8},
                          {120, 24, 9, 5, 5, 15, true, 1.0},
                          {101, 27, 5, 2, 64, 40, true, 0.7}};
    uint32_t seed = 20;
    for (const Case& c : cases) {
        SCOPED_TRACE(::testing::Message() << c.w << "x" << c.h << " window " << c.window << " "
                                          << c.min_d << ".." << c.max_d);
        // Values 0..(32767 / window^2) keep the sums in 15 bits.
        const int top = std::min(255, 32767 / (c.window * c.window));
        const cv::Mat l = random_image(c.w, c.h, top, seed++);
        const cv::Mat r = random_image(c.w, c.h, top, seed++);
        const cv::Mat mask = c.share >= 1.0 ? cv::Mat() : random_mask(c.w, c.h, c.share, seed++);
        MatchParams p;
        p.window = c.window;
        p.min_disparity = c.min_d;
        p.max_disparity = c.max_d;
        p.uniqueness_pct = c.uniq;
        p.subpixel = c.subpixel;
        cv::Mat both_l, both_r, sep_l, sep_r, ref_l, ref_r;
        MatchStats right_stats;
        const MatchStats ls = match_sad_both(l, r, mask, p, both_l, both_r, &right_stats);
        const MatchStats ss = match_sad(l, r, mask, p, MatchReference::kLeft, sep_l);
        const MatchStats rs =
            match_sad(l, r, left_right_lookup_mask(sep_l), p, MatchReference::kRight, sep_r);
        match_sad_reference(l, r, mask, p, MatchReference::kLeft, ref_l);
        match_sad_reference(l, r, left_right_lookup_mask(ref_l), p, MatchReference::kRight, ref_r);
        expect_same_map(both_l, sep_l);
        expect_same_map(both_r, sep_r);
        expect_same_map(both_l, ref_l);
        expect_same_map(both_r, ref_r);
        EXPECT_EQ(ls.searches, ss.searches);
        EXPECT_EQ(ls.matches, ss.matches);
        EXPECT_EQ(right_stats.searches, rs.searches);
        EXPECT_EQ(right_stats.matches, rs.matches);
        EXPECT_GT(right_stats.matches, 0);
    }
}

TEST(Matching, PureShiftIsFoundExactly) {
    // R(x, y) = L(x + 7, y): every left pixel with a full search range must find d = 7 with
    // a zero cost, and every right pixel (R(x) = L(x + 7)) too.
    const int shift = 7;
    const cv::Mat wide = random_image(100, 30, 200, 9);
    const cv::Mat l = wide(cv::Rect(0, 0, 80, 30)).clone();
    const cv::Mat r = wide(cv::Rect(shift, 0, 80, 30)).clone();
    cv::Mat ld, rd, cost;
    MatchParams p;
    p.window = 7;
    p.max_disparity = 16;
    p.subpixel = false;
    match_sad(l, r, cv::Mat(), p, MatchReference::kLeft, ld, &cost);
    match_sad(l, r, cv::Mat(), p, MatchReference::kRight, rd);
    const int r_half = p.window / 2;
    int checked = 0;
    for (int y = r_half; y < 30 - r_half; ++y) {
        for (int x = r_half + p.max_disparity; x < 80 - r_half; ++x) {
            ASSERT_EQ(ld.at<float>(y, x), 7.0f) << x << "," << y;
            ASSERT_EQ(cost.at<int32_t>(y, x), 0);
            ++checked;
        }
        for (int x = r_half; x < 80 - r_half - p.max_disparity; ++x) {
            ASSERT_EQ(rd.at<float>(y, x), 7.0f) << x << "," << y;
        }
    }
    EXPECT_GT(checked, 500);
}

TEST(Matching, NoValueWhereTheWindowOrTheRangeLeavesTheImage) {
    const cv::Mat l = random_image(50, 20, 255, 10);
    const cv::Mat r = random_image(50, 20, 255, 11);
    MatchParams p;
    p.window = 5;
    p.min_disparity = 4;
    p.max_disparity = 10;
    p.uniqueness_pct = 0;  // every searched pixel then gets a value
    cv::Mat ld, rd;
    const MatchStats ls = match_sad(l, r, cv::Mat(), p, MatchReference::kLeft, ld);
    const MatchStats rs = match_sad(l, r, cv::Mat(), p, MatchReference::kRight, rd);
    for (int y = 0; y < 20; ++y) {
        for (int x = 0; x < 50; ++x) {
            const bool rows_in = y >= 2 && y <= 17;
            // Left: window inside (2 <= x <= 47) and d = min fits (x - 4 - 2 >= 0).
            const bool left_has = rows_in && x >= 6 && x <= 47;
            // Right: window inside and x + 4 + 2 <= 49.
            const bool right_has = rows_in && x >= 2 && x <= 43;
            EXPECT_EQ(ld.at<float>(y, x) >= 0, left_has) << x << "," << y;
            EXPECT_EQ(rd.at<float>(y, x) >= 0, right_has) << x << "," << y;
            if (left_has) {
                // The range is clipped to the disparities whose window fits: d <= x - 2.
                EXPECT_LE(ld.at<float>(y, x), static_cast<float>(std::min(10, x - 2)));
            }
        }
    }
    EXPECT_EQ(ls.searches, 16 * 42);
    EXPECT_EQ(rs.searches, 16 * 42);
}

TEST(Matching, UniquenessRejectsAPeriodicPattern) {
    // Vertical stripes of period 6: shifts d and d + 6 match equally well.
    cv::Mat l(20, 60, CV_8UC1);
    for (int x = 0; x < 60; ++x)
        l.col(x).setTo((x % 6) * 40);
    cv::Mat r = l.clone();
    MatchParams p;
    p.window = 5;
    p.max_disparity = 20;
    cv::Mat strict, loose;
    const MatchStats s = match_sad(l, r, cv::Mat(), p, MatchReference::kLeft, strict);
    p.uniqueness_pct = 0;
    const MatchStats n = match_sad(l, r, cv::Mat(), p, MatchReference::kLeft, loose);
    EXPECT_GT(s.searches, 0);
    // Only where the clipped range (d <= x - 2) cannot reach the second minimum at d = 6.
    EXPECT_EQ(cv::countNonZero(strict(cv::Rect(8, 0, 52, 20)) >= 0), 0);
    EXPECT_EQ(s.matches, 16 * 6);
    EXPECT_EQ(n.matches, n.searches);
    // Without the test the first (smallest) of the tied minima wins.
    EXPECT_EQ(loose.at<float>(10, 40), 0.0f);
}

TEST(Matching, ParabolaOffset) {
    EXPECT_FLOAT_EQ(parabola_offset(4, 0, 4), 0.0f);
    EXPECT_FLOAT_EQ(parabola_offset(8, 0, 4), 4.0f / 24.0f);
    EXPECT_FLOAT_EQ(parabola_offset(4, 0, 8), -4.0f / 24.0f);
    EXPECT_FLOAT_EQ(parabola_offset(10, 10, 10), 0.0f);  // flat: no refinement
    EXPECT_FLOAT_EQ(parabola_offset(3, 5, 9), 0.0f);     // not a minimum
}

TEST(Matching, SubpixelRefinesTowardsTheCheaperNeighbour) {
    cv::Mat l, r;
    prefilter_xsobel(tsukuba_crop("imL.png", 150, 120, 100, 40), 31, l);
    prefilter_xsobel(tsukuba_crop("imR.png", 150, 120, 100, 40), 31, r);
    MatchParams p;
    p.max_disparity = 20;
    cv::Mat integer, refined;
    p.subpixel = false;
    match_sad(l, r, cv::Mat(), p, MatchReference::kLeft, integer);
    p.subpixel = true;
    match_sad(l, r, cv::Mat(), p, MatchReference::kLeft, refined);
    int fractional = 0;
    for (int y = 0; y < 40; ++y) {
        for (int x = 0; x < 100; ++x) {
            const float a = integer.at<float>(y, x);
            const float b = refined.at<float>(y, x);
            ASSERT_EQ(a >= 0, b >= 0);
            if (a < 0)
                continue;
            EXPECT_LE(std::fabs(a - b), 0.5f);
            fractional += a != b;
        }
    }
    EXPECT_GT(fractional, 100);
}

TEST(Matching, PrefilterIsClippedXSobel) {
    const cv::Mat src = tsukuba_crop("imL.png", 0, 0, 64, 48);
    cv::Mat ours, gx, expected;
    prefilter_xsobel(src, 31, ours);
    cv::Sobel(src, gx, CV_16S, 1, 0, 3);  // BORDER_REFLECT_101 default
    gx = cv::max(cv::min(gx, 31), -31);
    gx.convertTo(expected, CV_8U, 1.0, 31.0);
    EXPECT_EQ(cv::countNonZero(ours != expected), 0);
}

TEST(Matching, BadInputIsAnInputError) {
    const cv::Mat l = random_image(30, 20, 255, 12);
    cv::Mat d;
    MatchParams p;
    p.window = 4;
    EXPECT_THROW(match_sad(l, l, cv::Mat(), p, MatchReference::kLeft, d), InputError);
    p.window = 5;
    p.min_disparity = 6;
    p.max_disparity = 5;
    EXPECT_THROW(match_sad(l, l, cv::Mat(), p, MatchReference::kLeft, d), InputError);
    p.min_disparity = 0;
    EXPECT_THROW(
        match_sad(l, l(cv::Rect(0, 0, 29, 20)).clone(), cv::Mat(), p, MatchReference::kLeft, d),
        InputError);
    cv::Mat colour(20, 30, CV_8UC3);
    EXPECT_THROW(match_sad(colour, colour, cv::Mat(), p, MatchReference::kLeft, d), InputError);
}

}  // namespace
}  // namespace dm642
