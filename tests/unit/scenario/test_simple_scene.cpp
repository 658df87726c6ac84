// The traces/simple generator: deterministic, geometrically right, and the committed PNGs are
// exactly its output.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "kernels/io.h"
#include "tb/scenario/simple_scene.h"

namespace dm642 {
namespace {

const std::string kTrace = std::string(DM642_SOURCE_DIR) + "/traces/simple";

// Columns where the board's left edge is on row `row`: first pixel that is not background.
int first_board_column(const cv::Mat& image, int row, uint8_t background) {
    for (int x = 0; x < image.cols; ++x) {
        if (image.at<uint8_t>(row, x) != background)
            return x;
    }
    return -1;
}

TEST(SimpleScene, CommittedFramesAreTheGeneratorsOutput) {
    const std::vector<double> d = paper_table2_distances_cm();
    ASSERT_EQ(d.size(), 10u);
    for (size_t k = 0; k < d.size(); ++k) {
        const SimpleView view = render_simple_scene(d[k]);
        const cv::Mat left = load_grey_image(kTrace + "/" + simple_left_name(k), "left");
        const cv::Mat right = load_grey_image(kTrace + "/" + simple_right_name(k), "right");
        EXPECT_EQ(cv::norm(view.left, left, cv::NORM_INF), 0) << k;
        EXPECT_EQ(cv::norm(view.right, right, cv::NORM_INF), 0) << k;
    }
}

TEST(SimpleScene, ParallaxIsFocalTimesBaselineOverDistance) {
    const SimpleSceneOptions o;
    for (double z : paper_table2_distances_cm()) {
        const SimpleView v = render_simple_scene(z, o);
        const int row = o.height / 2;
        const int xl = first_board_column(v.left, row, o.background);
        const int xr = first_board_column(v.right, row, o.background);
        ASSERT_GE(xl, 0);
        ASSERT_GE(xr, 0);
        EXPECT_NEAR(xl - xr, o.focal_px * o.baseline_cm / z, 1.0) << z;
    }
    // Table 2's first row: 69 px at 120 cm, full resolution.
    EXPECT_NEAR(o.focal_px * o.baseline_cm / 120, 69, 0.5);
}

TEST(SimpleScene, DifferentSeedDifferentTexture) {
    SimpleSceneOptions other;
    other.seed = 643;
    EXPECT_GT(
        cv::norm(render_simple_scene(100).left, render_simple_scene(100, other).left, cv::NORM_INF),
        0);
}

TEST(SimpleScene, CalibrationIsForTheCapturedImages) {
    const StereoCalibration c = simple_scene_calibration();
    EXPECT_EQ(c.image_size, cv::Size(360, 288));
    EXPECT_DOUBLE_EQ(c.left.fx, 686);
    EXPECT_DOUBLE_EQ(c.baseline_mm(), 60);
    EXPECT_TRUE(c.rectified);
}

}  // namespace
}  // namespace dm642
