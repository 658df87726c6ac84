// Triangulation (paper eq. 8-10, origin at the baseline midpoint as in Fig. 7) checked on exact
// synthetic geometry: two ideal pinhole cameras with different principal points (doffs != 0).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "kernels/calibration.h"
#include "kernels/pipeline.h"
#include "kernels/triangulation.h"

namespace dm642 {
namespace {

RectifiedGeometry test_geometry() {
    RectifiedGeometry g;
    g.fx = 812.5;
    g.fy = 790.25;  // fy != fx to catch a Y computed with the wrong focal length
    g.cx_left = 310.75;
    g.cx_right = 342.125;  // doffs = 31.375
    g.cy = 241.5;
    g.baseline_mm = 120.0;
    return g;
}

// Ideal projection of a midpoint-frame point into both cameras (left centre at -B/2).
void project(const RectifiedGeometry& g, const cv::Point3d& p, double& xl, double& xr, double& y) {
    xl = g.fx * (p.x + g.baseline_mm / 2) / p.z + g.cx_left;
    xr = g.fx * (p.x - g.baseline_mm / 2) / p.z + g.cx_right;
    y = g.fy * p.y / p.z + g.cy;
}

void expect_relative(double got, double want, double rel) {
    EXPECT_LE(std::abs(got - want), rel * std::max(1.0, std::abs(want)))
        << "got " << got << " want " << want;
}

TEST(Triangulation, RecoversKnownPointsExactly) {
    const RectifiedGeometry g = test_geometry();
    const std::vector<cv::Point3d> truth = {
        {0, 0, 1200}, {-250.5, 80.25, 900}, {400, -300, 5000}, {12.5, 7.25, 350}, {-60, 0, 1200}};
    for (const cv::Point3d& p : truth) {
        double xl, xr, y;
        project(g, p, xl, xr, y);
        const double d = xl - xr;
        cv::Point3d got;
        ASSERT_TRUE(triangulate_pixel(g, xl, y, d, got));
        expect_relative(got.x, p.x, 1e-9);
        expect_relative(got.y, p.y, 1e-9);
        expect_relative(got.z, p.z, 1e-9);
        expect_relative(cv::norm(got), cv::norm(p), 1e-9);
    }
}

TEST(Triangulation, OriginIsTheBaselineMidpoint) {
    // A point straight ahead of the left camera sits at X = -B/2 in the midpoint frame.
    RectifiedGeometry g = test_geometry();
    g.cx_right = g.cx_left;  // the paper's identical cameras
    cv::Point3d p;
    const double z = 1000;
    ASSERT_TRUE(triangulate_pixel(g, g.cx_left, g.cy, g.fx * g.baseline_mm / z, p));
    EXPECT_NEAR(p.x, -g.baseline_mm / 2, 1e-9);
    EXPECT_NEAR(p.y, 0, 1e-12);
    EXPECT_NEAR(p.z, z, 1e-9);
}

TEST(Triangulation, RejectsPointsAtOrBeyondInfinity) {
    const RectifiedGeometry g = test_geometry();
    cv::Point3d p(7, 7, 7);
    EXPECT_FALSE(triangulate_pixel(g, 100, 100, -g.doffs(), p));
    EXPECT_FALSE(triangulate_pixel(g, 100, 100, -g.doffs() - 1, p));
    EXPECT_EQ(p, cv::Point3d(7, 7, 7));
}

TEST(Triangulation, GeometryFromMiddleburyStyleCalibration) {
    StereoCalibration c;
    c.left = {3979.911, 3979.911, 1244.772, 1019.507, {}};
    c.right = {3979.911, 3979.911, 1369.115, 1019.507, {}};
    c.translation = cv::Vec3d(-193.001, 0, 0);
    c.rectified = true;
    const RectifiedGeometry g = geometry_from_rectified(c);
    EXPECT_DOUBLE_EQ(g.doffs(), 1369.115 - 1244.772);
    EXPECT_DOUBLE_EQ(g.baseline_mm, 193.001);
    // Middlebury's own formula: Z = baseline * f / (d + doffs).
    cv::Point3d p;
    ASSERT_TRUE(triangulate_pixel(g, 1000, 900, 150.0, p));
    EXPECT_NEAR(p.z, 193.001 * 3979.911 / (150.0 + 124.343), 1e-9);
}

TEST(Triangulation, GeometryFromProjectionMatrices) {
    const cv::Matx34d p1(700, 0, 320, 0, 0, 700, 240, 0, 0, 0, 1, 0);
    const cv::Matx34d p2(700, 0, 330, -700 * 60.0, 0, 700, 240, 0, 0, 0, 1, 0);
    const RectifiedGeometry g = geometry_from_projections(p1, p2);
    EXPECT_DOUBLE_EQ(g.baseline_mm, 60.0);
    EXPECT_DOUBLE_EQ(g.doffs(), 10.0);
    const cv::Matx34d vertical(700, 0, 320, 0, 0, 700, 240, -700 * 60.0, 0, 0, 1, 0);
    EXPECT_THROW(geometry_from_projections(p1, vertical), std::exception);
}

TEST(Triangulation, MapToPointsAndMedianInRoi) {
    const RectifiedGeometry g = test_geometry();
    cv::Mat disparity(60, 80, CV_32FC1, cv::Scalar(kNoDisparity));
    // Left half of the ROI sees a plane at Z = 1000, right half a plane at Z = 2000;
    // the median must come from the majority (the nearer plane has one more column).
    const cv::Rect roi(10, 10, 21, 20);
    for (int y = 0; y < disparity.rows; ++y) {
        for (int x = 0; x < disparity.cols; ++x) {
            const double z = x <= 20 ? 1000 : 2000;
            disparity.at<float>(y, x) = static_cast<float>(g.fx * g.baseline_mm / z - g.doffs());
        }
    }
    disparity.at<float>(15, 15) = kNoDisparity;
    disparity.at<float>(16, 15) = std::nanf("");
    const std::vector<cv::Point3d> points = disparity_to_points(disparity, g, roi);
    EXPECT_EQ(points.size(), static_cast<size_t>(21 * 20 - 2));
    const RangeEstimate r = median_distance(disparity, g, roi);
    ASSERT_TRUE(r.has_distance);
    EXPECT_EQ(r.points, 21 * 20 - 2);
    EXPECT_EQ(r.roi_pixels, 21 * 20);
    EXPECT_NEAR(r.valid_ratio(), (21.0 * 20 - 2) / (21.0 * 20), 1e-12);
    // The nearer plane's points are all within a few % of 1000 mm (off-axis pixels are farther).
    EXPECT_GT(r.distance_mm, 1000 * 0.99);
    EXPECT_LT(r.distance_mm, 1000 * 1.2);
    // Recompute the median by brute force to check the selection itself.
    std::vector<double> d;
    for (const auto& p : points)
        d.push_back(cv::norm(p));
    std::sort(d.begin(), d.end());
    EXPECT_DOUBLE_EQ(r.distance_mm, (d[d.size() / 2 - 1] + d[d.size() / 2]) / 2);
}

TEST(Triangulation, EmptyRoiHasNoDistance) {
    const RectifiedGeometry g = test_geometry();
    const cv::Mat disparity(20, 20, CV_32FC1, cv::Scalar(kNoDisparity));
    const RangeEstimate r = median_distance(disparity, g, cv::Rect(0, 0, 20, 20));
    EXPECT_FALSE(r.has_distance);
    EXPECT_EQ(r.points, 0);
    EXPECT_EQ(r.roi_pixels, 400);
}

TEST(Triangulation, MedianOf) {
    EXPECT_EQ(median_of({}), 0);
    EXPECT_EQ(median_of({3, 1, 2}), 2);
    EXPECT_EQ(median_of({4, 1, 3, 2}), 2.5);
}

}  // namespace
}  // namespace dm642
