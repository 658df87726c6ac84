// One Google Benchmark per ranging kernel of the host pipeline, each on the intermediate images
// the pipeline itself produces for the Tsukuba pair (so feature density and disparity spread
// are a real scene's), single thread, plus the scaling runs of docs/performance.md "Scaling":
// the fused matching sweep and the whole pipeline against image size (Tsukuba resized) and
// against the disparity range. Run:
//   build/<dir>/bin/bench_kernels --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// (bench_filters has the OpenCV twins of the Gaussian and Sobel kernels.)
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <map>
#include <utility>

#include "kernels/features.h"
#include "kernels/gaussian.h"
#include "kernels/matching.h"
#include "kernels/pipeline.h"
#include "kernels/postfilter.h"
#include "kernels/sobel.h"
#include "kernels/stereo_eval.h"
#include "kernels/triangulation.h"

namespace {

using namespace dm642;

// Every stage's input, made by the pipeline's own stage functions at the default parameters.
struct Stages {
    cv::Mat left, right;              // grey input
    cv::Mat left_gauss, right_gauss;  // gaussian_blur
    cv::Mat left_match, right_match;  // pipeline_prefilter
    cv::Mat magnitude, direction;     // sobel_8dir (left)
    cv::Mat features;                 // select_features
    cv::Mat raw, right_raw;           // match_sad_both
    cv::Mat after_confidence;         // confidence_filter
    cv::Mat disparity;                // left_right_filter
};

// scale_pct: Tsukuba resized to that share of its 384x288 (area interpolation down, linear up).
const Stages& stages(int scale_pct = 100, int max_disparity = 48) {
    static std::map<std::pair<int, int>, Stages> cache;
    auto it = cache.find({scale_pct, max_disparity});
    if (it != cache.end())
        return it->second;
    const MiddleburyPair& pair = []() -> const MiddleburyPair& {
        static const MiddleburyPair p = load_middlebury_pair(DM642_TEST_DATA, "tsukuba");
        return p;
    }();
    Stages s;
    if (scale_pct == 100) {
        s.left = pair.left;
        s.right = pair.right;
    } else {
        const double f = scale_pct / 100.0;
        const int interp = f < 1 ? cv::INTER_AREA : cv::INTER_LINEAR;
        cv::resize(pair.left, s.left, cv::Size(), f, f, interp);
        cv::resize(pair.right, s.right, cv::Size(), f, f, interp);
    }
    PipelineParams p;
    p.max_disparity = max_disparity;
    const GaussianKernel k = make_gaussian_kernel(p.gauss_size, p.gauss_sigma);
    gaussian_blur(s.left, s.left_gauss, k);
    gaussian_blur(s.right, s.right_gauss, k);
    pipeline_prefilter(s.left_gauss, p, s.left_match);
    pipeline_prefilter(s.right_gauss, p, s.right_match);
    sobel_8dir(s.left_gauss, s.magnitude, s.direction);
    select_features(s.magnitude, pipeline_edge_threshold(s.magnitude, p), s.features);
    match_sad_both(s.left_match, s.right_match, s.features, pipeline_match_params(p), s.raw,
                   s.right_raw);
    confidence_filter(s.left_gauss, s.raw, pipeline_confidence_params(p), s.after_confidence);
    left_right_filter(s.after_confidence, s.right_raw, p.lr_max_diff, s.disparity);
    return cache.emplace(std::make_pair(scale_pct, max_disparity), std::move(s)).first->second;
}

void set_pixels(benchmark::State& state, const cv::Mat& img) {
    state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(img.total()));
}

void BM_gaussian(benchmark::State& state) {
    const Stages& s = stages();
    const GaussianKernel k = make_gaussian_kernel(5, 1.0);
    cv::Mat dst;
    for (auto _ : state) {
        gaussian_blur(s.left, dst, k);
        benchmark::DoNotOptimize(dst.data);
    }
    set_pixels(state, s.left);
}
BENCHMARK(BM_gaussian);

void BM_prefilter(benchmark::State& state) {
    const Stages& s = stages();
    cv::Mat dst;
    for (auto _ : state) {
        prefilter_xsobel(s.left_gauss, 31, dst);
        benchmark::DoNotOptimize(dst.data);
    }
    set_pixels(state, s.left);
}
BENCHMARK(BM_prefilter);

void BM_sobel_8dir(benchmark::State& state) {
    const Stages& s = stages();
    cv::Mat mag, dir;
    for (auto _ : state) {
        sobel_8dir(s.left_gauss, mag, dir);
        benchmark::DoNotOptimize(mag.data);
    }
    set_pixels(state, s.left);
}
BENCHMARK(BM_sobel_8dir);

void BM_features(benchmark::State& state) {
    const Stages& s = stages();
    cv::Mat mask;
    for (auto _ : state) {
        select_features(s.magnitude, default_edge_threshold(s.magnitude), mask);
        benchmark::DoNotOptimize(mask.data);
    }
    set_pixels(state, s.left);
}
BENCHMARK(BM_features);

// The fused sweep of both views at the features (the pipeline's matching stage).
void BM_match_both(benchmark::State& state) {
    const Stages& s = stages();
    const MatchParams p = pipeline_match_params(PipelineParams{});
    cv::Mat dl, dr;
    for (auto _ : state) {
        match_sad_both(s.left_match, s.right_match, s.features, p, dl, dr);
        benchmark::DoNotOptimize(dl.data);
    }
    set_pixels(state, s.left);
    state.SetLabel(match_vector_path());
}
BENCHMARK(BM_match_both);

// The same with the portable SSE2 path forced (kernels/matching.h), for the AVX2 gain.
void BM_match_both_portable(benchmark::State& state) {
    set_match_vector_path(MatchVectorPath::kPortable);
    BM_match_both(state);
    set_match_vector_path(MatchVectorPath::kAuto);
}
BENCHMARK(BM_match_both_portable);

void BM_confidence(benchmark::State& state) {
    const Stages& s = stages();
    const ConfidenceParams c = pipeline_confidence_params(PipelineParams{});
    cv::Mat out;
    for (auto _ : state) {
        confidence_filter(s.left_gauss, s.raw, c, out);
        benchmark::DoNotOptimize(out.data);
    }
    set_pixels(state, s.left);
}
BENCHMARK(BM_confidence);

void BM_left_right(benchmark::State& state) {
    const Stages& s = stages();
    cv::Mat out;
    for (auto _ : state) {
        left_right_filter(s.after_confidence, s.right_raw, 1, out);
        benchmark::DoNotOptimize(out.data);
    }
    set_pixels(state, s.left);
}
BENCHMARK(BM_left_right);

// Triangulation and the median range, with Middlebury-like geometry (f 444 px, B 160 mm); the
// values do not matter, only that every valid disparity is turned into a point.
void BM_triangulate(benchmark::State& state) {
    const Stages& s = stages();
    RectifiedGeometry g;
    g.fx = g.fy = 444;
    g.cx_left = g.cx_right = s.left.cols / 2.0;
    g.cy = s.left.rows / 2.0;
    g.baseline_mm = 160;
    const cv::Rect roi(0, 0, s.left.cols, s.left.rows);
    for (auto _ : state) {
        const RangeEstimate r = median_distance(s.disparity, g, roi);
        benchmark::DoNotOptimize(r.distance_mm);
    }
    set_pixels(state, s.left);
}
BENCHMARK(BM_triangulate);

// Scaling: range(0) = image size in % of 384x288, range(1) = max disparity.
void BM_match_scaling(benchmark::State& state) {
    const Stages& s = stages(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    PipelineParams pp;
    pp.max_disparity = static_cast<int>(state.range(1));
    const MatchParams p = pipeline_match_params(pp);
    cv::Mat dl, dr;
    for (auto _ : state) {
        match_sad_both(s.left_match, s.right_match, s.features, p, dl, dr);
        benchmark::DoNotOptimize(dl.data);
    }
    set_pixels(state, s.left);
    state.counters["pixels"] = static_cast<double>(s.left.total());
    state.counters["disparities"] = static_cast<double>(state.range(1) + 1);
}
BENCHMARK(BM_match_scaling)
    ->Args({50, 48})
    ->Args({100, 48})
    ->Args({200, 48})
    ->Args({100, 16})
    ->Args({100, 32})
    ->Args({100, 64})
    ->Args({100, 96});

void BM_pipeline_scaling(benchmark::State& state) {
    const Stages& s = stages(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    PipelineParams p;
    p.max_disparity = static_cast<int>(state.range(1));
    for (auto _ : state) {
        const PipelineResult r = run_pipeline(s.left, s.right, p);
        benchmark::DoNotOptimize(r.disparity.data);
    }
    set_pixels(state, s.left);
    state.counters["pixels"] = static_cast<double>(s.left.total());
    state.counters["disparities"] = static_cast<double>(state.range(1) + 1);
}
BENCHMARK(BM_pipeline_scaling)
    ->Args({50, 48})
    ->Args({100, 48})
    ->Args({200, 48})
    ->Args({100, 16})
    ->Args({100, 32})
    ->Args({100, 64})
    ->Args({100, 96});

}  // namespace

int main(int argc, char** argv) {
    cv::setNumThreads(1);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 2;
    try {
        benchmark::RunSpecifiedBenchmarks();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_kernels: %s\n", e.what());
        return 2;
    }
    benchmark::Shutdown();
    return 0;
}
