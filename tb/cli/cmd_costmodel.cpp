// `dm642tb costmodel --validate | --breakdown | --table3 [--left L --right R] [--set k=v]...
// [--markdown]`: the C64x cycle model (docs/models/c64x.md, docs/fidelity.md).
//   --validate   predicted vs published cycles of TI's IMGLIB reference kernels; exit 1 when any
//                is more than 10% off
//   --breakdown  predicted cycles per ranging kernel at the paper's parameters for 2..40% of the
//                pixels as features (synthetic workload), or for the workload the host pipeline
//                measures on --left/--right
//   --table3     the arithmetic behind the paper's Table 3 "CPU cycle" columns
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "kernels/errors.h"
#include "kernels/io.h"
#include "kernels/pipeline.h"
#include "models/c64x/cost_config.h"
#include "models/c64x/imglib_reference.h"
#include "models/c64x/ranging_costs.h"
#include "models/core/params.h"
#include "tb/cli/cli_support.h"

namespace dm642::cli {

namespace {

struct CostmodelOptions {
    bool validate = false;
    bool breakdown = false;
    bool table3 = false;
    bool markdown = false;
    std::string left;
    std::string right;
    std::vector<std::string> sets;
};

std::string fmt(const char* format, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

int run_validate(const CostParams& cost, bool markdown) {
    const auto rows = imglib_validation(cost);
    int failures = 0;
    if (markdown) {
        std::cout << "| kernel | size | published formula | published | predicted | error |\n"
                  << "|---|---|---|---:|---:|---:|\n";
    } else {
        std::printf("%-22s %-17s %10s %10s %8s\n", "kernel", "size", "published", "predicted",
                    "error");
    }
    for (const auto& r : rows) {
        const bool ok = std::fabs(r.rel_error) <= kValidationTolerance;
        failures += ok ? 0 : 1;
        if (markdown) {
            std::cout << "| " << r.kernel << " | " << r.size << " | `" << r.formula << "` | "
                      << r.published << " | " << r.predicted << " | "
                      << fmt("%+.1f%%", 100 * r.rel_error) << (ok ? "" : " FAIL") << " |\n";
        } else {
            std::printf("%-22s %-17s %10lld %10lld %+7.1f%%%s\n", r.kernel.c_str(), r.size.c_str(),
                        static_cast<long long>(r.published), static_cast<long long>(r.predicted),
                        100 * r.rel_error, ok ? "" : "  FAIL");
        }
    }
    std::printf("%s%zu cases, %d beyond %.0f%%\n", markdown ? "\n" : "", rows.size(), failures,
                100 * kValidationTolerance);
    return failures == 0 ? kExitPass : kExitCheckFailed;
}

void print_breakdown(const std::vector<std::pair<std::string, RangingCost>>& columns,
                     double cpu_mhz, bool markdown) {
    if (columns.empty())
        return;
    const RangingCost& first = columns.front().second;
    auto mcyc = [](int64_t c) { return fmt("%.3f", static_cast<double>(c) / 1e6); };
    if (markdown) {
        std::cout << "| kernel (Mcycles, CPU + stall) |";
        for (const auto& c : columns)
            std::cout << " " << c.first << " |";
        std::cout << "\n|---|";
        for (size_t i = 0; i < columns.size(); ++i)
            std::cout << "---:|";
        std::cout << "\n";
    } else {
        std::printf("%-26s", "kernel (Mcycles cpu+stall)");
        for (const auto& c : columns)
            std::printf(" %15s", c.first.c_str());
        std::printf("\n");
    }
    for (size_t k = 0; k < first.kernels.size(); ++k) {
        const std::string& name = first.kernels[k].name;
        if (markdown)
            std::cout << "| " << name << " |";
        else
            std::printf("%-26s", name.c_str());
        for (const auto& c : columns) {
            const RangingKernelCost* kc = c.second.find(name);
            const std::string cell =
                kc ? mcyc(kc->cost.cpu_cycles) + "+" + mcyc(kc->cost.stall_cycles) : "-";
            if (markdown)
                std::cout << " " << cell << " |";
            else
                std::printf(" %15s", cell.c_str());
        }
        if (!markdown)
            std::printf("\n");
        else
            std::cout << "\n";
    }
    auto row = [&](const char* label, auto value) {
        if (markdown)
            std::cout << "| **" << label << "** |";
        else
            std::printf("%-26s", label);
        for (const auto& c : columns) {
            const std::string cell = value(c.second);
            if (markdown)
                std::cout << " " << cell << " |";
            else
                std::printf(" %15s", cell.c_str());
        }
        if (markdown)
            std::cout << "\n";
        else
            std::printf("\n");
    };
    row("CPU Mcycles", [&](const RangingCost& r) { return mcyc(r.cpu_cycles()); });
    row("stall Mcycles", [&](const RangingCost& r) { return mcyc(r.stall_cycles()); });
    row("total Mcycles", [&](const RangingCost& r) { return mcyc(r.total_cycles()); });
    row("total ms", [&](const RangingCost& r) {
        return fmt("%.2f", static_cast<double>(r.total_cycles()) / (cpu_mhz * 1e3));
    });
    row("vs paper 39 ms", [&](const RangingCost& r) {
        return fmt("%+.0f%%",
                   100 * (static_cast<double>(r.total_cycles()) / (cpu_mhz * 1e3) / 39.0 - 1));
    });
}

PipelineParams pipeline_params_from_config(const Config& config) {
    PipelineParams p;
    p.window = static_cast<int>(config.get_int("algo.window"));
    p.min_disparity = static_cast<int>(config.get_int("algo.min_disparity"));
    p.max_disparity = static_cast<int>(config.get_int("algo.max_disparity"));
    return p;
}

int run_breakdown(const Config& config, const CostmodelOptions& opt) {
    const CostParams cost = cost_params_from_config(config);
    const PipelineParams params = pipeline_params_from_config(config);
    const double cpu_mhz = config.get_double("cpu.clock_mhz");
    std::vector<std::pair<std::string, RangingCost>> columns;
    if (!opt.left.empty() || !opt.right.empty()) {
        if (opt.left.empty() || opt.right.empty())
            throw_input_error("", "--left/--right", "give both images of the pair");
        const cv::Mat left = load_grey_image(opt.left, "left");
        const cv::Mat right = load_grey_image(opt.right, "right");
        const PipelineResult result = run_pipeline(left, right, params);
        const PipelineWorkload& w = result.workload;
        std::printf(
            "measured workload: %dx%d, %lld features (%.1f%%), %lld/%lld searches "
            "(left/right), %lld left matches, %lld after confidence, %lld after LR\n",
            w.width, w.height, static_cast<long long>(w.feature_pixels),
            100.0 * static_cast<double>(w.feature_pixels) / (double(w.width) * w.height),
            static_cast<long long>(w.left_searches), static_cast<long long>(w.right_searches),
            static_cast<long long>(w.left_matches),
            static_cast<long long>(w.valid_after_confidence),
            static_cast<long long>(w.valid_after_lr));
        columns.emplace_back("measured", predict_ranging_cost(w, params, cost));
    } else {
        for (double f : {0.02, 0.05, 0.10, 0.20, 0.40}) {
            const PipelineWorkload w = synthetic_workload(params, 360, 288, f);
            columns.emplace_back(fmt("%.0f%% features", 100 * f),
                                 predict_ranging_cost(w, params, cost));
        }
    }
    std::printf("C64x model at %.0f MHz, L2 cache %lld KiB, L2 miss %lld cycles, frames in %s\n",
                cpu_mhz, static_cast<long long>(cost.l2_cache_bytes / 1024),
                static_cast<long long>(cost.effective_l2_miss_cycles()),
                cost.frame_in_l2sram ? "L2 SRAM" : "SDRAM");
    print_breakdown(columns, cpu_mhz, opt.markdown);
    return kExitPass;
}

// Paper Table 3, "DSP/BIOS operating system" and "General PC system" columns.
int run_table3() {
    struct Row {
        double pc_cycles, pc_ms, dsp_cycles, dsp_ms;
    };
    const Row rows[] = {
        {450739544, 751.233, 2366240, 39.44}, {450606872, 751.011, 2371344, 39.52},
        {450582408, 750.971, 2343920, 39.07}, {450686928, 751.145, 2360584, 39.34},
        {450838296, 751.397, 2343144, 39.05}, {450728984, 751.215, 2372400, 39.54},
        {450676104, 751.127, 2350016, 39.17}, {450552816, 750.921, 2370416, 39.51},
        {450579216, 750.965, 2346016, 39.10}, {450757704, 751.263, 2358272, 39.30},
    };
    std::printf("%12s %9s %9s | %9s %7s %9s %11s %11s\n", "PC cycles", "PC ms", "PC MHz",
                "DSP count", "DSP ms", "count MHz", "CPU/8 ticks", "600MHz cyc");
    double sum_pc = 0, sum_dsp = 0;
    for (const Row& r : rows) {
        const double pc_mhz = r.pc_cycles / (r.pc_ms * 1e3);
        const double dsp_mhz = r.dsp_cycles / (r.dsp_ms * 1e3);
        sum_pc += pc_mhz;
        sum_dsp += dsp_mhz;
        std::printf("%12.0f %9.3f %9.3f | %9.0f %7.2f %9.3f %11.0f %11.0f\n", r.pc_cycles, r.pc_ms,
                    pc_mhz, r.dsp_cycles, r.dsp_ms, dsp_mhz, r.dsp_ms * 75e3, r.dsp_ms * 600e3);
    }
    const double n = sizeof rows / sizeof rows[0];
    std::printf("mean count rate: PC %.3f MHz (= 600 MHz CPU), DSP %.3f MHz (= 600/%.2f)\n",
                sum_pc / n, sum_dsp / n, 600.0 / (sum_dsp / n));
    std::printf(
        "CLK_gethtime on a 600 MHz C64x counts CPU/8 = 75 MHz; a 60 MHz count is CPU/8 "
        "of a 480 MHz core, or 75 MHz ticks converted with 60000 ticks/ms "
        "(then the true time is count / 75000 ms = %.2f ms for row 1)\n",
        rows[0].dsp_cycles / 75e3);
    return kExitPass;
}

}  // namespace

Command add_costmodel_command(CLI::App& app) {
    CLI::App* sub = app.add_subcommand("costmodel", "the C64x cycle model: validation, breakdown");
    auto opt = std::make_shared<CostmodelOptions>();
    sub->add_flag("--validate", opt->validate,
                  "predicted vs published IMGLIB cycles; exit 1 if any is > 10% off");
    sub->add_flag("--breakdown", opt->breakdown,
                  "predicted cycles per ranging kernel at the paper's parameters");
    sub->add_flag("--table3", opt->table3, "the arithmetic of the paper's Table 3 cycle columns");
    sub->add_flag("--markdown", opt->markdown, "print Markdown tables (docs/fidelity.md)");
    sub->add_option("--left", opt->left, "left image: breakdown for the measured workload");
    sub->add_option("--right", opt->right, "right image (with --left)");
    sub->add_option("--set", opt->sets, "override a parameter, k=v (dm642tb params)");
    return {sub, [opt]() {
                Config config;
                for (const std::string& s : opt->sets)
                    config.set_assignment(s, "--set");
                if (!opt->validate && !opt->breakdown && !opt->table3) {
                    print_error("costmodel: give --validate, --breakdown or --table3");
                    return static_cast<int>(kExitBadInput);
                }
                int rc = kExitPass;
                if (opt->validate) {
                    const int v = run_validate(cost_params_from_config(config), opt->markdown);
                    rc = std::max(rc, v);
                }
                if (opt->breakdown)
                    rc = std::max(rc, run_breakdown(config, *opt));
                if (opt->table3)
                    rc = std::max(rc, run_table3());
                return rc;
            }};
}

}  // namespace dm642::cli
