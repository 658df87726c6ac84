// `dm642tb run`: one scenario simulated on the Board with the ranging firmware, checked and
// reported (DESIGN.md 3, 5.4). One run per process, since SystemC elaborates once.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <string>
#include <vector>

#include "tb/scenario/scenario.h"

namespace dm642 {

struct RunOptions {
    std::string scenario_path;
    std::vector<std::string> set_assignments;  // "name=value", applied after the scenario
    std::string out_dir;                       // empty = out/<scenario name>
};

// Each distinct image pair of the scenario (frames.pairs) as the cameras get it: BGR, 8 bits
// (cv::IMREAD_COLOR), through kernels/io.h's image cache, whose pixels the Mats share (read
// only). InputError when one cannot be read.
std::vector<std::array<cv::Mat, 2>> decode_frame_images(const Scenario& scenario);

// For a sweep that forks its points, after enable_image_cache(): decodes the scenario's
// images and encodes them for the cameras (EncodedFrameCache::share), so every forked point
// inherits both instead of doing them again. Changes no result: a point's cameras get the
// same bytes either way.
void prepare_images_for_forked_runs(const Scenario& scenario);

// Returns the exit code (0 every check passed, 1 a check failed). Throws InputError for bad
// input (exit 2).
int run_scenario(const RunOptions& options);

}  // namespace dm642
