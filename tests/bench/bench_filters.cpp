// Speed of the pre-processing and edge kernels (paper 3.1-3.2) on the Tsukuba left image,
// next to the OpenCV calls that do the same work, single-threaded. Run:
//   build/<dir>/bin/bench_filters --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// `bench_filters --threshold-sweep` instead prints the table behind the default edge threshold
// (docs/kernels.md): feature share, and a plain 15x15 SAD's density and bad-1 with a
// left-right check, per threshold on Tsukuba and Venus.
#include "kernels/features.h"
#include "kernels/gaussian.h"
#include "kernels/sobel.h"

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

using namespace dm642;

const cv::Mat& tsukuba_left() {
    static const cv::Mat img = [] {
        const std::string path = std::string(DM642_TEST_DATA) + "/middlebury2001/tsukuba/imL.png";
        cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
        if (m.empty()) {
            std::fprintf(stderr, "bench_filters: cannot read %s\n", path.c_str());
            std::exit(2);
        }
        return m;
    }();
    return img;
}

void set_pixels(benchmark::State& state) {
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(tsukuba_left().total()));
}

void BM_gaussian_blur(benchmark::State& state) {
    const int size = static_cast<int>(state.range(0));
    const double sigma = state.range(1) / 10.0;
    const GaussianKernel k = make_gaussian_kernel(size, sigma);
    cv::Mat dst;
    for (auto _ : state) {
        gaussian_blur(tsukuba_left(), dst, k);
        benchmark::DoNotOptimize(dst.data);
    }
    set_pixels(state);
}
BENCHMARK(BM_gaussian_blur)->Args({3, 8})->Args({5, 10})->Args({7, 15});

void BM_cv_GaussianBlur(benchmark::State& state) {
    const int size = static_cast<int>(state.range(0));
    const double sigma = state.range(1) / 10.0;
    cv::Mat dst;
    for (auto _ : state) {
        cv::GaussianBlur(tsukuba_left(), dst, cv::Size(size, size), sigma, sigma,
                         cv::BORDER_REFLECT_101);
        benchmark::DoNotOptimize(dst.data);
    }
    set_pixels(state);
}
BENCHMARK(BM_cv_GaussianBlur)->Args({3, 8})->Args({5, 10})->Args({7, 15});

void BM_sobel_classic(benchmark::State& state) {
    cv::Mat gx, gy;
    for (auto _ : state) {
        sobel_classic(tsukuba_left(), gx, gy);
        benchmark::DoNotOptimize(gx.data);
        benchmark::DoNotOptimize(gy.data);
    }
    set_pixels(state);
}
BENCHMARK(BM_sobel_classic);

void BM_cv_Sobel_x_and_y(benchmark::State& state) {
    cv::Mat gx, gy;
    for (auto _ : state) {
        cv::Sobel(tsukuba_left(), gx, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REFLECT_101);
        cv::Sobel(tsukuba_left(), gy, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_REFLECT_101);
        benchmark::DoNotOptimize(gx.data);
        benchmark::DoNotOptimize(gy.data);
    }
    set_pixels(state);
}
BENCHMARK(BM_cv_Sobel_x_and_y);

void BM_sobel_8dir(benchmark::State& state) {
    cv::Mat smooth, mag, dir;
    gaussian_blur(tsukuba_left(), smooth, make_gaussian_kernel(5, 1.0));
    for (auto _ : state) {
        sobel_8dir(smooth, mag, dir);
        benchmark::DoNotOptimize(mag.data);
        benchmark::DoNotOptimize(dir.data);
    }
    set_pixels(state);
}
BENCHMARK(BM_sobel_8dir);

void BM_select_features(benchmark::State& state) {
    cv::Mat smooth, mag, dir, mask;
    gaussian_blur(tsukuba_left(), smooth, make_gaussian_kernel(5, 1.0));
    sobel_8dir(smooth, mag, dir);
    int64_t n = 0;
    for (auto _ : state) {
        n = select_features(mag, default_edge_threshold(mag), mask);
        benchmark::DoNotOptimize(mask.data);
    }
    state.counters["features"] = static_cast<double>(n);
    set_pixels(state);
}
BENCHMARK(BM_select_features);

// --threshold-sweep ---------------------------------------------------------------------

// Winner-take-all SAD disparity over 0..max_d with a window x window box, for the left view
// (L(x) <-> R(x - d)) or the right view (R(x) <-> L(x + d)); -1 where no full search fits.
cv::Mat sad_disparity(const cv::Mat& ref, const cv::Mat& other, int max_d, int window,
                      bool left_view) {
    const int w = ref.cols, h = ref.rows;
    cv::Mat best(h, w, CV_32F, cv::Scalar(1e30)), disp(h, w, CV_32S, cv::Scalar(-1));
    for (int d = 0; d <= max_d; ++d) {
        cv::Mat diff(h, w, CV_32F, cv::Scalar(1e6));
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const int xo = left_view ? x - d : x + d;
                if (xo >= 0 && xo < w)
                    diff.at<float>(y, x) =
                        std::abs(float(ref.at<uint8_t>(y, x)) - float(other.at<uint8_t>(y, xo)));
            }
        }
        cv::Mat cost;
        cv::boxFilter(diff, cost, CV_32F, cv::Size(window, window), cv::Point(-1, -1), false);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                if (cost.at<float>(y, x) < best.at<float>(y, x)) {
                    best.at<float>(y, x) = cost.at<float>(y, x);
                    disp.at<int>(y, x) = d;
                }
    }
    return disp;
}

int threshold_sweep() {
    struct Set {
        const char* name;
        double scale;
        int max_d;
    };
    const Set sets[] = {{"tsukuba", 16, 15}, {"venus", 8, 20}};
    std::printf("set      T    features  density  bad1   (shares of nonocc pixels with GT)\n");
    for (const Set& s : sets) {
        const std::string base = std::string(DM642_TEST_DATA) + "/middlebury2001/" + s.name + "/";
        const cv::Mat l = cv::imread(base + "imL.png", cv::IMREAD_GRAYSCALE);
        const cv::Mat r = cv::imread(base + "imR.png", cv::IMREAD_GRAYSCALE);
        const cv::Mat gt = cv::imread(base + "groundtruth.png", cv::IMREAD_GRAYSCALE);
        const cv::Mat nonocc = cv::imread(base + "nonocc.png", cv::IMREAD_GRAYSCALE);
        if (l.empty() || r.empty() || gt.empty() || nonocc.empty()) {
            std::fprintf(stderr, "bench_filters: cannot read %s*\n", base.c_str());
            return 2;
        }
        const GaussianKernel k = make_gaussian_kernel(5, 1.0);
        cv::Mat gl, gr, mag, dir;
        gaussian_blur(l, gl, k);
        gaussian_blur(r, gr, k);
        sobel_8dir(gl, mag, dir);
        const cv::Mat dl = sad_disparity(gl, gr, s.max_d, 15, true);
        const cv::Mat dr = sad_disparity(gr, gl, s.max_d, 15, false);
        int64_t valid = 0;
        for (int y = 0; y < l.rows; ++y)
            for (int x = 0; x < l.cols; ++x)
                valid += nonocc.at<uint8_t>(y, x) == 255 && gt.at<uint8_t>(y, x) != 0;
        const int def = default_edge_threshold(mag);
        std::vector<int> thresholds = {1, 4, 8, 12, 16, 24, 32};
        if (std::find(thresholds.begin(), thresholds.end(), def) == thresholds.end()) {
            thresholds.push_back(def);
        }
        for (int t : thresholds) {
            cv::Mat mask;
            select_features(mag, t, mask);
            int64_t feat = 0, kept = 0, bad = 0;
            for (int y = 0; y < l.rows; ++y) {
                for (int x = 0; x < l.cols; ++x) {
                    if (nonocc.at<uint8_t>(y, x) != 255 || gt.at<uint8_t>(y, x) == 0)
                        continue;
                    if (!mask.at<uint8_t>(y, x))
                        continue;
                    ++feat;
                    const int d = dl.at<int>(y, x);
                    if (d < 0 || x - d < 0 || std::abs(dr.at<int>(y, x - d) - d) > 1)
                        continue;
                    ++kept;
                    bad += std::abs(d - gt.at<uint8_t>(y, x) / s.scale) > 1;
                }
            }
            std::printf("%-8s %-4d %7.1f%%  %6.1f%%  %5.1f%%%s\n", s.name, t, 100.0 * feat / valid,
                        100.0 * kept / valid, kept ? 100.0 * bad / kept : 0.0,
                        t == def ? "  <- default_edge_threshold" : "");
        }
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    cv::setNumThreads(1);
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--threshold-sweep") == 0)
            return threshold_sweep();
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 2;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
