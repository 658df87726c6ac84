#include "kernels/stereo_eval.h"

#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "kernels/errors.h"
#include "kernels/io.h"

namespace dm642 {

namespace fs = std::filesystem;

namespace {

// Grey decode through the palette (IMREAD_GRAYSCALE), which is what the palette GT/mask PNGs
// of tests/data need; raw palette indices would be wrong values.
cv::Mat read_grey_exact(const std::string& path, const std::string& role) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw_input_error(path, role, "file does not exist");
    cv::Mat m;
    try {
        m = cv::imread(path, cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {
        throw_input_error(path, role, "cannot decode image");
    }
    if (m.empty())
        throw_input_error(path, role, "cannot decode image");
    return m;
}

void require_size(const cv::Mat& m, const cv::Mat& like, const std::string& path,
                  const std::string& role) {
    if (m.size() != like.size()) {
        throw_input_error(path, role,
                          std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                              " does not match the left image " + std::to_string(like.cols) + "x" +
                              std::to_string(like.rows));
    }
}

}  // namespace

const std::vector<std::string>& middlebury_pair_names() {
    static const std::vector<std::string> names = {"tsukuba", "venus", "aloe"};
    return names;
}

cv::Mat load_gt_disparity(const std::string& path, double scale) {
    const cv::Mat raw = read_grey_exact(path, "ground truth");
    cv::Mat gt;
    raw.convertTo(gt, CV_32FC1, 1.0 / scale);
    return gt;
}

cv::Mat aloe_nonocc_mask(const cv::Mat& gt_left, const cv::Mat& gt_right, double max_diff) {
    cv::Mat mask = cv::Mat::zeros(gt_left.size(), CV_8UC1);
    const int w = gt_left.cols;
    for (int y = 0; y < gt_left.rows; ++y) {
        const float* dl = gt_left.ptr<float>(y);
        const float* dr = gt_right.ptr<float>(y);
        uint8_t* m = mask.ptr<uint8_t>(y);
        for (int x = 0; x < w; ++x) {
            if (dl[x] <= 0)
                continue;
            const int xr = x - static_cast<int>(std::lround(dl[x]));
            if (xr < 0 || xr >= w || dr[xr] <= 0)
                continue;
            if (std::fabs(dr[xr] - dl[x]) <= max_diff)
                m[x] = 255;
        }
    }
    return mask;
}

MiddleburyPair load_middlebury_pair(const std::string& data_dir, const std::string& name) {
    MiddleburyPair pair;
    pair.name = name;
    if (name == "tsukuba" || name == "venus") {
        const std::string dir = data_dir + "/middlebury2001/" + name + "/";
        pair.left = load_grey_image(dir + "imL.png", "left");
        pair.right = load_grey_image(dir + "imR.png", "right");
        pair.gt = load_gt_disparity(dir + "groundtruth.png", name == "tsukuba" ? 16.0 : 8.0);
        pair.mask = read_grey_exact(dir + "nonocc.png", "mask");
        require_size(pair.gt, pair.left, dir + "groundtruth.png", "ground truth");
        require_size(pair.mask, pair.left, dir + "nonocc.png", "mask");
        pair.mask = pair.mask > 0;
    } else if (name == "aloe") {
        const std::string dir = data_dir + "/middlebury2006_third/aloe/";
        pair.left = load_grey_image(dir + "view1.png", "left");
        pair.right = load_grey_image(dir + "view5.png", "right");
        pair.gt = load_gt_disparity(dir + "disp1.png", 3.0);
        const cv::Mat gt_right = load_gt_disparity(dir + "disp5.png", 3.0);
        require_size(pair.gt, pair.left, dir + "disp1.png", "ground truth");
        require_size(gt_right, pair.left, dir + "disp5.png", "ground truth");
        pair.mask = aloe_nonocc_mask(pair.gt, gt_right);
    } else {
        throw_input_error("", "pair",
                          "unknown pair '" + name + "'; expected tsukuba, venus or aloe");
    }
    require_size(pair.right, pair.left, "", "right image");
    return pair;
}

DisparityMetrics evaluate_disparity(const cv::Mat& disparity, const cv::Mat& gt,
                                    const cv::Mat& mask) {
    if (disparity.type() != CV_32FC1 || gt.type() != CV_32FC1 || disparity.size() != gt.size()) {
        throw_input_error("", "evaluate", "disparity and GT must be CV_32FC1 of one size");
    }
    if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != gt.size())) {
        throw_input_error("", "evaluate", "mask must be CV_8UC1 of the GT size");
    }
    DisparityMetrics m;
    int64_t bad1 = 0;
    int64_t bad2 = 0;
    for (int y = 0; y < gt.rows; ++y) {
        const float* d = disparity.ptr<float>(y);
        const float* g = gt.ptr<float>(y);
        const uint8_t* k = mask.empty() ? nullptr : mask.ptr<uint8_t>(y);
        for (int x = 0; x < gt.cols; ++x) {
            if ((k != nullptr && k[x] == 0) || g[x] <= 0)
                continue;
            ++m.mask_pixels;
            if (!(d[x] >= 0))
                continue;
            ++m.valued_pixels;
            const double err = std::fabs(static_cast<double>(d[x]) - g[x]);
            bad1 += err > 1.0;
            bad2 += err > 2.0;
        }
    }
    if (m.mask_pixels > 0)
        m.density = static_cast<double>(m.valued_pixels) / m.mask_pixels;
    if (m.valued_pixels > 0) {
        m.bad1 = static_cast<double>(bad1) / m.valued_pixels;
        m.bad2 = static_cast<double>(bad2) / m.valued_pixels;
    }
    return m;
}

int stereobm_num_disparities(int max_disparity) {
    return std::max(16, (max_disparity + 15) / 16 * 16);
}

cv::Mat run_stereobm(const cv::Mat& left, const cv::Mat& right, const StereoBMParams& params) {
    const int threads = cv::getNumThreads();
    cv::setNumThreads(1);
    cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(params.num_disparities, params.window);
    bm->setDisp12MaxDiff(params.disp12_max_diff);
    cv::Mat fixed;
    bm->compute(left, right, fixed);
    cv::setNumThreads(threads);
    cv::Mat out;
    fixed.convertTo(out, CV_32FC1, 1.0 / 16.0);
    // Invalid pixels come back as (minDisparity - 1) * 16 = -16, i.e. negative: already "no value".
    return out;
}

}  // namespace dm642
