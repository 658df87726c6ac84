// `dm642tb run` with injected faults and with raw BT.656 captures. The faulted scenario
// (tests/data/scenarios/run/faults.yaml) holds every fault type on 6 frames of the default
// scene: the run must exit 1, print FAIL lines that name the component and the time, and
// report each fault with what was detected. traces/bt656 replays captures made by our own
// encoder: the run must range exactly as the pictures they were encoded from.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_runner.h"

namespace dm642 {
namespace {

namespace fs = std::filesystem;
using dm642::testing::fresh_dir;
using dm642::testing::run_dm642tb;
using dm642::testing::RunResult;
using dm642::testing::slurp;

const std::string kSource = DM642_SOURCE_DIR;

bool has(const std::string& text, const std::string& what) {
    return text.find(what) != std::string::npos;
}

TEST(RunFaults, EveryFaultIsReportedWithComponentAndTimeAndTheRunFails) {
    const fs::path out = fresh_dir("faults");
    const RunResult r = run_dm642tb(
        {"run", kSource + "/tests/data/scenarios/run/faults.yaml", "--out", out.string()},
        "faults");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    // The stall of VP0 at 90 ms: its Y FIFO (2560 B) is full 0.45 ms in.
    EXPECT_TRUE(has(r.err, "FAIL fifo_overruns: VP0 Y FIFO overran at 90.4")) << r.err;
    EXPECT_TRUE(has(r.err, "FAIL video_input: VP0 sync error at camera 0 frame 3 line 100, "))
        << r.err;
    ASSERT_TRUE(fs::exists(out / "report.json")) << r.err;
    const nlohmann::json report = nlohmann::json::parse(slurp((out / "report.json").string()));
    const nlohmann::json& injected = report["faults"]["injected"];
    ASSERT_EQ(injected.size(), 8u);
    auto detected = [&](size_t i) {
        std::string all;
        for (const auto& d : injected[i]["detected"])
            all += d.get<std::string>() + "\n";
        return all;
    };
    for (size_t i = 0; i < injected.size(); ++i) {
        EXPECT_TRUE(injected[i]["injected"]["applied"].get<bool>()) << i;
        EXPECT_TRUE(has(injected[i]["where"].get<std::string>(), "faults.yaml:")) << i;
    }
    EXPECT_TRUE(has(detected(0), "VP0 Y FIFO overran 90.4")) << detected(0);
    EXPECT_GT(injected[0]["injected"]["edma_events_held"].get<int>(), 0);
    EXPECT_TRUE(has(detected(1), "VP0 sync error at camera 0 frame 3 line 100")) << detected(1);
    EXPECT_TRUE(has(detected(1), "with 287 of 288 lines")) << detected(1);
    EXPECT_TRUE(has(detected(2), "camera 1 lost sync 140.0")) << detected(2);
    EXPECT_TRUE(has(detected(3), "VP0 got no camera 0 frame 4 (160.000..200.000 ms"))
        << detected(3);
    // Urgent copies at 100..104 ms: VP1 is capturing (VP0 is between its fields).
    EXPECT_TRUE(has(detected(4), "VP1 Y FIFO overran 100.")) << detected(4);
    EXPECT_GT(injected[4]["injected"]["max_capture_wait_us"].get<double>(), 1000.0);
    EXPECT_TRUE(has(detected(5), "VP0 Y FIFO overran 210.")) << detected(5);
    EXPECT_EQ(injected[6]["injected"]["bits_flipped"].get<int>(), 200 * 6);
    // The ranging firmware moves no data with the EDMA, so a lower capture queue alone has no
    // competitor: the run says so rather than inventing an effect.
    EXPECT_EQ(injected[7]["injected"]["param_entries_retargeted"].get<int>(), 24);
    EXPECT_FALSE(has(detected(7), "overran")) << detected(7);

    bool video_failed = false;
    for (const auto& c : report["checks"])
        video_failed |= c["name"] == "video_input" && !c["pass"].get<bool>();
    EXPECT_TRUE(video_failed);
}

TEST(RunFaults, TwoFaultedRunsGiveTheSameFaultsSectionAndFrames) {
    const std::string scenario = kSource + "/tests/data/scenarios/run/faults.yaml";
    const fs::path a = fresh_dir("faults_a");
    const fs::path b = fresh_dir("faults_b");
    run_dm642tb({"run", scenario, "--set", "run.frames=4", "--out", a.string()}, "faults_a");
    run_dm642tb({"run", scenario, "--set", "run.frames=4", "--out", b.string()}, "faults_b");
    ASSERT_TRUE(fs::exists(a / "report.json"));
    ASSERT_TRUE(fs::exists(b / "report.json"));
    const nlohmann::json ja = nlohmann::json::parse(slurp((a / "report.json").string()));
    const nlohmann::json jb = nlohmann::json::parse(slurp((b / "report.json").string()));
    EXPECT_FALSE(ja["faults"]["incidents"].empty());
    EXPECT_EQ(ja["faults"], jb["faults"]);
    EXPECT_EQ(ja["checks"], jb["checks"]);
    EXPECT_EQ(slurp((a / "frames.csv").string()), slurp((b / "frames.csv").string()));
}

TEST(RunFaults, RawBt656CapturesRangeExactlyAsThePicturesTheyWereEncodedFrom) {
    const fs::path raw = fresh_dir("bt656_raw");
    const fs::path pic = fresh_dir("bt656_pictures");
    const RunResult rr = run_dm642tb(
        {"run", kSource + "/traces/bt656/scenario.yaml", "--out", raw.string()}, "bt656_raw");
    const RunResult rp = run_dm642tb(
        {"run", kSource + "/tests/data/scenarios/run/bt656_pictures.yaml", "--out", pic.string()},
        "bt656_pictures");
    ASSERT_TRUE(fs::exists(raw / "report.json")) << rr.err;
    ASSERT_TRUE(fs::exists(pic / "report.json")) << rp.err;
    const nlohmann::json report = nlohmann::json::parse(slurp((raw / "report.json").string()));
    EXPECT_EQ(report["scenario"]["frames"]["kind"], "bt656");
    EXPECT_EQ(rr.exit_code, report["verdict"]["exit_code"].get<int>());
    EXPECT_GE(report["summary"]["frames"].get<int>(), 1);
    for (const auto& c : report["checks"]) {
        if (c["name"] == "video_input" || c["name"] == "fifo_overruns") {
            EXPECT_TRUE(c["pass"].get<bool>()) << c.dump();
        }
    }
    EXPECT_TRUE(report["faults"]["injected"].empty());
    const std::string csv = slurp((raw / "frames.csv").string());
    EXPECT_GT(csv.size(), 100u);
    EXPECT_EQ(csv, slurp((pic / "frames.csv").string()));
}

}  // namespace
}  // namespace dm642
