#include "tb/run/checks.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace dm642 {

namespace {

double ms(const sc_core::sc_time& t) {
    return t.to_seconds() * 1e3;
}

CheckResult check_budget(const RunObservations& obs) {
    CheckResult c{"budget", true, true, "", {}};
    uint64_t over = 0;
    FailureLines lines(c.failures, c.name);
    for (const FrameResult& f : obs.frames) {
        if (f.ranging_ms > obs.budget_ms) {
            ++over;
            lines.add([&] {
                return fmt::format(
                    "budget: firmware frame {} took {:.3f} ms > {:.3f} ms budget (ranging "
                    "{:.3f}..{:.3f} ms)",
                    f.index, f.ranging_ms, obs.budget_ms, ms(f.start_time), ms(f.end_time));
            });
        }
    }
    lines.close("frames over the budget");
    if (obs.frames.empty()) {
        // A run that ranged nothing has shown no frame within the budget: every pair dropped,
        // or the firmware never finished one. Passing vacuously would exit 0 on a dead system.
        c.pass = false;
        c.detail = fmt::format("no frame was ranged, so none is within the {:.3f} ms budget",
                               obs.budget_ms);
        c.failures.push_back("budget: the firmware ranged no frame in the run");
        return c;
    }
    c.pass = over == 0;
    c.detail = fmt::format("{} of {} frames over the {:.3f} ms budget", over, obs.frames.size(),
                           obs.budget_ms);
    return c;
}

CheckResult check_overruns(const RunObservations& obs) {
    CheckResult c{"fifo_overruns", true, true, "", {}};
    if (!obs.fifo_levels_modelled) {
        c.evaluated = false;
        c.detail = "not evaluated: run.fidelity=field does not model FIFO levels over time";
        return c;
    }
    c.pass = obs.overruns.size() <= obs.max_overruns;
    c.detail = fmt::format("{} FIFOs overran (allowed {})", obs.overruns.size(), obs.max_overruns);
    if (!c.pass) {
        for (const FifoOverrun& o : obs.overruns)
            c.failures.push_back(
                fmt::format("fifo_overruns: VP{} {} FIFO overran at {:.6f} ms, {} bytes dropped",
                            o.port, o.fifo, ms(o.first), o.dropped_bytes));
    }
    return c;
}

CheckResult check_drops(const RunObservations& obs) {
    CheckResult c{"frames_dropped", true, true, "", {}};
    c.pass = !obs.max_drops || obs.frames_dropped <= *obs.max_drops;
    c.detail = obs.max_drops
                   ? fmt::format("{} stereo pairs dropped (allowed {})", obs.frames_dropped,
                                 *obs.max_drops)
                   : fmt::format("{} stereo pairs dropped (not gated: no expect.max_drops)",
                                 obs.frames_dropped);
    if (!c.pass) {
        // Name where the skips happened: the frame after each gap.
        FailureLines lines(c.failures, c.name);
        for (const FrameResult& f : obs.frames) {
            if (f.dropped_before > 0)
                lines.add([&] {
                    return fmt::format(
                        "frames_dropped: firmware skipped {} pair(s) before frame {} "
                        "(started {:.3f} ms)",
                        f.dropped_before, f.index, ms(f.start_time));
                });
        }
        lines.close("gaps");
        c.failures.push_back(fmt::format("frames_dropped: {} in total > {} allowed",
                                         obs.frames_dropped, *obs.max_drops));
    }
    return c;
}

CheckResult check_races(const RunObservations& obs) {
    CheckResult c{"buffer_races", true, true, "", {}};
    c.pass = obs.race_count <= obs.max_races;
    c.detail = fmt::format("{} buffer races (allowed {})", obs.race_count, obs.max_races);
    if (!c.pass) {
        FailureLines lines(c.failures, c.name);
        for (const BufferRace& r : obs.races)
            lines.add([&] {
                return fmt::format(
                    "buffer_races: EDMA channel {} wrote camera {} buffer {} while the task "
                    "owned it, at {:.6f} ms",
                    r.channel, r.camera, r.buffer, ms(r.time));
            });
        lines.count_more(obs.race_count - std::min<uint64_t>(obs.race_count, obs.races.size()));
        lines.close("races");
    }
    return c;
}

}  // namespace

void FailureLines::close(const std::string& what) {
    if (omitted_ > 0)
        lines_.push_back(fmt::format("{}: {} more {} not listed", check_, omitted_, what));
}

std::vector<std::optional<double>> range_errors_pct(const RunObservations& obs) {
    std::vector<std::optional<double>> out(obs.frames.size());
    for (size_t i = 0; i < obs.frames.size(); ++i) {
        const FrameResult& f = obs.frames[i];
        if (i < obs.truth_cm.size() && obs.truth_cm[i] && f.has_distance && *obs.truth_cm[i] > 0)
            out[i] = std::abs(f.distance_mm / 10.0 - *obs.truth_cm[i]) / *obs.truth_cm[i] * 100.0;
    }
    return out;
}

std::vector<std::optional<double>> reference_errors_pct(const RunObservations& obs) {
    std::vector<std::optional<double>> out(obs.frames.size());
    for (size_t i = 0; i < obs.frames.size(); ++i) {
        if (i < obs.truth_cm.size() && i < obs.reference_cm.size() && obs.truth_cm[i] &&
            obs.reference_cm[i] && *obs.truth_cm[i] > 0)
            out[i] = std::abs(*obs.reference_cm[i] - *obs.truth_cm[i]) / *obs.truth_cm[i] * 100.0;
    }
    return out;
}

cv::Mat gt_to_capture(const cv::Mat& gt_source, const CaptureGeometry& geometry) {
    cv::Mat out(geometry.height(), geometry.width(), CV_32FC1, cv::Scalar(-1.0f));
    if (gt_source.empty() || gt_source.type() != CV_32FC1)
        return out;
    const PalFit fit = pal_fit_for(gt_source.size());
    const double scale = fit.scale * (geometry.scale_half ? 0.5 : 1.0);
    for (int y = 0; y < out.rows; ++y) {
        float* o = out.ptr<float>(y);
        for (int x = 0; x < out.cols; ++x) {
            const cv::Point2d src = geometry.to_source({static_cast<double>(x), double(y)}, fit);
            const long sx = std::lround(src.x);
            const long sy = std::lround(src.y);
            if (sx < 0 || sy < 0 || sx >= gt_source.cols || sy >= gt_source.rows)
                continue;
            const float g = gt_source.at<float>(static_cast<int>(sy), static_cast<int>(sx));
            if (g >= 0)
                o[x] = static_cast<float>(g * scale);
        }
    }
    return out;
}

DisparityAccuracy disparity_accuracy(const cv::Mat& disparity, const cv::Mat& gt) {
    DisparityAccuracy a;
    if (disparity.size() != gt.size() || disparity.type() != CV_32FC1 || gt.type() != CV_32FC1)
        return a;
    int64_t bad1 = 0;
    int64_t bad2 = 0;
    double abs_sum = 0;
    for (int y = 0; y < gt.rows; ++y) {
        const float* d = disparity.ptr<float>(y);
        const float* g = gt.ptr<float>(y);
        for (int x = 0; x < gt.cols; ++x) {
            if (!(g[x] >= 0))
                continue;
            ++a.gt_pixels;
            if (!(d[x] >= 0))
                continue;
            ++a.valued_pixels;
            const double err = std::abs(static_cast<double>(d[x]) - g[x]);
            abs_sum += err;
            bad1 += err > 1.0;
            bad2 += err > 2.0;
        }
    }
    if (a.gt_pixels > 0)
        a.density = static_cast<double>(a.valued_pixels) / static_cast<double>(a.gt_pixels);
    if (a.valued_pixels > 0) {
        const auto n = static_cast<double>(a.valued_pixels);
        a.bad1 = static_cast<double>(bad1) / n;
        a.bad2 = static_cast<double>(bad2) / n;
        a.mean_abs_error_px = abs_sum / n;
    }
    return a;
}

std::vector<CheckResult> run_checks(const RunObservations& obs) {
    std::vector<CheckResult> checks;
    checks.push_back(check_budget(obs));
    checks.push_back(check_overruns(obs));
    checks.push_back(check_drops(obs));
    checks.push_back(check_races(obs));
    if (obs.accuracy_pct) {
        CheckResult c{"accuracy", true, true, "", {}};
        double sum = 0;
        size_t n = 0;
        for (const auto& e : range_errors_pct(obs)) {
            if (e) {
                sum += 100.0 - *e;
                ++n;
            }
        }
        if (n == 0 && obs.disparity_accuracy && obs.disparity_accuracy->valued_pixels > 0) {
            // No distance to compare: the disparity map against its GT (100 - bad-1).
            const double accuracy = 100.0 * (1.0 - obs.disparity_accuracy->bad1);
            c.pass = accuracy >= *obs.accuracy_pct;
            c.detail = fmt::format(
                "disparity accuracy (100 - bad-1) {:.3f} % over {} pixels of frame {} "
                "(minimum {:.3f} %)",
                accuracy, obs.disparity_accuracy->valued_pixels, obs.disparity_accuracy->frame,
                *obs.accuracy_pct);
            if (!c.pass)
                c.failures.push_back(fmt::format(
                    "accuracy: firmware frame {} disparity accuracy {:.3f} % < {:.3f} %",
                    obs.disparity_accuracy->frame, accuracy, *obs.accuracy_pct));
        } else if (n == 0) {
            // A gate with nothing to measure must not pass silently.
            c.pass = false;
            c.detail = "no frame had both a distance and a ground-truth distance";
            c.failures.push_back(
                "accuracy: firmware published no distance to compare with "
                "ground_truth.distance_cm");
        } else {
            const double mean = sum / static_cast<double>(n);
            c.pass = mean >= *obs.accuracy_pct;
            c.detail = fmt::format("mean accuracy {:.3f} % over {} frames (minimum {:.3f} %)", mean,
                                   n, *obs.accuracy_pct);
            if (!c.pass)
                c.failures.push_back(fmt::format(
                    "accuracy: firmware distance mean accuracy {:.3f} % < {:.3f} % over {} frames",
                    mean, *obs.accuracy_pct, n));
        }
        checks.push_back(c);
    }
    return checks;
}

}  // namespace dm642
