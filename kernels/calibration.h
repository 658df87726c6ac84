// The stereo calibration of a camera pair: what triangulation (paper eq. 8-10) and
// rectification need. Two file formats are read: the project's own YAML (docs/calibration.md,
// also written by `dm642tb calibrate`) and Middlebury's calib.txt (cam0=[f 0 cx; 0 f cy; 0 0 1],
// cam1=..., doffs, baseline in mm, ...).
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <string>

namespace dm642 {

// One pinhole camera with the paper's distortion model (Table 1: radial k1 k2 k3, tangential
// p1 p2), in OpenCV's order [k1 k2 p1 p2 k3]. Focal lengths and principal point in pixels.
struct CameraIntrinsics {
    double fx = 0;
    double fy = 0;
    double cx = 0;
    double cy = 0;
    std::array<double, 5> distortion{};  // k1 k2 p1 p2 k3

    cv::Matx33d camera_matrix() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
    bool has_distortion() const;
};

struct StereoCalibration {
    CameraIntrinsics left;
    CameraIntrinsics right;
    cv::Size image_size{0, 0};  // 0x0 = not stated (then any input size is accepted)
    // Right camera pose relative to the left one, OpenCV convention: X_right = R * X_left + T.
    // T in millimetres; for a horizontal pair with the right camera on the +x side, T = (-B,0,0).
    cv::Matx33d rotation = cv::Matx33d::eye();
    cv::Vec3d translation{0, 0, 0};
    // The paper's "actual light sensing pixel distance" in mm. Optional (0 = unknown): with f in
    // pixels, Z = f * B / d needs no pitch; it only converts f to millimetres for reports.
    double pixel_pitch_mm = 0;
    bool rectified = false;  // images are already row-aligned: use them as they are
    double rms_px = -1;      // reprojection RMS of the calibration that produced this (-1 = n/a)
    int ndisp = 0;           // Middlebury's disparity-range hint (0 = not stated)

    double baseline_mm() const { return cv::norm(translation); }
};

// Project YAML. Every error is an InputError "FILE:LINE:COL: FIELD: what was expected".
StereoCalibration parse_calibration_yaml(const std::string& text, const std::string& file_name);
StereoCalibration load_calibration_yaml(const std::string& path);
std::string calibration_to_yaml(const StereoCalibration& calib);
void save_calibration_yaml(const StereoCalibration& calib, const std::string& path);  // atomic

// Middlebury calib.txt: errors are "FILE:LINE: KEY: what was expected". Unknown keys are
// ignored; a known key with a bad value is an error. The result is marked rectified, T = (-B,0,0).
StereoCalibration parse_middlebury_calib(const std::string& text, const std::string& file_name);
StereoCalibration load_middlebury_calib(const std::string& path);

// Either format, told apart by content (a line "cam0=" means Middlebury), so the extension does
// not matter.
StereoCalibration load_calibration(const std::string& path);

// Checks a calibration against the images it is applied to; InputError naming the file.
void check_calibration_fits(const StereoCalibration& calib, cv::Size image_size,
                            const std::string& file_name);

}  // namespace dm642
