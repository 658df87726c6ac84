// SIGINT / SIGTERM during `dm642tb run` (docs/reliability.md): the run stops simulating, writes
// complete reports of the frames that finished, marks them interrupted and exits 1 (a check
// failed: the run is not complete). The signal is sent once the progress line shows the
// simulation is under way, so the test does not depend on how fast the machine is.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "tests/support/cli_runner.h"

namespace dm642 {
namespace {

namespace fs = std::filesystem;
using dm642::testing::fresh_dir;
using dm642::testing::slurp;

constexpr int kFrames = 400;  // far more than can finish before the signal arrives

struct Interrupted {
    int exit_code = -1;
    std::string err;
};

// Starts `dm642tb run` on the default trace, waits for its first progress line, sends `sig`.
Interrupted run_and_signal(const fs::path& out, int sig) {
    const fs::path err_path = out / "stderr.txt";
    const pid_t pid = ::fork();
    if (pid == 0) {
        const std::string scenario =
            std::string(DM642_SOURCE_DIR) + "/traces/default/scenario.yaml";
        const std::string frames = "run.frames=" + std::to_string(kFrames);
        const std::string result = (out / "result").string();
        std::freopen(err_path.c_str(), "w", stderr);
        std::freopen("/dev/null", "w", stdout);
        ::execl(DM642TB_BINARY, DM642TB_BINARY, "run", scenario.c_str(), "--set", frames.c_str(),
                "--out", result.c_str(), static_cast<char*>(nullptr));
        std::_Exit(127);
    }
    Interrupted r;
    if (pid < 0)
        return r;
    // Bounded by ctest's timeout; the loop ends as soon as the run reports progress.
    for (;;) {
        int status = 0;
        if (::waitpid(pid, &status, WNOHANG) == pid) {
            r.err = slurp(err_path.string());
            return r;  // finished (or failed) before the signal: the test reports it
        }
        if (slurp(err_path.string()).find("dm642tb: run: ") != std::string::npos)
            break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = slurp(err_path.string());
    return r;
}

void expect_complete_interrupted_reports(const fs::path& dir, const Interrupted& r,
                                         const std::string& signal_name) {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    ASSERT_TRUE(fs::exists(dir / "report.json")) << r.err;
    const nlohmann::json report = nlohmann::json::parse(slurp((dir / "report.json").string()));
    EXPECT_EQ(report["verdict"]["interrupted"], true);
    EXPECT_EQ(report["verdict"]["signal"], signal_name);
    EXPECT_EQ(report["verdict"]["exit_code"], 1);
    const size_t frames = report["summary"]["frames"].get<size_t>();
    EXPECT_GE(frames, 1u) << "the progress line came after at least one ranged frame";
    EXPECT_LT(frames, static_cast<size_t>(kFrames));
    EXPECT_EQ(report["frames"].size(), frames);
    bool completion_failed = false;
    for (const auto& c : report["checks"]) {
        if (c["name"] == "completion")
            completion_failed = !c["pass"].get<bool>();
    }
    EXPECT_TRUE(completion_failed);
    EXPECT_NE(r.err.find("FAIL completion: interrupted by " + signal_name), std::string::npos)
        << r.err;
    // frames.csv has a row per finished frame, and no temporary file is left behind.
    const std::string csv = slurp((dir / "frames.csv").string());
    size_t rows = 0;
    for (char ch : csv)
        rows += ch == '\n';
    EXPECT_EQ(rows, frames + 1);
    EXPECT_TRUE(fs::exists(dir / "report.md"));
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(RunSignals, SigintStopsTheRunAndLeavesCompleteReportsMarkedInterrupted) {
    const fs::path out = fresh_dir("sigint");
    const Interrupted r = run_and_signal(out, SIGINT);
    expect_complete_interrupted_reports(out / "result", r, "SIGINT");
}

TEST(RunSignals, SigtermStopsTheRunAndLeavesCompleteReportsMarkedInterrupted) {
    const fs::path out = fresh_dir("sigterm");
    const Interrupted r = run_and_signal(out, SIGTERM);
    expect_complete_interrupted_reports(out / "result", r, "SIGTERM");
}

}  // namespace
}  // namespace dm642
