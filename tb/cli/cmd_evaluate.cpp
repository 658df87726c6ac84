// `dm642tb evaluate [--data DIR] [--window W] [--max-disp N] [--markdown] ...`: our host
// pipeline and OpenCV StereoBM on the Middlebury pairs of tests/data, with density, bad-1,
// bad-2 and the median time per pair. docs/accuracy.md is made from its --markdown output.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <sstream>

#include "kernels/errors.h"
#include "kernels/pipeline.h"
#include "kernels/stereo_eval.h"
#include "tb/cli/cli_support.h"

namespace dm642::cli {

namespace {

struct EvaluateOptions {
    std::string data = "tests/data";
    std::vector<std::string> pairs;
    int window = 15;
    int max_disp = 48;
    int runs = 5;
    bool markdown = false;
    PipelineParams params;
};

template <typename F>
double median_ms(int runs, F&& f) {
    std::vector<double> ms;
    for (int i = 0; i < runs; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

struct Row {
    std::string pair;
    std::string method;
    std::string range;
    DisparityMetrics metrics;
    double ms = 0;
};

std::string pct(double v) {
    return fmt::format("{:.1f}%", 100.0 * v);
}

int run_evaluate(const EvaluateOptions& o) {
    if (o.runs < 1)
        throw InputError("--runs: " + std::to_string(o.runs) + " is below 1");
    PipelineParams params = o.params;
    params.window = o.window;
    params.max_disparity = o.max_disp;
    StereoBMParams bm;
    bm.window = o.window;
    bm.num_disparities = stereobm_num_disparities(o.max_disp);
    if (bm.window < 5 || bm.window > 255 || bm.window % 2 == 0) {
        throw InputError("--window: " + std::to_string(bm.window) +
                         " is outside StereoBM's odd 5..255");
    }
    const std::vector<std::string>& names = o.pairs.empty() ? middlebury_pair_names() : o.pairs;
    std::vector<Row> rows;
    for (const std::string& name : names) {
        const MiddleburyPair pair = load_middlebury_pair(o.data, name);
        PipelineResult ours;
        const double ours_ms =
            median_ms(o.runs, [&] { ours = run_pipeline(pair.left, pair.right, params); });
        rows.push_back({name, "ours",
                        fmt::format("{}..{}", params.min_disparity, params.max_disparity),
                        evaluate_disparity(ours.disparity, pair.gt, pair.mask), ours_ms});
        cv::Mat theirs;
        const double bm_ms =
            median_ms(o.runs, [&] { theirs = run_stereobm(pair.left, pair.right, bm); });
        rows.push_back({name, "StereoBM", fmt::format("0..{}", bm.num_disparities - 1),
                        evaluate_disparity(theirs, pair.gt, pair.mask), bm_ms});
    }
    if (o.markdown) {
        std::cout << "| pair | method | disparities | density | bad-1 | bad-2 | ms (median of "
                  << o.runs << ") |\n|---|---|---|---|---|---|---|\n";
        for (const Row& r : rows) {
            std::cout << fmt::format("| {} | {} | {} | {} | {} | {} | {:.2f} |\n", r.pair, r.method,
                                     r.range, pct(r.metrics.density), pct(r.metrics.bad1),
                                     pct(r.metrics.bad2), r.ms);
        }
    } else {
        for (const Row& r : rows) {
            std::cout << fmt::format(
                "{:<8} {:<9} disp {:<6} density {:>6}  bad-1 {:>6}  bad-2 {:>6}  {:8.2f} ms\n",
                r.pair, r.method, r.range, pct(r.metrics.density), pct(r.metrics.bad1),
                pct(r.metrics.bad2), r.ms);
        }
    }
    return static_cast<int>(kExitPass);
}

}  // namespace

Command add_evaluate_command(CLI::App& app) {
    CLI::App* sub = app.add_subcommand(
        "evaluate", "accuracy and speed of the host pipeline vs OpenCV StereoBM (Middlebury)");
    auto o = std::make_shared<EvaluateOptions>();
    sub->add_option("--data", o->data, "test data directory (a copy of tests/data)")
        ->capture_default_str();
    sub->add_option("--pairs", o->pairs, "pairs to run (tsukuba, venus, aloe); default all")
        ->delimiter(',');
    sub->add_option("--window", o->window, "SAD window (both methods)")->capture_default_str();
    sub->add_option("--max-disp", o->max_disp,
                    "our max disparity (inclusive); StereoBM gets the next multiple of 16")
        ->capture_default_str();
    sub->add_option("--runs", o->runs, "timed runs per method and pair (median reported)")
        ->capture_default_str();
    sub->add_flag("--markdown", o->markdown, "print a Markdown table (docs/accuracy.md)");
    // Variants of our pipeline, for the comparison tables of docs/accuracy.md.
    sub->add_option("--prefilter-cap", o->params.prefilter_cap,
                    "x-Sobel clip of the matching pre-filter; 0 = match on Gaussian grey")
        ->capture_default_str();
    sub->add_option("--uniqueness", o->params.uniqueness_pct, "uniqueness test %, 0 = off")
        ->capture_default_str();
    sub->add_option("--conf-threshold", o->params.confidence_threshold,
                    "eq. 11 threshold; 0 = default, < 0 = no confidence filter")
        ->capture_default_str();
    sub->add_option("--conf-region", o->params.confidence_region,
                    "eq. 11 region side; 0 = the window")
        ->capture_default_str();
    sub->add_option("--edge-threshold", o->params.edge_threshold,
                    "feature threshold on the 8-direction Sobel; 0 = default")
        ->capture_default_str();
    sub->add_option("--lr-max-diff", o->params.lr_max_diff, "eq. 13 bound; < 0 = no LR check")
        ->capture_default_str();
    sub->add_flag("--dense", o->params.dense, "match every pixel, not only features");
    return {sub, [o]() { return run_evaluate(*o); }};
}

}  // namespace dm642::cli
