// Feature selection: one compare per pixel, counted in the same pass.
#include "kernels/features.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace dm642 {

namespace {

void check_magnitude(const cv::Mat& magnitude, const char* who) {
    if (magnitude.empty() || magnitude.type() != CV_16UC1) {
        throw std::invalid_argument(std::string(who) + ": magnitude must be a non-empty CV_16UC1");
    }
}

}  // namespace

int64_t select_features(const cv::Mat& magnitude_in, int threshold, cv::Mat& mask) {
    check_magnitude(magnitude_in, "select_features");
    // A local header keeps the input alive even when mask is the same cv::Mat as magnitude.
    const cv::Mat magnitude = magnitude_in;
    const int w = magnitude.cols;
    const int h = magnitude.rows;
    if (threshold > 65535) {
        mask = cv::Mat::zeros(h, w, CV_8UC1);
        return 0;
    }
    // Reusing mask's buffer spares fresh pages on every frame; never reuse the input's.
    if (mask.datastart != nullptr && mask.datastart == magnitude.datastart)
        mask.release();
    mask.create(h, w, CV_8UC1);
    int64_t count = 0;
    // Every 16-bit value passes a threshold <= 0, so clamping keeps the compare in 16 bits.
    const uint16_t t = static_cast<uint16_t>(std::max(threshold, 0));
    for (int y = 0; y < h; ++y) {
        const uint16_t* m = magnitude.ptr<uint16_t>(y);
        uint8_t* o = mask.ptr<uint8_t>(y);
        int row_count = 0;
        for (int x = 0; x < w; ++x) {
            const uint8_t on = static_cast<uint8_t>(m[x] >= t);
            o[x] = static_cast<uint8_t>(-on);
            row_count += on;
        }
        count += row_count;
    }
    return count;
}

int median_edge_magnitude(const cv::Mat& magnitude) {
    check_magnitude(magnitude, "median_edge_magnitude");
    // A histogram instead of a sort: the 8-direction magnitude of 8-bit images is at most
    // 4 * 255 = 1020, larger values (other sources) share the last bin and only matter if
    // they are the median, which then reads as that bin.
    constexpr int kBins = 1024;
    std::vector<int64_t> hist(kBins, 0);
    for (int y = 0; y < magnitude.rows; ++y) {
        const uint16_t* m = magnitude.ptr<uint16_t>(y);
        for (int x = 0; x < magnitude.cols; ++x)
            ++hist[m[x] < kBins ? m[x] : kBins - 1];
    }
    const int64_t n = static_cast<int64_t>(magnitude.rows) * magnitude.cols;
    const int64_t need = (n + 1) / 2;
    int64_t at_or_above = 0;
    for (int t = kBins - 1; t > 0; --t) {
        at_or_above += hist[t];
        if (at_or_above >= need)
            return t;
    }
    return 0;
}

int64_t count_at_or_above(const cv::Mat& magnitude, int threshold) {
    check_magnitude(magnitude, "count_at_or_above");
    if (threshold <= 0)
        return static_cast<int64_t>(magnitude.total());
    if (threshold > 65535)
        return 0;
    const auto t = static_cast<uint16_t>(threshold);
    int64_t count = 0;
    for (int y = 0; y < magnitude.rows; ++y) {
        const uint16_t* m = magnitude.ptr<uint16_t>(y);
        int row_count = 0;
        for (int x = 0; x < magnitude.cols; ++x)
            row_count += m[x] >= t ? 1 : 0;
        count += row_count;
    }
    return count;
}

int default_edge_threshold(const cv::Mat& magnitude) {
    check_magnitude(magnitude, "default_edge_threshold");
    // clamp(median, floor, cap) is the largest t in [floor, cap] with at least half the pixels
    // at or above it (or floor when there is none), and that count falls as t rises, so a
    // binary search over the 9 candidates needs at most 4 vectorised counting passes instead
    // of a full (scalar, scattered) histogram for the median.
    const int64_t need = (static_cast<int64_t>(magnitude.total()) + 1) / 2;
    int lo = kEdgeThresholdFloor;  // answer >= lo
    int hi = kEdgeThresholdTexture;
    if (count_at_or_above(magnitude, hi) >= need)
        return hi;
    // Invariant: count(lo) >= need or lo == floor; count(hi) < need.
    while (hi - lo > 1) {
        const int mid = lo + (hi - lo) / 2;
        if (count_at_or_above(magnitude, mid) >= need) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

}  // namespace dm642
