#include "kernels/triangulation.h"

#include <algorithm>
#include <cmath>

#include "kernels/calibration.h"
#include "kernels/errors.h"
#include "kernels/pipeline.h"

namespace dm642 {

RectifiedGeometry geometry_from_rectified(const StereoCalibration& calib) {
    RectifiedGeometry g;
    g.fx = calib.left.fx;
    g.fy = calib.left.fy;
    g.cx_left = calib.left.cx;
    g.cx_right = calib.right.cx;
    g.cy = calib.left.cy;
    g.baseline_mm = calib.baseline_mm();
    return g;
}

RectifiedGeometry geometry_from_projections(const cv::Matx34d& p1, const cv::Matx34d& p2) {
    if (p2(0, 0) <= 0 || p2(1, 3) != 0.0 || p2(0, 3) >= 0) {
        // stereoRectify put the baseline on the y axis, or the right camera is on the left.
        throw InputError(
            "calibration: only horizontal stereo pairs with the right camera on the right are "
            "supported");
    }
    RectifiedGeometry g;
    g.fx = p1(0, 0);
    g.fy = p1(1, 1);
    g.cx_left = p1(0, 2);
    g.cx_right = p2(0, 2);
    g.cy = p1(1, 2);
    g.baseline_mm = -p2(0, 3) / p2(0, 0);
    return g;
}

bool triangulate_pixel(const RectifiedGeometry& g, double x, double y, double d,
                       cv::Point3d& point) {
    const double denominator = d + g.doffs();
    if (!(denominator > 0) || !std::isfinite(denominator))
        return false;
    const double z = g.fx * g.baseline_mm / denominator;
    point.x = (x - g.cx_left) * z / g.fx - g.baseline_mm / 2;
    point.y = (y - g.cy) * z / g.fy;
    point.z = z;
    return true;
}

namespace {

cv::Rect clip_roi(const cv::Mat& disparity, const cv::Rect& roi) {
    if (disparity.type() != CV_32FC1) {
        throw std::invalid_argument("triangulation: disparity map must be CV_32FC1");
    }
    return roi & cv::Rect(0, 0, disparity.cols, disparity.rows);
}

template <typename Visit>
void for_each_point(const cv::Mat& disparity, const RectifiedGeometry& g, const cv::Rect& roi,
                    Visit visit) {
    for (int y = roi.y; y < roi.y + roi.height; ++y) {
        const float* row = disparity.ptr<float>(y);
        for (int x = roi.x; x < roi.x + roi.width; ++x) {
            const float d = row[x];
            if (d == kNoDisparity || !std::isfinite(d) || d < 0)
                continue;
            cv::Point3d p;
            if (triangulate_pixel(g, x, y, d, p))
                visit(p);
        }
    }
}

}  // namespace

std::vector<cv::Point3d> disparity_to_points(const cv::Mat& disparity, const RectifiedGeometry& g,
                                             const cv::Rect& roi) {
    const cv::Rect r = clip_roi(disparity, roi);
    std::vector<cv::Point3d> points;
    for_each_point(disparity, g, r, [&points](const cv::Point3d& p) { points.push_back(p); });
    return points;
}

double median_of(std::vector<double> values) {
    if (values.empty())
        return 0;
    const size_t mid = values.size() / 2;
    std::nth_element(values.begin(), values.begin() + mid, values.end());
    const double upper = values[mid];
    if (values.size() % 2 == 1)
        return upper;
    const double lower = *std::max_element(values.begin(), values.begin() + mid);
    return (lower + upper) / 2;
}

RangeEstimate median_distance(const cv::Mat& disparity, const RectifiedGeometry& g,
                              const cv::Rect& roi) {
    const cv::Rect r = clip_roi(disparity, roi);
    RangeEstimate estimate;
    estimate.roi_pixels = static_cast<int64_t>(r.area());
    std::vector<double> distances;
    for_each_point(disparity, g, r,
                   [&distances](const cv::Point3d& p) { distances.push_back(cv::norm(p)); });
    estimate.points = static_cast<int64_t>(distances.size());
    if (!distances.empty()) {
        estimate.has_distance = true;
        estimate.distance_mm = median_of(std::move(distances));
    }
    return estimate;
}

}  // namespace dm642
