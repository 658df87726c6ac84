// Rectification from a calibration (cv::stereoRectify + initUndistortRectifyMap + remap, with
// the paper's radial + tangential distortion model), or the identity for pairs that are already
// rectified (no resampling at all, so their pixels and disparities stay exactly as given).
#pragma once

#include <opencv2/core.hpp>

#include "kernels/calibration.h"
#include "kernels/triangulation.h"

namespace dm642 {

struct Rectification {
    bool identity = true;  // input already rectified: rectify_pair copies nothing
    cv::Size image_size;
    cv::Matx33d r1 = cv::Matx33d::eye();
    cv::Matx33d r2 = cv::Matx33d::eye();
    cv::Matx34d p1;  // rectified projection matrices (OpenCV convention)
    cv::Matx34d p2;
    cv::Mat left_map_x, left_map_y;  // CV_32FC1 maps for cv::remap
    cv::Mat right_map_x, right_map_y;
    RectifiedGeometry geometry;  // what triangulation uses, taken from p1/p2
};

// image_size must match calib.image_size when the calibration states one (InputError).
// Throws InputError for vertical pairs (only horizontal stereo is supported).
Rectification build_rectification(const StereoCalibration& calib, cv::Size image_size);

// Remaps both images into the rectified frame (bilinear); the identity returns the inputs.
void rectify_pair(const Rectification& rect, const cv::Mat& left, const cv::Mat& right,
                  cv::Mat& left_out, cv::Mat& right_out);

// Where an original (distorted) left/right pixel lands in the rectified image.
cv::Point2d rectify_point_left(const Rectification& rect, const StereoCalibration& calib,
                               cv::Point2d pixel);
cv::Point2d rectify_point_right(const Rectification& rect, const StereoCalibration& calib,
                                cv::Point2d pixel);

}  // namespace dm642
