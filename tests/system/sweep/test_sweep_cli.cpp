// `dm642tb sweep` and `sweep-merge` end to end on the default trace shortened to 2 frames, a
// 2x2 grid: two shards merged give the unsharded results byte for byte (results.csv,
// summary.md; host timings live in host.csv), a rerun resumes (finished points are not run
// again, a point whose report is missing or of another configuration is), bad arguments exit
// 2 before any point runs, and an interrupted sweep keeps what finished.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/cli_runner.h"

namespace dm642 {
namespace {

namespace fs = std::filesystem;
using dm642::testing::fresh_dir;
using dm642::testing::run_dm642tb;
using dm642::testing::RunResult;
using dm642::testing::slurp;

const std::string kScenario = std::string(DM642_SOURCE_DIR) + "/traces/default/scenario.yaml";

std::vector<std::string> sweep_args(const fs::path& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"sweep",  kScenario,
                                     "--grid", "cpu.clock_mhz=500,720",
                                     "--grid", "vp.fifo_bytes=1024,5120",
                                     "--set",  "run.frames=2",
                                     "--jobs", "2",
                                     "--out",  out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
}

size_t rows(const std::string& csv) {
    size_t n = 0;
    for (char c : csv)
        n += c == '\n';
    return n - 1;  // header
}

TEST(SweepCli, ShardsMergedEqualTheWholeSweepAndARerunResumes) {
    const fs::path whole = fresh_dir("whole");
    const RunResult r = run_dm642tb(sweep_args(whole), "whole");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string csv = slurp((whole / "results.csv").string());
    const std::string md = slurp((whole / "summary.md").string());
    ASSERT_EQ(rows(csv), 4u) << csv;
    for (const char* id : {"p0000", "p0001", "p0002", "p0003"})
        EXPECT_TRUE(fs::exists(whole / "points" / id / "report.json")) << id;
    EXPECT_NE(md.find("Design: full factorial (2 x 2), 4 points."), std::string::npos) << md;
    EXPECT_NE(md.find("## Sensitivity: frame time"), std::string::npos);
    EXPECT_NE(r.err.find("4/4 points done"), std::string::npos) << r.err;
    // The clock is the only axis that changes the kernels' cycles into time.
    const auto report = [&](const char* id) {
        return nlohmann::json::parse(slurp((whole / "points" / id / "report.json").string()));
    };
    EXPECT_GT(report("p0000")["summary"]["frame_time_ms"]["max"].get<double>(),
              report("p0002")["summary"]["frame_time_ms"]["max"].get<double>());
    EXPECT_EQ(report("p0001")["config"]["vp.fifo_bytes"], 5120);
    // Points skip the trace and the native kernel timings (the host, not the point) unless
    // the sweep names them; the summary's command shows it.
    EXPECT_EQ(report("p0000")["config"]["run.trace"], false);
    EXPECT_FALSE(fs::exists(whole / "points/p0000/timeline.json"));
    EXPECT_FALSE(fs::exists(whole / "points/p0000/waves.vcd"));
    EXPECT_EQ(report("p0000")["config"]["run.host_timing"], false);
    EXPECT_FALSE(report("p0000")["host"].contains("kernels_ms"));
    EXPECT_NE(md.find("--set run.trace=false --set run.figures=false --set "
                      "run.host_timing=false"),
              std::string::npos)
        << md;
    EXPECT_FALSE(fs::exists(whole / "points/p0000/frame_time.svg"));
    EXPECT_FALSE(fs::exists(whole / "points/p0000/fig9_final.png"));
    EXPECT_TRUE(report("p0000")["figures"]["fig9"].is_null());
    EXPECT_NE(md.find("The points wrote no traces (run.trace=false) or figures "
                      "(run.figures=false); to look inside one, run it alone: `dm642tb run " +
                      kScenario),
              std::string::npos)
        << md;

    const fs::path s1 = fresh_dir("shard1"), s2 = fresh_dir("shard2"), merged = fresh_dir("merged");
    const RunResult a = run_dm642tb(sweep_args(s1, {"--shard", "1/2"}), "shard1");
    const RunResult b = run_dm642tb(sweep_args(s2, {"--shard", "2/2"}), "shard2");
    ASSERT_EQ(a.exit_code, 0) << a.err;
    ASSERT_EQ(b.exit_code, 0) << b.err;
    EXPECT_TRUE(fs::exists(s1 / "points/p0000/report.json"));
    EXPECT_FALSE(fs::exists(s1 / "points/p0001"));
    EXPECT_TRUE(fs::exists(s2 / "points/p0001/report.json"));
    EXPECT_EQ(rows(slurp((s1 / "results.csv").string())), 2u);
    const RunResult m =
        run_dm642tb({"sweep-merge", s1.string(), s2.string(), "--out", merged.string()}, "merge");
    ASSERT_EQ(m.exit_code, 0) << m.err;
    EXPECT_EQ(slurp((merged / "results.csv").string()), csv);
    EXPECT_EQ(slurp((merged / "summary.md").string()), md);
    EXPECT_EQ(rows(slurp((merged / "host.csv").string())), 4u);

    // A missing shard: merged results say so and the exit code is 1.
    const fs::path half = fresh_dir("half");
    const RunResult h = run_dm642tb({"sweep-merge", s1.string(), "--out", half.string()}, "half");
    EXPECT_EQ(h.exit_code, 1);
    EXPECT_NE(slurp((half / "summary.md").string()).find("**INCOMPLETE**: 2 of 4 points"),
              std::string::npos);

    // Resume: nothing to run; then a lost report and a report of another configuration.
    const std::string kept = slurp((whole / "points/p0003/report.json").string());
    const RunResult again = run_dm642tb(sweep_args(whole), "again");
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_NE(again.err.find("0 to run (4 already done)"), std::string::npos) << again.err;
    EXPECT_EQ(slurp((whole / "results.csv").string()), csv);
    fs::remove(whole / "points/p0001/report.json");
    nlohmann::json edited =
        nlohmann::json::parse(slurp((whole / "points/p0002/report.json").string()));
    edited["config"]["cpu.clock_mhz"] = 600.0;
    {
        std::ofstream f(whole / "points/p0002/report.json");
        f << edited.dump();
    }
    const RunResult resumed = run_dm642tb(sweep_args(whole), "resumed");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("2 to run (2 already done)"), std::string::npos) << resumed.err;
    // Host timings differ between runs, so an unchanged report proves p0003 was not rerun.
    EXPECT_EQ(slurp((whole / "points/p0003/report.json").string()), kept);
    EXPECT_EQ(slurp((whole / "results.csv").string()), csv);
    EXPECT_EQ(slurp((whole / "summary.md").string()), md);
}

TEST(SweepCli, APointTimesTheHostKernelsAndTracesOnlyWhenTheSweepAsks) {
    const fs::path out = fresh_dir("host_timing");
    const RunResult r =
        run_dm642tb({"sweep", kScenario, "--grid", "run.host_timing=true,false", "--set",
                     "run.frames=2", "--set", "run.trace=true", "--out", out.string()},
                    "host_timing");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto point = [&](const char* id) {
        return nlohmann::json::parse(slurp((out / "points" / id / "report.json").string()));
    };
    const nlohmann::json timed = point("p0000"), untimed = point("p0001");
    ASSERT_EQ(timed["config"]["run.host_timing"], true);
    ASSERT_EQ(untimed["config"]["run.host_timing"], false);
    EXPECT_GT(timed["host"]["kernels_ms"]["match"].get<double>(), 0.0) << timed["host"].dump();
    EXPECT_GT(timed["host"]["speed"]["modelling_overhead"].get<double>(), -1.0);
    EXPECT_FALSE(untimed["host"].contains("kernels_ms")) << untimed["host"].dump();
    EXPECT_FALSE(untimed["host"]["speed"].contains("kernel_ms"));
    EXPECT_FALSE(untimed["host"]["speed"].contains("modelling_overhead"));
    // The split measured inside the run needs no native re-run.
    EXPECT_GT(untimed["host"]["speed"]["platform_in_run_ms"].get<double>(), 0.0);
    EXPECT_NE(slurp((out / "points/p0000/run.log").string()).find("Table 3, frame 0"),
              std::string::npos);
    EXPECT_EQ(slurp((out / "points/p0001/run.log").string()).find("Table 3"), std::string::npos);
    EXPECT_TRUE(fs::exists(out / "points/p0001/timeline.json"));  // asked for with --set
    // Everything but the host section is the same: the switch only measures.
    nlohmann::json a = timed, b = untimed;
    for (nlohmann::json* j : {&a, &b}) {
        j->erase("host");
        (*j)["config"].erase("run.host_timing");
    }
    EXPECT_EQ(a, b);
}

TEST(SweepCli, BadArgumentsExitTwoBeforeAnyPointRuns) {
    const fs::path out = fresh_dir("bad");
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Case> cases = {
        {{"--grid", "cpu.clock_mz=500,600"},
         "--grid: cpu.clock_mz: unknown parameter; did you mean 'cpu.clock_mhz'?"},
        {{"--grid", "l2.cache_kb=64,48"}, "--grid: l2.cache_kb: '48' is not valid"},
        {{"--grid", "cpu.clock_mhz=500", "--set", "cpu.clock_mhz=600"}, "also fixed with --set"},
        {{"--grid", "cpu.clock_mhz=500", "--set", "windw=15"}, "did you mean 'algo.window'"},
        {{"--grid", "cpu.clock_mhz=500", "--shard", "3/2"}, "--shard: 3/2: expected I/N"},
        {{"--grid", "cpu.clock_mhz=500", "--design", "lhs"},
         "--design: lhs: expected full or ofat"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> args = {"sweep", kScenario, "--out", out.string()};
        args.insert(args.end(), c.args.begin(), c.args.end());
        const RunResult r = run_dm642tb(args, "bad");
        EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(out / "points")) << c.message;
    }
    // Options before the positional: each --grid takes one value, the scenario stays itself.
    const RunResult order = run_dm642tb(
        {"sweep", "--grid", "cpu.clock_mhz=0", kScenario, "--out", out.string()}, "order");
    EXPECT_EQ(order.exit_code, 2);
    EXPECT_NE(order.err.find("--grid: cpu.clock_mhz: '0' is not valid"), std::string::npos)
        << order.err;
    const RunResult missing = run_dm642tb(
        {"sweep", "nope.yaml", "--grid", "cpu.clock_mhz=500", "--out", out.string()}, "missing");
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_NE(missing.err.find("nope.yaml"), std::string::npos) << missing.err;
    const RunResult not_sweep =
        run_dm642tb({"sweep-merge", out.string(), "--out", (out / "m").string()}, "notsweep");
    EXPECT_EQ(not_sweep.exit_code, 2);
    EXPECT_NE(not_sweep.err.find("sweep.json"), std::string::npos) << not_sweep.err;
}

pid_t spawn_dm642tb(const std::vector<std::string>& args, const fs::path& log) {
    fs::create_directories(log.parent_path());
    const pid_t pid = fork();
    if (pid == 0) {
        std::vector<char*> argv;
        const std::string binary = DM642TB_BINARY;
        argv.push_back(const_cast<char*>(binary.c_str()));
        for (const std::string& a : args)
            argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        if (!freopen(log.c_str(), "w", stderr))
            _exit(99);
        execv(binary.c_str(), argv.data());
        _exit(98);
    }
    return pid;
}

bool wait_for_file(const fs::path& path) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(100);
    while (!fs::exists(path) && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return fs::exists(path);
}

// SIGTERM while points run: no more are launched, running ones finish, the results cover the
// finished points and summary.md says it was interrupted; the same command then completes it.
TEST(SweepCli, InterruptKeepsFinishedPointsAndTheRerunCompletes) {
    const fs::path out = fresh_dir("interrupt");
    const std::vector<std::string> args = {"sweep",  kScenario, "--grid", "run.frames=1,2,3,4,5,6",
                                           "--jobs", "1",       "--out",  out.string()};
    const fs::path log = fs::path(DM642_SYSTEM_OUT) / "logs" / "interrupt.err";
    const pid_t pid = spawn_dm642tb(args, log);
    ASSERT_GE(pid, 0);
    // Signal as soon as the first point has finished (its point.json is written then).
    EXPECT_TRUE(wait_for_file(out / "points/p0000/point.json"));
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << slurp(log.string());
    const std::string err = slurp(log.string());
    const std::string csv = slurp((out / "results.csv").string());
    const size_t finished = rows(csv);
    ASSERT_GE(finished, 1u) << err;
    EXPECT_LT(finished, 6u) << "the sweep finished before the signal arrived: " << err;
    if (finished < 6) {
        EXPECT_EQ(WEXITSTATUS(status), 1) << err;
        EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
        EXPECT_NE(slurp((out / "summary.md").string()).find("**INTERRUPTED**"), std::string::npos);
    }
    const RunResult rerun = run_dm642tb(args, "interrupt_rerun");
    ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
    EXPECT_NE(rerun.err.find(std::to_string(6 - finished) + " to run"), std::string::npos)
        << rerun.err;
    EXPECT_EQ(rows(slurp((out / "results.csv").string())), 6u);
    EXPECT_EQ(slurp((out / "summary.md").string()).find("INTERRUPTED"), std::string::npos);
}

}  // namespace
}  // namespace dm642

namespace dm642 {
namespace {

// A second signal stops the running points too: their folders go (an interrupted run's report
// is not the point's result), what finished stays, and the rerun completes the sweep.
TEST(SweepCli, SecondSignalStopsRunningPointsWhichRunAgainOnResume) {
    const fs::path out = fresh_dir("interrupt2");
    const std::vector<std::string> args = {"sweep",  kScenario, "--grid", "run.frames=1,60,9,10",
                                           "--jobs", "1",       "--out",  out.string()};
    const pid_t pid = spawn_dm642tb(args, fs::path(DM642_SYSTEM_OUT) / "logs" / "interrupt2.err");
    ASSERT_GE(pid, 0);
    // p0001 (60 frames, ~0.3 s in a Release build) is running once p0000 has finished, and
    // still is at the second signal, 100 ms (twenty of the sweep's polls) later: were it done, the
    // sweep could have finished too, and the second signal would meet a process past its
    // handlers (points run forked, so they no longer pay a process start).
    EXPECT_TRUE(wait_for_file(out / "points/p0000/point.json"));
    kill(pid, SIGTERM);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    const std::string err =
        slurp((fs::path(DM642_SYSTEM_OUT) / "logs" / "interrupt2.err").string());
    ASSERT_TRUE(WIFEXITED(status)) << err;
    EXPECT_EQ(WEXITSTATUS(status), 1) << err;
    EXPECT_NE(slurp((out / "summary.md").string()).find("**INTERRUPTED**"), std::string::npos);
    // Every point folder left is a finished, uninterrupted result.
    size_t kept = 0;
    for (const auto& entry : fs::directory_iterator(out / "points")) {
        const nlohmann::json report =
            nlohmann::json::parse(slurp((entry.path() / "report.json").string()));
        EXPECT_FALSE(report["verdict"].value("interrupted", false)) << entry.path();
        ++kept;
    }
    EXPECT_GE(kept, 1u);
    EXPECT_LT(kept, 4u) << err;
    EXPECT_EQ(rows(slurp((out / "results.csv").string())), kept);
    const RunResult rerun = run_dm642tb(args, "interrupt2_rerun");
    ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
    EXPECT_NE(rerun.err.find(std::to_string(4 - kept) + " to run"), std::string::npos) << rerun.err;
    EXPECT_EQ(rows(slurp((out / "results.csv").string())), 4u);
}

}  // namespace
}  // namespace dm642
