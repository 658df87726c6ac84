// `dm642tb run` end to end on the default trace, shortened with run.frames: the binary is
// spawned once per run (SystemC elaborates once per process), its exit code, stderr and
// outputs are checked, and two runs are compared byte for byte outside the "host" section.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "tests/support/cli_runner.h"
#include "tests/support/trace_checks.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace dm642 {
namespace {

namespace fs = std::filesystem;

const std::string kDefaultScenario =
    std::string(DM642_SOURCE_DIR) + "/traces/default/scenario.yaml";

using dm642::testing::fresh_dir;
using dm642::testing::run_dm642tb;
using dm642::testing::RunResult;
using dm642::testing::slurp;

size_t count_lines(const std::string& text) {
    size_t n = 0;
    for (char c : text)
        n += c == '\n';
    return n;
}

RunResult run_default(const fs::path& out, const std::string& tag) {
    return run_dm642tb({"run", kDefaultScenario, "--set", "run.frames=4", "--out", out.string()},
                       tag);
}

TEST(RunCli, DefaultTraceExitCodeFollowsTheChecksAndTheReportHasEverySummaryKey) {
    const fs::path out = fresh_dir("default4");
    const RunResult r = run_default(out, "default4");
    ASSERT_TRUE(fs::exists(out / "report.json")) << r.err;
    const nlohmann::json report = nlohmann::json::parse(slurp((out / "report.json").string()));
    EXPECT_EQ(report["schema_version"], 1);
    const nlohmann::json& s = report["summary"];
    for (const char* key : {"frames", "frame_time_ms", "budget_ms", "budget_pass", "fifo_overruns",
                            "max_fifo_fill_bytes", "frames_dropped", "buffer_races",
                            "range_error_pct", "cpu_load", "emif_utilization"})
        EXPECT_TRUE(s.contains(key)) << key;
    for (const char* key : {"mean", "max", "p99"})
        EXPECT_TRUE(s["frame_time_ms"].contains(key)) << key;
    for (const char* key : {"wall_s", "sim_s", "sim_to_wall", "peak_rss_mb"})
        EXPECT_TRUE(report["host"].contains(key)) << key;
    EXPECT_TRUE(report["config"].is_object());
    EXPECT_TRUE(report["scenario"].is_object());
    // No distance ground truth in the default trace.
    EXPECT_TRUE(s["range_error_pct"].is_null());

    const size_t frames = s["frames"].get<size_t>();
    ASSERT_GE(frames, 1u);
    ASSERT_EQ(report["frames"].size(), frames);
    EXPECT_DOUBLE_EQ(s["budget_ms"].get<double>(), 39.0);
    for (const auto& f : report["frames"]) {
        EXPECT_FALSE(f["kernels"].empty());
        for (const auto& k : f["kernels"]) {
            EXPECT_TRUE(k.contains("name"));
            EXPECT_GT(k["cpu_cycles"].get<int64_t>(), 0);
        }
    }

    // Exit code 1 iff some check failed, and one FAIL line per failure names it.
    bool any_failed = false;
    for (const auto& c : report["checks"]) {
        if (!c["pass"].get<bool>()) {
            any_failed = true;
            for (const auto& line : c["failures"])
                EXPECT_NE(r.err.find("FAIL " + line.get<std::string>()), std::string::npos) << line;
        }
    }
    EXPECT_EQ(r.exit_code, any_failed ? 1 : 0) << r.err;
    // At the defaults the ranging takes ~63 ms on tsukuba, over the 39 ms budget.
    EXPECT_FALSE(s["budget_pass"].get<bool>());
    EXPECT_GT(s["frame_time_ms"]["max"].get<double>(), 39.0);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("FAIL budget: firmware frame 0"), std::string::npos) << r.err;
    EXPECT_EQ(report["verdict"]["exit_code"], r.exit_code);

    // frames.csv: a header and a row per published frame.
    const std::string csv = slurp((out / "frames.csv").string());
    EXPECT_EQ(csv.rfind("index,", 0), 0u);
    EXPECT_EQ(count_lines(csv), frames + 1);
    EXPECT_TRUE(fs::exists(out / "report.md"));
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(RunCli, TwoRunsGiveTheSameReportOutsideHostAndTheSameCsv) {
    const fs::path a = fresh_dir("repeat_a");
    const fs::path b = fresh_dir("repeat_b");
    const RunResult ra = run_default(a, "repeat_a");
    const RunResult rb = run_default(b, "repeat_b");
    EXPECT_EQ(ra.exit_code, rb.exit_code);
    nlohmann::json ja = nlohmann::json::parse(slurp((a / "report.json").string()));
    nlohmann::json jb = nlohmann::json::parse(slurp((b / "report.json").string()));
    ja.erase("host");
    jb.erase("host");
    EXPECT_EQ(ja.dump(), jb.dump());
    EXPECT_EQ(slurp((a / "frames.csv").string()), slurp((b / "frames.csv").string()));
    EXPECT_EQ(slurp((a / "report.md").string()), slurp((b / "report.md").string()));
    EXPECT_EQ(slurp((a / "timeline.json").string()), slurp((b / "timeline.json").string()));
    EXPECT_EQ(slurp((a / "waves.vcd").string()), slurp((b / "waves.vcd").string()));
}

TEST(RunCli, UnknownSetNameExits2WithASuggestion) {
    const fs::path out = fresh_dir("bad_set");
    const RunResult r = run_dm642tb(
        {"run", kDefaultScenario, "--set", "run.frame=3", "--out", out.string()}, "bad_set");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("did you mean"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "report.json"));
}

TEST(RunCli, MissingScenarioExits2NamingTheFile) {
    const fs::path out = fresh_dir("missing");
    const std::string missing = (out / "no_such_scenario.yaml").string();
    const RunResult r = run_dm642tb({"run", missing, "--out", out.string()}, "missing");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("no_such_scenario.yaml"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "report.json"));
}

// timeline.json and waves.vcd of a short run: what a viewer needs (every event with ph/ts/
// pid/tid, spans that nest per track, counters within the FIFO capacities of the run's
// vp.fifo_bytes, a VCD header and monotonic times), and agreement with report.json.
TEST(RunCli, TimelineAndWavesDescribeTheRun) {
    const fs::path out = fresh_dir("trace2");
    const RunResult r = run_dm642tb(
        {"run", kDefaultScenario, "--set", "run.frames=2", "--out", out.string()}, "trace2");
    ASSERT_TRUE(fs::exists(out / "report.json")) << r.err;
    ASSERT_TRUE(fs::exists(out / "timeline.json"));
    ASSERT_TRUE(fs::exists(out / "waves.vcd"));
    const nlohmann::json report = nlohmann::json::parse(slurp((out / "report.json").string()));
    const double fifo_bytes = report["config"]["vp.fifo_bytes"].get<double>();
    std::map<std::string, double> capacity;
    for (const char* port : {"VP0", "VP1"}) {
        capacity[std::string(port) + " Y"] = fifo_bytes / 2;
        capacity[std::string(port) + " Cb"] = fifo_bytes / 4;
        capacity[std::string(port) + " Cr"] = fifo_bytes / 4;
    }
    const nlohmann::json timeline = nlohmann::json::parse(slurp((out / "timeline.json").string()));
    for (const std::string& e : dm642::testing::check_timeline(timeline, capacity))
        ADD_FAILURE() << e;

    std::map<std::string, int64_t> tid_of;
    for (const auto& e : timeline["traceEvents"]) {
        if (e["ph"] == "M" && e["name"] == "thread_name")
            tid_of[e["args"]["name"].get<std::string>()] = e["tid"].get<int64_t>();
    }
    ASSERT_EQ(tid_of.count("CPU TSK ranging"), 1u);
    ASSERT_EQ(tid_of.count("frames (ranging)"), 1u);
    const int64_t task = tid_of["CPU TSK ranging"];
    const int64_t frames_tid = tid_of["frames (ranging)"];
    std::set<std::string> task_spans;
    std::vector<double> frame_ts;
    std::map<int64_t, size_t> trs;
    std::map<std::string, size_t> counters;
    double max_level = 0;
    for (const auto& e : timeline["traceEvents"]) {
        if (e["ph"] == "X" && e["tid"] == task)
            task_spans.insert(e["name"].get<std::string>());
        if (e["ph"] == "X" && e["tid"] == frames_tid)
            frame_ts.push_back(e["ts"].get<double>());
        if (e["ph"] == "X" && e["name"].get<std::string>().rfind("TR", 0) == 0)
            ++trs[e["tid"].get<int64_t>()];
        if (e["ph"] == "C") {
            ++counters[e["name"].get<std::string>()];
            max_level = std::max(max_level, e["args"]["bytes"].get<double>());
        }
    }
    // Every kernel the firmware charged shows as a span of the ranging task.
    for (const auto& k : report["frames"][0]["kernels"])
        EXPECT_EQ(task_spans.count(k["name"].get<std::string>()), 1u) << k["name"];
    // One frame span per published frame, where report.json says it started.
    ASSERT_EQ(frame_ts.size(), report["frames"].size());
    for (size_t i = 0; i < frame_ts.size(); ++i)
        EXPECT_NEAR(frame_ts[i], report["frames"][i]["start_ms"].get<double>() * 1e3, 1e-3);
    // The six capture channels each moved data and each FIFO has its counter.
    for (const char* fifo : {"VP0 Y", "VP0 Cb", "VP0 Cr", "VP1 Y", "VP1 Cb", "VP1 Cr"}) {
        EXPECT_GT(counters[std::string(fifo) + " fill"], 0u) << fifo;
        bool track = false;
        for (const auto& [name, tid] : tid_of) {
            if (name.find(std::string("(") + fifo + ")") != std::string::npos)
                track = trs[tid] > 0;
        }
        EXPECT_TRUE(track) << fifo;
    }
    // The counters sample each FIFO's peak before every TR drains it.
    EXPECT_EQ(max_level, report["summary"]["max_fifo_fill_bytes"].get<double>());

    const dm642::testing::VcdSummary vcd =
        dm642::testing::check_vcd(slurp((out / "waves.vcd").string()));
    for (const std::string& e : vcd.errors)
        ADD_FAILURE() << e;
    std::map<std::string, std::string> id;
    for (const auto& [i, name] : vcd.names)
        id[name] = i;
    for (const char* name :
         {"dm642.irq.EDMA_INT", "dm642.irq.TINT0", "dm642.cpu.ifr", "dm642.cpu.ranging",
          "dm642.cpu.edma_isr", "dm642.vp0.Y_fill", "dm642.vp1.Cr_fill"}) {
        ASSERT_EQ(id.count(name), 1u) << name;
        EXPECT_GT(vcd.changes.count(id[name]) ? vcd.changes.at(id[name]) : 0u, 0u) << name;
    }
    EXPECT_EQ(static_cast<double>(vcd.last_time),
              std::round(timeline["otherData"]["end_us"].get<double>() * 1e6));
}

// GTKWave's own reader: vcd2fst parses waves.vcd, fst2vcd writes it back; the times and every
// variable's final value must survive. Skipped where gtkwave is not installed.
TEST(RunCli, WavesReadBackThroughGtkwavesConverter) {
    if (std::system("command -v vcd2fst >/dev/null 2>&1 && command -v fst2vcd >/dev/null 2>&1") !=
        0)
        GTEST_SKIP() << "vcd2fst / fst2vcd (Debian package gtkwave) not installed";
    const fs::path out = fresh_dir("trace_gtkwave");
    const RunResult r = run_dm642tb(
        {"run", kDefaultScenario, "--set", "run.frames=1", "--out", out.string()}, "trace_gtkwave");
    ASSERT_TRUE(fs::exists(out / "waves.vcd")) << r.err;
    const std::string vcd = (out / "waves.vcd").string();
    const std::string fst = (out / "waves.fst").string();
    const std::string back = (out / "back.vcd").string();
    ASSERT_EQ(std::system(("vcd2fst " + dm642::testing::shell_quote(vcd) + " " +
                           dm642::testing::shell_quote(fst) + " >/dev/null 2>&1")
                              .c_str()),
              0);
    ASSERT_EQ(std::system(("fst2vcd " + dm642::testing::shell_quote(fst) + " >" +
                           dm642::testing::shell_quote(back) + " 2>/dev/null")
                              .c_str()),
              0);
    const dm642::testing::VcdSummary ours = dm642::testing::check_vcd(slurp(vcd));
    const dm642::testing::VcdSummary theirs = dm642::testing::check_vcd(slurp(back));
    ASSERT_TRUE(ours.errors.empty());
    for (const std::string& e : theirs.errors)
        ADD_FAILURE() << e;
    EXPECT_EQ(theirs.times, ours.times);
    EXPECT_EQ(theirs.last_time, ours.last_time);
    auto by_name = [](const dm642::testing::VcdSummary& v) {
        std::map<std::string, std::string> m;
        for (const auto& [id, name] : v.names) {
            std::string value = v.last.count(id) ? v.last.at(id) : "";
            value.erase(0, std::min(value.find_first_not_of('0'), value.size() - 1));
            m[name] = value;
        }
        return m;
    };
    EXPECT_EQ(by_name(theirs), by_name(ours));
}

TEST(RunCli, TraceOffWritesNeitherFileAndRemovesAnEarlierRunsFiles) {
    const fs::path out = fresh_dir("trace_off");
    for (const char* name : {"timeline.json", "waves.vcd"})
        std::ofstream(out / name) << "from an earlier run\n";
    const RunResult r = run_dm642tb({"run", kDefaultScenario, "--set", "run.frames=1", "--set",
                                     "run.trace=false", "--out", out.string()},
                                    "trace_off");
    ASSERT_TRUE(fs::exists(out / "report.json")) << r.err;
    EXPECT_FALSE(fs::exists(out / "timeline.json"));
    EXPECT_FALSE(fs::exists(out / "waves.vcd"));
}

// run.fidelity=field against the burst-level run on traces/simple: the same pixels reach the
// buffers, so every ranged frame finds the same features, points and distance; the frame times
// differ by the line-fill estimate (+0.7% measured, docs/performance.md), and the field level
// needs several times fewer delta cycles (8x measured; a count, not a time).
TEST(RunCli, FieldFidelityRangesTheSameFramesAsBurstWithFrameTimesWithinOnePointFivePercent) {
    const std::string scenario = std::string(DM642_SOURCE_DIR) + "/traces/simple/scenario.yaml";
    nlohmann::json report[2];
    int exit_code[2] = {0, 0};
    const char* levels[2] = {"burst", "field"};
    for (int i = 0; i < 2; ++i) {
        const fs::path out = fresh_dir(std::string("fidelity_") + levels[i]);
        const RunResult r =
            run_dm642tb({"run", scenario, "--set", "run.frames=4", "--set", "run.trace=false",
                         "--set", std::string("run.fidelity=") + levels[i], "--out", out.string()},
                        std::string("fidelity_") + levels[i]);
        ASSERT_TRUE(fs::exists(out / "report.json")) << r.err;
        exit_code[i] = r.exit_code;
        report[i] = nlohmann::json::parse(slurp((out / "report.json").string()));
    }
    const nlohmann::json& burst = report[0];
    const nlohmann::json& field = report[1];
    EXPECT_EQ(exit_code[0], exit_code[1]);
    ASSERT_EQ(burst["frames"].size(), field["frames"].size());
    ASSERT_GE(burst["frames"].size(), 2u);
    for (size_t k = 0; k < burst["frames"].size(); ++k) {
        const nlohmann::json& b = burst["frames"][k];
        const nlohmann::json& f = field["frames"][k];
        EXPECT_EQ(b["field"], f["field"]) << k;
        EXPECT_EQ(b["features"], f["features"]) << k;
        EXPECT_EQ(b["valid_points"], f["valid_points"]) << k;
        EXPECT_EQ(b["distance_cm"], f["distance_cm"]) << k;
        const double ratio = f["ranging_ms"].get<double>() / b["ranging_ms"].get<double>();
        EXPECT_NEAR(ratio, 1.0, 0.015) << k;
    }
    ASSERT_EQ(burst["checks"].size(), field["checks"].size());
    for (size_t c = 0; c < burst["checks"].size(); ++c) {
        const nlohmann::json& b = burst["checks"][c];
        const nlohmann::json& f = field["checks"][c];
        ASSERT_EQ(b["name"], f["name"]);
        EXPECT_TRUE(b["evaluated"].get<bool>());
        if (f["name"] == "fifo_overruns") {
            EXPECT_FALSE(f["evaluated"].get<bool>());
            continue;
        }
        EXPECT_TRUE(f["evaluated"].get<bool>()) << f["name"];
        EXPECT_EQ(b["pass"], f["pass"]) << f["name"];
    }
    EXPECT_TRUE(burst["summary"]["max_fifo_fill_bytes"].is_number());
    EXPECT_TRUE(field["summary"]["max_fifo_fill_bytes"].is_null());
    EXPECT_LT(4 * field["host"]["speed"]["delta_cycles"].get<uint64_t>(),
              burst["host"]["speed"]["delta_cycles"].get<uint64_t>());
}

// traces/default overwrites buffers in use from its eighth frame on (63 ms ranging against
// a ring of three fields). At field level a field is written in one transfer at its end, after
// the task may have released the buffer: the probe still counts the race, because the
// field's bytes reached the buffer from its first line on.
TEST(RunCli, FieldFidelityStillFindsTheBufferRacesOfTheDefaultTrace) {
    for (const char* level : {"burst", "field"}) {
        const fs::path out = fresh_dir(std::string("races_") + level);
        const RunResult r = run_dm642tb(
            {"run", kDefaultScenario, "--set", "run.frames=12", "--set", "run.trace=false", "--set",
             std::string("run.fidelity=") + level, "--out", out.string()},
            std::string("races_") + level);
        ASSERT_TRUE(fs::exists(out / "report.json")) << r.err;
        const nlohmann::json report = nlohmann::json::parse(slurp((out / "report.json").string()));
        EXPECT_GT(report["summary"]["buffer_races"].get<uint64_t>(), 0u) << level;
    }
}

TEST(RunCli, FieldFidelityRefusesFaultsThatActOnFifoAndEdmaTiming) {
    const fs::path out = fresh_dir("fidelity_faults");
    const RunResult r =
        run_dm642tb({"run", std::string(DM642_SOURCE_DIR) + "/traces/starved/scenario.yaml",
                     "--set", "run.fidelity=field", "--out", out.string()},
                    "fidelity_faults");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("edma_starved"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("run.fidelity=field"), std::string::npos) << r.err;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_FALSE(fs::exists(out / "report.json"));
}

}  // namespace
}  // namespace dm642
