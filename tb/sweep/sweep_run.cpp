#include "tb/sweep/sweep_run.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <sstream>
#include <thread>

#include "kernels/errors.h"
#include "kernels/io.h"
#include "models/core/host_allocator.h"
#include "tb/run/run.h"
#include "tb/scenario/scenario.h"
#include "tb/sweep/sweep_design.h"
#include "tb/sweep/sweep_results.h"

namespace dm642 {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

volatile std::sig_atomic_t g_signals = 0;

// How often the launch loop looks for finished points and stop signals.
constexpr int kPollMs = 5;

void on_sweep_stop_signal(int) {
    if (g_signals < 100)
        g_signals = g_signals + 1;
}

// SIGINT/SIGTERM only set a flag for the duration of the sweep (until its outputs are written);
// the loop looks at it between polls.
class StopSignals {
public:
    StopSignals() {
        g_signals = 0;
        struct sigaction sa {};
        sa.sa_handler = on_sweep_stop_signal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = 0;
        sigaction(SIGINT, &sa, &old_int_);
        sigaction(SIGTERM, &sa, &old_term_);
    }
    ~StopSignals() {
        sigaction(SIGINT, &old_int_, nullptr);
        sigaction(SIGTERM, &old_term_, nullptr);
    }
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

private:
    struct sigaction old_int_ {};
    struct sigaction old_term_ {};
};

std::string duration_text(double s) {
    if (s < 0)
        return "?";
    const long total = static_cast<long>(s + 0.5);
    if (total < 60)
        return fmt::format("{} s", total);
    if (total < 3600)
        return fmt::format("{}m{:02}s", total / 60, total % 60);
    return fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60);
}

std::string last_line(const fs::path& path) {
    std::ifstream in(path);
    std::string line, last;
    while (std::getline(in, line)) {
        if (line.find_first_not_of(" \t\r") != std::string::npos)
            last = line;
    }
    return last;
}

// Threads of this process (/proc/self/task); 0 when unknown. A forked child has only the
// forking thread, so a process with more (an OpenCV pool) must exec its points.
size_t thread_count() {
    std::error_code ec;
    size_t n = 0;
    for (fs::directory_iterator it("/proc/self/task", ec), end; !ec && it != end; it.increment(ec))
        ++n;
    return ec ? 0 : n;
}

// The child gets its own process group: a terminal's Ctrl-C reaches only the sweep, which
// decides whether running points finish (first signal) or are stopped (second). With
// `run_forked` it runs the point without exec, so it first drops what it inherited that an
// exec would have reset: the sweep's signal handlers and its unflushed output.
pid_t launch(const std::string& binary, const std::vector<std::string>& args,
             const std::string& log_path, const std::function<int(int, char**)>* run_forked) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(binary.c_str()));
    for (const std::string& a : args)
        argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid != 0)
        return pid;
    setpgid(0, 0);
    if (run_forked != nullptr) {
        std::signal(SIGINT, SIG_DFL);
        std::signal(SIGTERM, SIG_DFL);
    }
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int log = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0)
        dup2(null_fd, 0);
    if (log >= 0) {
        dup2(log, 1);
        dup2(log, 2);
    }
    if (run_forked != nullptr) {
        int code = 3;
        try {
            code = (*run_forked)(static_cast<int>(argv.size() - 1), argv.data());
        } catch (const std::exception& e) {
            std::cerr << "dm642tb: sweep: internal error in the point process: " << e.what()
                      << '\n';
        }
        std::cout.flush();
        std::cerr.flush();
        std::fflush(nullptr);
        // Not exit(): the sweep's static objects and atexit handlers are the parent's.
        _exit(code);
    }
    execv(binary.c_str(), argv.data());
    static const char msg[] = "dm642tb: sweep: cannot execute the run binary\n";
    const ssize_t ignored = write(2, msg, sizeof msg - 1);
    (void)ignored;
    _exit(3);
}

json manifest(const SweepSpec& spec, const std::optional<Shard>& shard, size_t design_points,
              const std::string& state) {
    json m = {{"schema_version", 1},
              {"sweep", spec_to_json(spec)},
              {"design_points", design_points},
              {"shard", shard ? json{{"index", shard->index}, {"count", shard->count}} : json()},
              {"state", state}};
    return m;
}

SweepSpec read_manifest(const fs::path& dir) {
    const fs::path path = dir / "sweep.json";
    const auto j = read_json_file(path);
    if (!j || !j->is_object() || !j->contains("sweep"))
        throw_input_error(path.string(), "",
                          "cannot read a sweep manifest (is this a `dm642tb sweep --out` folder?)");
    return spec_from_json((*j)["sweep"], path.string());
}

}  // namespace

int run_sweep(const SweepOptions& o) {
    SweepSpec spec;
    spec.scenario_path = o.scenario_path;
    spec.design = parse_design(o.design);
    for (const std::string& g : o.grids)
        spec.axes.push_back(parse_grid(g));
    spec.sets = o.sets;
    add_sweep_point_defaults(spec);
    validate_spec(spec);
    std::optional<Shard> shard;
    if (!o.shard.empty())
        shard = parse_shard(o.shard);
    if (o.jobs < 1 || o.jobs > 1024)
        throw_input_error("--jobs", std::to_string(o.jobs), "expected 1..1024");
    if (o.out_dir.empty())
        throw_input_error("--out", "", "an output folder is required");
    // The sweep's own work needs no OpenCV pool, and without one it stays single-threaded,
    // so its point processes can be forked without exec (SweepOptions::run_forked).
    cv::setNumThreads(1);
    // Decoded and encoded for the cameras here once, the scenario's images reach every forked
    // point through the caches; points exec'ed instead (SweepOptions::run_binary, no
    // run_forked) would not inherit them.
    const bool forks_points = o.run_binary.empty() && o.run_forked;
    if (forks_points)
        enable_image_cache();
    Scenario scenario;
    // What the driver decodes and encodes here and then frees must not stay in its heap, where
    // every point would copy each page it reuses (host_allocator.h).
    with_large_blocks_unmapped_when_freed([&] {
        scenario = load_scenario(o.scenario_path);
        if (forks_points)
            prepare_images_for_forked_runs(scenario);
    });
    spec.scenario_name = scenario.name;

    // Every point's full configuration is settled before anything runs, so a combination the
    // run would refuse (e.g. a calibration that no longer fits the capture) is exit 2 up front.
    const std::vector<SweepPoint> points = generate_points(spec);
    std::vector<PointRecord> records;
    for (const SweepPoint& p : points) {
        if (shard && !shard->contains(p.index))
            continue;
        PointRecord r;
        r.point = p;
        try {
            r.config = make_run_config(scenario, p.assignments).to_json();
        } catch (const InputError& e) {
            throw InputError("point " + p.id + ": " + e.what());
        }
        records.push_back(std::move(r));
    }

    const fs::path out(o.out_dir);
    const fs::path points_dir = out / "points";
    make_directories(points_dir.string());
    write_json_atomic((out / "sweep.json").string(),
                      manifest(spec, shard, points.size(), "running"));
    const std::string binary =
        o.run_binary.empty() ? fs::read_symlink("/proc/self/exe").string() : o.run_binary;

    // Resume: a point whose report.json exists with exactly this point's parameters is done.
    std::vector<size_t> todo;
    size_t skipped = 0;
    for (size_t i = 0; i < records.size(); ++i) {
        PointRecord& r = records[i];
        const fs::path dir = points_dir / r.point.id;
        const auto report = read_json_file(dir / "report.json");
        if (report && is_finished_report(*report, r.config)) {
            ++skipped;
            const PointRecord old = load_point(dir, r.point, &r.config);
            if (old.state != PointRecord::State::kCompleted) {
                // The report survived but point.json did not (killed between the two writes).
                const json verdict = report->value("verdict", json());
                r.exit_code = verdict.is_object() ? verdict.value("exit_code", 1) : 1;
                r.host = {{"process_wall_s", nullptr}};
                write_json_atomic((dir / "point.json").string(), point_json(r));
            }
            continue;
        }
        todo.push_back(i);
    }

    std::cerr << fmt::format(
        "dm642tb: sweep: {} points{}, {} to run ({} already done), {} at a time\n", records.size(),
        shard ? fmt::format(" (shard {}/{} of {})", shard->index, shard->count, points.size())
              : std::string(),
        todo.size(), skipped, std::min(o.jobs, std::max<size_t>(todo.size(), 1)));

    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&t0]() {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    struct Running {
        size_t record;
        std::chrono::steady_clock::time_point start;
    };
    std::map<pid_t, Running> running;
    size_t next = 0, finished = 0, failed = 0, stopped = 0;
    bool announced = false, killed = false;
    // Until the outputs are written: a signal that arrives once the last point has ended
    // (points that finish quickly after the first Ctrl-C) must not kill the sweep while it
    // writes its results; it only counts, as during the run.
    StopSignals signals;
    {
        while (true) {
            if (g_signals >= 1 && !announced) {
                announced = true;
                std::cerr << fmt::format(
                    "dm642tb: sweep: interrupted; launching no more points, waiting for {} "
                    "running (signal again to stop them)\n",
                    running.size());
            }
            if (g_signals >= 2 && !killed) {
                killed = true;
                std::cerr << fmt::format(
                    "dm642tb: sweep: stopping {} running points (they run again on resume)\n",
                    running.size());
                for (const auto& kv : running)
                    kill(kv.first, SIGTERM);
            }
            while (g_signals == 0 && running.size() < o.jobs && next < todo.size()) {
                PointRecord& r = records[todo[next++]];
                const fs::path dir = points_dir / r.point.id;
                // A stale report of another configuration must not outlive a failed rerun.
                std::error_code ec;
                fs::remove_all(dir, ec);
                make_directories(dir.string());
                std::vector<std::string> args = {"run", o.scenario_path};
                for (const std::string& a : r.point.assignments) {
                    args.push_back("--set");
                    args.push_back(a);
                }
                args.push_back("--out");
                args.push_back(dir.string());
                const bool fork_only = o.run_binary.empty() && o.run_forked && thread_count() == 1;
                const pid_t pid = launch(binary, args, (dir / "run.log").string(),
                                         fork_only ? &o.run_forked : nullptr);
                if (pid < 0)
                    throw std::runtime_error("fork failed: " + std::string(strerror(errno)));
                running[pid] = {todo[next - 1], std::chrono::steady_clock::now()};
            }
            if (running.empty())
                break;
            // Polled, not blocking: the signal may land on another thread (OpenCV's pool),
            // which would leave a blocking waitpid asleep until some point ends. Every 5 ms:
            // a point's end waits for the next poll, and at 50 ms that was ~25 ms of idle
            // cores per point, a seventh of a sweep of 2-frame points.
            int status = 0;
            const pid_t pid = waitpid(-1, &status, WNOHANG);
            if (pid == 0) {
                std::this_thread::sleep_for(std::chrono::milliseconds(kPollMs));
                continue;
            }
            if (pid < 0) {
                if (errno == EINTR)
                    continue;
                throw std::runtime_error("waitpid failed: " + std::string(strerror(errno)));
            }
            auto it = running.find(pid);
            if (it == running.end())
                continue;
            PointRecord& r = records[it->second.record];
            const double wall =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start)
                    .count();
            running.erase(it);
            const fs::path dir = points_dir / r.point.id;
            // Every point running at the second signal was stopped; whatever it wrote then
            // (`run` reports an interrupted run) is not its result, so it runs again on resume.
            if (killed) {
                std::error_code ec;
                fs::remove_all(dir, ec);
                ++stopped;
                continue;
            }
            r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            r.host = {{"process_wall_s", wall}};
            if (!fs::exists(dir / "report.json"))
                r.error = last_line(dir / "run.log");
            write_json_atomic((dir / "point.json").string(), point_json(r));
            ++finished;
            if (!fs::exists(dir / "report.json")) {
                ++failed;
                std::cerr << fmt::format(
                    "dm642tb: sweep: {} ended without a report (exit {}): {}\n", r.point.id,
                    r.exit_code, r.error);
            }
            const double t = elapsed();
            // Points still to finish over the rate so far; running points count whole.
            const double eta =
                t / static_cast<double>(finished) * static_cast<double>(todo.size() - finished);
            std::cerr << fmt::format(
                "dm642tb: sweep: {}/{} points done ({} run now, {} skipped, {} without report), "
                "{} running, elapsed {}, ETA {}\n",
                skipped + finished, records.size(), finished, skipped, failed, running.size(),
                duration_text(t), g_signals ? std::string("-") : duration_text(eta));
        }
    }
    // A signal after the last point was launched, with nothing stopped, loses nothing.
    const bool interrupted = g_signals > 0 && (next < todo.size() || stopped > 0);
    const double wall = elapsed();

    for (PointRecord& r : records)
        r = load_point(points_dir / r.point.id, r.point, &r.config);
    SweepStatus status;
    status.design_points = points.size();
    status.shard = shard;
    status.assigned_points = records.size();
    status.interrupted = interrupted;
    write_sweep_outputs(out, spec, records, status);
    size_t complete = 0;
    for (const PointRecord& r : records)
        complete += r.state == PointRecord::State::kCompleted;
    write_json_atomic((out / "host.json").string(),
                      {{"wall_s", wall},
                       {"jobs", o.jobs},
                       {"points_run", finished},
                       {"points_skipped", skipped},
                       {"points_per_minute", wall > 0 ? 60.0 * finished / wall : 0.0}});
    const std::string state = interrupted                  ? "interrupted"
                              : complete == records.size() ? "complete"
                                                           : "incomplete";
    write_json_atomic((out / "sweep.json").string(), manifest(spec, shard, points.size(), state));
    std::cerr << fmt::format(
        "dm642tb: sweep: {}: {} of {} points with a report, {} run in {} (summary in {})\n", state,
        complete, records.size(), finished, duration_text(wall), (out / "summary.md").string());
    return state == "complete" ? 0 : 1;
}

int merge_sweeps(const MergeOptions& o) {
    if (o.inputs.empty())
        throw_input_error("sweep-merge", "", "give at least one shard folder");
    if (o.out_dir.empty())
        throw_input_error("--out", "", "an output folder is required");
    const SweepSpec spec = read_manifest(o.inputs.front());
    json reference = spec_to_json(spec);
    reference.erase("scenario");  // shards may run from other working directories
    for (size_t i = 1; i < o.inputs.size(); ++i) {
        json other = spec_to_json(read_manifest(o.inputs[i]));
        other.erase("scenario");
        if (other != reference)
            throw_input_error((fs::path(o.inputs[i]) / "sweep.json").string(), "sweep",
                              "not a shard of the same sweep as " + o.inputs.front() +
                                  " (scenario, --grid, --set or --design differ)");
    }
    const std::vector<SweepPoint> points = generate_points(spec);
    const fs::path out(o.out_dir);
    make_directories((out / "points").string());
    std::vector<PointRecord> records;
    size_t duplicates = 0;
    for (const SweepPoint& p : points) {
        PointRecord chosen;
        chosen.point = p;
        fs::path source;
        for (const std::string& input : o.inputs) {
            const fs::path dir = fs::path(input) / "points" / p.id;
            PointRecord r = load_point(dir, p, nullptr);
            if (r.state == PointRecord::State::kNotRun)
                continue;
            if (chosen.state != PointRecord::State::kNotRun) {
                ++duplicates;
                if (chosen.state == PointRecord::State::kCompleted ||
                    r.state != PointRecord::State::kCompleted)
                    continue;
            }
            chosen = r;
            source = dir;
        }
        if (!source.empty()) {
            const fs::path target = out / "points" / p.id;
            std::error_code ec;
            if (!fs::equivalent(source, target, ec)) {
                const fs::path tmp = out / "points" / (p.id + ".tmp." + std::to_string(getpid()));
                fs::remove_all(tmp, ec);
                fs::copy(source, tmp, fs::copy_options::recursive, ec);
                if (ec)
                    throw_input_error(target.string(), "",
                                      "cannot copy the point (" + ec.message() + ")");
                fs::remove_all(target, ec);
                fs::rename(tmp, target, ec);
                if (ec)
                    throw_input_error(target.string(), "", "cannot write (" + ec.message() + ")");
            }
        }
        records.push_back(std::move(chosen));
    }
    if (duplicates > 0)
        std::cerr << fmt::format(
            "dm642tb: sweep-merge: {} points appear in more than one input; the first with a "
            "report is used\n",
            duplicates);
    SweepStatus status;
    status.design_points = points.size();
    status.assigned_points = points.size();
    write_sweep_outputs(out, spec, records, status);
    json hosts = json::array();
    for (const std::string& input : o.inputs) {
        const auto h = read_json_file(fs::path(input) / "host.json");
        hosts.push_back({{"input", input}, {"host", h ? *h : json()}});
    }
    write_json_atomic((out / "host.json").string(), {{"merged_from", hosts}});
    size_t complete = 0;
    for (const PointRecord& r : records)
        complete += r.state == PointRecord::State::kCompleted;
    const std::string state = complete == records.size() ? "complete" : "incomplete";
    write_json_atomic((out / "sweep.json").string(),
                      manifest(spec, std::nullopt, points.size(), state));
    std::cerr << fmt::format(
        "dm642tb: sweep-merge: {}: {} of {} points with a report (summary in {})\n", state,
        complete, points.size(), (out / "summary.md").string());
    return state == "complete" ? 0 : 1;
}

}  // namespace dm642
