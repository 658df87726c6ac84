#include "kernels/calibration.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "kernels/errors.h"
#include "kernels/io.h"
#include "kernels/yaml_reader.h"

namespace dm642 {

bool CameraIntrinsics::has_distortion() const {
    for (double k : distortion) {
        if (k != 0.0)
            return true;
    }
    return false;
}

namespace {

// ---------------------------------------------------------------------------------------------
// Project YAML

CameraIntrinsics read_camera(const YamlReader& reader, const YAML::Node& node,
                             const std::string& field) {
    reader.require_map(node, field);
    reader.check_keys(node, field, {"fx", "fy", "cx", "cy", "distortion"});
    CameraIntrinsics cam;
    cam.fx = reader.positive(reader.required(node, field, "fx"), field + ".fx");
    cam.fy = reader.positive(reader.required(node, field, "fy"), field + ".fy");
    cam.cx = reader.number(reader.required(node, field, "cx"), field + ".cx");
    cam.cy = reader.number(reader.required(node, field, "cy"), field + ".cy");
    if (node["distortion"]) {
        const std::vector<double> k =
            reader.numbers(node["distortion"], field + ".distortion", 1, 5);
        for (size_t i = 0; i < 5; ++i)
            cam.distortion[i] = k[i];
    }
    return cam;
}

// Shortest text that reads back to the same double, so save/load round-trips exactly.
std::string num(double v) {
    std::ostringstream out;
    out << std::setprecision(17) << v;
    double back = std::strtod(out.str().c_str(), nullptr);
    for (int precision = 6; precision < 17; ++precision) {
        std::ostringstream shorter;
        shorter << std::setprecision(precision) << v;
        back = std::strtod(shorter.str().c_str(), nullptr);
        if (back == v)
            return shorter.str();
    }
    return out.str();
}

std::string list(const double* values, size_t n) {
    std::string text = "[";
    for (size_t i = 0; i < n; ++i)
        text += (i ? ", " : "") + num(values[i]);
    return text + "]";
}

// ---------------------------------------------------------------------------------------------
// Middlebury calib.txt

std::string trim(const std::string& s) {
    const char* ws = " \t\r\n\f\v";
    const size_t b = s.find_first_not_of(ws);
    if (b == std::string::npos)
        return "";
    const size_t e = s.find_last_not_of(ws);
    return s.substr(b, e - b + 1);
}

bool parse_double(const std::string& text, double& value) {
    const std::string t = trim(text);
    if (t.empty())
        return false;
    errno = 0;
    char* end = nullptr;
    value = std::strtod(t.c_str(), &end);
    return end == t.c_str() + t.size() && errno == 0 && std::isfinite(value);
}

class MiddleburyLine {
public:
    MiddleburyLine(std::string file, int line, std::string key)
        : file_(std::move(file)), line_(line), key_(std::move(key)) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw_input_error(file_ + ":" + std::to_string(line_), key_, what);
    }

    double number(const std::string& value) const {
        double v = 0;
        if (!parse_double(value, v))
            fail("expected a number, got '" + value + "'");
        return v;
    }

    int positive_int(const std::string& value) const {
        const double v = number(value);
        if (v <= 0 || v != std::floor(v) || v > std::numeric_limits<int>::max()) {
            fail("expected a positive integer, got '" + value + "'");
        }
        return static_cast<int>(v);
    }

    CameraIntrinsics camera(const std::string& value) const {
        const char* expected = "expected 9 numbers in [f 0 cx; 0 f cy; 0 0 1]";
        if (value.size() < 2 || value.front() != '[' || value.back() != ']')
            fail(expected);
        std::string inner = value.substr(1, value.size() - 2);
        std::vector<double> m;
        int rows = 1;
        for (char& c : inner) {
            if (c == ';') {
                c = ' ';
                ++rows;
            }
        }
        std::istringstream in(inner);
        std::string token;
        while (in >> token) {
            double v = 0;
            if (!parse_double(token, v))
                fail(std::string(expected) + ", got '" + token + "'");
            m.push_back(v);
        }
        if (m.size() != 9 || rows != 3)
            fail(expected);
        if (m[1] != 0 || m[3] != 0 || m[6] != 0 || m[7] != 0 || m[8] != 1) {
            fail("expected a camera matrix of the form [f 0 cx; 0 f cy; 0 0 1]");
        }
        if (m[0] <= 0 || m[4] <= 0)
            fail("focal length must be positive");
        CameraIntrinsics cam;
        cam.fx = m[0];
        cam.fy = m[4];
        cam.cx = m[2];
        cam.cy = m[5];
        return cam;
    }

private:
    std::string file_;
    int line_;
    std::string key_;
};

bool looks_like_middlebury(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        const std::string t = trim(line);
        const size_t eq = t.find('=');
        if (eq != std::string::npos && trim(t.substr(0, eq)) == "cam0")
            return true;
    }
    return false;
}

}  // namespace

StereoCalibration parse_calibration_yaml(const std::string& text, const std::string& file_name) {
    const YAML::Node root = parse_yaml_document(text, file_name);
    const YamlReader reader(file_name);
    if (!root || root.IsNull())
        throw_input_error(file_name, "", "empty calibration file");
    reader.require_map(root, "");
    reader.check_keys(root, "",
                      {"format", "version", "image_size", "rectified", "pixel_pitch_mm", "rms_px",
                       "left", "right", "rotation", "translation_mm"});
    StereoCalibration calib;
    if (root["format"]) {
        const YAML::Node f = root["format"];
        if (!f.IsScalar() || f.Scalar() != "dm642-stereo-calibration") {
            reader.fail(f, "format", "expected 'dm642-stereo-calibration'");
        }
    }
    if (root["version"]) {
        if (reader.positive_int(root["version"], "version") != 1) {
            reader.fail(root["version"], "version", "unsupported version (expected 1)");
        }
    }
    if (root["image_size"]) {
        const YAML::Node size = root["image_size"];
        reader.require_map(size, "image_size");
        reader.check_keys(size, "image_size", {"width", "height"});
        calib.image_size.width =
            reader.positive_int(reader.required(size, "image_size", "width"), "image_size.width");
        calib.image_size.height =
            reader.positive_int(reader.required(size, "image_size", "height"), "image_size.height");
    }
    if (root["rectified"])
        calib.rectified = reader.boolean(root["rectified"], "rectified");
    if (root["pixel_pitch_mm"]) {
        calib.pixel_pitch_mm = reader.number(root["pixel_pitch_mm"], "pixel_pitch_mm");
        if (calib.pixel_pitch_mm < 0) {
            reader.fail(root["pixel_pitch_mm"], "pixel_pitch_mm",
                        "expected a positive number (or 0 = unknown)");
        }
    }
    if (root["rms_px"])
        calib.rms_px = reader.number(root["rms_px"], "rms_px");
    calib.left = read_camera(reader, reader.required(root, "", "left"), "left");
    calib.right = read_camera(reader, reader.required(root, "", "right"), "right");
    if (root["rotation"]) {
        const YAML::Node node = root["rotation"];
        const std::vector<double> r = reader.numbers(node, "rotation", 3, 3);
        calib.rotation = cv::Matx33d(r.data());
        const cv::Matx33d should_be_eye = calib.rotation * calib.rotation.t();
        if (cv::norm(should_be_eye - cv::Matx33d::eye()) > 1e-3 ||
            cv::determinant(calib.rotation) < 0) {
            reader.fail(node, "rotation", "expected a rotation matrix (orthonormal, det +1)");
        }
    }
    const YAML::Node t = reader.required(root, "", "translation_mm");
    const std::vector<double> tv = reader.numbers(t, "translation_mm", 1, 3);
    calib.translation = cv::Vec3d(tv[0], tv[1], tv[2]);
    if (calib.baseline_mm() <= 0) {
        reader.fail(t, "translation_mm", "baseline |T| must be positive");
    }
    return calib;
}

StereoCalibration load_calibration_yaml(const std::string& path) {
    return parse_calibration_yaml(read_text_file(path), path);
}

std::string calibration_to_yaml(const StereoCalibration& c) {
    std::ostringstream out;
    out << "# dm642 stereo calibration (docs/calibration.md)\n"
        << "format: dm642-stereo-calibration\n"
        << "version: 1\n";
    if (c.image_size.width > 0) {
        out << "image_size: {width: " << c.image_size.width << ", height: " << c.image_size.height
            << "}\n";
    }
    out << "rectified: " << (c.rectified ? "true" : "false") << "\n";
    if (c.pixel_pitch_mm > 0)
        out << "pixel_pitch_mm: " << num(c.pixel_pitch_mm) << "\n";
    if (c.rms_px >= 0)
        out << "rms_px: " << num(c.rms_px) << "\n";
    auto camera = [&out](const char* name, const CameraIntrinsics& cam) {
        out << name << ":\n"
            << "  fx: " << num(cam.fx) << "\n"
            << "  fy: " << num(cam.fy) << "\n"
            << "  cx: " << num(cam.cx) << "\n"
            << "  cy: " << num(cam.cy) << "\n"
            << "  distortion: " << list(cam.distortion.data(), 5) << "  # k1 k2 p1 p2 k3\n";
    };
    camera("left", c.left);
    camera("right", c.right);
    out << "rotation:  # right camera relative to left: X_right = R * X_left + T\n";
    for (int r = 0; r < 3; ++r)
        out << "  - " << list(&c.rotation(r, 0), 3) << "\n";
    out << "translation_mm: " << list(c.translation.val, 3) << "  # baseline "
        << num(c.baseline_mm()) << " mm\n";
    return out.str();
}

void save_calibration_yaml(const StereoCalibration& calib, const std::string& path) {
    write_text_atomic(path, calibration_to_yaml(calib));
}

StereoCalibration parse_middlebury_calib(const std::string& text, const std::string& file_name) {
    StereoCalibration calib;
    calib.rectified = true;
    std::map<std::string, int> seen;  // key -> line, for duplicate detection
    double baseline = 0;
    double doffs = 0;
    int doffs_line = 0;
    bool has_cam0 = false, has_cam1 = false, has_baseline = false, has_doffs = false;
    int width = 0, height = 0;
    std::istringstream in(text);
    std::string raw;
    int line_no = 0;
    while (std::getline(in, raw)) {
        ++line_no;
        const std::string line = trim(raw);
        if (line.empty() || line[0] == '#')
            continue;
        const size_t eq = line.find('=');
        if (eq == std::string::npos) {
            throw_input_error(file_name + ":" + std::to_string(line_no), "",
                              "expected key=value, got '" + line + "'");
        }
        const std::string key = trim(line.substr(0, eq));
        const std::string value = trim(line.substr(eq + 1));
        const MiddleburyLine at(file_name, line_no, key);
        static const std::set<std::string> known = {"cam0",  "cam1",   "doffs", "baseline",
                                                    "width", "height", "ndisp", "vmin",
                                                    "vmax",  "dyavg",  "dymax", "isint"};
        if (known.count(key) == 0)
            continue;  // other tools add their own keys
        if (seen.count(key)) {
            at.fail("duplicate key (first on line " + std::to_string(seen[key]) + ")");
        }
        seen[key] = line_no;
        if (key == "cam0") {
            calib.left = at.camera(value);
            has_cam0 = true;
        } else if (key == "cam1") {
            calib.right = at.camera(value);
            has_cam1 = true;
        } else if (key == "doffs") {
            doffs = at.number(value);
            doffs_line = line_no;
            has_doffs = true;
        } else if (key == "baseline") {
            baseline = at.number(value);
            if (baseline <= 0)
                at.fail("expected a positive baseline in mm, got '" + value + "'");
            has_baseline = true;
        } else if (key == "width") {
            width = at.positive_int(value);
        } else if (key == "height") {
            height = at.positive_int(value);
        } else if (key == "ndisp") {
            calib.ndisp = at.positive_int(value);
        } else if (key == "isint") {
            const double v = at.number(value);
            if (v != 0 && v != 1)
                at.fail("expected 0 or 1, got '" + value + "'");
        } else {
            at.number(value);  // vmin, vmax, dyavg, dymax: informative, but must be numbers
        }
    }
    if (!has_cam0)
        throw_input_error(file_name, "cam0", "missing required key");
    if (!has_cam1)
        throw_input_error(file_name, "cam1", "missing required key");
    if (!has_baseline)
        throw_input_error(file_name, "baseline", "missing required key");
    if ((width > 0) != (height > 0)) {
        throw_input_error(file_name, width > 0 ? "height" : "width",
                          "width and height must be given together");
    }
    calib.image_size = cv::Size(width, height);
    if (has_doffs) {
        const double expected = calib.right.cx - calib.left.cx;
        if (std::abs(doffs - expected) > 0.01) {
            throw_input_error(file_name + ":" + std::to_string(doffs_line), "doffs",
                              "disagrees with cam1 cx - cam0 cx = " + num(expected));
        }
    }
    if (std::abs(calib.left.cy - calib.right.cy) > 0.01) {
        throw_input_error(file_name + ":" + std::to_string(seen["cam1"]), "cam1",
                          "cy differs from cam0's, so the pair is not rectified");
    }
    calib.translation = cv::Vec3d(-baseline, 0, 0);
    return calib;
}

StereoCalibration load_middlebury_calib(const std::string& path) {
    return parse_middlebury_calib(read_text_file(path), path);
}

StereoCalibration load_calibration(const std::string& path) {
    const std::string text = read_text_file(path);
    if (text.find('\0') != std::string::npos) {
        throw_input_error(path, "", "binary file; expected a project YAML or Middlebury calib.txt");
    }
    if (looks_like_middlebury(text))
        return parse_middlebury_calib(text, path);
    return parse_calibration_yaml(text, path);
}

void check_calibration_fits(const StereoCalibration& calib, cv::Size image_size,
                            const std::string& file_name) {
    if (calib.image_size.width > 0 && calib.image_size != image_size) {
        throw_input_error(file_name, "image_size",
                          "calibration is for " + std::to_string(calib.image_size.width) + "x" +
                              std::to_string(calib.image_size.height) + " images, the input is " +
                              std::to_string(image_size.width) + "x" +
                              std::to_string(image_size.height));
    }
}

}  // namespace dm642
