// Triangulation of a rectified pair (paper eq. 8-10) with the origin at the middle of the
// baseline (paper Fig. 7). With f in pixels, Z = f * B / disparity needs no pixel pitch: the
// paper's "(x_r - x_l) * pixel distance" and "f in mm" carry the same pitch, which cancels.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace dm642 {

struct StereoCalibration;

// The rectified pair as triangulation sees it: a shared focal length (fx, fy), a shared row
// centre cy and per-camera column centres (cx_right - cx_left = Middlebury's doffs; 0 for the
// paper's identical cameras and for OpenCV's CALIB_ZERO_DISPARITY rectification).
struct RectifiedGeometry {
    double fx = 0;
    double fy = 0;
    double cx_left = 0;
    double cx_right = 0;
    double cy = 0;
    double baseline_mm = 0;

    double doffs() const { return cx_right - cx_left; }
};

// From a calibration whose images are already rectified (left's fx, fy, cx, cy; right's cx).
RectifiedGeometry geometry_from_rectified(const StereoCalibration& calib);

// From the projection matrices of cv::stereoRectify (P2(0,3) = -B * f for a horizontal pair).
RectifiedGeometry geometry_from_projections(const cv::Matx34d& p1, const cv::Matx34d& p2);

// Left-view pixel (x, y) with disparity d (the right-view match is at x - d):
//   Z = f B / (d + doffs), X = (x - cx_left) Z / fx - B / 2, Y = (y - cy) Z / fy   [mm]
// Returns false (and leaves point alone) when d + doffs <= 0: the point would be at or beyond
// infinity.
bool triangulate_pixel(const RectifiedGeometry& g, double x, double y, double d,
                       cv::Point3d& point);

// Every valid disparity (finite, not kNoDisparity, d + doffs > 0) of a CV_32FC1 map inside roi.
std::vector<cv::Point3d> disparity_to_points(const cv::Mat& disparity, const RectifiedGeometry& g,
                                             const cv::Rect& roi);

struct RangeEstimate {
    bool has_distance = false;  // false when the roi has no valid point
    double distance_mm = 0;     // median |P| of the valid points, P from the baseline midpoint
    int64_t points = 0;         // valid 3-D points in the roi
    int64_t roi_pixels = 0;
    double valid_ratio() const {
        return roi_pixels > 0 ? static_cast<double>(points) / static_cast<double>(roi_pixels) : 0;
    }
};

// The paper's target range: median distance from the baseline midpoint over the roi (the
// median, not the mean, so a few surviving mismatches do not pull the answer).
RangeEstimate median_distance(const cv::Mat& disparity, const RectifiedGeometry& g,
                              const cv::Rect& roi);

// Median of the values (upper-lower mean for an even count); 0 for none.
double median_of(std::vector<double> values);

}  // namespace dm642
