// `dm642tb range` and `dm642tb calibrate` end to end: the binary is spawned, its exit code,
// stderr and output files are checked.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "tests/support/cli_runner.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "kernels/calibration.h"
#include "kernels/io.h"
#include "kernels/rectify.h"
#include "kernels/triangulation.h"

namespace dm642 {
namespace {

namespace fs = std::filesystem;

const std::string kData = DM642_TEST_DATA;
const std::string kTsukuba = kData + "/middlebury2001/tsukuba/";
// Measured share of valued non-occluded pixels within 1 px of the ground truth, with margin
// (docs/range.md has the measurement).
constexpr double kTsukubaMinGoodShare = 0.90;  // measured 95.0 % (2026-12-13)

using dm642::testing::fresh_dir;
using dm642::testing::run_dm642tb;
using dm642::testing::RunResult;
using dm642::testing::slurp;

void expect_no_temporaries(const fs::path& dir) {
    for (const auto& e : fs::directory_iterator(dir)) {
        EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
    }
}

TEST(RangeCli, TsukubaDisparityAgreesWithGroundTruth) {
    const fs::path out = fresh_dir("tsukuba");
    const RunResult r =
        run_dm642tb({"range", "--left", kTsukuba + "imL.png", "--right", kTsukuba + "imR.png",
                     "--max-disp", "15", "--out", out.string()},
                    "tsukuba");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("disparity.png"), std::string::npos) << r.out;
    expect_no_temporaries(out);

    const cv::Mat png = cv::imread((out / "disparity.png").string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(png.type(), CV_16UC1);
    ASSERT_EQ(png.size(), cv::Size(384, 288));
    const cv::Mat gt = cv::imread(kTsukuba + "groundtruth.png", cv::IMREAD_GRAYSCALE);
    const cv::Mat mask = cv::imread(kTsukuba + "nonocc.png", cv::IMREAD_GRAYSCALE);
    int64_t valued = 0, good = 0;
    for (int y = 0; y < png.rows; ++y) {
        for (int x = 0; x < png.cols; ++x) {
            const uint16_t v = png.at<uint16_t>(y, x);
            if (v == 0 || mask.at<uchar>(y, x) != 255 || gt.at<uchar>(y, x) == 0)
                continue;
            ++valued;
            const double d = v / 256.0, truth = gt.at<uchar>(y, x) / 16.0;
            if (std::abs(d - truth) <= 1.0)
                ++good;
        }
    }
    const double share = valued ? static_cast<double>(good) / static_cast<double>(valued) : 0;
    std::printf("tsukuba: %lld valued nonocc pixels, %.2f%% within 1 px of the ground truth\n",
                static_cast<long long>(valued), 100 * share);
    EXPECT_GT(valued, 384 * 288 / 50);  // at least 2 % density
    EXPECT_GE(share, kTsukubaMinGoodShare);

    const nlohmann::json j = nlohmann::json::parse(slurp((out / "range.json").string()));
    for (const char* key : {"target_distance_cm", "points", "valid_ratio", "roi", "timing_ms"}) {
        EXPECT_TRUE(j.contains(key)) << key;
    }
    EXPECT_TRUE(j["target_distance_cm"].is_null());  // no calibration: no distance
    EXPECT_EQ(j["roi"], nlohmann::json({0, 0, 384, 288}));
    int64_t nonzero = cv::countNonZero(png);
    EXPECT_EQ(j["points"].get<int64_t>(), nonzero);
    EXPECT_NEAR(j["valid_ratio"].get<double>(), nonzero / (384.0 * 288.0), 1e-9);
    for (const char* stage : {"load", "rectify", "triangulate", "total"}) {
        EXPECT_TRUE(j["timing_ms"].contains(stage)) << stage;
    }
    EXPECT_GT(j["timing_ms"].size(), 4u);  // the pipeline's own stages too
}

// A textured fronto-parallel plane at a known depth seen by an ideal pinhole pair whose
// principal points differ (doffs != 0), described by a Middlebury-style calib.txt.
struct SyntheticScene {
    double f = 500, baseline = 100, cx_left = 150, cx_right = 160, cy = 120, z = 1200;
    cv::Size size{320, 240};
};

cv::Mat render_plane(const SyntheticScene& s, const cv::Mat& texture, double texel_mm, bool left) {
    cv::Mat map_x(s.size, CV_32FC1), map_y(s.size, CV_32FC1);
    const double cx = left ? s.cx_left : s.cx_right;
    const double centre = left ? -s.baseline / 2 : s.baseline / 2;
    for (int y = 0; y < s.size.height; ++y) {
        for (int x = 0; x < s.size.width; ++x) {
            const double wx = (x - cx) * s.z / s.f + centre;
            const double wy = (y - s.cy) * s.z / s.f;
            map_x.at<float>(y, x) = static_cast<float>(wx / texel_mm + texture.cols / 2.0);
            map_y.at<float>(y, x) = static_cast<float>(wy / texel_mm + texture.rows / 2.0);
        }
    }
    cv::Mat image;
    cv::remap(texture, image, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);
    return image;
}

// Renders the scene into DIR (one per test: ctest runs the cases in parallel processes): left.png,
// right.png, and three descriptions of the same pair: calib.txt (Middlebury), rectified.yaml
// (project YAML, rectified: true) and raw.yaml (rectified: false, so the run goes through
// stereoRectify + remap).
fs::path synthetic_scene_dir(const SyntheticScene& s, const std::string& name) {
    const fs::path out = fresh_dir(name);
    const double texel_mm = 3;
    cv::Mat noise(400, 500, CV_8UC1);
    cv::RNG rng(642);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    cv::Mat texture;
    cv::GaussianBlur(noise, texture, cv::Size(0, 0), 1.0);
    cv::normalize(texture, texture, 0, 255, cv::NORM_MINMAX);
    cv::imwrite((out / "left.png").string(), render_plane(s, texture, texel_mm, true));
    cv::imwrite((out / "right.png").string(), render_plane(s, texture, texel_mm, false));
    std::ofstream((out / "calib.txt").string())
        << "cam0=[" << s.f << " 0 " << s.cx_left << "; 0 " << s.f << " " << s.cy << "; 0 0 1]\n"
        << "cam1=[" << s.f << " 0 " << s.cx_right << "; 0 " << s.f << " " << s.cy << "; 0 0 1]\n"
        << "doffs=" << s.cx_right - s.cx_left << "\nbaseline=" << s.baseline
        << "\nwidth=" << s.size.width << "\nheight=" << s.size.height << "\nndisp=48\n";
    for (const bool rectified : {true, false}) {
        std::ofstream((out / (rectified ? "rectified.yaml" : "raw.yaml")).string())
            << "image_size: {width: " << s.size.width << ", height: " << s.size.height << "}\n"
            << "rectified: " << (rectified ? "true" : "false") << "\n"
            << "left: {fx: " << s.f << ", fy: " << s.f << ", cx: " << s.cx_left << ", cy: " << s.cy
            << "}\n"
            << "right: {fx: " << s.f << ", fy: " << s.f << ", cx: " << s.cx_right
            << ", cy: " << s.cy << "}\n"
            << "translation_mm: [" << -s.baseline << ", 0, 0]\n";
    }
    return out;
}

class SyntheticPlane : public ::testing::TestWithParam<const char*> {};

TEST_P(SyntheticPlane, DistanceWithinOnePercent) {
    const std::string calib_name = GetParam();
    const SyntheticScene s;
    const fs::path scene = synthetic_scene_dir(s, std::string("scene_") + calib_name);
    const fs::path out = fresh_dir(std::string("synthetic_") + calib_name);
    const cv::Rect roi(100, 70, 120, 100);
    const RunResult r =
        run_dm642tb({"range", "--left", (scene / "left.png").string(), "--right",
                     (scene / "right.png").string(), "--calib", (scene / calib_name).string(),
                     "--roi", "100,70,120,100", "--out", out.string()},
                    std::string("synthetic_") + calib_name);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("target distance:"), std::string::npos) << r.out;

    // Truth: the median over the ROI's pixels of their exact 3-D distance from the midpoint.
    // The ROI is in the rectified left view; for raw.yaml that view comes from stereoRectify,
    // whose P1 says which ray each rectified pixel is (R1 = identity for this pure x baseline).
    RectifiedGeometry g;
    g.fx = g.fy = s.f;
    g.cx_left = s.cx_left;
    g.cy = s.cy;
    bool resampled = false;
    if (calib_name == "raw.yaml") {
        const StereoCalibration c = load_calibration((scene / calib_name).string());
        const Rectification rect = build_rectification(c, s.size);
        ASSERT_LT(cv::norm(rect.r1 - cv::Matx33d::eye()), 1e-9);
        g = rect.geometry;
        resampled = true;
    }
    std::vector<double> truth;
    for (int y = roi.y; y < roi.y + roi.height; ++y) {
        for (int x = roi.x; x < roi.x + roi.width; ++x) {
            const double X = (x - g.cx_left) * s.z / g.fx - s.baseline / 2;
            const double Y = (y - g.cy) * s.z / g.fy;
            truth.push_back(std::sqrt(X * X + Y * Y + s.z * s.z));
        }
    }
    std::sort(truth.begin(), truth.end());
    const double truth_cm = (truth[truth.size() / 2 - 1] + truth[truth.size() / 2]) / 20;

    const nlohmann::json j = nlohmann::json::parse(slurp((out / "range.json").string()));
    ASSERT_TRUE(j["target_distance_cm"].is_number()) << j.dump();
    const double got_cm = j["target_distance_cm"].get<double>();
    std::printf("synthetic plane (%s): target %.3f cm, truth %.3f cm (%+.3f%%), %lld points\n",
                calib_name.c_str(), got_cm, truth_cm, 100 * (got_cm - truth_cm) / truth_cm,
                static_cast<long long>(j["points"].get<int64_t>()));
    EXPECT_NEAR(got_cm, truth_cm, 0.01 * truth_cm);
    EXPECT_GT(j["points"].get<int64_t>(), 100);
    EXPECT_EQ(j["roi"], nlohmann::json({100, 70, 120, 100}));
    EXPECT_EQ(j["rectified_by_us"].get<bool>(), resampled);
    expect_no_temporaries(out);
}

INSTANTIATE_TEST_SUITE_P(Calibrations, SyntheticPlane,
                         ::testing::Values("calib.txt", "rectified.yaml", "raw.yaml"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                             std::string name = info.param;
                             for (char& c : name)
                                 c = std::isalnum(c) ? c : '_';
                             return name;
                         });

struct BadRun {
    const char* tag;
    std::vector<std::string> args;
    const char* fragment;
};

void PrintTo(const BadRun& bad, std::ostream* os) {
    *os << bad.tag;
}

class RangeCliBadInput : public ::testing::TestWithParam<BadRun> {};

TEST_P(RangeCliBadInput, ExitsTwoWithAOneLineMessage) {
    const BadRun& bad = GetParam();
    const fs::path out = fresh_dir(std::string("bad_") + bad.tag);
    std::vector<std::string> args = bad.args;
    args.push_back("--out");
    args.push_back((out / "result").string());
    const RunResult r = run_dm642tb(args, bad.tag);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(bad.fragment), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out / "result" / "range.json"));
    EXPECT_FALSE(fs::exists(out / "result" / "disparity.png"));
}

const std::string kL = kTsukuba + "imL.png";
const std::string kR = kTsukuba + "imR.png";

INSTANTIATE_TEST_SUITE_P(
    Range, RangeCliBadInput,
    ::testing::Values(
        BadRun{"missing_left",
               {"range", "--left", kTsukuba + "nope.png", "--right", kR},
               "nope.png: left: image file does not exist"},
        BadRun{"size_mismatch",
               {"range", "--left", kL, "--right", kData + "/middlebury2001/venus/imR.png"},
               "right: image size 434x383 differs from the left image"},
        BadRun{"roi_outside",
               {"range", "--left", kL, "--right", kR, "--roi", "300,200,100,100"},
               "--roi: rectangle 300,200,100,100 is not inside the 384x288 image"},
        BadRun{"roi_three",
               {"range", "--left", kL, "--right", kR, "--roi", "1,2,3"},
               "--roi: expected x,y,w,h (4 integers)"},
        BadRun{"roi_zero",
               {"range", "--left", kL, "--right", kR, "--roi", "1,2,0,5"},
               "--roi: width and height must be > 0"},
        BadRun{"even_window",
               {"range", "--left", kL, "--right", kR, "--window", "14"},
               "--window: expected an odd number >= 3, got 14"},
        BadRun{"disp_order",
               {"range", "--left", kL, "--right", kR, "--min-disp", "20", "--max-disp", "10"},
               "--max-disp: expected a value >= --min-disp (20)"},
        BadRun{"disp_width",
               {"range", "--left", kL, "--right", kR, "--max-disp", "400"},
               "--max-disp: expected a value below the image width 384"},
        BadRun{"bad_calib",
               {"range", "--left", kL, "--right", kR, "--calib",
                kData + "/calib/bad_mb_baseline_text.txt"},
               "bad_mb_baseline_text.txt:3: baseline: expected a number"},
        BadRun{"calib_size",
               {"range", "--left", kL, "--right", kR, "--calib", kData + "/calib/good.yaml"},
               "image_size: calibration is for 720x576 images, the input is 384x288"},
        BadRun{"calibrate_count",
               {"calibrate", "--left-glob", kData + "/opencv_stereo_calib/left0*.jpg",
                "--right-glob", kData + "/opencv_stereo_calib/right*.jpg", "--square", "25"},
               "9 left images but 13 right images"},
        BadRun{
            "calibrate_board",
            {"calibrate", "--left-glob", kData + "/opencv_stereo_calib/left*.jpg", "--right-glob",
             kData + "/opencv_stereo_calib/right*.jpg", "--board", "9by6", "--square", "25"},
            "--board: expected COLSxROWS"}),
    [](const ::testing::TestParamInfo<BadRun>& info) { return std::string(info.param.tag); });

TEST(CalibrateCli, OpenCvPairsGiveSubPixelRmsAndALoadableYaml) {
    const fs::path out = fresh_dir("calibrate");
    const std::string yaml = (out / "calib.yaml").string();
    const RunResult r =
        run_dm642tb({"calibrate", "--left-glob", kData + "/opencv_stereo_calib/left*.jpg",
                     "--right-glob", kData + "/opencv_stereo_calib/right*.jpg", "--board", "9x6",
                     "--square", "25", "--out", yaml},
                    "calibrate");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("reprojection RMS"), std::string::npos) << r.out;
    const StereoCalibration c = load_calibration(yaml);
    std::printf("calibrate: RMS %.4f px, baseline %.3f mm\n", c.rms_px, c.baseline_mm());
    EXPECT_GT(c.rms_px, 0);
    EXPECT_LT(c.rms_px, 1.0);
    EXPECT_EQ(c.image_size, cv::Size(640, 480));
    EXPECT_FALSE(c.rectified);
    expect_no_temporaries(out);
}

}  // namespace
}  // namespace dm642
