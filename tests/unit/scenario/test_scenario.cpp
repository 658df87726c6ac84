// The scenario loader (tb/scenario/scenario.h): the shipped traces load, every malformed file
// of the corpus fails with its own one-line message, config precedence, traffic CSV parsing
// and path resolution.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "kernels/errors.h"
#include "tb/scenario/scenario.h"

namespace dm642 {
namespace {

const std::string kSource = DM642_SOURCE_DIR;
const std::string kData = DM642_TEST_DATA;

std::string error_of(const std::string& path) {
    try {
        load_scenario(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(ShippedTraces, DefaultIsThePapersComplexScene) {
    const Scenario s = load_scenario(kSource + "/traces/default/scenario.yaml");
    EXPECT_EQ(s.name, "default");
    ASSERT_EQ(s.frames.kind, ScenarioFrames::Kind::kImages);
    EXPECT_GE(s.frames.count, 25u);
    EXPECT_EQ(s.frames.pair_for_frame(24).size, cv::Size(384, 288));
    EXPECT_NE(s.timing.camera[0].phase_us, s.timing.camera[1].phase_us);
    ASSERT_TRUE(s.expect.budget_ms);
    EXPECT_DOUBLE_EQ(*s.expect.budget_ms, 39);
    EXPECT_TRUE(s.ground_truth.has_disparity());
    const Config c = make_run_config(s, {});
    EXPECT_EQ(c.get_int("algo.window"), 15);
    EXPECT_EQ(c.get_int("algo.min_disparity"), 0);
    EXPECT_EQ(c.get_int("algo.max_disparity"), 48);
    EXPECT_TRUE(c.get_bool("vp.scale_half"));
    EXPECT_DOUBLE_EQ(c.get_double("budget.frame_ms"), 39);
    EXPECT_EQ(s.expect.exit_code, 0);
}

TEST(ShippedTraces, SimpleHasTable2GroundTruthAndCalibration) {
    const Scenario s = load_scenario(kSource + "/traces/simple/scenario.yaml");
    EXPECT_EQ(s.frames.count, 10u);
    const std::vector<double> expected = {120, 107, 91, 90, 82, 81, 75, 73, 67, 64};
    EXPECT_EQ(s.ground_truth.distance_cm, expected);
    ASSERT_TRUE(s.calibration);
    EXPECT_DOUBLE_EQ(s.calibration->baseline_mm(), 60);
    EXPECT_EQ(s.calibration->image_size, cv::Size(360, 288));
    const Config c = make_run_config(s, {});  // calibration fits the captured geometry
    // A capture geometry the calibration was not made for is refused.
    EXPECT_THROW(make_run_config(s, {"vp.scale_half=false"}), InputError);
    ASSERT_TRUE(s.expect.accuracy_pct);
    EXPECT_GE(c.get_int("algo.max_disparity"), 65);  // Table 2's 125 px / 2 at 64 cm
}

TEST(ShippedTraces, OverloadExpectsAFailedRun) {
    const Scenario s = load_scenario(kSource + "/traces/overload/scenario.yaml");
    EXPECT_EQ(s.expect.exit_code, 1);
    EXPECT_EQ(s.expect.max_overruns, 0u);
    EXPECT_EQ(s.traffic.priority, 0);  // urgent: above the capture EDMA
    ASSERT_FALSE(s.traffic.requests.empty());
    uint64_t bytes = 0;
    for (const TrafficRequest& r : s.traffic.requests)
        bytes += r.bytes;
    EXPECT_GE(bytes, 20u << 20);
    const Config c = make_run_config(s, {});              // addresses fit the SDRAM
    EXPECT_DOUBLE_EQ(c.get_double("emif.clock_mhz"), 5);  // where the burst starves the EDMA
}

struct BadCase {
    const char* file;
    const char* fragment;
};

const BadCase kBadCases[] = {
#include "bad_cases.inc"
};

TEST(BadScenarios, EachFailsWithItsMessage) {
    ASSERT_GE(std::size(kBadCases), 25u);
    for (const BadCase& c : kBadCases) {
        const std::string path = kData + "/scenarios/bad/" + c.file;
        std::string message;
        try {
            load_scenario(path);
            message = "(no error)";
        } catch (const InputError& e) {
            message = e.what();
        } catch (const std::exception& e) {
            message = std::string("(not an InputError) ") + e.what();
        }
        // DM642_PRINT_MESSAGES=1 lists them, for docs/scenario-format.md.
        if (std::getenv("DM642_PRINT_MESSAGES"))
            std::cout << message << "\n";
        EXPECT_NE(message.find(c.fragment), std::string::npos)
            << c.file << ": got: " << message << "\nexpected fragment: " << c.fragment;
        // One line that names the file it is about (the scenario, or a file it names).
        EXPECT_EQ(message.find('\n'), std::string::npos) << c.file << ": " << message;
        EXPECT_EQ(message.rfind(kData + "/scenarios/bad/", 0), 0u) << c.file << ": " << message;
    }
}

TEST(BadScenarios, ErrorsNameLineAndColumn) {
    const std::string m = error_of(kData + "/scenarios/bad/fault_port.yaml");
    EXPECT_NE(m.find("fault_port.yaml:7:30:"), std::string::npos) << m;
    const std::string u = error_of(kData + "/scenarios/bad/unknown_top.yaml");
    EXPECT_NE(u.find("unknown_top.yaml:6:1: expects"), std::string::npos) << u;
    // A CSV error keeps its own line and is located where the scenario names the file.
    const std::string t = error_of(kData + "/scenarios/bad/traffic_bad_line.yaml");
    EXPECT_NE(t.find("traffic_bad_line.yaml:6:17: traffic.file: "), std::string::npos) << t;
    EXPECT_NE(t.find("traffic_bad.csv:4: dir:"), std::string::npos) << t;
    const std::string i = error_of(kData + "/scenarios/bad/pair_not_image.yaml");
    EXPECT_NE(i.find("README.md: cannot decode"), std::string::npos) << i;
}

TEST(BadScenarios, MissingScenarioFile) {
    const std::string m = error_of(kData + "/scenarios/bad/does_not_exist.yaml");
    EXPECT_NE(m.find("does_not_exist.yaml"), std::string::npos) << m;
}

TEST(RunConfig, DefaultsThenScenarioThenSet) {
    const Scenario s = load_scenario(kData + "/scenarios/good/relative.yaml");
    const Config plain;
    const Config c = make_run_config(s, {});
    EXPECT_EQ(c.get_int("algo.window"), 11);                      // scenario platform
    EXPECT_EQ(c.get_string("edma.vp_priority"), "high");          // scenario platform, dotted
    EXPECT_DOUBLE_EQ(c.get_double("budget.frame_ms"), 20);        // expect.budget_ms
    EXPECT_DOUBLE_EQ(c.get_double("camera.left_phase_us"), 100);  // timing
    EXPECT_DOUBLE_EQ(c.get_double("camera.right_phase_us"), 2000);
    EXPECT_EQ(c.get_int("camera.jitter_seed"), 7);
    EXPECT_EQ(c.get_int("algo.max_disparity"), plain.get_int("algo.max_disparity"));  // default
    const Config d = make_run_config(
        s, {"algo.window=13", "budget.frame_ms=30", "camera.left_phase_us=5", "algo.window=9"});
    EXPECT_EQ(d.get_int("algo.window"), 9);  // the last --set wins
    EXPECT_DOUBLE_EQ(d.get_double("budget.frame_ms"), 30);
    EXPECT_DOUBLE_EQ(d.get_double("camera.left_phase_us"), 5);
    EXPECT_EQ(d.get_string("edma.vp_priority"), "high");
    try {
        make_run_config(s, {"algo.windw=3"});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("did you mean 'algo.window'"), std::string::npos)
            << e.what();
    }
}

TEST(RunConfig, PlatformOverridesTimingAndBudget) {
    // platform comes after timing and expect.budget_ms, so a platform value wins over them.
    Scenario s = load_scenario(kData + "/scenarios/good/relative.yaml");
    s.platform = YAML::Load("{budget: {frame_ms: 25}, camera.left_phase_us: 7}");
    const Config c = make_run_config(s, {});
    EXPECT_DOUBLE_EQ(c.get_double("budget.frame_ms"), 25);
    EXPECT_DOUBLE_EQ(c.get_double("camera.left_phase_us"), 7);
}

TEST(RunConfig, CameraTimingPerCamera) {
    const Scenario s = load_scenario(kData + "/scenarios/good/relative.yaml");
    const Config c = make_run_config(s, {});
    const CameraTiming left = scenario_camera_timing(s, c, 0);
    const CameraTiming right = scenario_camera_timing(s, c, 1);
    EXPECT_EQ(left.phase_cycles, 2700u);    // 100 us at 27 MHz
    EXPECT_EQ(right.phase_cycles, 54000u);  // 2000 us
    EXPECT_EQ(left.jitter_cycles, 135u);    // 5 us
    EXPECT_EQ(right.jitter_cycles, 405u);   // 15 us
    EXPECT_EQ(left.frames, 5u);
    EXPECT_EQ(right.dropped_frames, (std::set<uint64_t>{1, 3}));
    EXPECT_EQ(left.dropped_frames, (std::set<uint64_t>{4}));  // the frame_drop fault
    const Config shorter = make_run_config(s, {"run.frames=2", "camera.jitter_us=1"});
    EXPECT_EQ(scenario_camera_timing(s, shorter, 0).frames, 2u);
    EXPECT_EQ(scenario_camera_timing(s, shorter, 1).jitter_cycles, 27u);  // --set: both
    // A longer run cycles through the 5 frames (the soak runs 2,000 frames of a 25-frame trace).
    const Config longer = make_run_config(s, {"run.frames=12"});
    EXPECT_EQ(scenario_camera_timing(s, longer, 0).frames, 12u);
}

TEST(RelativePaths, ResolveAgainstTheScenarioFolderNotTheWorkingDirectory) {
    char cwd[4096];
    ASSERT_NE(getcwd(cwd, sizeof cwd), nullptr);
    ASSERT_EQ(chdir("/"), 0);
    Scenario s;
    std::string error;
    try {
        s = load_scenario(kData + "/scenarios/good/relative.yaml");
    } catch (const std::exception& e) {
        error = e.what();
    }
    ASSERT_EQ(chdir(cwd), 0);
    ASSERT_EQ(error, "");
    EXPECT_EQ(s.dir, kData + "/scenarios/good");
    ASSERT_EQ(s.frames.pairs.size(), 2u);
    EXPECT_EQ(s.frames.pairs[0].left, kData + "/middlebury2001/venus/imL.png");
    EXPECT_EQ(s.frames.pair_for_frame(3).left, kData + "/middlebury2001/venus/imR.png");
    EXPECT_EQ(s.calibration_file, kData + "/calib/middlebury_minimal.txt");
    EXPECT_EQ(s.traffic.file, kData + "/scenarios/good/traffic.csv");
    EXPECT_EQ(s.faults.size(), 6u);
    EXPECT_DOUBLE_EQ(s.ground_truth.distance_for_frame(3), 200);
}

TEST(ScenarioJson, DumpsWhatWasLoaded) {
    const Scenario s = load_scenario(kData + "/scenarios/good/relative.yaml");
    const nlohmann::json j = scenario_to_json(s);
    EXPECT_EQ(j["name"], "relative-paths");
    EXPECT_EQ(j["frames"]["count"], 5);
    EXPECT_EQ(j["faults"].size(), 6u);
    EXPECT_EQ(j["faults"][0]["type"], "fifo_stall");
    EXPECT_EQ(j["platform"]["algo.window"], 11);
    EXPECT_EQ(j["traffic"]["priority"], "high");
    EXPECT_EQ(j["traffic"]["requests"], 3);
    EXPECT_EQ(j["expect"]["exit_code"], 1);
    EXPECT_EQ(j["timing"]["cameras"][1]["dropped_frames"], nlohmann::json::array({1, 3}));
}

// ----- traffic CSV

TEST(TrafficCsv, ParsesGoodLines) {
    const auto r = parse_traffic_csv(
        "# comment\n\ntime_us,bytes,dir,offset\n0,128,read\n 10.5 , 4096 ,write,0x1000\n"
        "10.5,64,read,4096\n",
        "t.csv");
    ASSERT_EQ(r.size(), 3u);
    EXPECT_EQ(r[0].time, sc_core::SC_ZERO_TIME);
    EXPECT_TRUE(r[0].is_read);
    EXPECT_EQ(r[1].time, sc_core::sc_time(10.5, sc_core::SC_US));
    EXPECT_EQ(r[1].bytes, 4096u);
    EXPECT_FALSE(r[1].is_read);
    EXPECT_EQ(r[1].offset, 0x1000u);
    EXPECT_EQ(r[2].offset, 4096u);
}

TEST(TrafficCsv, BadLinesNameTheLine) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"0,64,read\n-1,64,read\n", "t.csv:2: time_us: expected a time"},
        {"0,64,read\nabc,64,read\n", "t.csv:2: time_us"},
        {"5,64,read\n4,64,read\n", "t.csv:2: time_us: times must not decrease"},
        {"#\n0,0,read\n", "t.csv:2: bytes: expected an integer in [1, 4294967295], got '0'"},
        {"0,4294967296,read\n", "t.csv:1: bytes"},
        {"0,-5,read\n", "t.csv:1: bytes"},
        {"0,64,rd\n", "t.csv:1: dir: expected read or write, got 'rd'"},
        {"0,64\n", "t.csv:1: expected 3 or 4 columns"},
        {"0,64,read,1,2\n", "t.csv:1: expected 3 or 4 columns"},
        {"0,64,read,zz\n", "t.csv:1: offset"},
        {"0,64,read,\n", "t.csv:1: offset"},
        {"time_us,size,dir\n", "t.csv:1: header"},
        {"# only comments\n", "t.csv: no traffic requests"},
    };
    for (const auto& [text, fragment] : cases) {
        std::string message = "(no error)";
        try {
            parse_traffic_csv(text, "t.csv");
        } catch (const InputError& e) {
            message = e.what();
        }
        EXPECT_NE(message.find(fragment), std::string::npos)
            << "input: " << text << "got: " << message;
    }
}

TEST(TrafficCsv, BeyondSdramIsRefusedByTheRunConfig) {
    Scenario s = load_scenario(kData + "/scenarios/good/relative.yaml");
    s.traffic.requests.back().offset = 31u << 20;
    s.traffic.requests.back().bytes = 2u << 20;
    EXPECT_THROW(make_run_config(s, {}), InputError);
    EXPECT_NO_THROW(make_run_config(s, {"sdram.size_mb=64"}));
}

}  // namespace
}  // namespace dm642
