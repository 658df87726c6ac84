#include "kernels/rectify.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "kernels/errors.h"

namespace dm642 {

namespace {

cv::Mat distortion_of(const CameraIntrinsics& cam) {
    return cv::Mat(cam.distortion.size(), 1, CV_64F, const_cast<double*>(cam.distortion.data()))
        .clone();
}

cv::Point2d rectify_point(const CameraIntrinsics& cam, const cv::Matx33d& r, const cv::Matx34d& p,
                          cv::Point2d pixel) {
    std::vector<cv::Point2d> in{pixel}, out;
    const cv::Matx33d new_k(p(0, 0), p(0, 1), p(0, 2), p(1, 0), p(1, 1), p(1, 2), p(2, 0), p(2, 1),
                            p(2, 2));
    cv::undistortPoints(in, out, cv::Mat(cam.camera_matrix()), distortion_of(cam), cv::Mat(r),
                        cv::Mat(new_k));
    return out[0];
}

}  // namespace

Rectification build_rectification(const StereoCalibration& calib, cv::Size image_size) {
    check_calibration_fits(calib, image_size, "calibration");
    Rectification rect;
    rect.image_size = image_size;
    if (calib.rectified) {
        rect.identity = true;
        rect.geometry = geometry_from_rectified(calib);
        const RectifiedGeometry& g = rect.geometry;
        rect.p1 = cv::Matx34d(g.fx, 0, g.cx_left, 0, 0, g.fy, g.cy, 0, 0, 0, 1, 0);
        rect.p2 =
            cv::Matx34d(g.fx, 0, g.cx_right, -g.baseline_mm * g.fx, 0, g.fy, g.cy, 0, 0, 0, 1, 0);
        return rect;
    }
    rect.identity = false;
    cv::Mat r1, r2, p1, p2, q;
    // alpha = 0 keeps only valid pixels, so no black border enters the edge detector as a
    // spurious feature; CALIB_ZERO_DISPARITY makes cx equal in both views (doffs = 0).
    cv::stereoRectify(cv::Mat(calib.left.camera_matrix()), distortion_of(calib.left),
                      cv::Mat(calib.right.camera_matrix()), distortion_of(calib.right), image_size,
                      cv::Mat(calib.rotation), cv::Mat(calib.translation), r1, r2, p1, p2, q,
                      cv::CALIB_ZERO_DISPARITY, 0, image_size);
    rect.r1 = cv::Matx33d(r1);
    rect.r2 = cv::Matx33d(r2);
    rect.p1 = cv::Matx34d(p1);
    rect.p2 = cv::Matx34d(p2);
    rect.geometry = geometry_from_projections(rect.p1, rect.p2);
    cv::initUndistortRectifyMap(cv::Mat(calib.left.camera_matrix()), distortion_of(calib.left), r1,
                                p1, image_size, CV_32FC1, rect.left_map_x, rect.left_map_y);
    cv::initUndistortRectifyMap(cv::Mat(calib.right.camera_matrix()), distortion_of(calib.right),
                                r2, p2, image_size, CV_32FC1, rect.right_map_x, rect.right_map_y);
    return rect;
}

void rectify_pair(const Rectification& rect, const cv::Mat& left, const cv::Mat& right,
                  cv::Mat& left_out, cv::Mat& right_out) {
    if (left.size() != rect.image_size || right.size() != rect.image_size) {
        throw InputError("rectify: image size differs from the rectification's");
    }
    if (rect.identity) {
        left_out = left;
        right_out = right;
        return;
    }
    cv::remap(left, left_out, rect.left_map_x, rect.left_map_y, cv::INTER_LINEAR,
              cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::remap(right, right_out, rect.right_map_x, rect.right_map_y, cv::INTER_LINEAR,
              cv::BORDER_CONSTANT, cv::Scalar(0));
}

cv::Point2d rectify_point_left(const Rectification& rect, const StereoCalibration& calib,
                               cv::Point2d pixel) {
    if (rect.identity)
        return pixel;
    return rectify_point(calib.left, rect.r1, rect.p1, pixel);
}

cv::Point2d rectify_point_right(const Rectification& rect, const StereoCalibration& calib,
                                cv::Point2d pixel) {
    if (rect.identity)
        return pixel;
    return rectify_point(calib.right, rect.r2, rect.p2, pixel);
}

}  // namespace dm642
