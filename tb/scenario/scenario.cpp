#include "tb/scenario/scenario.h"

#include <glob.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "kernels/errors.h"
#include "kernels/io.h"
#include "kernels/yaml_reader.h"

namespace dm642 {

namespace fs = std::filesystem;

const char* fault_type_name(FaultType type) {
    switch (type) {
        case FaultType::kFifoStall:
            return "fifo_stall";
        case FaultType::kEdmaDisabled:
            return "edma_disabled";
        case FaultType::kEdmaStarved:
            return "edma_starved";
        case FaultType::kBt656SyncError:
            return "bt656_sync_error";
        case FaultType::kBt656BitErrors:
            return "bt656_bit_errors";
        case FaultType::kCameraSyncLoss:
            return "camera_sync_loss";
        case FaultType::kFrameDrop:
            return "frame_drop";
    }
    return "?";
}

namespace {

const std::vector<std::string> kPriorities = {"urgent", "high", "medium", "low"};
// Longest sequence and time values accepted: far beyond any useful run, small enough that
// frame times in picoseconds cannot overflow 64 bits.
constexpr long long kMaxFrames = 1000000;
constexpr double kMaxTimeMs = 1e7;

std::string trim(const std::string& s) {
    const char* ws = " \t\r\n";
    const size_t b = s.find_first_not_of(ws);
    if (b == std::string::npos)
        return "";
    return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

class Loader {
public:
    Loader(const std::string& path, Scenario& out) : r_(path), s_(out) {}

    void load() {
        s_.path = r_.file();
        const fs::path parent = fs::path(r_.file()).parent_path();
        s_.dir = parent.empty() ? "." : parent.string();
        const YAML::Node root = parse_yaml_document(read_text_file(r_.file()), r_.file());
        if (!root || root.IsNull())
            throw_input_error(r_.file(), "", "empty scenario file");
        r_.require_map(root, "(top)");
        r_.check_keys_suggest(root, "",
                              {"name", "description", "frames", "timing", "calibration",
                               "ground_truth", "traffic", "faults", "platform", "expect"});
        s_.name = r_.text(r_.required(root, "", "name"), "name");
        for (char c : s_.name) {
            if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.')
                r_.fail(root["name"], "name", "expected letters, digits, '_', '-' or '.' only");
        }
        if (root["description"])
            s_.description = scalar_text(root["description"], "description");
        // The platform default for a scenario that leaves the right camera's phase out.
        s_.timing.camera[1].phase_us = default_right_phase();
        frames(r_.required(root, "", "frames"));
        if (root["timing"])
            timing(root["timing"]);
        if (root["calibration"])
            calibration(root["calibration"]);
        if (root["ground_truth"])
            ground_truth(root["ground_truth"]);
        if (root["traffic"])
            traffic(root["traffic"]);
        if (root["faults"])
            faults(root["faults"]);
        if (root["platform"])
            platform(root["platform"]);
        if (root["expect"])
            expect(root["expect"]);
    }

private:
    std::string scalar_text(const YAML::Node& node, const std::string& field) const {
        if (!node.IsScalar())
            r_.fail(node, field, "expected a text");
        return node.Scalar();
    }

    // A path relative to the scenario's folder (absolute paths are taken as they are).
    std::string resolve(const YAML::Node& node, const std::string& field) const {
        const std::string rel = r_.text(node, field);
        const fs::path p(rel);
        return p.is_absolute() ? p.lexically_normal().string()
                               : (fs::path(s_.dir) / p).lexically_normal().string();
    }

    // Resolves and checks that a regular file is there.
    std::string existing_file(const YAML::Node& node, const std::string& field) const {
        const std::string path = resolve(node, field);
        std::error_code ec;
        if (!fs::exists(path, ec))
            r_.fail(node, field, "file not found: " + path);
        if (!fs::is_regular_file(path, ec))
            r_.fail(node, field, "not a regular file: " + path);
        return path;
    }

    // Image loader errors, located at the field that named the file.
    cv::Size image_size(const YAML::Node& node, const std::string& field,
                        const std::string& path) const {
        try {
            return load_grey_image(path, "").size();
        } catch (const InputError& e) {
            r_.fail(node, field, e.what());
        }
    }

    int camera(const YAML::Node& node, const std::string& field) const {
        if (node.IsScalar()) {
            const std::string v = node.Scalar();
            if (v == "left" || v == "0")
                return 0;
            if (v == "right" || v == "1")
                return 1;
        }
        r_.fail(node, field, "expected left or right (or 0 or 1)");
    }

    uint64_t count(const YAML::Node& node, const std::string& field) const {
        return static_cast<uint64_t>(r_.integer_in(node, field, 1, kMaxFrames));
    }

    // ----- frames
    void frames(const YAML::Node& node) {
        r_.require_map(node, "frames");
        r_.check_keys_suggest(node, "frames",
                              {"pairs", "left_glob", "right_glob", "bt656", "repeat", "count"});
        const bool pairs = bool(node["pairs"]);
        const bool globs = node["left_glob"] || node["right_glob"];
        const bool raw = bool(node["bt656"]);
        if (int(pairs) + int(globs) + int(raw) != 1) {
            r_.fail(node, "frames",
                    "expected exactly one of pairs, left_glob + right_glob, or bt656");
        }
        ScenarioFrames& f = s_.frames;
        if (pairs) {
            const YAML::Node list = node["pairs"];
            if (!list.IsSequence() || list.size() == 0)
                r_.fail(list, "frames.pairs", "expected a non-empty list of {left, right}");
            for (size_t i = 0; i < list.size(); ++i) {
                const std::string field = "frames.pairs[" + std::to_string(i) + "]";
                const YAML::Node item = list[i];
                r_.require_map(item, field);
                r_.check_keys_suggest(item, field, {"left", "right"});
                const YAML::Node l = r_.required(item, field, "left");
                const YAML::Node rr = r_.required(item, field, "right");
                add_pair(l, field + ".left", existing_file(l, field + ".left"), rr,
                         field + ".right", existing_file(rr, field + ".right"));
            }
        } else if (globs) {
            const YAML::Node lg = r_.required(node, "frames", "left_glob");
            const YAML::Node rg = r_.required(node, "frames", "right_glob");
            const std::vector<std::string> left = expand(lg, "frames.left_glob");
            const std::vector<std::string> right = expand(rg, "frames.right_glob");
            if (left.size() != right.size()) {
                r_.fail(rg, "frames.right_glob",
                        "matches " + std::to_string(right.size()) + " files, left_glob " +
                            std::to_string(left.size()));
            }
            for (size_t i = 0; i < left.size(); ++i)
                add_pair(lg, "frames.left_glob", left[i], rg, "frames.right_glob", right[i]);
        } else {
            bt656(node["bt656"]);
        }
        f.distinct = f.kind == ScenarioFrames::Kind::kImages ? f.pairs.size() : f.distinct;
        if (node["repeat"] && node["count"])
            r_.fail(node["count"], "frames.count", "give either repeat or count, not both");
        f.count = f.distinct;
        if (node["repeat"]) {
            const uint64_t repeat = count(node["repeat"], "frames.repeat");
            if (repeat > static_cast<uint64_t>(kMaxFrames) / f.distinct) {
                r_.fail(node["repeat"], "frames.repeat",
                        "sequence longer than " + std::to_string(kMaxFrames) + " frames");
            }
            f.count = repeat * f.distinct;
        }
        if (node["count"])
            f.count = count(node["count"], "frames.count");
    }

    std::vector<std::string> expand(const YAML::Node& node, const std::string& field) const {
        const std::string pattern = resolve(node, field);
        glob_t g{};
        const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
        std::vector<std::string> paths;
        if (rc == 0) {
            for (size_t i = 0; i < g.gl_pathc; ++i)
                paths.emplace_back(g.gl_pathv[i]);
        }
        globfree(&g);
        if (paths.empty())
            r_.fail(node, field, "no file matches " + pattern);
        std::sort(paths.begin(), paths.end());  // glob sorts too; be explicit about the order
        return paths;
    }

    void add_pair(const YAML::Node& ln, const std::string& lf, const std::string& left,
                  const YAML::Node& rn, const std::string& rf, const std::string& right) {
        ImagePair pair{left, right, image_size(ln, lf, left)};
        const cv::Size rs = image_size(rn, rf, right);
        if (rs != pair.size) {
            r_.fail(rn, rf,
                    "image is " + std::to_string(rs.width) + "x" + std::to_string(rs.height) +
                        ", its left image " + left + " is " + std::to_string(pair.size.width) +
                        "x" + std::to_string(pair.size.height));
        }
        s_.frames.pairs.push_back(pair);
    }

    void bt656(const YAML::Node& node) {
        ScenarioFrames& f = s_.frames;
        f.kind = ScenarioFrames::Kind::kBt656;
        r_.require_map(node, "frames.bt656");
        r_.check_keys_suggest(node, "frames.bt656", {"left", "right"});
        std::array<uint64_t, kScenarioCameras> frames{};
        for (unsigned cam = 0; cam < kScenarioCameras; ++cam) {
            const std::string key = cam == 0 ? "left" : "right";
            const std::string field = "frames.bt656." + key;
            YAML::Node list = r_.required(node, "frames.bt656", key);
            std::vector<YAML::Node> items;
            if (list.IsScalar()) {
                items.push_back(list);
            } else if (list.IsSequence() && list.size() > 0) {
                for (size_t i = 0; i < list.size(); ++i)
                    items.push_back(list[i]);
            } else {
                r_.fail(list, field, "expected a file or a non-empty list of files");
            }
            for (size_t i = 0; i < items.size(); ++i) {
                const std::string item_field =
                    list.IsScalar() ? field : field + "[" + std::to_string(i) + "]";
                const std::string path = existing_file(items[i], item_field);
                std::error_code ec;
                const uintmax_t size = fs::file_size(path, ec);
                if (ec)
                    r_.fail(items[i], item_field, "cannot read " + path);
                if (size == 0 || size % kBt656FrameBytes != 0) {
                    r_.fail(items[i], item_field,
                            path + " has " + std::to_string(size) +
                                " bytes; expected a non-zero multiple of 1080000 (1728 x 625, "
                                "one PAL frame of BT.656)");
                }
                std::ifstream probe(path, std::ios::binary);
                if (!probe)
                    r_.fail(items[i], item_field, "cannot open " + path);
                frames[cam] += size / kBt656FrameBytes;
                f.bt656_files[cam].push_back(path);
            }
        }
        if (frames[0] != frames[1]) {
            r_.fail(node["right"], "frames.bt656.right",
                    "holds " + std::to_string(frames[1]) + " frames, left holds " +
                        std::to_string(frames[0]));
        }
        f.distinct = frames[0];
    }

    // ----- timing
    void timing(const YAML::Node& node) {
        r_.require_map(node, "timing");
        r_.check_keys_suggest(node, "timing", {"field_rate_hz", "seed", "left", "right", "drops"});
        ScenarioTiming& t = s_.timing;
        if (node["field_rate_hz"]) {
            const double rate = r_.number(node["field_rate_hz"], "timing.field_rate_hz");
            if (rate != 50) {
                r_.fail(node["field_rate_hz"], "timing.field_rate_hz",
                        "expected 50 (PAL 625/50, the only standard the TVP5150 model emits), "
                        "got " +
                            node["field_rate_hz"].Scalar());
            }
            t.field_rate_hz = rate;
        }
        if (node["seed"])
            t.seed = static_cast<uint64_t>(r_.integer_in(node["seed"], "timing.seed", 0, 1e9));
        for (unsigned cam = 0; cam < kScenarioCameras; ++cam) {
            const std::string key = cam == 0 ? "left" : "right";
            if (!node[key])
                continue;
            const std::string field = "timing." + key;
            const YAML::Node c = node[key];
            r_.require_map(c, field);
            r_.check_keys_suggest(c, field, {"phase_us", "jitter_us"});
            // Ranges as the platform parameters declare them (one frame, 1 ms).
            if (c["phase_us"]) {
                t.camera[cam].phase_us =
                    r_.number_in(c["phase_us"], field + ".phase_us", 0, 40000, "us");
            }
            if (c["jitter_us"]) {
                t.camera[cam].jitter_us =
                    r_.number_in(c["jitter_us"], field + ".jitter_us", 0, 1000, "us");
            }
        }
        if (node["drops"]) {
            const YAML::Node list = node["drops"];
            if (!list.IsSequence())
                r_.fail(list, "timing.drops", "expected a list of {camera, frames}");
            for (size_t i = 0; i < list.size(); ++i) {
                const std::string field = "timing.drops[" + std::to_string(i) + "]";
                const YAML::Node d = list[i];
                r_.require_map(d, field);
                r_.check_keys_suggest(d, field, {"camera", "frames"});
                const int cam = camera(r_.required(d, field, "camera"), field + ".camera");
                const YAML::Node fr = r_.required(d, field, "frames");
                if (!fr.IsSequence() || fr.size() == 0)
                    r_.fail(fr, field + ".frames", "expected a non-empty list of frame indices");
                for (size_t j = 0; j < fr.size(); ++j)
                    drop(cam, fr[j], field + ".frames[" + std::to_string(j) + "]");
            }
        }
    }

    double default_right_phase() const {
        return std::stod(platform_param_schema().find("camera.right_phase_us")->default_value);
    }

    void drop(int cam, const YAML::Node& node, const std::string& field) {
        const long long frame = r_.integer_in(node, field, 0, kMaxFrames - 1);
        if (static_cast<uint64_t>(frame) >= s_.frames.count) {
            r_.fail(node, field,
                    "frame " + std::to_string(frame) + " is beyond the sequence of " +
                        std::to_string(s_.frames.count) + " frames");
        }
        s_.timing.camera[cam].dropped_frames.insert(static_cast<uint64_t>(frame));
    }

    // ----- calibration
    void calibration(const YAML::Node& node) {
        const std::string path = existing_file(node, "calibration");
        try {
            s_.calibration = load_calibration(path);
        } catch (const InputError& e) {
            // The calibration loader names its own file, line and key.
            r_.fail(node, "calibration", e.what());
        }
        s_.calibration_file = path;
    }

    // ----- ground truth
    void ground_truth(const YAML::Node& node) {
        r_.require_map(node, "ground_truth");
        r_.check_keys_suggest(node, "ground_truth",
                              {"distance_cm", "disparity", "reference_cm", "reference_ms", "roi"});
        GroundTruth& g = s_.ground_truth;
        if (!node["distance_cm"] && !node["disparity"])
            r_.fail(node, "ground_truth", "expected distance_cm or disparity (or both)");
        if (node["distance_cm"])
            per_frame_distances(node["distance_cm"], "ground_truth.distance_cm", g.distance_cm);
        if (node["reference_cm"]) {
            if (!node["distance_cm"])
                r_.fail(node["reference_cm"], "ground_truth.reference_cm",
                        "needs ground_truth.distance_cm (the reference is shown beside it)");
            per_frame_distances(node["reference_cm"], "ground_truth.reference_cm", g.reference_cm);
        }
        if (node["roi"]) {
            const YAML::Node d = node["roi"];
            const std::string field = "ground_truth.roi";
            if (!node["distance_cm"])
                r_.fail(d, field, "needs ground_truth.distance_cm (the distance it locates)");
            if (!d.IsSequence() || d.size() != 4)
                r_.fail(d, field, "expected [x, y, width, height] in captured pixels");
            const auto v = [&](size_t i, int64_t lo) {
                return static_cast<int>(
                    r_.integer_in(d[i], field + "[" + std::to_string(i) + "]", lo, 100000));
            };
            g.roi = cv::Rect(v(0, 0), v(1, 0), v(2, 1), v(3, 1));
        }
        if (node["reference_ms"]) {
            const YAML::Node d = node["reference_ms"];
            const std::string field = "ground_truth.reference_ms";
            r_.require_map(d, field);
            r_.check_keys_suggest(d, field, {"dsp", "pc"});
            auto times = [&](const char* key, std::vector<double>& out) {
                const YAML::Node t = d[key];
                if (!t)
                    return;
                const std::string f = field + "." + key;
                if (!t.IsSequence() || t.size() == 0)
                    r_.fail(t, f, "expected a non-empty list of times in ms");
                for (size_t i = 0; i < t.size(); ++i)
                    out.push_back(
                        r_.number_in(t[i], f + "[" + std::to_string(i) + "]", 0.000001, 1e9, "ms"));
            };
            times("dsp", g.reference_dsp_ms);
            times("pc", g.reference_pc_ms);
            if (g.reference_dsp_ms.empty() && g.reference_pc_ms.empty())
                r_.fail(d, field, "expected dsp or pc (or both)");
        }
        if (node["disparity"]) {
            const YAML::Node d = node["disparity"];
            const std::string field = "ground_truth.disparity";
            r_.require_map(d, field);
            r_.check_keys_suggest(d, field, {"file", "scale"});
            const YAML::Node file = r_.required(d, field, "file");
            const std::string path = existing_file(file, field + ".file");
            g.disparity_scale = r_.positive(r_.required(d, field, "scale"), field + ".scale");
            const cv::Mat raw = read_image(path, cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH);
            if (raw.empty())
                r_.fail(file, field + ".file", "cannot decode " + path + " as an image");
            if (s_.frames.kind != ScenarioFrames::Kind::kImages) {
                r_.fail(d, field,
                        "a disparity map needs image frames (the raw captures have no "
                        "source geometry)");
            }
            for (const ImagePair& p : s_.frames.pairs) {
                if (p.size != raw.size()) {
                    r_.fail(file, field + ".file",
                            path + " is " + std::to_string(raw.cols) + "x" +
                                std::to_string(raw.rows) + ", the left image " + p.left + " is " +
                                std::to_string(p.size.width) + "x" + std::to_string(p.size.height));
                }
            }
            cv::Mat values;
            raw.convertTo(values, CV_32F, 1.0 / g.disparity_scale);
            values.setTo(-1.0f, raw == 0);
            g.disparity = values;
            g.disparity_file = path;
        }
    }

    // One value, or one per frame of the sequence, or one per distinct frame.
    void per_frame_distances(const YAML::Node& d, const std::string& field,
                             std::vector<double>& out) {
        if (d.IsScalar()) {
            out.push_back(distance(d, field));
        } else if (d.IsSequence()) {
            if (d.size() != s_.frames.count && d.size() != s_.frames.distinct) {
                r_.fail(d, field,
                        "expected one value or a list of " + std::to_string(s_.frames.count) +
                            " (one per frame) or " + std::to_string(s_.frames.distinct) +
                            " (one per distinct frame), got " + std::to_string(d.size()));
            }
            for (size_t i = 0; i < d.size(); ++i)
                out.push_back(distance(d[i], field + "[" + std::to_string(i) + "]"));
        } else {
            r_.fail(d, field, "expected a number or a list of numbers");
        }
    }

    double distance(const YAML::Node& node, const std::string& field) const {
        return r_.number_in(node, field, 1, 100000, "cm");
    }

    // ----- traffic
    void traffic(const YAML::Node& node) {
        r_.require_map(node, "traffic");
        r_.check_keys_suggest(node, "traffic", {"file", "priority"});
        const YAML::Node file = r_.required(node, "traffic", "file");
        const std::string path = existing_file(file, "traffic.file");
        try {
            s_.traffic.requests = parse_traffic_csv(read_text_file(path), path);
        } catch (const InputError& e) {
            // The CSV error names its own line; prefix where the scenario named the file.
            r_.fail(file, "traffic.file", e.what());
        }
        s_.traffic.file = path;
        if (node["priority"]) {
            const std::string p = r_.choice(node["priority"], "traffic.priority", kPriorities);
            s_.traffic.priority = static_cast<uint8_t>(
                std::find(kPriorities.begin(), kPriorities.end(), p) - kPriorities.begin());
        }
    }

    // ----- faults
    void faults(const YAML::Node& node) {
        if (!node.IsSequence())
            r_.fail(node, "faults", "expected a list of {type: ..., ...}");
        for (size_t i = 0; i < node.size(); ++i)
            fault(node[i], "faults[" + std::to_string(i) + "]");
    }

    void window(const YAML::Node& node, const std::string& field, Fault& f) const {
        f.at_ms =
            r_.number_in(r_.required(node, field, "at_ms"), field + ".at_ms", 0, kMaxTimeMs, "ms");
        const YAML::Node d = r_.required(node, field, "duration_ms");
        f.duration_ms = r_.number_in(d, field + ".duration_ms", 0, kMaxTimeMs, "ms");
        if (f.duration_ms <= 0)
            r_.fail(d, field + ".duration_ms", "expected a positive duration, got " + d.Scalar());
    }

    uint64_t frame_index(const YAML::Node& node, const std::string& field) const {
        const long long frame = r_.integer_in(node, field, 0, kMaxFrames - 1);
        if (static_cast<uint64_t>(frame) >= s_.frames.count) {
            r_.fail(node, field,
                    "frame " + std::to_string(frame) + " is beyond the sequence of " +
                        std::to_string(s_.frames.count) + " frames");
        }
        return static_cast<uint64_t>(frame);
    }

    void fault(const YAML::Node& node, const std::string& field) {
        r_.require_map(node, field);
        const std::vector<std::string> types = {
            "fifo_stall",       "edma_disabled",    "edma_starved", "bt656_sync_error",
            "bt656_bit_errors", "camera_sync_loss", "frame_drop"};
        const YAML::Node type_node = r_.required(node, field, "type");
        if (!type_node.IsScalar())
            r_.fail(type_node, field + ".type", "expected a fault type");
        const std::string type = type_node.Scalar();
        const auto it = std::find(types.begin(), types.end(), type);
        if (it == types.end()) {
            std::string best;
            size_t best_d = std::numeric_limits<size_t>::max();
            for (const auto& t : types) {
                const size_t d = YamlReader::edit_distance(type, t);
                if (d < best_d) {
                    best_d = d;
                    best = t;
                }
            }
            r_.fail(type_node, field + ".type",
                    "unknown fault type '" + type + "'; did you mean '" + best + "'?");
        }
        Fault f;
        f.type = static_cast<FaultType>(it - types.begin());
        f.where = yaml_where(r_.file(), node);
        const std::string fld = field + "(" + type + ")";
        switch (f.type) {
            case FaultType::kFifoStall:
                r_.check_keys_suggest(node, fld, {"type", "port", "at_ms", "duration_ms"});
                f.port = static_cast<int>(
                    r_.integer_in(r_.required(node, fld, "port"), fld + ".port", 0, 2));
                window(node, fld, f);
                break;
            case FaultType::kEdmaDisabled:
                r_.check_keys_suggest(node, fld, {"type", "at_ms", "duration_ms"});
                window(node, fld, f);
                break;
            case FaultType::kEdmaStarved: {
                r_.check_keys_suggest(node, fld,
                                      {"type", "at_ms", "duration_ms", "bytes", "priority"});
                window(node, fld, f);
                if (bool(node["bytes"]) == bool(node["priority"]))
                    r_.fail(node, fld, "expected exactly one of bytes or priority");
                if (node["bytes"]) {
                    f.bytes = static_cast<uint64_t>(
                        r_.integer_in(node["bytes"], fld + ".bytes", 1, 1ll << 32));
                } else {
                    const std::string p =
                        r_.choice(node["priority"], fld + ".priority", kPriorities);
                    f.priority = static_cast<int>(
                        std::find(kPriorities.begin(), kPriorities.end(), p) - kPriorities.begin());
                }
                break;
            }
            case FaultType::kBt656SyncError:
                r_.check_keys_suggest(node, fld, {"type", "camera", "frame", "line"});
                f.camera = camera(r_.required(node, fld, "camera"), fld + ".camera");
                f.frame = frame_index(r_.required(node, fld, "frame"), fld + ".frame");
                f.line = static_cast<int>(
                    r_.integer_in(r_.required(node, fld, "line"), fld + ".line", 1, 625));
                break;
            case FaultType::kBt656BitErrors:
                r_.check_keys_suggest(node, fld, {"type", "camera", "rate", "count", "seed"});
                f.camera = camera(r_.required(node, fld, "camera"), fld + ".camera");
                if (bool(node["rate"]) == bool(node["count"]))
                    r_.fail(node, fld, "expected exactly one of rate or count");
                if (node["rate"]) {
                    f.rate = r_.number_in(node["rate"], fld + ".rate", 0, 1, "per bit");
                    if (f.rate <= 0)
                        r_.fail(node["rate"], fld + ".rate", "expected a rate above 0");
                } else {
                    f.count = static_cast<uint64_t>(
                        r_.integer_in(node["count"], fld + ".count", 1,
                                      static_cast<long long>(kBt656FrameBytes) * 8));
                }
                if (node["seed"]) {
                    f.seed = static_cast<uint64_t>(
                        r_.integer_in(node["seed"], fld + ".seed", 0, 1000000000));
                }
                break;
            case FaultType::kCameraSyncLoss:
                r_.check_keys_suggest(node, fld, {"type", "camera", "at_ms", "duration_ms"});
                f.camera = camera(r_.required(node, fld, "camera"), fld + ".camera");
                window(node, fld, f);
                break;
            case FaultType::kFrameDrop:
                r_.check_keys_suggest(node, fld, {"type", "camera", "frame"});
                f.camera = camera(r_.required(node, fld, "camera"), fld + ".camera");
                f.frame = frame_index(r_.required(node, fld, "frame"), fld + ".frame");
                // A dropped frame is a camera timing fact; keep one list for the camera model.
                s_.timing.camera[f.camera].dropped_frames.insert(f.frame);
                break;
        }
        s_.faults.push_back(f);
    }

    // ----- platform
    void platform(const YAML::Node& node) {
        if (node.IsNull())
            return;
        // Validated now, against the parameter schema, so a typo fails before any run.
        Config probe;
        probe.load_yaml(node, r_.file());
        s_.platform = node;
    }

    // ----- expect
    void expect(const YAML::Node& node) {
        r_.require_map(node, "expect");
        r_.check_keys_suggest(
            node, "expect",
            {"budget_ms", "max_overruns", "max_drops", "max_races", "accuracy_pct", "exit_code"});
        ScenarioExpect& e = s_.expect;
        if (node["budget_ms"]) {
            // The range of budget.frame_ms.
            e.budget_ms = r_.number_in(node["budget_ms"], "expect.budget_ms", 0.001, 1e6, "ms");
        }
        auto limit = [&](const char* key, uint64_t& out) {
            if (node[key]) {
                out = static_cast<uint64_t>(
                    r_.integer_in(node[key], std::string("expect.") + key, 0, 1000000000));
            }
        };
        limit("max_overruns", e.max_overruns);
        if (node["max_drops"]) {
            e.max_drops = static_cast<uint64_t>(
                r_.integer_in(node["max_drops"], "expect.max_drops", 0, 1000000000));
        }
        limit("max_races", e.max_races);
        if (node["accuracy_pct"]) {
            e.accuracy_pct = r_.number_in(node["accuracy_pct"], "expect.accuracy_pct", 0, 100, "%");
            if (!s_.ground_truth.has_distance() && !s_.ground_truth.has_disparity()) {
                r_.fail(node["accuracy_pct"], "expect.accuracy_pct",
                        "needs ground_truth (distance_cm or disparity)");
            }
        }
        if (node["exit_code"]) {
            e.exit_code =
                static_cast<int>(r_.integer_in(node["exit_code"], "expect.exit_code", 0, 1));
        }
    }

    YamlReader r_;
    Scenario& s_;
};

// One CSV field as an integer (decimal or 0x hex), whole field consumed.
bool parse_u64(const std::string& text, uint64_t& value) {
    if (text.empty() || text[0] == '-' || text[0] == '+')
        return false;
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(text.c_str(), &end, 0);
    if (errno != 0 || end != text.c_str() + text.size())
        return false;
    value = v;
    return true;
}

}  // namespace

Scenario load_scenario(const std::string& path) {
    Scenario s;
    try {
        Loader(path, s).load();
    } catch (const YAML::Exception& e) {
        // A node shape the checks above did not foresee is still the user's input, not a bug.
        throw_input_error(
            path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1),
            "", "unexpected YAML structure: " + e.msg);
    }
    return s;
}

std::vector<TrafficRequest> parse_traffic_csv(const std::string& text, const std::string& file) {
    std::vector<TrafficRequest> out;
    std::istringstream in(text);
    std::string raw;
    int line_no = 0;
    bool seen_data = false;
    double last_us = 0;
    while (std::getline(in, raw)) {
        ++line_no;
        const std::string line = trim(raw);
        if (line.empty() || line[0] == '#')
            continue;
        const std::string at = file + ":" + std::to_string(line_no);
        std::vector<std::string> cols;
        std::stringstream ss(line);
        std::string col;
        while (std::getline(ss, col, ','))
            cols.push_back(trim(col));
        if (!line.empty() && line.back() == ',')
            cols.push_back("");
        if (!seen_data && out.empty() && !cols.empty() && cols[0] == "time_us") {
            // The optional header; it must name the columns in our order.
            if (cols.size() < 3 || cols.size() > 4 || cols[1] != "bytes" ||
                (cols[2] != "dir" && cols[2] != "read_write") ||
                (cols.size() == 4 && cols[3] != "offset")) {
                throw_input_error(at, "header", "expected 'time_us,bytes,dir[,offset]'");
            }
            seen_data = true;
            continue;
        }
        seen_data = true;
        if (cols.size() < 3 || cols.size() > 4) {
            throw_input_error(at, "",
                              "expected 3 or 4 columns time_us,bytes,read|write[,offset], got " +
                                  std::to_string(cols.size()));
        }
        errno = 0;
        char* end = nullptr;
        const double us = std::strtod(cols[0].c_str(), &end);
        if (cols[0].empty() || errno != 0 || end != cols[0].c_str() + cols[0].size() ||
            !std::isfinite(us) || us < 0 || us > kMaxTimeMs * 1000) {
            throw_input_error(at, "time_us",
                              "expected a time in [0, 1e10] us, got '" + cols[0] + "'");
        }
        if (us < last_us) {
            throw_input_error(at, "time_us",
                              "times must not decrease (" + cols[0] +
                                  " after an earlier, later "
                                  "request)");
        }
        last_us = us;
        uint64_t bytes = 0;
        if (!parse_u64(cols[1], bytes) || bytes == 0 || bytes > 0xFFFFFFFFull) {
            throw_input_error(at, "bytes",
                              "expected an integer in [1, 4294967295], got '" + cols[1] + "'");
        }
        if (cols[2] != "read" && cols[2] != "write") {
            throw_input_error(at, "dir", "expected read or write, got '" + cols[2] + "'");
        }
        uint64_t offset = 0;
        if (cols.size() == 4 && !parse_u64(cols[3], offset)) {
            throw_input_error(
                at, "offset",
                "expected a byte offset into SDRAM (decimal or 0x hex), got '" + cols[3] + "'");
        }
        TrafficRequest r;
        // Whole picoseconds: the time base of the models; no accumulated rounding.
        r.time = sc_core::sc_time(std::llround(us * 1e6) * 1.0, sc_core::SC_PS);
        r.bytes = static_cast<uint32_t>(bytes);
        r.is_read = cols[2] == "read";
        r.offset = offset;
        out.push_back(r);
    }
    if (out.empty())
        throw_input_error(file, "",
                          "no traffic requests (expected time_us,bytes,read|write lines)");
    return out;
}

Config make_run_config(const Scenario& s, const std::vector<std::string>& set_assignments) {
    Config config;
    const std::string origin = s.path + ": timing";
    auto num = [](double v) {
        std::ostringstream out;
        out.precision(17);
        out << v;
        return out.str();
    };
    config.set("camera.left_phase_us", num(s.timing.camera[0].phase_us), origin);
    config.set("camera.right_phase_us", num(s.timing.camera[1].phase_us), origin);
    config.set("camera.jitter_us",
               num(std::max(s.timing.camera[0].jitter_us, s.timing.camera[1].jitter_us)), origin);
    config.set("camera.jitter_seed", std::to_string(s.timing.seed), origin);
    if (s.expect.budget_ms)
        config.set("budget.frame_ms", num(*s.expect.budget_ms), s.path + ": expect.budget_ms");
    if (s.platform && !s.platform.IsNull())
        config.load_yaml(s.platform, s.path);
    for (const std::string& a : set_assignments)
        config.set_assignment(a, "--set");

    if (s.calibration && s.calibration->image_size.width > 0) {
        const bool half = config.get_bool("vp.scale_half");
        const bool frame = config.get_string("vp.capture_field") == "frame";
        check_calibration_fits(*s.calibration, cv::Size(half ? 360 : 720, frame ? 576 : 288),
                               s.calibration_file + " (against the captured images)");
    }
    const uint64_t sdram = static_cast<uint64_t>(config.get_int("sdram.size_mb")) << 20;
    for (size_t i = 0; i < s.traffic.requests.size(); ++i) {
        const TrafficRequest& r = s.traffic.requests[i];
        if (r.offset + r.bytes > sdram) {
            throw_input_error(s.traffic.file, "request " + std::to_string(i + 1),
                              "offset + bytes = " + std::to_string(r.offset + r.bytes) +
                                  " is beyond the " + std::to_string(sdram >> 20) +
                                  " MiB SDRAM (sdram.size_mb)");
        }
    }
    return config;
}

CameraTiming scenario_camera_timing(const Scenario& s, const Config& config, unsigned camera) {
    CameraTiming t = camera_timing_from(config, camera == 1);
    const double written = std::max(s.timing.camera[0].jitter_us, s.timing.camera[1].jitter_us);
    if (config.get_double("camera.jitter_us") == written) {
        const double us_per_cycle = 1e6 / static_cast<double>(Tvp5150Camera::kByteClockHz);
        t.jitter_cycles =
            static_cast<uint64_t>(std::llround(s.timing.camera[camera].jitter_us / us_per_cycle));
    }
    t.dropped_frames = s.timing.camera[camera].dropped_frames;
    const uint64_t run_frames = static_cast<uint64_t>(config.get_int("run.frames"));
    // run.frames > 0 is the run's length either way (report-format.md): a longer run cycles
    // through the sequence, as the frame sources and the ground truth do (soak runs).
    t.frames = run_frames > 0 ? run_frames : s.frames.count;
    return t;
}

nlohmann::json scenario_to_json(const Scenario& s) {
    using nlohmann::json;
    json j;
    j["path"] = s.path;
    j["name"] = s.name;
    j["description"] = s.description;
    json frames;
    frames["kind"] = s.frames.kind == ScenarioFrames::Kind::kImages ? "images" : "bt656";
    frames["count"] = s.frames.count;
    frames["distinct"] = s.frames.distinct;
    if (s.frames.kind == ScenarioFrames::Kind::kImages) {
        json pairs = json::array();
        for (const ImagePair& p : s.frames.pairs) {
            pairs.push_back({{"left", p.left},
                             {"right", p.right},
                             {"width", p.size.width},
                             {"height", p.size.height}});
        }
        frames["pairs"] = pairs;
    } else {
        frames["bt656"] = {{"left", s.frames.bt656_files[0]}, {"right", s.frames.bt656_files[1]}};
    }
    j["frames"] = frames;
    json cams = json::array();
    for (unsigned c = 0; c < kScenarioCameras; ++c) {
        const CameraSchedule& cs = s.timing.camera[c];
        cams.push_back({{"camera", c == 0 ? "left" : "right"},
                        {"phase_us", cs.phase_us},
                        {"jitter_us", cs.jitter_us},
                        {"dropped_frames", std::vector<uint64_t>(cs.dropped_frames.begin(),
                                                                 cs.dropped_frames.end())}});
    }
    j["timing"] = {
        {"field_rate_hz", s.timing.field_rate_hz}, {"seed", s.timing.seed}, {"cameras", cams}};
    j["calibration"] = s.calibration_file.empty() ? json(nullptr) : json(s.calibration_file);
    json gt = json::object();
    if (s.ground_truth.has_distance())
        gt["distance_cm"] = s.ground_truth.distance_cm;
    if (!s.ground_truth.reference_cm.empty())
        gt["reference_cm"] = s.ground_truth.reference_cm;
    if (!s.ground_truth.roi.empty()) {
        const cv::Rect& roi = s.ground_truth.roi;
        gt["roi"] = {roi.x, roi.y, roi.width, roi.height};
    }
    if (!s.ground_truth.reference_dsp_ms.empty())
        gt["reference_ms"]["dsp"] = s.ground_truth.reference_dsp_ms;
    if (!s.ground_truth.reference_pc_ms.empty())
        gt["reference_ms"]["pc"] = s.ground_truth.reference_pc_ms;
    if (s.ground_truth.has_disparity()) {
        gt["disparity"] = {{"file", s.ground_truth.disparity_file},
                           {"scale", s.ground_truth.disparity_scale}};
    }
    j["ground_truth"] = gt;
    if (s.traffic.file.empty()) {
        j["traffic"] = nullptr;
    } else {
        uint64_t bytes = 0;
        for (const TrafficRequest& r : s.traffic.requests)
            bytes += r.bytes;
        j["traffic"] = {{"file", s.traffic.file},
                        {"priority", kPriorities[s.traffic.priority]},
                        {"requests", s.traffic.requests.size()},
                        {"bytes", bytes}};
    }
    json faults = json::array();
    for (const Fault& f : s.faults) {
        json fj = {{"type", fault_type_name(f.type)}, {"where", f.where}};
        if (f.camera >= 0)
            fj["camera"] = f.camera == 0 ? "left" : "right";
        if (f.port >= 0)
            fj["port"] = f.port;
        if (f.duration_ms > 0) {
            fj["at_ms"] = f.at_ms;
            fj["duration_ms"] = f.duration_ms;
        }
        if (f.type == FaultType::kBt656SyncError || f.type == FaultType::kFrameDrop)
            fj["frame"] = f.frame;
        if (f.line > 0)
            fj["line"] = f.line;
        if (f.bytes > 0)
            fj["bytes"] = f.bytes;
        if (f.priority >= 0)
            fj["priority"] = kPriorities[f.priority];
        if (f.rate > 0)
            fj["rate"] = f.rate;
        if (f.count > 0)
            fj["count"] = f.count;
        if (f.type == FaultType::kBt656BitErrors)
            fj["seed"] = f.seed;
        faults.push_back(fj);
    }
    j["faults"] = faults;
    if (s.platform && !s.platform.IsNull()) {
        Config flat(platform_param_schema());
        flat.load_yaml(s.platform, s.path);
        json overrides = json::object();
        const json all = flat.to_json();
        for (const ParamSpec& spec : flat.schema().specs()) {
            if (!flat.is_default(spec.name))
                overrides[spec.name] = all[spec.name];
        }
        j["platform"] = overrides;
    } else {
        j["platform"] = json::object();
    }
    json e = {{"max_overruns", s.expect.max_overruns},
              {"max_drops", s.expect.max_drops ? json(*s.expect.max_drops) : json(nullptr)},
              {"max_races", s.expect.max_races},
              {"exit_code", s.expect.exit_code}};
    e["budget_ms"] = s.expect.budget_ms ? json(*s.expect.budget_ms) : json(nullptr);
    e["accuracy_pct"] = s.expect.accuracy_pct ? json(*s.expect.accuracy_pct) : json(nullptr);
    j["expect"] = e;
    return j;
}

}  // namespace dm642
