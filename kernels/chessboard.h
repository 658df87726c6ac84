// Stereo calibration from chessboard image pairs with OpenCV, as the paper did (its Table 1
// came from OpenCV with radial + tangential distortion): corners by findChessboardCorners +
// cornerSubPix, each camera by calibrateCamera, then stereoCalibrate for R and T.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "kernels/calibration.h"

namespace dm642 {

struct ChessboardOptions {
    cv::Size board{9, 6};  // inner corners (columns x rows)
    double square_mm = 0;  // side of one square; sets the unit of T (mm)
};

struct SkippedPair {
    std::string left;
    std::string right;
    std::string reason;  // e.g. "board not found in the left image"
};

struct ChessboardCalibration {
    StereoCalibration calibration;  // not rectified; rms_px filled in
    double rms_px = 0;              // stereoCalibrate's reprojection RMS over both views
    double left_rms_px = 0;         // single-camera RMS values, for the report
    double right_rms_px = 0;
    std::vector<std::string> used_left;  // pairs that entered the calibration
    std::vector<std::string> used_right;
    std::vector<SkippedPair> skipped;
};

// Files matching a shell pattern (glob(3)), sorted by name. InputError when none match.
std::vector<std::string> expand_glob(const std::string& pattern, const std::string& option);

// Parses "9x6" (inner corners, each >= 2). InputError naming the option.
cv::Size parse_board_size(const std::string& text);

// Finds the board in one grey image; false when not found.
bool find_chessboard(const cv::Mat& grey, cv::Size board, std::vector<cv::Point2f>& corners);

// Pairs left[i] with right[i] (the caller sorts). InputError when the counts differ, an image
// cannot be loaded, sizes differ, or fewer than 3 pairs show the board.
ChessboardCalibration calibrate_stereo_chessboard(const std::vector<std::string>& left,
                                                  const std::vector<std::string>& right,
                                                  const ChessboardOptions& options);

}  // namespace dm642
