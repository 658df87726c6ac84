#include "models/tvp5150/pal_fit.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace dm642 {

namespace {

// out[i] = (in[2i] + in[2i+1] + 1) / 2: 4:4:4 chroma to 4:2:2. SSE2's rounding average is that
// formula exactly, 16 outputs per step (the scalar loop was a fifth of the cameras' start-up).
void average_pairs(const uint8_t* in, uint8_t* out, int n_out) {
    int i = 0;
#if defined(__SSE2__)
    const __m128i low_bytes = _mm_set1_epi16(0x00FF);
    for (; i + 16 <= n_out; i += 16) {
        const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + 2 * i));
        const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + 2 * i + 16));
        const __m128i avg_a = _mm_avg_epu16(_mm_and_si128(a, low_bytes), _mm_srli_epi16(a, 8));
        const __m128i avg_b = _mm_avg_epu16(_mm_and_si128(b, low_bytes), _mm_srli_epi16(b, 8));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), _mm_packus_epi16(avg_a, avg_b));
    }
#endif
    for (; i < n_out; ++i)
        out[i] = static_cast<uint8_t>((in[2 * i] + in[2 * i + 1] + 1) / 2);
}

}  // namespace

cv::Point2d PalFit::to_pal(cv::Point2d source) const {
    // Pixel centres: source centre (x + 0.5) lands at PAL centre (X + 0.5).
    return {(source.x + 0.5) * scaled_width / source_width - 0.5 + offset_x,
            (source.y + 0.5) * scaled_height / source_height - 0.5 + offset_y};
}

cv::Point2d PalFit::to_source(cv::Point2d pal) const {
    return {(pal.x - offset_x + 0.5) * source_width / scaled_width - 0.5,
            (pal.y - offset_y + 0.5) * source_height / scaled_height - 0.5};
}

PalFit pal_fit_for(cv::Size source) {
    if (source.width <= 0 || source.height <= 0) {
        throw std::invalid_argument("pal_fit: empty source image");
    }
    PalFit fit;
    fit.source_width = source.width;
    fit.source_height = source.height;
    fit.scale = std::min(static_cast<double>(bt656::kActivePixels) / source.width,
                         static_cast<double>(bt656::kActiveLines) / source.height);
    fit.scaled_width = std::clamp(static_cast<int>(std::lround(source.width * fit.scale)), 1,
                                  bt656::kActivePixels);
    fit.scaled_height = std::clamp(static_cast<int>(std::lround(source.height * fit.scale)), 1,
                                   bt656::kActiveLines);
    fit.offset_x = (bt656::kActivePixels - fit.scaled_width) / 2;
    fit.offset_y = (bt656::kActiveLines - fit.scaled_height) / 2;
    return fit;
}

bt656::Frame422 fit_to_pal(const cv::Mat& image, PalFit* fit_out) {
    if (image.empty() || image.depth() != CV_8U ||
        (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
        throw std::invalid_argument("fit_to_pal: need a non-empty 8-bit grey/BGR/BGRA image");
    }
    const PalFit fit = pal_fit_for(image.size());
    if (fit_out != nullptr)
        *fit_out = fit;

    cv::Mat y_src, cb_src, cr_src;
    if (image.channels() == 1) {
        y_src = image;
    } else {
        cv::Mat bgr = image;
        if (image.channels() == 4)
            cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
        cv::Mat ycrcb;
        cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);
        cv::Mat planes[3];
        cv::split(ycrcb, planes);
        y_src = planes[0];
        cr_src = planes[1];
        cb_src = planes[2];
    }
    const cv::Size scaled(fit.scaled_width, fit.scaled_height);
    const int interp = fit.scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR;
    auto resize = [&](const cv::Mat& in) {
        if (in.size() == scaled)
            return in.clone();
        cv::Mat out;
        cv::resize(in, out, scaled, 0, 0, interp);
        return out;
    };

    bt656::Frame422 frame = bt656::make_frame(16, 128);
    cv::Mat y_pal(bt656::kActiveLines, bt656::kActivePixels, CV_8UC1, frame.y.data());
    const cv::Rect roi(fit.offset_x, fit.offset_y, fit.scaled_width, fit.scaled_height);
    resize(y_src).copyTo(y_pal(roi));
    if (!cb_src.empty()) {
        cv::Mat cb_full(bt656::kActiveLines, bt656::kActivePixels, CV_8UC1, cv::Scalar(128));
        cv::Mat cr_full(bt656::kActiveLines, bt656::kActivePixels, CV_8UC1, cv::Scalar(128));
        resize(cb_src).copyTo(cb_full(roi));
        resize(cr_src).copyTo(cr_full(roi));
        const int half = bt656::kActivePixels / 2;
        for (int r = 0; r < bt656::kActiveLines; ++r) {
            average_pairs(cb_full.ptr<uint8_t>(r), &frame.cb[r * half], half);
            average_pairs(cr_full.ptr<uint8_t>(r), &frame.cr[r * half], half);
        }
    }
    return frame;
}

cv::Point2d CaptureGeometry::to_pal(cv::Point2d captured) const {
    const double x = scale_half ? 2.0 * captured.x : captured.x;
    const double y = 2.0 * captured.y + (field == 2 ? 1.0 : 0.0);
    return {x, y};
}

cv::Point2d CaptureGeometry::to_source(cv::Point2d captured, const PalFit& fit) const {
    return fit.to_source(to_pal(captured));
}

}  // namespace dm642
