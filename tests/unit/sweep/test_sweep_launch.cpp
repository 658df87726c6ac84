// How a sweep starts its point processes: forked without exec through
// SweepOptions::run_forked (no second process start), each child with the signal
// dispositions an exec would have given it, and the point's command line as `run` expects it.
// The forked command here is a stand-in that records what it got instead of simulating.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tb/cli/commands.h"
#include "tb/sweep/sweep_run.h"

namespace dm642 {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

bool handler_is_default(int signal_number) {
    struct sigaction current {};
    sigaction(signal_number, nullptr, &current);
    return current.sa_handler == SIG_DFL;
}

TEST(SweepLaunch, PointsRunInForkedChildrenWithTheirCommandLineAndDefaultSignals) {
    const fs::path out =
        fs::path(::testing::TempDir()) / ("sweep_launch_" + std::to_string(getpid()));
    fs::remove_all(out);
    SweepOptions o;
    o.scenario_path = std::string(DM642_SOURCE_DIR) + "/traces/default/scenario.yaml";
    o.grids = {"cpu.clock_mhz=500,600"};
    o.sets = {"run.frames=2"};
    o.jobs = 2;
    o.out_dir = out.string();
    const pid_t sweep_pid = getpid();
    o.run_forked = [sweep_pid](int argc, char** argv) {
        // The --out folder is the last argument; write what the child saw there.
        std::ofstream f(fs::path(argv[argc - 1]) / "child.txt");
        f << (getpid() != sweep_pid) << ' ' << handler_is_default(SIGINT) << ' '
          << handler_is_default(SIGTERM) << ' ' << (argv[argc] == nullptr) << '\n';
        for (int i = 0; i < argc; ++i)
            f << argv[i] << '\n';
        std::cout << "stdout of the point\n";
        return 0;
    };
    // No point writes a report, so the sweep ends "without a report" (exit 1).
    EXPECT_EQ(run_sweep(o), 1);
    for (const char* id : {"p0000", "p0001"}) {
        const fs::path dir = out / "points" / id;
        const std::string child = slurp(dir / "child.txt");
        ASSERT_FALSE(child.empty()) << id << ": run_forked was not called";
        std::istringstream lines(child);
        std::string flags, program, command, scenario;
        std::getline(lines, flags);
        EXPECT_EQ(flags, "1 1 1 1")
            << id << ": another process, SIGINT and SIGTERM default, argv null-terminated";
        std::getline(lines, program);
        std::getline(lines, command);
        std::getline(lines, scenario);
        EXPECT_FALSE(program.empty());  // the sweep's own binary, as an exec'ed point has
        EXPECT_EQ(command, "run");
        EXPECT_EQ(scenario, o.scenario_path);
        EXPECT_NE(child.find("--set\nrun.frames=2\n"), std::string::npos) << child;
        EXPECT_NE(child.find("--out\n" + dir.string() + "\n"), std::string::npos) << child;
        // The child's standard output goes to the point's log, as an exec'ed run's does.
        EXPECT_EQ(slurp(dir / "run.log"), "stdout of the point\n");
    }
    fs::remove_all(out);
}

// A signal that reaches the sweep after its last point, while it writes the results, only
// counts: the sweep still writes every output and returns. The sweep's plotting is the hook:
// a `gnuplot` first on PATH that sends SIGTERM to its parent, the sweep. (The points run
// the real `dm642tb run`, in forked children with the real gnuplot.)
TEST(SweepLaunch, ASignalWhileTheResultsAreWrittenDoesNotKillTheSweep) {
    const fs::path out =
        fs::path(::testing::TempDir()) / ("sweep_late_" + std::to_string(getpid()));
    const fs::path fake_bin = out / "fake_bin";
    fs::remove_all(out);
    fs::create_directories(fake_bin);
    {
        std::ofstream gnuplot(fake_bin / "gnuplot");
        gnuplot << "#!/bin/sh\nkill -TERM $PPID\nexit 1\n";
    }
    fs::permissions(fake_bin / "gnuplot", fs::perms::owner_all);
    const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin";
    setenv("PATH", (fake_bin.string() + ":" + path).c_str(), 1);

    SweepOptions o;
    o.scenario_path = std::string(DM642_SOURCE_DIR) + "/traces/default/scenario.yaml";
    o.grids = {"cpu.clock_mhz=600,700"};
    o.sets = {"run.frames=2", "run.trace=false"};
    o.jobs = 1;
    o.out_dir = (out / "sweep").string();
    o.run_forked = [path](int argc, char** argv) {
        setenv("PATH", path.c_str(), 1);
        return cli::run_command_line(argc, argv);
    };
    const int code = run_sweep(o);
    setenv("PATH", path.c_str(), 1);
    // Both points have their reports, so the sweep is complete (its plots failed: no SVGs).
    EXPECT_EQ(code, 0);
    for (const char* name : {"results.csv", "summary.md", "host.json", "sweep.json"})
        EXPECT_TRUE(fs::exists(out / "sweep" / name)) << name;
    EXPECT_NE(slurp(out / "sweep" / "sweep.json").find("\"complete\""), std::string::npos);
    fs::remove_all(out);
}

}  // namespace
}  // namespace dm642
