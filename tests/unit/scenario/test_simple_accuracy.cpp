// The paper's Table 2 check on the shipped simple trace: each of the ten rendered pairs goes
// through the capture path's geometry (PAL field 1, the video port's 1/2 scaler: 720x576 ->
// 360x288), the host pipeline at the trace's parameters, and triangulation with the trace's
// calibration; the median distance of the valid points in a 21x21 ROI on the target's centre
// is compared with the rendered truth.
// The paper reports a mean relative error of 0.37%; ours must not be worse.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "kernels/calibration.h"
#include "kernels/pipeline.h"
#include "kernels/triangulation.h"
#include "models/vport/half_scale.h"

using namespace dm642;

namespace {

const std::string kTrace = std::string(DM642_SOURCE_DIR) + "/traces/simple/";

// Field 1 (even rows) of the 720x576 picture, each line through the 1/2 scaler.
cv::Mat captured(const std::string& file) {
    const cv::Mat full = cv::imread(kTrace + file, cv::IMREAD_GRAYSCALE);
    EXPECT_EQ(full.cols, 720);
    EXPECT_EQ(full.rows, 576);
    cv::Mat out(full.rows / 2, full.cols / 2, CV_8UC1);
    for (int l = 0; l < out.rows; ++l)
        half_scale_line(full.ptr<uint8_t>(2 * l), full.cols, out.ptr<uint8_t>(l));
    return out;
}

}  // namespace

TEST(SimpleTraceAccuracy, MeanRelativeDistanceErrorBeatsThePapersTable2) {
    const double truth_cm[10] = {120, 107, 91, 90, 82, 81, 75, 73, 67, 64};
    const StereoCalibration calib = load_calibration(kTrace + "calibration.yaml");
    const RectifiedGeometry g = geometry_from_rectified(calib);
    PipelineParams params;
    params.max_disparity = 72;  // the trace's platform override (Table 2's parallaxes)
    double sum_rel = 0;
    for (int i = 0; i < 10; ++i) {
        char left[32], right[32];
        std::snprintf(left, sizeof left, "left_%02d.png", i);
        std::snprintf(right, sizeof right, "right_%02d.png", i);
        const cv::Mat l = captured(left);
        const cv::Mat r = captured(right);
        const PipelineResult res = run_pipeline(l, r, params);
        // Table 2 measures a single point: the ROI is aimed at the board's centre, as the
        // operator aims at the target (it lies on the midpoint's perpendicular, so the left
        // camera, B/2 to its left, sees it f*(B/2)/Z right of its principal point).
        const double x_target = g.cx_left + g.fx * (g.baseline_mm / 2) / (10.0 * truth_cm[i]);
        const cv::Rect roi(static_cast<int>(std::lround(x_target)) - 10,
                           static_cast<int>(std::lround(g.cy)) - 10, 21, 21);
        const RangeEstimate est = median_distance(res.disparity, g, roi);
        ASSERT_TRUE(est.has_distance) << left;
        const double cm = est.distance_mm / 10.0;
        const double rel = std::abs(cm - truth_cm[i]) / truth_cm[i];
        sum_rel += rel;
        std::printf(
            "[ table 2 ] actual %5.1f cm  measured %7.2f cm  accuracy %6.2f%%  points %lld\n",
            truth_cm[i], cm, 100.0 * (1.0 - rel), static_cast<long long>(est.points));
    }
    const double mean_rel = sum_rel / 10.0;
    std::printf("[ table 2 ] mean relative error %.3f%% (paper 0.37%%)\n", 100.0 * mean_rel);
    EXPECT_LT(mean_rel, 0.0037);
}
