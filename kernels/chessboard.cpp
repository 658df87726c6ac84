#include "kernels/chessboard.h"

#include <glob.h>

#include <algorithm>
#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "kernels/errors.h"
#include "kernels/io.h"

namespace dm642 {

std::vector<std::string> expand_glob(const std::string& pattern, const std::string& option) {
    glob_t result{};
    const int rc = ::glob(pattern.c_str(), 0, nullptr, &result);
    std::vector<std::string> files;
    if (rc == 0) {
        for (size_t i = 0; i < result.gl_pathc; ++i)
            files.emplace_back(result.gl_pathv[i]);
    }
    ::globfree(&result);
    if (rc == GLOB_NOMATCH || files.empty()) {
        throw_input_error("", option, "no file matches '" + pattern + "'");
    }
    if (rc != 0)
        throw_input_error("", option, "cannot expand '" + pattern + "'");
    std::sort(files.begin(), files.end());
    return files;
}

cv::Size parse_board_size(const std::string& text) {
    const size_t x = text.find_first_of("xX");
    auto bad = [&text]() {
        throw_input_error("", "--board",
                          "expected COLSxROWS of inner corners, e.g. 9x6, got '" + text + "'");
    };
    if (x == std::string::npos || x == 0 || x + 1 >= text.size())
        bad();
    const std::string a = text.substr(0, x), b = text.substr(x + 1);
    if (a.find_first_not_of("0123456789") != std::string::npos ||
        b.find_first_not_of("0123456789") != std::string::npos || a.size() > 4 || b.size() > 4) {
        bad();
    }
    const cv::Size size(std::atoi(a.c_str()), std::atoi(b.c_str()));
    if (size.width < 2 || size.height < 2) {
        throw_input_error("", "--board", "a board needs at least 2x2 inner corners");
    }
    return size;
}

bool find_chessboard(const cv::Mat& grey, cv::Size board, std::vector<cv::Point2f>& corners) {
    corners.clear();
    const int flags =
        cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
    if (!cv::findChessboardCorners(grey, board, corners, flags))
        return false;
    cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
    return true;
}

ChessboardCalibration calibrate_stereo_chessboard(const std::vector<std::string>& left,
                                                  const std::vector<std::string>& right,
                                                  const ChessboardOptions& options) {
    if (left.size() != right.size()) {
        throw InputError("calibrate: " + std::to_string(left.size()) + " left images but " +
                         std::to_string(right.size()) + " right images (they pair by sorted name)");
    }
    if (!(options.square_mm > 0)) {
        throw_input_error("", "--square", "expected a positive square size in mm");
    }
    std::vector<cv::Point3f> board_points;
    for (int r = 0; r < options.board.height; ++r) {
        for (int c = 0; c < options.board.width; ++c) {
            board_points.emplace_back(static_cast<float>(c * options.square_mm),
                                      static_cast<float>(r * options.square_mm), 0.0f);
        }
    }
    ChessboardCalibration out;
    std::vector<std::vector<cv::Point3f>> object_points;
    std::vector<std::vector<cv::Point2f>> left_points, right_points;
    cv::Size image_size;
    for (size_t i = 0; i < left.size(); ++i) {
        const StereoPair pair = load_stereo_pair(left[i], right[i]);
        if (image_size.width == 0)
            image_size = pair.left.size();
        if (pair.left.size() != image_size) {
            throw_input_error(left[i], "left",
                              "image size differs from the first pair's (" + left[0] + ")");
        }
        std::vector<cv::Point2f> lc, rc;
        const bool found_left = find_chessboard(pair.left, options.board, lc);
        const bool found_right = found_left && find_chessboard(pair.right, options.board, rc);
        if (!found_left || !found_right) {
            out.skipped.push_back({left[i], right[i],
                                   std::string("board not found in the ") +
                                       (found_left ? "right" : "left") + " image"});
            continue;
        }
        object_points.push_back(board_points);
        left_points.push_back(lc);
        right_points.push_back(rc);
        out.used_left.push_back(left[i]);
        out.used_right.push_back(right[i]);
    }
    if (object_points.size() < 3) {
        throw InputError("calibrate: the board was found in only " +
                         std::to_string(object_points.size()) +
                         " pairs; at least 3 are needed (check --board)");
    }
    // Each camera alone first: stereoCalibrate converges far better from good intrinsics.
    cv::Mat k1, d1, k2, d2;
    std::vector<cv::Mat> rvecs, tvecs;
    out.left_rms_px =
        cv::calibrateCamera(object_points, left_points, image_size, k1, d1, rvecs, tvecs);
    out.right_rms_px =
        cv::calibrateCamera(object_points, right_points, image_size, k2, d2, rvecs, tvecs);
    cv::Mat r, t, e, f;
    out.rms_px = cv::stereoCalibrate(
        object_points, left_points, right_points, k1, d1, k2, d2, image_size, r, t, e, f,
        cv::CALIB_USE_INTRINSIC_GUESS,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
    StereoCalibration& c = out.calibration;
    auto fill = [](const cv::Mat& k, const cv::Mat& d, CameraIntrinsics& cam) {
        cam.fx = k.at<double>(0, 0);
        cam.fy = k.at<double>(1, 1);
        cam.cx = k.at<double>(0, 2);
        cam.cy = k.at<double>(1, 2);
        for (int i = 0; i < 5; ++i)
            cam.distortion[i] = d.at<double>(i);
    };
    fill(k1, d1, c.left);
    fill(k2, d2, c.right);
    c.image_size = image_size;
    c.rotation = cv::Matx33d(r);
    c.translation = cv::Vec3d(t.at<double>(0), t.at<double>(1), t.at<double>(2));
    c.rectified = false;
    c.rms_px = out.rms_px;
    return out;
}

}  // namespace dm642
