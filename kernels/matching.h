// SAD block matching of the paper's 3.3 (window W x W, disparities min..max), at feature pixels
// or at every pixel, with the left or the right image as reference. Exact definitions (cost,
// borders, sub-pixel fit, uniqueness, "no value") are in docs/matching.md.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

namespace dm642 {

// Which view the disparity map belongs to.
//  kLeft:  L(x, y) matches R(x - d, y).
//  kRight: R(x, y) matches L(x + d, y).
enum class MatchReference { kLeft, kRight };

struct MatchParams {
    int window = 15;  // odd, >= 3
    int min_disparity = 0;
    int max_disparity = 48;   // inclusive
    bool subpixel = true;     // parabola through the minimum and its two neighbours
    int uniqueness_pct = 15;  // 0 = no uniqueness test
};

struct MatchStats {
    int64_t searches = 0;  // pixels where a search ran (in the mask, window and range inside)
    int64_t matches = 0;   // pixels that got a disparity
};

// left, right: CV_8UC1, same size (the matching images, e.g. prefilter_xsobel of the Gaussian
// output). mask: CV_8UC1 of the same size (non-zero = search here) or empty = every pixel.
// disparity: CV_32FC1 of the reference view, kNoDisparity (pipeline.h) where there is none.
// min_cost (optional): CV_32SC1, the SAD at the chosen integer disparity, -1 where none.
// Throws InputError on bad parameters or mismatched images.
MatchStats match_sad(const cv::Mat& left, const cv::Mat& right, const cv::Mat& mask,
                     const MatchParams& params, MatchReference reference, cv::Mat& disparity,
                     cv::Mat* min_cost = nullptr);

// Both views in one sweep, as the pipeline runs them: left_disparity is exactly match_sad(...,
// kLeft, left_disparity), and right_disparity is exactly match_sad(..., kRight, ...) with mask =
// left_right_lookup_mask(left_disparity) (kernels/postfilter.h), because the right-view SAD at
// (x_r, d) is the left-view SAD at (x_r + d, d): the right search costs no second sweep.
MatchStats match_sad_both(const cv::Mat& left, const cv::Mat& right, const cv::Mat& mask,
                          const MatchParams& params, cv::Mat& left_disparity,
                          cv::Mat& right_disparity, MatchStats* right_stats = nullptr);

// The same result computed by direct window sums at every (pixel, disparity): slow, obviously
// correct, the oracle the fast path is tested against.
MatchStats match_sad_reference(const cv::Mat& left, const cv::Mat& right, const cv::Mat& mask,
                               const MatchParams& params, MatchReference reference,
                               cv::Mat& disparity, cv::Mat* min_cost = nullptr);

// The vector path of match_sad_both's fused sweep (15-bit sums): the portable SSE2 path, or
// its 16-lane AVX2 selection where the CPU has AVX2 (detected at run time; the build targets
// plain SSE2). Both give bit-identical maps; kPortable forces SSE2 process-wide (tests compare
// the two, benchmarks measure both). match_vector_path() names the path now taken: "avx2",
// "sse2" or "generic" (no SSE2).
enum class MatchVectorPath { kAuto, kPortable };
void set_match_vector_path(MatchVectorPath path);
const char* match_vector_path();

// The matching pre-filter (StereoBM's idea): x-Sobel of src (3x3, BORDER_REFLECT_101), clipped
// to [-cap, cap] and shifted by cap, so CV_8UC1 values 0..2*cap. It removes the grey offset
// between the cameras and compresses their gain difference. cap in 1..127.
void prefilter_xsobel(const cv::Mat& src, int cap, cv::Mat& dst);

// Sub-pixel offset of the parabola through (-1, c_minus), (0, c0), (1, c_plus), in (-0.5, 0.5);
// 0 when the three points are not a strict minimum.
float parabola_offset(int32_t c_minus, int32_t c0, int32_t c_plus);

}  // namespace dm642
