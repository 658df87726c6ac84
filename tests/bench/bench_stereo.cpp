// Our host pipeline and OpenCV StereoBM (single thread) on each Middlebury pair of tests/data,
// in one process so their ratio is meaningful; bm_pipeline_portable forces the matching's
// portable SSE2 path (kernels/matching.h) where the CPU would take AVX2. docs/performance.md
// gives the command and results.
#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include <opencv2/core/utility.hpp>

#include "kernels/pipeline.h"
#include "kernels/stereo_eval.h"

namespace {

const dm642::MiddleburyPair& pair_named(const std::string& name) {
    static std::map<std::string, dm642::MiddleburyPair> cache;
    auto it = cache.find(name);
    if (it == cache.end()) {
        it = cache.emplace(name, dm642::load_middlebury_pair(DM642_TEST_DATA, name)).first;
    }
    return it->second;
}

void run_ours(benchmark::State& state, const std::string& name, int max_disparity) {
    const dm642::MiddleburyPair& pair = pair_named(name);
    dm642::PipelineParams params;
    params.max_disparity = max_disparity;
    for (auto _ : state) {
        dm642::PipelineResult r = dm642::run_pipeline(pair.left, pair.right, params);
        benchmark::DoNotOptimize(r.disparity.data);
    }
    state.SetLabel(dm642::match_vector_path());
}

void bm_pipeline(benchmark::State& state, const std::string& name, int max_disparity) {
    dm642::set_match_vector_path(dm642::MatchVectorPath::kAuto);
    run_ours(state, name, max_disparity);
}

void bm_pipeline_portable(benchmark::State& state, const std::string& name, int max_disparity) {
    dm642::set_match_vector_path(dm642::MatchVectorPath::kPortable);
    run_ours(state, name, max_disparity);
    dm642::set_match_vector_path(dm642::MatchVectorPath::kAuto);
}

void bm_stereobm(benchmark::State& state, const std::string& name, int max_disparity) {
    const dm642::MiddleburyPair& pair = pair_named(name);
    dm642::StereoBMParams params;
    params.num_disparities = dm642::stereobm_num_disparities(max_disparity);
    for (auto _ : state) {
        cv::Mat d = dm642::run_stereobm(pair.left, pair.right, params);
        benchmark::DoNotOptimize(d.data);
    }
}

}  // namespace

BENCHMARK_CAPTURE(bm_pipeline, tsukuba, std::string("tsukuba"), 48)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_pipeline_portable, tsukuba, std::string("tsukuba"), 48)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_stereobm, tsukuba, std::string("tsukuba"), 48)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_pipeline, venus, std::string("venus"), 48)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_pipeline_portable, venus, std::string("venus"), 48)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_stereobm, venus, std::string("venus"), 48)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_pipeline, aloe, std::string("aloe"), 48)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_pipeline_portable, aloe, std::string("aloe"), 48)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_stereobm, aloe, std::string("aloe"), 48)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_pipeline, aloe_80, std::string("aloe"), 80)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_stereobm, aloe_80, std::string("aloe"), 80)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
