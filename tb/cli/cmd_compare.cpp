// `dm642tb compare NEW/report.json BASELINE.json [--tolerance PCT] [--junit FILE]
// [--markdown FILE] [--strict-config]`: timing regression report (tb/compare/compare.h,
// docs/regression.md). Markdown on stdout; exit 1 iff a gated figure regressed.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "kernels/errors.h"
#include "kernels/io.h"
#include "tb/cli/cli_support.h"
#include "tb/compare/compare.h"

namespace dm642::cli {

namespace {

struct CompareCliOptions {
    std::string current;
    std::string baseline;
    double tolerance_pct = 1.0;
    std::string junit;
    std::string markdown;
    bool strict_config = false;
};

int run_compare(const CompareCliOptions& o) {
    std::string current_file;
    std::string baseline_file;
    const nlohmann::json current = load_report(o.current, &current_file);
    const nlohmann::json baseline = load_report(o.baseline, &baseline_file);
    CompareOptions options;
    options.tolerance_pct = o.tolerance_pct;
    options.strict_config = o.strict_config;
    const Comparison c = compare_reports(current, current_file, baseline, baseline_file, options);
    const std::string md = comparison_markdown(c);
    // Files first: an unwritable --junit is bad input (exit 2) before anything is printed.
    if (!o.junit.empty())
        write_text_atomic(o.junit, comparison_junit(c));
    if (!o.markdown.empty())
        write_text_atomic(o.markdown, md);
    std::cout << md;
    for (const ReportDifference& d : c.differences)
        print_error(fmt::format("warning: {} differs: baseline {}, new {}", d.field, d.baseline,
                                d.current));
    for (const std::string& line : regression_lines(c))
        print_error(line);
    print_error(fmt::format("compare {}: {} ({} regressed, {} better, {} gated figures)",
                            c.scenario, c.regressions() > 0 ? "REGRESSION" : "PASS",
                            c.regressions(), c.improvements(), c.gated()));
    return c.regressions() > 0 ? kExitCheckFailed : kExitPass;
}

}  // namespace

Command add_compare_command(CLI::App& app) {
    CLI::App* sub = app.add_subcommand(
        "compare", "compare a run's report.json with a baseline; exit 1 on a timing regression");
    auto o = std::make_shared<CompareCliOptions>();
    sub->add_option("new", o->current, "the new run's report.json (or its --out directory)")
        ->required();
    sub->add_option("baseline", o->baseline, "baseline report (e.g. traces/NAME/baseline.json)")
        ->required();
    sub->add_option("--tolerance", o->tolerance_pct,
                    "allowed worsening of times, cycles and range error, % of the baseline "
                    "(counts are always exact)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    sub->add_option("--junit", o->junit, "also write JUnit XML here (one testcase per figure)");
    sub->add_option("--markdown", o->markdown, "also write the Markdown report here");
    sub->add_flag("--strict-config", o->strict_config,
                  "a parameter or scenario field that differs is an error (exit 2), not a warning");
    return {sub, [o]() { return run_compare(*o); }};
}

}  // namespace dm642::cli
