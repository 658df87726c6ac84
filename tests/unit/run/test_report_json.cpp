// report.json written a frame at a time (tb/run/report.h write_report_json): the same bytes as
// dumping the whole tree, whatever the number of frames, and the frames' own keys and strings
// cannot be mistaken for the list's place.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tb/run/checks.h"
#include "tb/run/report.h"

namespace dm642 {
namespace {

namespace fs = std::filesystem;

RunObservations observed(size_t frames) {
    RunObservations obs;
    obs.budget_ms = 39.0;
    for (size_t i = 0; i < frames; ++i) {
        FrameResult f;
        f.index = i;
        f.field = {2 * i, 2 * i + 1};
        f.capture_time = {sc_core::sc_time(static_cast<double>(i) * 40.0, sc_core::SC_MS),
                          sc_core::sc_time(static_cast<double>(i) * 40.0 + 0.5, sc_core::SC_MS)};
        f.ranging_ms = 30.0 + static_cast<double>(i);
        f.kernels = {{"gaussian", 100, 7, 0, 0}, {"match_left", 9000, 31, 0, 0}};
        f.features = 1000 + static_cast<int64_t>(i);
        f.has_distance = i % 2 == 0;
        f.distance_mm = 1234.5;
        obs.frames.push_back(f);
        obs.truth_cm.push_back(i == 1 ? std::optional<double>() : std::optional<double>(120.0));
    }
    return obs;
}

std::string written(const nlohmann::json& report, const ReportFrames& frames) {
    const fs::path path =
        fs::temp_directory_path() / ("dm642_report_json_" + std::to_string(::getpid()) + ".json");
    write_report_json(path.string(), report, frames);
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    fs::remove(path);
    return text.str();
}

std::string whole_tree(nlohmann::json report, const ReportFrames& frames) {
    report["frames"] = nlohmann::json::array();
    for (size_t i = 0; i < frames.size(); ++i)
        report["frames"].push_back(frames.at(i));
    return report.dump(2) + "\n";
}

TEST(ReportJson, FrameAtATimeEqualsTheWholeTreeDumped) {
    for (const size_t n : {0u, 1u, 3u}) {
        const RunObservations obs = observed(n);
        const std::vector<CheckResult> checks = run_checks(obs);
        nlohmann::json report =
            make_report_json(obs, checks, RunSummaryInputs{}, {{"cpu.clock_mhz", 600.0}},
                             {{"name", "unit"}, {"frames", {{"count", n}}}}, HostStats{}, 1, 1);
        report["faults"] = nlohmann::json::array();
        report["figures"] = {{"plots_note", nullptr}};
        EXPECT_FALSE(report.contains("frames"));
        const ReportFrames frames(obs);
        ASSERT_EQ(frames.size(), n);
        EXPECT_EQ(written(report, frames), whole_tree(report, frames)) << n << " frames";
    }
}

TEST(ReportJson, TheMarkerInsideAStringOrANestedFramesKeyIsLeftAlone) {
    const RunObservations obs = observed(2);
    nlohmann::json report = make_report_json(
        obs, run_checks(obs), RunSummaryInputs{}, {},
        {{"name", "@@dm642tb-report-frames@@"}, {"frames", "@@dm642tb-report-frames@@"}},
        HostStats{}, 1, 1);
    const ReportFrames frames(obs);
    const std::string text = written(report, frames);
    EXPECT_EQ(text, whole_tree(report, frames));
    EXPECT_EQ(nlohmann::json::parse(text)["frames"].size(), 2u);
}

}  // namespace
}  // namespace dm642
