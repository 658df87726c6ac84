// Soak (ctest label "soak", not in the default test preset: it runs for minutes): 2,000 frames
// of traces/default must finish with flat memory. report.json's host.rss_mb holds the resident
// set after frame 100 and at the end; what may grow between them is the per-frame record the
// reports are made of (frames[], timeline spans), bounded by kAllowedGrowthPerFrameKb. Without
// traces, writing the reports afterwards may add at most kAllowedReportStageMb to that.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tests/support/cli_runner.h"

namespace dm642 {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 2000;
// docs/reliability.md: the measured growth and where this bound comes from.
constexpr double kAllowedGrowthPerFrameKb = SOAK_KB_PER_FRAME;
// The report stage's own peak (the process's high-water mark over the RSS at the end of the
// simulation): bounded outputs only, the FIFO-fill log's plot being the largest. Holding the
// frame list as a JSON tree, as before dc6329f, took ~8 KB per frame: ~10 MB here.
constexpr double kAllowedReportStageMb = 6.0;

// report_stage_mb: the bound on the report stage's own peak; none with traces, whose writing
// holds the trace window's events (bounded by run.trace_ms, not by the run's length).
void soak(const std::string& tag, const std::vector<std::string>& extra_sets,
          std::optional<double> report_stage_mb) {
    const fs::path out = dm642::testing::fresh_dir(tag);
    const std::string scenario = std::string(DM642_SOURCE_DIR) + "/traces/default/scenario.yaml";
    std::vector<std::string> args = {"run", scenario, "--set",
                                     "run.frames=" + std::to_string(kFrames)};
    for (const std::string& s : extra_sets) {
        args.push_back("--set");
        args.push_back(s);
    }
    args.push_back("--out");
    args.push_back(out.string());
    const dm642::testing::RunResult r = dm642::testing::run_dm642tb(args, tag);
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
    const nlohmann::json report =
        nlohmann::json::parse(dm642::testing::slurp((out / "report.json").string()));
    EXPECT_EQ(report["verdict"]["interrupted"], false);
    const size_t frames = report["summary"]["frames"].get<size_t>();
    EXPECT_GT(frames, 1000u) << "most of the 2000 pairs are ranged";
    const nlohmann::json& rss = report["host"]["rss_mb"];
    ASSERT_TRUE(rss["after_frame_100"].is_number()) << rss.dump();
    const double early = rss["after_frame_100"].get<double>();
    const double end = rss["end"].get<double>();
    const double allowed = kAllowedGrowthPerFrameKb * static_cast<double>(frames - 100) / 1024.0;
    std::cout << tag << ": " << frames << " frames, RSS after frame 100 " << early << " MB, end "
              << end << " MB, peak " << report["host"]["peak_rss_mb"] << " MB, allowed growth "
              << allowed << " MB\n";
    EXPECT_LE(end - early, allowed)
        << "RSS after frame 100 " << early << " MB, at the end " << end << " MB";
    // This test process runs one dm642tb (ctest runs each test alone), so the children's
    // high-water mark is that run's, report writing included.
    rusage children{};
    ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &children), 0);
    const double process_peak = static_cast<double>(children.ru_maxrss) / 1024.0;
    std::cout << tag << ": process peak " << process_peak << " MB, " << process_peak - end
              << " MB over the simulation's end\n";
    if (report_stage_mb) {
        EXPECT_LE(process_peak - end, *report_stage_mb)
            << "the reports took " << process_peak - end << " MB more than the simulation held";
    }
}

// The models, the firmware and the checkers' records alone.
TEST(Soak, TwoThousandFramesWithoutTracesKeepMemoryFlat) {
    soak("soak2000_no_trace", {"run.trace=false"}, kAllowedReportStageMb);
}

// As the README runs it: timeline.json and waves.vcd recorded too.
TEST(Soak, TwoThousandFramesWithTracesKeepMemoryFlat) {
    soak("soak2000", {}, std::nullopt);
}

}  // namespace
}  // namespace dm642
