#include "kernels/postfilter.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "kernels/errors.h"
#include "kernels/pipeline.h"

namespace dm642 {

namespace {

inline bool has_value(float d) {
    return d >= 0.0f;
}

// The right-view column a left disparity points at; one definition for the filter and the
// lookup mask so the right search runs exactly where the filter reads. Callers pass d >= 0;
// below 2^23 the fraction d - trunc(d) is exact in float, so rounding half away from zero by
// hand equals std::lround without its libm call (a third of left_right_filter's instructions).
inline int right_column(int x, float d) {
    if (d < 8388608.0f) {
        const int t = static_cast<int>(d);
        return x - (t + (d - static_cast<float>(t) >= 0.5f ? 1 : 0));
    }
    return x - static_cast<int>(std::lround(d));
}

void check_disparity(const cv::Mat& m, const char* field) {
    if (m.empty() || m.type() != CV_32FC1) {
        throw_input_error("", field, "expected a non-empty CV_32FC1 disparity map");
    }
}

}  // namespace

double confidence_score(const cv::Mat& grey, const cv::Mat& disparity, const cv::Rect& tile,
                        double delta) {
    int64_t g_sum = 0;
    int64_t g_sq = 0;
    double d_sum = 0;
    double d_sq = 0;
    int64_t n_valued = 0;
    for (int y = tile.y; y < tile.y + tile.height; ++y) {
        const uint8_t* g = grey.ptr<uint8_t>(y);
        const float* d = disparity.ptr<float>(y);
        for (int x = tile.x; x < tile.x + tile.width; ++x) {
            g_sum += g[x];
            g_sq += static_cast<int64_t>(g[x]) * g[x];
            if (has_value(d[x])) {
                d_sum += d[x];
                d_sq += static_cast<double>(d[x]) * d[x];
                ++n_valued;
            }
        }
    }
    if (n_valued == 0)
        return -1.0;
    const double n = static_cast<double>(tile.area());
    const double g_mean = static_cast<double>(g_sum) / n;
    const double g_var = std::max(0.0, static_cast<double>(g_sq) / n - g_mean * g_mean);
    const double d_mean = d_sum / static_cast<double>(n_valued);
    const double d_var = std::max(0.0, d_sq / static_cast<double>(n_valued) - d_mean * d_mean);
    return g_var / (d_var + delta);
}

ConfidenceStats confidence_filter(const cv::Mat& grey, const cv::Mat& disparity,
                                  const ConfidenceParams& params, cv::Mat& out) {
    check_disparity(disparity, "confidence.disparity");
    if (grey.type() != CV_8UC1 || grey.size() != disparity.size()) {
        throw_input_error("", "confidence.grey", "expected CV_8UC1 of the disparity map's size");
    }
    if (params.region < 1) {
        throw_input_error("", "algo.confidence_region",
                          std::to_string(params.region) + " is not a positive region side");
    }
    if (!(params.delta > 0)) {
        throw_input_error("", "algo.confidence_delta", "expected a positive delta");
    }
    if (!(params.threshold >= 0)) {
        throw_input_error("", "algo.confidence_threshold", "expected a threshold >= 0");
    }
    ConfidenceStats stats;
    // A fresh buffer as clone() gives (no Mat sharing out's old buffer sees the change), but
    // from out's allocator, which the pipeline points at its kept result buffers.
    cv::Mat fresh;
    fresh.allocator = out.allocator;
    disparity.copyTo(fresh);
    out = fresh;
    for (int ty = 0; ty < disparity.rows; ty += params.region) {
        for (int tx = 0; tx < disparity.cols; tx += params.region) {
            const cv::Rect tile(tx, ty, std::min(params.region, disparity.cols - tx),
                                std::min(params.region, disparity.rows - ty));
            ++stats.regions;
            const double f = confidence_score(grey, disparity, tile, params.delta);
            if (f < 0 || f >= params.threshold)
                continue;
            ++stats.regions_removed;
            out(tile).setTo(kNoDisparity);
        }
    }
    for (int y = 0; y < out.rows; ++y) {
        const float* d = out.ptr<float>(y);
        for (int x = 0; x < out.cols; ++x)
            stats.survivors += has_value(d[x]) ? 1 : 0;
    }
    return stats;
}

LeftRightStats left_right_filter(const cv::Mat& left_disparity, const cv::Mat& right_disparity,
                                 double max_diff, cv::Mat& out) {
    check_disparity(left_disparity, "left_right.left");
    check_disparity(right_disparity, "left_right.right");
    if (left_disparity.size() != right_disparity.size()) {
        throw_input_error("", "left_right", "left and right disparity maps differ in size");
    }
    if (!(max_diff >= 0))
        throw_input_error("", "algo.lr_max_diff", "expected >= 0");
    LeftRightStats stats;
    out.create(left_disparity.size(), CV_32FC1);
    out.setTo(kNoDisparity);
    const int w = left_disparity.cols;
    for (int y = 0; y < left_disparity.rows; ++y) {
        const float* dl = left_disparity.ptr<float>(y);
        const float* dr = right_disparity.ptr<float>(y);
        float* o = out.ptr<float>(y);
        for (int x = 0; x < w; ++x) {
            const float d2 = dl[x];
            if (!has_value(d2))
                continue;
            ++stats.checked;
            const int xr = right_column(x, d2);
            if (xr < 0 || xr >= w)
                continue;
            const float d1 = dr[xr];
            if (!has_value(d1) || std::fabs(d1 - d2) > max_diff)
                continue;
            o[x] = 0.5f * (d1 + d2);
            ++stats.survivors;
        }
    }
    return stats;
}

cv::Mat left_right_lookup_mask(const cv::Mat& left_disparity) {
    check_disparity(left_disparity, "left_right.left");
    cv::Mat mask = cv::Mat::zeros(left_disparity.size(), CV_8UC1);
    const int w = left_disparity.cols;
    for (int y = 0; y < left_disparity.rows; ++y) {
        const float* dl = left_disparity.ptr<float>(y);
        uint8_t* m = mask.ptr<uint8_t>(y);
        for (int x = 0; x < w; ++x) {
            if (!has_value(dl[x]))
                continue;
            const int xr = right_column(x, dl[x]);
            if (xr >= 0 && xr < w)
                m[xr] = 255;
        }
    }
    return mask;
}

}  // namespace dm642
