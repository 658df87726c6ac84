// The generator of traces/simple: the paper's "very simple scenario" (4.2, Table 2) rendered
// synthetically, because the paper's own images are not available. One fronto-parallel square
// board with a random block texture (edges and corners everywhere) in front of a plain
// background, seen by two ideal pinhole cameras with parallel optical axes 6 cm apart (paper
// 4.1), at the ten distances of Table 2.
//
// Focal length: Table 2 lists the measured parallax for each actual distance; with Z = f B / d
// each row implies f = Z d / B (120 cm x 69 px / 6 cm = 1380 px, ..., 64 x 125 / 6 = 1333 px).
// Their mean is 1372.35 px, so f = 1372 px at the camera's full 720 x 576 PAL resolution
// (square pixels assumed). Table 1's 1912.569 / 2091.546 px do not fit Table 2 with B = 6 cm
// (they would give 95.6 px at 120 cm); docs/scenario-format.md and traces/simple/README.md
// discuss it. The video port keeps one field and halves each line, so in the captured
// 360 x 288 images f is 686 px on both axes and the parallax is half of Table 2's.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "kernels/calibration.h"

namespace dm642 {

struct SimpleSceneOptions {
    int width = 720;  // the PAL picture: fit_to_pal maps it 1:1
    int height = 576;
    double focal_px = 1372;    // at width x height (see above)
    double baseline_cm = 6;    // paper 4.1
    double board_cm = 24;      // side of the square board
    double cell_cm = 1;        // texture cell side
    uint32_t seed = 642;       // texture (std::mt19937, its output is fixed by the standard)
    uint8_t background = 110;  // plain grey: no features, so every match lies on the board
    int supersample = 4;       // per axis, box filter: the camera's pixel integration
};

struct SimpleView {
    cv::Mat left;  // CV_8UC1, width x height
    cv::Mat right;
};

// Table 2's actual distances in cm, in the paper's order.
std::vector<double> paper_table2_distances_cm();

// The board is centred between the cameras on the
// baseline's perpendicular, so the origin-to-target distance equals Z. Deterministic.
SimpleView render_simple_scene(double distance_cm, const SimpleSceneOptions& options = {});

// Calibration of the captured images (360 x 288 after field selection and 1/2 scaling):
// f / 2, principal point mapped through the capture geometry, T = (-B, 0, 0), rectified.
StereoCalibration simple_scene_calibration(const SimpleSceneOptions& options = {});

// Writes left_NN.png / right_NN.png (NN = 00..09, Table 2 order) and calibration.yaml into dir.
void write_simple_trace(const std::string& dir, const SimpleSceneOptions& options = {});

// File names write_simple_trace uses for frame k.
std::string simple_left_name(size_t k);
std::string simple_right_name(size_t k);

}  // namespace dm642
