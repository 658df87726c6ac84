// `dm642tb range --left L --right R [--calib C] [--roi x,y,w,h] [--min-disp N] [--max-disp N]
// [--window W] [--out DIR]`: the host ("general PC") pipeline on one pair (DESIGN.md 5.1, 5.3).
// Writes DIR/disparity.png (16-bit, disparity x 256, 0 = none) and DIR/range.json; range.json
// is written last, so its presence means the run finished (docs/range.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "kernels/calibration.h"
#include "kernels/errors.h"
#include "kernels/io.h"
#include "kernels/pipeline.h"
#include "kernels/rectify.h"
#include "kernels/triangulation.h"
#include "tb/cli/cli_support.h"

namespace dm642::cli {

namespace {

struct RangeOptions {
    std::string left;
    std::string right;
    std::string calib;
    std::string roi;
    int min_disp = 0;
    int max_disp = 48;
    int window = 15;
    std::string out = "out/range";
};

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

cv::Rect parse_roi(const std::string& text, cv::Size image) {
    const std::string expected = "expected x,y,w,h (4 integers), got '" + text + "'";
    std::vector<long> v;
    std::stringstream in(text);
    std::string part;
    while (std::getline(in, part, ',')) {
        size_t used = 0;
        long value = 0;
        try {
            value = std::stol(part, &used);
        } catch (const std::exception&) {
            throw_input_error("", "--roi", expected);
        }
        while (used < part.size() && (part[used] == ' ' || part[used] == '\t'))
            ++used;
        if (used != part.size())
            throw_input_error("", "--roi", expected);
        v.push_back(value);
    }
    if (v.size() != 4 || (!text.empty() && text.back() == ',')) {
        throw_input_error("", "--roi", expected);
    }
    if (v[2] <= 0 || v[3] <= 0)
        throw_input_error("", "--roi", "width and height must be > 0");
    // Compared as differences: x + w could overflow for values near LONG_MAX.
    if (v[0] < 0 || v[1] < 0 || v[0] > image.width || v[1] > image.height ||
        v[2] > image.width - v[0] || v[3] > image.height - v[1]) {
        throw_input_error("", "--roi",
                          "rectangle " + text + " is not inside the " +
                              std::to_string(image.width) + "x" + std::to_string(image.height) +
                              " image");
    }
    return cv::Rect(static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]),
                    static_cast<int>(v[3]));
}

void validate_range_options(const RangeOptions& o, cv::Size image) {
    if (o.window < 3 || o.window % 2 == 0) {
        throw_input_error("", "--window",
                          "expected an odd number >= 3, got " + std::to_string(o.window));
    }
    if (o.window > image.width || o.window > image.height) {
        throw_input_error("", "--window",
                          std::to_string(o.window) + " is larger than the " +
                              std::to_string(image.width) + "x" + std::to_string(image.height) +
                              " image");
    }
    if (o.min_disp < 0)
        throw_input_error("", "--min-disp", "expected a value >= 0");
    if (o.max_disp < o.min_disp) {
        throw_input_error("", "--max-disp",
                          "expected a value >= --min-disp (" + std::to_string(o.min_disp) + ")");
    }
    if (o.max_disp >= image.width) {
        throw_input_error("", "--max-disp",
                          "expected a value below the image width " + std::to_string(image.width));
    }
}

int64_t count_valid(const cv::Mat& disparity, const cv::Rect& roi) {
    int64_t n = 0;
    for (int y = roi.y; y < roi.y + roi.height; ++y) {
        const float* row = disparity.ptr<float>(y);
        for (int x = roi.x; x < roi.x + roi.width; ++x) {
            if (row[x] != kNoDisparity && std::isfinite(row[x]) && row[x] >= 0)
                ++n;
        }
    }
    return n;
}

int run_range(const RangeOptions& o) {
    const Clock::time_point start = Clock::now();
    const StereoPair pair = load_stereo_pair(o.left, o.right);
    std::optional<StereoCalibration> calib;
    if (!o.calib.empty()) {
        calib = load_calibration(o.calib);
        check_calibration_fits(*calib, pair.left.size(), o.calib);
    }
    const double load_ms = ms_since(start);

    const cv::Size size = pair.left.size();
    validate_range_options(o, size);
    const cv::Rect roi =
        o.roi.empty() ? cv::Rect(0, 0, size.width, size.height) : parse_roi(o.roi, size);
    PipelineParams params;
    params.window = o.window;
    params.min_disparity = o.min_disp;
    params.max_disparity = o.max_disp;
    validate_pipeline_params(params, size.width, size.height);
    make_directories(o.out);

    Clock::time_point t = Clock::now();
    cv::Mat left = pair.left, right = pair.right;
    std::optional<Rectification> rect;
    if (calib) {
        rect = build_rectification(*calib, size);
        rectify_pair(*rect, pair.left, pair.right, left, right);
    }
    const double rectify_ms = ms_since(t);

    const PipelineResult result = run_pipeline(left, right, params);

    t = Clock::now();
    std::optional<RangeEstimate> estimate;
    if (rect)
        estimate = median_distance(result.disparity, rect->geometry, roi);
    const double triangulate_ms = ms_since(t);

    const std::string disparity_path = o.out + "/disparity.png";
    const std::string json_path = o.out + "/range.json";
    // A stale range.json from an earlier run must not vouch for this run's outputs.
    std::remove(json_path.c_str());
    write_png_atomic(disparity_path, encode_disparity_u16(result.disparity));

    nlohmann::json timing = nlohmann::json::object();
    timing["load"] = load_ms;
    timing["rectify"] = rectify_ms;
    // A stage reported more than once (e.g. per view) is summed, never silently overwritten.
    for (const StageTiming& stage : result.timing) {
        timing[stage.name] = timing.value(stage.name, 0.0) + stage.ms;
    }
    timing["triangulate"] = triangulate_ms;
    const int64_t roi_pixels = static_cast<int64_t>(roi.area());
    const int64_t points = estimate ? estimate->points : count_valid(result.disparity, roi);
    nlohmann::json json;
    if (estimate && estimate->has_distance) {
        json["target_distance_cm"] = estimate->distance_mm / 10.0;
    } else {
        json["target_distance_cm"] = nullptr;
    }
    json["points"] = points;
    json["valid_ratio"] = static_cast<double>(points) / static_cast<double>(roi_pixels);
    json["roi"] = {roi.x, roi.y, roi.width, roi.height};
    json["image_size"] = {size.width, size.height};
    json["calibration"] = o.calib.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.calib);
    json["rectified_by_us"] = rect.has_value() && !rect->identity;
    json["params"] = {
        {"window", o.window}, {"min_disparity", o.min_disp}, {"max_disparity", o.max_disp}};
    json["disparity_png"] = "disparity.png";
    timing["total"] = ms_since(start);
    json["timing_ms"] = timing;
    write_json_atomic(json_path, json);

    if (estimate && estimate->has_distance) {
        std::printf("target distance: %.2f cm\n", estimate->distance_mm / 10.0);
    } else if (estimate) {
        std::printf("target distance: none (no valid point in the ROI)\n");
    } else {
        std::printf("target distance: none (no --calib given)\n");
    }
    std::printf("points: %lld of %lld ROI pixels (valid ratio %.4f)\n",
                static_cast<long long>(points), static_cast<long long>(roi_pixels),
                static_cast<double>(points) / static_cast<double>(roi_pixels));
    std::printf("total: %.1f ms\n", timing["total"].get<double>());
    std::printf("wrote %s, %s\n", disparity_path.c_str(), json_path.c_str());
    return kExitPass;
}

}  // namespace

Command add_range_command(CLI::App& app) {
    CLI::App* sub = app.add_subcommand("range", "host ranging pipeline on one stereo pair");
    auto o = std::make_shared<RangeOptions>();
    sub->add_option("--left", o->left, "left image")->required();
    sub->add_option("--right", o->right, "right image")->required();
    sub->add_option("--calib", o->calib,
                    "calibration: project YAML or Middlebury calib.txt (docs/calibration.md)");
    sub->add_option("--roi", o->roi, "region x,y,w,h for the target distance (default: image)");
    sub->add_option("--min-disp", o->min_disp, "smallest disparity searched")
        ->capture_default_str();
    sub->add_option("--max-disp", o->max_disp, "largest disparity searched (inclusive)")
        ->capture_default_str();
    sub->add_option("--window", o->window, "SAD window side, odd")->capture_default_str();
    sub->add_option("--out", o->out, "output directory")->capture_default_str();
    return {sub, [o]() { return run_range(*o); }};
}

}  // namespace dm642::cli
