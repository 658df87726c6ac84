// Rectification: a distorted, rotated stereo view of a known dot pattern is synthesised from a
// known calibration; after rectification every dot must sit on the same row in both images, and
// triangulating with the rectified projections (P1/P2) must give the dot's true position.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "kernels/calibration.h"
#include "kernels/errors.h"
#include "kernels/rectify.h"
#include "kernels/triangulation.h"

namespace dm642 {
namespace {

constexpr double kPlaneZ = 1500;   // mm, in the left camera frame
constexpr double kDotPitch = 100;  // mm between dots
constexpr double kDotSigma = 5;    // mm, Gaussian dot radius

StereoCalibration test_calibration() {
    StereoCalibration c;
    c.image_size = cv::Size(640, 480);
    c.left = {600, 602, 322.5, 236.25, {-0.20, 0.05, 0.001, -0.0015, 0.0}};
    c.right = {605, 604, 315.0, 244.5, {-0.15, 0.02, -0.001, 0.001, 0.0}};
    cv::Matx33d r;
    cv::Rodrigues(cv::Vec3d(0.008, -0.015, 0.004), r);
    c.rotation = r;
    c.translation = cv::Vec3d(-100, 1.5, -2.0);
    return c;
}

std::vector<cv::Point3d> dots() {
    std::vector<cv::Point3d> points;
    for (int j = -3; j <= 3; ++j) {
        for (int i = -5; i <= 5; ++i)
            points.emplace_back(i * kDotPitch, j * kDotPitch, kPlaneZ);
    }
    return points;
}

// Renders what a camera with pose (r, t) (X_cam = r X_left + t) sees of the dot plane: each
// pixel's ray is undistorted, intersected with the plane, and shaded by the nearest dot.
cv::Mat render(const CameraIntrinsics& cam, const cv::Matx33d& r, const cv::Vec3d& t,
               cv::Size size) {
    std::vector<cv::Point2f> pixels;
    for (int y = 0; y < size.height; ++y) {
        for (int x = 0; x < size.width; ++x)
            pixels.emplace_back(x, y);
    }
    std::vector<cv::Point2f> rays;
    cv::Mat dist(5, 1, CV_64F, const_cast<double*>(cam.distortion.data()));
    cv::undistortPoints(
        pixels, rays, cv::Mat(cam.camera_matrix()), dist, cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-9));
    const cv::Matx33d rt = r.t();
    const cv::Vec3d centre = -(rt * t);
    cv::Mat image(size, CV_8UC1);
    for (int k = 0; k < static_cast<int>(rays.size()); ++k) {
        const cv::Vec3d dir = rt * cv::Vec3d(rays[k].x, rays[k].y, 1.0);
        const double s = (kPlaneZ - centre[2]) / dir[2];
        const double px = centre[0] + s * dir[0], py = centre[1] + s * dir[1];
        const double nx = std::round(px / kDotPitch) * kDotPitch;
        const double ny = std::round(py / kDotPitch) * kDotPitch;
        const double d2 = (px - nx) * (px - nx) + (py - ny) * (py - ny);
        const double v = 20 + 220 * std::exp(-d2 / (2 * kDotSigma * kDotSigma));
        image.at<uchar>(k / size.width, k % size.width) = cv::saturate_cast<uchar>(v);
    }
    return image;
}

// Intensity-weighted centroid of the blob around a predicted position.
bool centroid_near(const cv::Mat& image, cv::Point2d guess, cv::Point2d& out) {
    const int half = 7;
    const int cx = static_cast<int>(std::round(guess.x)),
              cy = static_cast<int>(std::round(guess.y));
    if (cx - half < 0 || cy - half < 0 || cx + half >= image.cols || cy + half >= image.rows) {
        return false;
    }
    double sum = 0, sx = 0, sy = 0;
    for (int y = cy - half; y <= cy + half; ++y) {
        for (int x = cx - half; x <= cx + half; ++x) {
            const double w = std::max(0.0, image.at<uchar>(y, x) - 60.0);
            sum += w;
            sx += w * x;
            sy += w * y;
        }
    }
    if (sum <= 0)
        return false;
    out = {sx / sum, sy / sum};
    return true;
}

cv::Point2d project_distorted(const CameraIntrinsics& cam, const cv::Matx33d& r, const cv::Vec3d& t,
                              const cv::Point3d& p) {
    std::vector<cv::Point3d> in{p};
    std::vector<cv::Point2d> out;
    cv::Vec3d rvec;
    cv::Rodrigues(r, rvec);
    cv::projectPoints(in, rvec, t, cv::Mat(cam.camera_matrix()),
                      cv::Mat(5, 1, CV_64F, const_cast<double*>(cam.distortion.data())), out);
    return out[0];
}

TEST(Rectify, PointsLandOnTheSameRowAndTriangulateToTheTruth) {
    const StereoCalibration c = test_calibration();
    const cv::Mat left = render(c.left, cv::Matx33d::eye(), cv::Vec3d(0, 0, 0), c.image_size);
    const cv::Mat right = render(c.right, c.rotation, c.translation, c.image_size);
    const Rectification rect = build_rectification(c, c.image_size);
    ASSERT_FALSE(rect.identity);
    cv::Mat left_r, right_r;
    rectify_pair(rect, left, right, left_r, right_r);
    ASSERT_EQ(left_r.size(), c.image_size);

    int checked = 0;
    double worst_row = 0, worst_rel = 0;
    for (const cv::Point3d& p : dots()) {
        const cv::Point2d pl = rectify_point_left(
            rect, c, project_distorted(c.left, cv::Matx33d::eye(), {0, 0, 0}, p));
        const cv::Point2d pr =
            rectify_point_right(rect, c, project_distorted(c.right, c.rotation, c.translation, p));
        cv::Point2d ml, mr;
        if (!centroid_near(left_r, pl, ml) || !centroid_near(right_r, pr, mr))
            continue;
        ++checked;
        // The rectified images really contain the dot where the maps say.
        EXPECT_LT(cv::norm(ml - pl), 0.5) << "left dot " << p;
        EXPECT_LT(cv::norm(mr - pr), 0.5) << "right dot " << p;
        worst_row = std::max(worst_row, std::abs(ml.y - mr.y));
        EXPECT_LT(std::abs(ml.y - mr.y), 0.5) << "dot " << p;
        // Triangulate with the rectified geometry; the truth in the rectified left frame is
        // R1 * P, shifted to the baseline midpoint.
        const cv::Vec3d truth_r = rect.r1 * cv::Vec3d(p.x, p.y, p.z);
        const cv::Point3d truth(truth_r[0] - rect.geometry.baseline_mm / 2, truth_r[1], truth_r[2]);
        cv::Point3d got;
        ASSERT_TRUE(triangulate_pixel(rect.geometry, ml.x, ml.y, ml.x - mr.x, got));
        const double rel = cv::norm(got - truth) / cv::norm(truth);
        worst_rel = std::max(worst_rel, rel);
        EXPECT_LT(rel, 0.01) << "dot " << p << " got " << got << " want " << truth;
        // Exact with the mapped (not detected) positions: pins the P1/P2 geometry itself.
        ASSERT_TRUE(triangulate_pixel(rect.geometry, pl.x, pl.y, pl.x - pr.x, got));
        EXPECT_LT(cv::norm(got - truth) / cv::norm(truth), 1e-4) << "dot " << p;
        EXPECT_NEAR(pl.y, pr.y, 1e-3);
    }
    std::printf("checked %d dots, worst row offset %.3f px, worst relative 3-D error %.5f\n",
                checked, worst_row, worst_rel);
    EXPECT_GE(checked, 40);
    EXPECT_NEAR(rect.geometry.baseline_mm, c.baseline_mm(), 1e-9);
    EXPECT_NEAR(rect.geometry.doffs(), 0, 1e-9);  // CALIB_ZERO_DISPARITY
}

TEST(Rectify, WithoutRectificationRowsDiffer) {
    // Guards the test above: the raw views of this calibration are not row-aligned.
    const StereoCalibration c = test_calibration();
    double worst = 0;
    for (const cv::Point3d& p : dots()) {
        const cv::Point2d pl = project_distorted(c.left, cv::Matx33d::eye(), {0, 0, 0}, p);
        const cv::Point2d pr = project_distorted(c.right, c.rotation, c.translation, p);
        worst = std::max(worst, std::abs(pl.y - pr.y));
    }
    EXPECT_GT(worst, 3.0);
}

TEST(Rectify, AlreadyRectifiedIsTheIdentity) {
    StereoCalibration c;
    c.left = {500, 500, 160, 120, {}};
    c.right = {500, 500, 170, 120, {}};
    c.translation = cv::Vec3d(-100, 0, 0);
    c.rectified = true;
    const Rectification rect = build_rectification(c, cv::Size(320, 240));
    EXPECT_TRUE(rect.identity);
    cv::Mat left(240, 320, CV_8UC1), right(240, 320, CV_8UC1);
    cv::randu(left, 0, 255);
    cv::randu(right, 0, 255);
    cv::Mat lo, ro;
    rectify_pair(rect, left, right, lo, ro);
    EXPECT_EQ(lo.data, left.data);  // no resampling, not even a copy
    EXPECT_EQ(ro.data, right.data);
    EXPECT_DOUBLE_EQ(rect.geometry.doffs(), 10);
    EXPECT_DOUBLE_EQ(rect.geometry.baseline_mm, 100);
    EXPECT_EQ(rectify_point_left(rect, c, {12.5, 7.25}), cv::Point2d(12.5, 7.25));
}

TEST(Rectify, SizeMismatchAndVerticalPairsAreInputErrors) {
    StereoCalibration c = test_calibration();
    EXPECT_THROW(build_rectification(c, cv::Size(320, 240)), InputError);
    c.translation = cv::Vec3d(0, -100, 0);
    EXPECT_THROW(build_rectification(c, c.image_size), InputError);
}

}  // namespace
}  // namespace dm642
