#include "tb/run/figures.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "kernels/io.h"
#include "kernels/pipeline.h"
#include "models/board/board.h"

extern char** environ;

namespace dm642 {

namespace {

namespace fs = std::filesystem;

const char* kFifoNames[] = {"Y", "Cb", "Cr"};
// Enough points for a readable line on a 900 px plot; more only makes the SVG heavier.
constexpr size_t kMaxPlotPoints = 2000;

std::string gnuplot_command() {
    const char* env = std::getenv("DM642TB_GNUPLOT");
    return env != nullptr && *env != '\0' ? env : "gnuplot";
}

// Runs gnuplot on `script`, which must write its plot to `output_tmp`; stdout and stderr go
// to /dev/null so a failing gnuplot cannot interleave with our progress lines. Returns an
// empty string on success, else why it failed.
std::string run_gnuplot(const std::string& script, const fs::path& script_path) {
    write_text_atomic(script_path.string(), script);
    const std::string command = gnuplot_command();
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    std::string arg0 = command;
    std::string arg1 = script_path.string();
    char* argv[] = {arg0.data(), arg1.data(), nullptr};
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, command.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    std::string error;
    if (rc != 0) {
        error = fmt::format("{} could not be started ({})", command, std::strerror(rc));
    } else {
        int status = 0;
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        // posix_spawnp reports a missing program as exit status 127 of the child on glibc.
        if (!WIFEXITED(status) || WEXITSTATUS(status) == 127)
            error = fmt::format("{} was not found", command);
        else if (WEXITSTATUS(status) != 0)
            error = fmt::format("{} failed (exit status {})", command, WEXITSTATUS(status));
    }
    std::error_code ec;
    fs::remove(script_path, ec);
    return error;
}

// The terminal's defaults carry no date; "noenhanced" keeps underscores literal.
constexpr const char* kSvgTerminal =
    "set terminal svg size 900,420 font \"sans,11\" noenhanced background \"white\"\n";

fs::path plot_tmp(const fs::path& dir, const std::string& name) {
    return dir / (name + ".tmp." + std::to_string(getpid()));
}

// Puts a plot gnuplot wrote under its temporary name into place; "" or why not.
std::string rename_plot(const fs::path& dir, const std::string& name) {
    const fs::path tmp = plot_tmp(dir, name);
    std::error_code ec;
    fs::rename(tmp, dir / name, ec);
    if (ec) {
        fs::remove(tmp, ec);
        return "cannot rename " + tmp.string() + ": " + ec.message();
    }
    return "";
}

// gnuplot writes `name` under a temporary name first; renamed into place only when it
// succeeded, so a crashed gnuplot cannot leave a truncated SVG that looks complete.
std::string plot(const fs::path& dir, const std::string& name, const std::string& body) {
    const fs::path tmp = plot_tmp(dir, name);
    const std::string script =
        fmt::format("{}set output \"{}\"\n{}", kSvgTerminal, tmp.string(), body);
    std::string error = run_gnuplot(script, dir / (name + ".gp.tmp." + std::to_string(getpid())));
    std::error_code ec;
    if (error.empty() && !fs::exists(tmp))
        error = "gnuplot wrote no " + name;
    if (!error.empty()) {
        fs::remove(tmp, ec);
        return error;
    }
    return rename_plot(dir, name);
}

struct PlotJob {
    const char* key;
    std::string name;
    std::string body;
};

// Every plot from one gnuplot process (`reset` between them; each SVG is byte for byte what
// a gnuplot of its own writes): a gnuplot start is ~20 ms, and with two per run the plots
// were ~30% of a sweep of short points. True when every plot was written and put in place;
// false leaves nothing behind, and the caller draws them one by one, so a failure is named
// for the plot that has it.
bool plot_together(const fs::path& dir, const std::vector<PlotJob>& jobs) {
    std::string script = kSvgTerminal;
    for (const PlotJob& job : jobs)
        script += fmt::format("set output \"{}\"\n{}unset output\nreset\n",
                              plot_tmp(dir, job.name).string(), job.body);
    bool written = run_gnuplot(script, dir / ("plots.gp.tmp." + std::to_string(getpid()))).empty();
    for (const PlotJob& job : jobs)
        written = written && fs::exists(plot_tmp(dir, job.name));
    std::error_code ec;
    if (!written) {
        for (const PlotJob& job : jobs)
            fs::remove(plot_tmp(dir, job.name), ec);
        return false;
    }
    bool placed = true;
    for (const PlotJob& job : jobs)
        placed = rename_plot(dir, job.name).empty() && placed;
    return placed;
}

std::string frame_time_body(const FigureInputs& in, const RunObservations& obs) {
    std::string b =
        "set title \"Ranging time per frame (CLK_gethtime) against the budget\"\n"
        "set xlabel \"frame (publication order)\"\nset ylabel \"ms\"\nset grid\n"
        "set key bottom right box opaque\nset yrange [0:*]\n";
    b += fmt::format("set xrange [-0.5:{}]\n", static_cast<double>(obs.frames.size()) - 0.5);
    // Frames are whole numbers: one tic each while they fit, gnuplot's choice beyond.
    b += obs.frames.size() <= 30 ? "set xtics 1\n" : "set format x \"%.0f\"\n";
    b += "$frames << EOD\n";
    for (const FrameResult& f : obs.frames)
        b += fmt::format("{} {:.6f}\n", f.index, f.ranging_ms);
    b += "EOD\n";
    b += fmt::format(
        "plot $frames using 1:2 with linespoints lw 2 pt 7 ps 0.6 title \"ranging time\", \\\n"
        "  {:.6f} with lines dt 2 lw 2 lc rgb \"red\" title \"budget {:.3f} ms\"",
        in.budget_ms, in.budget_ms);
    if (in.reference_frame_ms > 0)
        b += fmt::format(
            ", \\\n  {:.6f} with lines dt 3 lw 2 lc rgb \"dark-green\" title \"paper, Table 3 "
            "mean {:.2f} ms\"",
            in.reference_frame_ms, in.reference_frame_ms);
    return b + "\n";
}

std::string fifo_fill_body(const FifoFillLog& fills) {
    std::string b = fmt::format(
        "set title \"Video-port FIFO fill over time (peak per {:g} ms bin)\"\n", fills.bin_ms());
    b += "set xlabel \"simulated time (ms)\"\nset ylabel \"bytes\"\nset grid\n"
         "set key outside right top\nset yrange [0:*]\n";
    std::string plots;
    std::vector<uint32_t> capacities;
    for (size_t s = 0; s < fills.series().size(); ++s) {
        const FifoFillLog::Series& series = fills.series()[s];
        if (series.reads == 0)
            continue;
        const size_t bins = series.peak.size();
        const size_t group = std::max<size_t>(1, (bins + kMaxPlotPoints - 1) / kMaxPlotPoints);
        b += fmt::format("$s{} << EOD\n", s);
        for (size_t g = 0; g * group < bins; ++g) {
            uint32_t peak = 0;
            bool any = false;
            for (size_t i = g * group; i < std::min(bins, (g + 1) * group); ++i) {
                if (series.peak[i] != FifoFillLog::kNoSample) {
                    peak = std::max(peak, series.peak[i]);
                    any = true;
                }
            }
            if (any)
                b += fmt::format("{:.3f} {}\n", static_cast<double>(g * group) * fills.bin_ms(),
                                 peak);
        }
        b += "EOD\n";
        plots += fmt::format("{}$s{} using 1:2 with lines lw 1.5 title \"VP{} {}\"",
                             plots.empty() ? "plot " : ", \\\n  ", s, series.port,
                             kFifoNames[series.fifo]);
        if (std::find(capacities.begin(), capacities.end(), series.capacity) == capacities.end())
            capacities.push_back(series.capacity);
    }
    if (plots.empty())
        return "";
    for (uint32_t c : capacities)
        plots +=
            fmt::format(", \\\n  {} with lines dt 2 lc rgb \"red\" title \"capacity {} B\"", c, c);
    return b + plots + "\n";
}

int valid_pixels(const cv::Mat& disparity) {
    int n = 0;
    for (int y = 0; y < disparity.rows; ++y) {
        const float* d = disparity.ptr<float>(y);
        for (int x = 0; x < disparity.cols; ++x)
            n += d[x] >= 0;
    }
    return n;
}

// The colour scale with its end values, so the Fig. 9 images can be read.
cv::Mat colour_scale(int max_disparity) {
    constexpr int kWidth = 360;
    cv::Mat ramp(1, kWidth, CV_32FC1);
    for (int x = 0; x < kWidth; ++x)
        ramp.at<float>(0, x) = static_cast<float>(max_disparity) * x / (kWidth - 1);
    cv::Mat bar;
    cv::repeat(colour_disparity(ramp, max_disparity), 20, 1, bar);
    cv::Mat out(44, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
    bar.copyTo(out(cv::Rect(0, 0, kWidth, 20)));
    const cv::Scalar black(0, 0, 0);
    cv::putText(out, "0 px", {2, 38}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_8);
    const std::string top = std::to_string(max_disparity) + " px";
    cv::putText(out, top, {kWidth - 8 * static_cast<int>(top.size()) - 4, 38},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_8);
    return out;
}

}  // namespace

void FifoFillLog::attach(Board& board, unsigned ports) {
    series_.clear();
    for (unsigned p = 0; p < ports; ++p) {
        for (unsigned f = 0; f < 3; ++f)
            add_series(p, f, board.vport(p).fifo_capacity(static_cast<VpFifo>(f)));
    }
    for (unsigned p = 0; p < ports; ++p) {
        board.vport(p).add_fill_observer(
            // The level before the read is the bin's candidate peak; the one after it is lower.
            [this, p](VpFifo fifo, const sc_core::sc_time& t, uint32_t level_before, uint32_t) {
                record(p, static_cast<unsigned>(fifo), t, level_before);
            });
    }
}

void FifoFillLog::record(unsigned port, unsigned fifo, const sc_core::sc_time& t, uint32_t level) {
    const size_t index = static_cast<size_t>(port) * 3 + fifo;
    if (index >= series_.size())
        return;
    Series& s = series_[index];
    while (t.value() / bin_ps_ >= kMaxBins)
        double_bin_width();
    const auto bin = static_cast<size_t>(t.value() / bin_ps_);
    if (bin >= s.peak.size())
        s.peak.resize(bin + 1, kNoSample);
    if (s.peak[bin] == kNoSample || level > s.peak[bin])
        s.peak[bin] = level;
    ++s.reads;
}

void FifoFillLog::double_bin_width() {
    for (Series& s : series_) {
        std::vector<uint32_t>& p = s.peak;
        for (size_t i = 0; i < p.size(); i += 2) {
            uint32_t merged = p[i];
            if (i + 1 < p.size() && p[i + 1] != kNoSample)
                merged = merged == kNoSample ? p[i + 1] : std::max(merged, p[i + 1]);
            p[i / 2] = merged;
        }
        p.resize((p.size() + 1) / 2);
    }
    bin_ps_ *= 2;
}

cv::Mat colour_disparity(const cv::Mat& disparity, int max_disparity) {
    cv::Mat index(disparity.size(), CV_8UC1);
    const double scale = max_disparity > 0 ? 255.0 / max_disparity : 0.0;
    for (int y = 0; y < disparity.rows; ++y) {
        const float* d = disparity.ptr<float>(y);
        uint8_t* o = index.ptr<uint8_t>(y);
        for (int x = 0; x < disparity.cols; ++x)
            o[x] = static_cast<uint8_t>(std::clamp(std::lround(d[x] * scale), 0L, 255L));
    }
    cv::Mat bgr;
    cv::applyColorMap(index, bgr, cv::COLORMAP_TURBO);
    for (int y = 0; y < disparity.rows; ++y) {
        const float* d = disparity.ptr<float>(y);
        cv::Vec3b* o = bgr.ptr<cv::Vec3b>(y);
        for (int x = 0; x < disparity.cols; ++x) {
            if (!(d[x] >= 0))
                o[x] = cv::Vec3b(0, 0, 0);
        }
    }
    return bgr;
}

nlohmann::json write_report_figures(const FigureInputs& in, const RunObservations& obs,
                                    const FifoFillLog& fills) {
    using nlohmann::json;
    const fs::path dir(in.out_dir);
    json figures = {{"plots", json::object()}, {"plots_note", nullptr}, {"fig9", nullptr}};
    if (!in.draw) {
        // Files of an earlier run in the same directory would pass for this run's.
        for (const char* name : {"frame_time.svg", "fifo_fill.svg", "fig9_left.png", "fig9_raw.png",
                                 "fig9_confidence.png", "fig9_final.png", "fig9_scale.png"}) {
            std::error_code ec;
            fs::remove(dir / name, ec);
        }
        figures["plots_note"] = kFiguresOffNote;
        return figures;
    }
    std::vector<PlotJob> jobs;
    if (!obs.frames.empty())
        jobs.push_back({"frame_time", "frame_time.svg", frame_time_body(in, obs)});
    jobs.push_back({"fifo_fill", "fifo_fill.svg", fifo_fill_body(fills)});
    jobs.erase(
        std::remove_if(jobs.begin(), jobs.end(), [](const PlotJob& j) { return j.body.empty(); }),
        jobs.end());
    if (jobs.size() > 1 && plot_together(dir, jobs)) {
        for (const PlotJob& job : jobs)
            figures["plots"][job.key] = job.name;
    } else {
        std::vector<std::string> notes;
        for (const PlotJob& job : jobs) {
            const std::string error = plot(dir, job.name, job.body);
            if (error.empty()) {
                figures["plots"][job.key] = job.name;
                continue;
            }
            notes.push_back(error);
            // One failure explains the rest: a missing gnuplot is not retried per plot.
            if (error.find("not found") != std::string::npos ||
                error.find("could not be started") != std::string::npos)
                break;
        }
        if (!notes.empty())
            figures["plots_note"] = notes.front();
    }

    const auto staged =
        std::find_if(obs.frames.begin(), obs.frames.end(), [](const FrameResult& f) {
            return !f.raw_disparity.empty() && !f.after_confidence.empty() && !f.disparity.empty();
        });
    if (staged != obs.frames.end()) {
        const FrameResult& f = *staged;
        json fig9 = {{"frame", f.index}, {"max_disparity", in.max_disparity}};
        auto png = [&](const char* key, const std::string& name, const cv::Mat& image) {
            write_png_atomic((dir / name).string(), image);
            fig9[key] = name;
        };
        if (!f.left.empty())
            png("left", "fig9_left.png", f.left);
        png("raw", "fig9_raw.png", colour_disparity(f.raw_disparity, in.max_disparity));
        png("confidence", "fig9_confidence.png",
            colour_disparity(f.after_confidence, in.max_disparity));
        png("final", "fig9_final.png", colour_disparity(f.disparity, in.max_disparity));
        png("scale", "fig9_scale.png", colour_scale(in.max_disparity));
        fig9["valid_pixels"] = {{"raw", valid_pixels(f.raw_disparity)},
                                {"confidence", valid_pixels(f.after_confidence)},
                                {"final", valid_pixels(f.disparity)}};
        figures["fig9"] = fig9;
    }
    return figures;
}

}  // namespace dm642
