// How a camera image of any size becomes the 720x576 PAL picture the TVP5150 digitises, and
// the inverse mapping the ranging pipeline needs to relate captured pixels to the source.
//
// Rule: scale to fit preserving the aspect ratio (s = min(720 / w, 576 / h)), centre, and
// pad with black (Y = 16, Cb = Cr = 128). A 720x576 image maps 1:1. Scaling uses
// cv::INTER_AREA when shrinking and cv::INTER_LINEAR when enlarging. Grey images give
// Cb = Cr = 128; colour (BGR/BGRA) images are converted with OpenCV's BT.601 full-range
// YCrCb, and Cb/Cr are subsampled 4:2:2 by averaging horizontal pairs, rounded half up.
#pragma once

#include <opencv2/core.hpp>

#include "models/tvp5150/bt656.h"

namespace dm642 {

struct PalFit {
    int source_width = 0;
    int source_height = 0;
    double scale = 1.0;  // PAL pixels per source pixel (both axes)
    int offset_x = 0;    // top-left of the scaled image inside the 720x576 picture
    int offset_y = 0;
    int scaled_width = 0;
    int scaled_height = 0;

    // Pixel-centre mappings between source and PAL frame coordinates.
    cv::Point2d to_pal(cv::Point2d source) const;
    cv::Point2d to_source(cv::Point2d pal) const;
};

// std::invalid_argument for an empty size.
PalFit pal_fit_for(cv::Size source);

// std::invalid_argument for an empty image or one that is not 8-bit with 1, 3 or 4 channels.
bt656::Frame422 fit_to_pal(const cv::Mat& image, PalFit* fit = nullptr);

// What the video port delivers: one field (1 or 2) of the PAL frame, optionally 1/2 scaled
// horizontally (the filter output j is centred on input pixel 2j).
struct CaptureGeometry {
    int field = 1;
    bool scale_half = true;
    int width() const { return scale_half ? 360 : 720; }
    int height() const { return bt656::kFieldLines; }
    // Captured pixel (x, y) -> PAL frame coordinates.
    cv::Point2d to_pal(cv::Point2d captured) const;
    // Captured pixel -> source image coordinates, through the fit.
    cv::Point2d to_source(cv::Point2d captured, const PalFit& fit) const;
};

}  // namespace dm642
