// Stereo calibration on OpenCV's 13 real chessboard pairs (9x6 inner corners).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include <unistd.h>

#include "kernels/chessboard.h"
#include "kernels/errors.h"

namespace dm642 {
namespace {

const std::string kDir = std::string(DM642_TEST_DATA) + "/opencv_stereo_calib";

TEST(Chessboard, ParsesBoardSize) {
    EXPECT_EQ(parse_board_size("9x6"), cv::Size(9, 6));
    EXPECT_EQ(parse_board_size("7X5"), cv::Size(7, 5));
    EXPECT_THROW(parse_board_size("9"), InputError);
    EXPECT_THROW(parse_board_size("x6"), InputError);
    EXPECT_THROW(parse_board_size("9x-6"), InputError);
    EXPECT_THROW(parse_board_size("1x6"), InputError);
    EXPECT_THROW(parse_board_size("9x6x2"), InputError);
}

TEST(Chessboard, GlobIsSortedAndReportsNoMatch) {
    const auto left = expand_glob(kDir + "/left*.jpg", "--left-glob");
    ASSERT_EQ(left.size(), 13u);
    EXPECT_NE(left.front().find("left01.jpg"), std::string::npos);
    EXPECT_NE(left.back().find("left14.jpg"), std::string::npos);
    try {
        expand_glob(kDir + "/nothing*.jpg", "--left-glob");
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--left-glob"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("no file matches"), std::string::npos) << e.what();
    }
}

TEST(Chessboard, CountMismatchIsAnInputError) {
    auto left = expand_glob(kDir + "/left*.jpg", "--left-glob");
    auto right = expand_glob(kDir + "/right*.jpg", "--right-glob");
    right.pop_back();
    ChessboardOptions options;
    options.square_mm = 25;
    try {
        calibrate_stereo_chessboard(left, right, options);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("13 left images but 12 right"), std::string::npos)
            << e.what();
    }
}

TEST(Chessboard, WrongBoardFindsTooFewPairs) {
    // A 3-pair subset with a board size that is not on the images: every pair is skipped.
    auto left = expand_glob(kDir + "/left0[1-3].jpg", "--left-glob");
    auto right = expand_glob(kDir + "/right0[1-3].jpg", "--right-glob");
    ChessboardOptions options;
    options.board = cv::Size(5, 4);
    options.square_mm = 25;
    EXPECT_THROW(calibrate_stereo_chessboard(left, right, options), InputError);
}

TEST(Chessboard, PairsWithoutTheBoardAreSkippedAndReported) {
    // Three real pairs plus one where the left view shows no board (a flat grey picture).
    const std::string blank = std::filesystem::temp_directory_path().string() + "/dm642_blank_" +
                              std::to_string(::getpid()) + ".png";
    cv::imwrite(blank, cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
    std::vector<std::string> left = expand_glob(kDir + "/left0[1-3].jpg", "--left-glob");
    std::vector<std::string> right = expand_glob(kDir + "/right0[1-3].jpg", "--right-glob");
    left.push_back(blank);
    right.push_back(kDir + "/right04.jpg");
    ChessboardOptions options;
    options.square_mm = 25;
    const ChessboardCalibration result = calibrate_stereo_chessboard(left, right, options);
    std::remove(blank.c_str());
    ASSERT_EQ(result.skipped.size(), 1u);
    EXPECT_EQ(result.skipped[0].left, blank);
    EXPECT_EQ(result.skipped[0].reason, "board not found in the left image");
    EXPECT_EQ(result.used_left.size(), 3u);
    EXPECT_GT(result.rms_px, 0);
}

TEST(Chessboard, RealPairsCalibrateBelowOnePixelRms) {
    const auto left = expand_glob(kDir + "/left*.jpg", "--left-glob");
    const auto right = expand_glob(kDir + "/right*.jpg", "--right-glob");
    ChessboardOptions options;
    options.board = cv::Size(9, 6);
    options.square_mm = 25;  // left_intrinsics.yml's square_size 0.025, presumably metres
    const ChessboardCalibration result = calibrate_stereo_chessboard(left, right, options);
    std::printf("stereo RMS %.4f px (left %.4f, right %.4f), %zu pairs used, %zu skipped\n",
                result.rms_px, result.left_rms_px, result.right_rms_px, result.used_left.size(),
                result.skipped.size());
    for (const auto& s : result.skipped)
        std::printf("skipped %s: %s\n", s.left.c_str(), s.reason.c_str());
    const StereoCalibration& c = result.calibration;
    std::printf("f %.3f %.3f / %.3f %.3f, c %.3f %.3f / %.3f %.3f, T %.3f %.3f %.3f mm\n",
                c.left.fx, c.left.fy, c.right.fx, c.right.fy, c.left.cx, c.left.cy, c.right.cx,
                c.right.cy, c.translation[0], c.translation[1], c.translation[2]);
    EXPECT_LT(result.rms_px, 1.0);
    EXPECT_GT(result.rms_px, 0.0);
    EXPECT_GE(result.used_left.size(), 10u);
    EXPECT_EQ(result.used_left.size() + result.skipped.size(), 13u);
    EXPECT_EQ(c.image_size, cv::Size(640, 480));
    EXPECT_DOUBLE_EQ(c.rms_px, result.rms_px);
    EXPECT_FALSE(c.rectified);
    // Sanity of the physics, loose on purpose: the two cameras resemble intrinsics.yml's
    // (f about 535 px), and the right camera sits to the right (T.x < 0) by a few squares.
    EXPECT_NEAR(c.left.fx, 535, 30);
    EXPECT_NEAR(c.right.fx, 535, 30);
    EXPECT_LT(c.translation[0], 0);
    EXPECT_GT(std::abs(c.translation[0]), std::abs(c.translation[1]));
    EXPECT_GT(std::abs(c.translation[0]), std::abs(c.translation[2]));
}

}  // namespace
}  // namespace dm642
