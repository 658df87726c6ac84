#include "kernels/features.h"

#include <stdexcept>

namespace dm642 {

int64_t select_features(const cv::Mat& magnitude, int threshold, cv::Mat& mask) {
    if (magnitude.empty() || magnitude.type() != CV_16UC1) {
        throw std::invalid_argument("select_features: magnitude must be a non-empty CV_16UC1");
    }
    const int w = magnitude.cols;
    const int h = magnitude.rows;
    cv::Mat out(h, w, CV_8UC1);
    int64_t count = 0;
    // Below 0 every pixel passes, above 65535 none does: clamp so the compare stays 16-bit.
    const uint16_t t = static_cast<uint16_t>(threshold < 0       ? 0
                                             : threshold > 65535 ? 65535
                                                                 : threshold);
    const bool none = threshold > 65535;
    for (int y = 0; y < h; ++y) {
        const uint16_t* m = magnitude.ptr<uint16_t>(y);
        uint8_t* o = out.ptr<uint8_t>(y);
        int row_count = 0;
        for (int x = 0; x < w; ++x) {
            const uint8_t on = static_cast<uint8_t>(!none && m[x] >= t);
            o[x] = static_cast<uint8_t>(-on);
            row_count += on;
        }
        count += row_count;
    }
    mask = out;
    return count;
}

int default_edge_threshold(const cv::Mat& magnitude) {
    if (magnitude.empty() || magnitude.type() != CV_16UC1) {
        throw std::invalid_argument(
            "default_edge_threshold: magnitude must be a non-empty CV_16UC1");
    }
    return kDefaultEdgeThreshold;
}

}  // namespace dm642
