// The fixed small run of the instruction-count speed guard (tests/bench/callgrind_guard.sh):
// one Middlebury pair through run_pipeline at the paper's parameters. A warm-up call (another
// function) first sizes the per-thread scratch, so the measured call is the steady state of a
// frame sequence; callgrind counts only measured_run (--toggle-collect; noipa keeps GCC from
// folding the two identical functions into one), which keeps image loading, OpenCV's start-up
// and the process set-up out of the figure.
// `guard_pipeline --cpu-class` names the reference line that applies on this CPU;
// `guard_pipeline PAIR stereobm` measures OpenCV StereoBM (single thread) the same way, for the
// instruction ratio in docs/performance.md; `guard_pipeline PAIR portable` our pipeline with the
// matching's portable SSE2 path forced (kernels/matching.h). Two more arguments, SCALE_PCT and
// MAX_DISPARITY, resize the pair and set the range, for the instruction-count scaling runs of
// docs/performance.md "Scaling".
#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "kernels/pipeline.h"
#include "kernels/stereo_eval.h"

namespace {

int64_t one_run(const cv::Mat& left, const cv::Mat& right, bool stereobm, int max_disparity) {
    if (stereobm) {
        dm642::StereoBMParams params;
        params.num_disparities = dm642::stereobm_num_disparities(max_disparity);
        const cv::Mat d = dm642::run_stereobm(left, right, params);
        return cv::countNonZero(d > 0);
    }
    dm642::PipelineParams params;
    params.max_disparity = max_disparity;
    const dm642::PipelineResult r = dm642::run_pipeline(left, right, params);
    return r.workload.valid_after_lr;
}

__attribute__((noipa)) int64_t warm_up(const cv::Mat& left, const cv::Mat& right, bool bm,
                                       int max_disparity) {
    return one_run(left, right, bm, max_disparity);
}

__attribute__((noipa)) int64_t measured_run(const cv::Mat& left, const cv::Mat& right, bool bm,
                                            int max_disparity) {
    return one_run(left, right, bm, max_disparity);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::string(argv[1]) == "--cpu-class") {
        // glibc's and OpenCV's run-time dispatch follow these features (callgrind_guard.sh).
#if defined(__x86_64__)
        std::printf("%s\n", __builtin_cpu_supports("avx2") ? "x86_64-avx2" : "x86_64-sse2");
#else
        std::printf("other\n");
#endif
        return 0;
    }
    const std::string name = argc > 1 ? argv[1] : "tsukuba";
    const std::string mode = argc > 2 ? argv[2] : "pipeline";
    if (mode != "pipeline" && mode != "stereobm" && mode != "portable") {
        std::fprintf(stderr, "guard_pipeline: mode '%s' is not pipeline, portable or stereobm\n",
                     mode.c_str());
        return 2;
    }
    const bool bm = mode == "stereobm";
    if (mode == "portable")
        dm642::set_match_vector_path(dm642::MatchVectorPath::kPortable);
    cv::setNumThreads(1);
    try {
        const dm642::MiddleburyPair pair = dm642::load_middlebury_pair(DM642_TEST_DATA, name);
        const int scale_pct = argc > 3 ? std::atoi(argv[3]) : 100;
        const int max_disparity =
            argc > 4 ? std::atoi(argv[4]) : dm642::PipelineParams{}.max_disparity;
        if (scale_pct < 10 || scale_pct > 400 || max_disparity < 1) {
            std::fprintf(stderr, "guard_pipeline: SCALE_PCT must be 10..400, MAX_DISPARITY >= 1\n");
            return 2;
        }
        cv::Mat left = pair.left;
        cv::Mat right = pair.right;
        if (scale_pct != 100) {
            const double f = scale_pct / 100.0;
            const int interp = f < 1 ? cv::INTER_AREA : cv::INTER_LINEAR;
            cv::resize(pair.left, left, cv::Size(), f, f, interp);
            cv::resize(pair.right, right, cv::Size(), f, f, interp);
        }
        warm_up(left, right, bm, max_disparity);
        const int64_t valid = measured_run(left, right, bm, max_disparity);
        std::printf("guard_pipeline %s %s (%s): %lld valid disparities\n", name.c_str(),
                    mode.c_str(), bm ? "OpenCV" : dm642::match_vector_path(),
                    static_cast<long long>(valid));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "guard_pipeline: %s\n", e.what());
        return 2;
    }
    return 0;
}
