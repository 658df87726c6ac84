// Keeps traces/<name>/baseline.json current: each shipped trace is run in full by the dm642tb
// of this build and compared with its baseline (--strict-config, so a baseline made with other
// parameters fails too). A failure prints the Markdown table; after a deliberate model change
// the fix is tb/scripts/update-baselines.sh (docs/regression.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/cli_runner.h"

namespace dm642 {
namespace {

namespace fs = std::filesystem;
using dm642::testing::fresh_dir;
using dm642::testing::run_dm642tb;
using dm642::testing::RunResult;
using dm642::testing::slurp;

const fs::path kTraces = fs::path(DM642_SOURCE_DIR) / "traces";

std::vector<std::string> shipped_traces() {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(kTraces)) {
        if (fs::exists(e.path() / "scenario.yaml"))
            names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

TEST(Baselines, EveryShippedTraceHasOne) {
    const std::vector<std::string> names = shipped_traces();
    for (const char* expected : {"default", "simple", "overload"})
        EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
    for (const std::string& name : names)
        EXPECT_TRUE(fs::exists(kTraces / name / "baseline.json"))
            << "traces/" << name << " has no baseline.json: run tb/scripts/update-baselines.sh";
}

class TraceBaseline : public ::testing::TestWithParam<std::string> {};

TEST_P(TraceBaseline, RunMatchesItsBaseline) {
    const std::string name = GetParam();
    const fs::path out = fresh_dir("baseline_" + name);
    const RunResult run =
        run_dm642tb({"run", (kTraces / name / "scenario.yaml").string(), "--out", out.string()},
                    "baseline_run_" + name);
    // Exit 1 is the trace's verdict (overload is built to fail); compare judges the figures.
    ASSERT_LE(run.exit_code, 1) << run.err;
    ASSERT_TRUE(fs::exists(out / "report.json")) << run.err;

    const fs::path junit = out / "compare.xml";
    const RunResult cmp = run_dm642tb(
        {"compare", (out / "report.json").string(), (kTraces / name / "baseline.json").string(),
         "--strict-config", "--junit", junit.string()},
        "baseline_compare_" + name);
    if (cmp.exit_code != 0) {
        // A strict refusal (exit 2) has no table: the lenient comparison shows what moved.
        const RunResult table = run_dm642tb({"compare", (out / "report.json").string(),
                                             (kTraces / name / "baseline.json").string()},
                                            "baseline_table_" + name);
        ADD_FAILURE() << "traces/" << name
                      << " moved from its baseline; if deliberate, run "
                         "tb/scripts/update-baselines.sh\n"
                      << cmp.err << table.out << table.err;
    }
    EXPECT_NE(cmp.out.find("**Verdict: PASS**"), std::string::npos) << cmp.out;
    const std::string xml = slurp(junit.string());
    EXPECT_NE(xml.find("<testsuites name=\"dm642tb compare\""), std::string::npos) << xml;
    EXPECT_NE(xml.find("failures=\"0\""), std::string::npos) << xml;
}

INSTANTIATE_TEST_SUITE_P(Shipped, TraceBaseline, ::testing::ValuesIn(shipped_traces()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace dm642
