#include "tb/scenario/simple_scene.h"

#include <cmath>
#include <cstdio>
#include <random>

#include "kernels/io.h"

namespace dm642 {

std::vector<double> paper_table2_distances_cm() {
    return {120, 107, 91, 90, 82, 81, 75, 73, 67, 64};
}

namespace {

// Grey level of each texture cell, row-major. Drawn from the raw mt19937 output rather than a
// distribution, whose algorithm the standard leaves to the library.
std::vector<uint8_t> texture(int cells, uint32_t seed) {
    std::mt19937 gen(seed);
    std::vector<uint8_t> t(static_cast<size_t>(cells) * cells);
    for (auto& v : t)
        v = static_cast<uint8_t>(20 + gen() % 216);  // 20..235: strong edges on any background
    return t;
}

cv::Mat render_view(double distance_cm, double camera_x_cm, const SimpleSceneOptions& o,
                    const std::vector<uint8_t>& tex, int cells) {
    cv::Mat image(o.height, o.width, CV_8UC1);
    const double cx = (o.width - 1) / 2.0;
    const double cy = (o.height - 1) / 2.0;
    const double half = o.board_cm / 2;
    const int n = o.supersample;
    for (int v = 0; v < o.height; ++v) {
        for (int u = 0; u < o.width; ++u) {
            int sum = 0;
            for (int sy = 0; sy < n; ++sy) {
                for (int sx = 0; sx < n; ++sx) {
                    // Sub-pixel sample -> ray -> intersection with the board plane Z = distance.
                    const double pu = u - 0.5 + (sx + 0.5) / n;
                    const double pv = v - 0.5 + (sy + 0.5) / n;
                    const double x = (pu - cx) * distance_cm / o.focal_px + camera_x_cm;
                    const double y = (pv - cy) * distance_cm / o.focal_px;
                    if (x < -half || x >= half || y < -half || y >= half) {
                        sum += o.background;
                        continue;
                    }
                    const int col = std::min(cells - 1, static_cast<int>((x + half) / o.cell_cm));
                    const int row = std::min(cells - 1, static_cast<int>((y + half) / o.cell_cm));
                    sum += tex[static_cast<size_t>(row) * cells + col];
                }
            }
            image.at<uint8_t>(v, u) = static_cast<uint8_t>((sum + n * n / 2) / (n * n));
        }
    }
    return image;
}

}  // namespace

SimpleView render_simple_scene(double distance_cm, const SimpleSceneOptions& o) {
    const int cells = static_cast<int>(std::ceil(o.board_cm / o.cell_cm));
    const std::vector<uint8_t> tex = texture(cells, o.seed);
    // World origin at the baseline midpoint (paper Fig. 7): left camera at -B/2, right at +B/2.
    SimpleView view;
    view.left = render_view(distance_cm, -o.baseline_cm / 2, o, tex, cells);
    view.right = render_view(distance_cm, o.baseline_cm / 2, o, tex, cells);
    return view;
}

StereoCalibration simple_scene_calibration(const SimpleSceneOptions& o) {
    StereoCalibration c;
    CameraIntrinsics cam;
    // Captured pixel (x, y) sits on PAL pixel (2x, 2y) (field 1, 1/2 scaling: pal_fit.h), so
    // focal lengths and the principal point halve.
    cam.fx = o.focal_px / 2;
    cam.fy = o.focal_px / 2;
    cam.cx = (o.width - 1) / 2.0 / 2;
    cam.cy = (o.height - 1) / 2.0 / 2;
    c.left = cam;
    c.right = cam;
    c.image_size = cv::Size(o.width / 2, o.height / 2);
    c.translation = cv::Vec3d(-o.baseline_cm * 10, 0, 0);
    c.rectified = true;
    return c;
}

std::string simple_left_name(size_t k) {
    char name[32];
    std::snprintf(name, sizeof name, "left_%02zu.png", k);
    return name;
}

std::string simple_right_name(size_t k) {
    char name[32];
    std::snprintf(name, sizeof name, "right_%02zu.png", k);
    return name;
}

void write_simple_trace(const std::string& dir, const SimpleSceneOptions& o) {
    make_directories(dir);
    const std::vector<double> distances = paper_table2_distances_cm();
    for (size_t k = 0; k < distances.size(); ++k) {
        const SimpleView view = render_simple_scene(distances[k], o);
        write_png_atomic(dir + "/" + simple_left_name(k), view.left);
        write_png_atomic(dir + "/" + simple_right_name(k), view.right);
    }
    save_calibration_yaml(simple_scene_calibration(o), dir + "/calibration.yaml");
}

}  // namespace dm642
