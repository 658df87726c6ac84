// Calibration files: the project YAML (round trip, every field checked) and Middlebury calib.txt
// (messy but valid files accepted, malformed ones rejected with file:line and the key).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "kernels/calibration.h"
#include "kernels/errors.h"
#include "kernels/io.h"

namespace dm642 {
namespace {

const std::string kDir = std::string(DM642_TEST_DATA) + "/calib/";

std::string error_of(const std::string& file) {
    try {
        load_calibration(kDir + file);
    } catch (const InputError& e) {
        return e.what();
    }
    return "<no error>";
}

TEST(MiddleburyCalib, ReadsTheStandardFile) {
    const StereoCalibration c = load_middlebury_calib(kDir + "middlebury_good.txt");
    EXPECT_DOUBLE_EQ(c.left.fx, 3979.911);
    EXPECT_DOUBLE_EQ(c.left.fy, 3979.911);
    EXPECT_DOUBLE_EQ(c.left.cx, 1244.772);
    EXPECT_DOUBLE_EQ(c.left.cy, 1019.507);
    EXPECT_DOUBLE_EQ(c.right.cx, 1369.115);
    EXPECT_DOUBLE_EQ(c.baseline_mm(), 193.001);
    EXPECT_DOUBLE_EQ(c.translation[0], -193.001);
    EXPECT_EQ(c.image_size, cv::Size(2964, 1988));
    EXPECT_EQ(c.ndisp, 270);
    EXPECT_TRUE(c.rectified);
    EXPECT_FALSE(c.left.has_distortion());
}

TEST(MiddleburyCalib, ToleratesSpacesTabsCrlfBlankLinesAndUnknownKeys) {
    const StereoCalibration c = load_calibration(kDir + "middlebury_messy.txt");
    EXPECT_DOUBLE_EQ(c.left.fx, 1000.5);
    EXPECT_DOUBLE_EQ(c.left.cx, 320.25);
    EXPECT_DOUBLE_EQ(c.left.cy, 240.5);
    EXPECT_DOUBLE_EQ(c.right.cx, 330.25);
    EXPECT_DOUBLE_EQ(c.baseline_mm(), 120.5);
    EXPECT_EQ(c.image_size, cv::Size(640, 480));
}

TEST(MiddleburyCalib, MinimalFileHasNoImageSize) {
    const StereoCalibration c = load_calibration(kDir + "middlebury_minimal.txt");
    EXPECT_EQ(c.image_size, cv::Size(0, 0));
    EXPECT_DOUBLE_EQ(c.baseline_mm(), 60);
}

struct BadFile {
    const char* file;
    const char* fragment;
};

void PrintTo(const BadFile& bad, std::ostream* os) {
    *os << bad.file;
}

class BadCalibration : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadCalibration, IsRejectedWithAPreciseMessage) {
    const BadFile bad = GetParam();
    const std::string message = error_of(bad.file);
    EXPECT_NE(message.find(bad.fragment), std::string::npos)
        << "file " << bad.file << ": got '" << message << "'";
    EXPECT_NE(message.find(bad.file), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
}

INSTANTIATE_TEST_SUITE_P(
    Middlebury, BadCalibration,
    ::testing::Values(
        BadFile{"bad_mb_cam0_rows.txt", ":1: cam0: expected 9 numbers in [f 0 cx; 0 f cy; 0 0 1]"},
        BadFile{"bad_mb_baseline_text.txt", ":3: baseline: expected a number, got 'sixty'"},
        BadFile{"bad_mb_no_baseline.txt", "baseline: missing required key"},
        BadFile{"bad_mb_doffs_mismatch.txt", ":3: doffs: disagrees with cam1 cx - cam0 cx = 20"},
        BadFile{"bad_mb_width.txt", ":4: width: expected a positive integer, got '64.5'"},
        BadFile{"bad_mb_negative_f.txt", ":1: cam0: focal length must be positive"},
        BadFile{"bad_mb_cam1_token.txt", ":2: cam1: expected 9 numbers"},
        BadFile{"bad_mb_duplicate.txt", ":4: baseline: duplicate key (first on line 3)"},
        BadFile{"bad_mb_no_equals.txt", ":3: expected key=value, got 'baseline 60'"},
        BadFile{"bad_mb_nan.txt", ":3: baseline: expected a number, got 'nan'"}));

INSTANTIATE_TEST_SUITE_P(
    Yaml, BadCalibration,
    ::testing::Values(
        BadFile{"bad_yaml_missing_fx.yaml", ":9:3: left.fx: missing required field"},
        BadFile{"bad_yaml_fx_text.yaml", ":9:7: left.fx: expected a number, got 'big'"},
        BadFile{"bad_yaml_negative_f.yaml", ":10:7: left.fy: expected a positive number, got -5"},
        BadFile{"bad_yaml_distortion4.yaml", ":13:15: left.distortion: expected 5 numbers, got 4"},
        BadFile{"bad_yaml_rotation_rows.yaml",
                "rotation: expected 9 numbers (flat, or 3 rows of 3)"},
        BadFile{"bad_yaml_nan.yaml", ":11:7: left.cx: expected a finite number, got .nan"},
        BadFile{"bad_yaml_unknown_key.yaml", ":7:1: rms_pix: unknown field"},
        BadFile{"bad_yaml_no_translation.yaml", "translation_mm: missing required field"},
        BadFile{"bad_yaml_rectified_word.yaml", ":5:12: rectified: expected true or false"},
        BadFile{"bad_yaml_syntax.yaml", "YAML syntax error"},
        BadFile{"bad_yaml_zero_baseline.yaml",
                ":24:17: translation_mm: baseline |T| must be positive"},
        BadFile{"bad_yaml_not_rotation.yaml", ":21:3: rotation: expected a rotation matrix"}));

TEST(CalibrationYaml, ReadsTheDocumentedExample) {
    const StereoCalibration c = load_calibration(kDir + "good.yaml");
    EXPECT_DOUBLE_EQ(c.left.fx, 1912.569);
    EXPECT_DOUBLE_EQ(c.left.fy, 2091.546);
    EXPECT_DOUBLE_EQ(c.left.cx, 351.5);
    EXPECT_DOUBLE_EQ(c.right.cy, 287.5);
    EXPECT_DOUBLE_EQ(c.left.distortion[0], -0.116);
    EXPECT_DOUBLE_EQ(c.left.distortion[1], -0.376);
    EXPECT_DOUBLE_EQ(c.left.distortion[3], 0.003);
    EXPECT_EQ(c.image_size, cv::Size(720, 576));
    EXPECT_DOUBLE_EQ(c.pixel_pitch_mm, 0.00635);
    EXPECT_DOUBLE_EQ(c.rms_px, 0.287);
    EXPECT_DOUBLE_EQ(c.baseline_mm(), 60);
    EXPECT_FALSE(c.rectified);
}

TEST(CalibrationYaml, MinimalFileUsesDefaults) {
    const StereoCalibration c = load_calibration(kDir + "minimal.yaml");
    EXPECT_TRUE(c.rectified);
    EXPECT_EQ(c.image_size, cv::Size(0, 0));
    EXPECT_EQ(c.rotation, cv::Matx33d::eye());
    EXPECT_DOUBLE_EQ(c.right.cx, 170);
    EXPECT_EQ(c.rms_px, -1);
}

TEST(CalibrationYaml, SaveLoadRoundTripsExactly) {
    StereoCalibration c;
    c.left = {535.7391234567, 535.58, 342.352, 235.03, {0.1, -0.2, 0.001, -0.002, 0.3}};
    c.right = {539.588, 539.085, 328.215, 248.822, {-0.1, 0.2, 0, 0, 1.0 / 3.0}};
    c.image_size = cv::Size(640, 480);
    const double a = 0.01;
    c.rotation = cv::Matx33d(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
    c.translation = cv::Vec3d(-83.447, 0.964, -0.008);
    c.rms_px = 0.4438;
    c.pixel_pitch_mm = 0.0056;
    const std::string path = std::filesystem::temp_directory_path().string() +
                             "/dm642_calib_roundtrip_" + std::to_string(::getpid()) + ".yaml";
    save_calibration_yaml(c, path);
    const StereoCalibration back = load_calibration(path);
    std::remove(path.c_str());
    EXPECT_EQ(back.left.fx, c.left.fx);
    EXPECT_EQ(back.left.distortion, c.left.distortion);
    EXPECT_EQ(back.right.distortion, c.right.distortion);
    EXPECT_EQ(back.right.cy, c.right.cy);
    EXPECT_EQ(back.rotation, c.rotation);
    EXPECT_EQ(back.translation, c.translation);
    EXPECT_EQ(back.image_size, c.image_size);
    EXPECT_EQ(back.rms_px, c.rms_px);
    EXPECT_EQ(back.pixel_pitch_mm, c.pixel_pitch_mm);
    EXPECT_FALSE(back.rectified);
}

TEST(Calibration, MissingFileNamesIt) {
    try {
        load_calibration(kDir + "does_not_exist.yaml");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("does_not_exist.yaml: file does not exist"),
                  std::string::npos)
            << e.what();
    }
}

TEST(Calibration, FormatIsToldByContentNotExtension) {
    const std::string path = std::filesystem::temp_directory_path().string() + "/dm642_calib_mb_" +
                             std::to_string(::getpid()) + ".yaml";
    write_text_atomic(path, read_text_file(kDir + "middlebury_minimal.txt"));
    const StereoCalibration c = load_calibration(path);
    std::remove(path.c_str());
    EXPECT_TRUE(c.rectified);
    EXPECT_DOUBLE_EQ(c.baseline_mm(), 60);
}

TEST(Calibration, BinaryAndForeignFilesAreRejected) {
    const std::string png = std::string(DM642_TEST_DATA) + "/middlebury2001/tsukuba/imL.png";
    EXPECT_THROW(load_calibration(png), InputError);
    try {
        load_calibration(std::string(DM642_TEST_DATA) + "/opencv_stereo_calib/intrinsics.yml");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown field"), std::string::npos) << e.what();
    }
}

TEST(Calibration, SizeCheckAgainstImages) {
    const StereoCalibration c = load_calibration(kDir + "middlebury_messy.txt");
    EXPECT_NO_THROW(check_calibration_fits(c, cv::Size(640, 480), "x.txt"));
    EXPECT_THROW(check_calibration_fits(c, cv::Size(320, 240), "x.txt"), InputError);
}

}  // namespace
}  // namespace dm642
