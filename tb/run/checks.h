// The run's checkers (DESIGN.md 3 step 4): what a finished simulation is judged on. Each check
// is a pure function of what the run observed, so report.json and the exit code agree by
// construction: exit 1 iff some CheckResult has pass = false.
#pragma once

#include <systemc>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "models/tvp5150/pal_fit.h"
#include "tb/firmware/ranging_firmware.h"

namespace dm642 {

// One FIFO of one video port that dropped bytes for lack of room.
struct FifoOverrun {
    unsigned port = 0;
    const char* fifo = "Y";  // "Y", "Cb", "Cr"
    uint64_t dropped_bytes = 0;
    sc_core::sc_time first;  // the first dropped byte
};

// The final disparity map of one frame against a ground-truth map (docs/report-format.md,
// summary.disparity_accuracy). Only pixels where the GT is known count.
struct DisparityAccuracy {
    uint64_t frame = 0;         // FrameResult index
    int64_t gt_pixels = 0;      // captured pixels with a known GT disparity
    int64_t valued_pixels = 0;  // of those, pixels the map gives a disparity
    double density = 0;         // valued / gt
    double bad1 = 0;            // share of valued pixels with |d - gt| > 1 px (captured pixels)
    double bad2 = 0;            // > 2 px
    double mean_abs_error_px = 0;
};

// A source-image GT disparity map (CV_32FC1, negative = unknown) in the captured field's
// geometry: each captured pixel takes the GT of the nearest source pixel it shows (through the
// camera's PAL fit and the port's field select and 1/2 scaling), and disparities are scaled by
// the same horizontal factor (PAL px per source px, then 1/2 when scaling). Captured pixels on
// the black padding are unknown.
cv::Mat gt_to_capture(const cv::Mat& gt_source, const CaptureGeometry& geometry);

// disparity, gt: CV_32FC1 of one size, negative = none / unknown.
DisparityAccuracy disparity_accuracy(const cv::Mat& disparity, const cv::Mat& gt);

struct RunObservations {
    std::vector<FrameResult> frames;
    double budget_ms = 0;
    std::vector<FifoOverrun> overruns;
    bool fifo_levels_modelled = true;  // false at run.fidelity=field
    uint64_t frames_dropped = 0;
    std::vector<BufferRace> races;  // the first ones (RangingFirmware::kKeptRaces)
    uint64_t race_count = 0;        // all of them
    // Per frame (same order as frames): the ground-truth distance, when the scenario has one.
    std::vector<std::optional<double>> truth_cm;
    // Per frame: another measurement of the same distance (ground_truth.reference_cm).
    std::vector<std::optional<double>> reference_cm;
    // The final map of the first frame that kept it, against ground_truth.disparity.
    std::optional<DisparityAccuracy> disparity_accuracy;
    // Gates (scenario expect.*).
    uint64_t max_overruns = 0;
    uint64_t max_races = 0;
    std::optional<uint64_t> max_drops;   // none = drops are reported, not gated
    std::optional<double> accuracy_pct;  // minimum mean accuracy (100 - error %)
};

struct CheckResult {
    std::string name;  // "budget", "fifo_overruns", "frames_dropped", "buffer_races", "accuracy"
    bool pass = true;
    // false: the run's fidelity cannot see what the check looks for (run.fidelity=field and
    // fifo_overruns); such a check passes and says so in `detail`
    bool evaluated = true;
    std::string detail;  // one line for report.json, with the totals
    // One line per failure, naming component and time: the first kMaxFailureLines of the
    // check, then one line counting the rest.
    std::vector<std::string> failures;
};

// A long failing run lists a bounded number of failures per check, so report.json and the
// memory that builds it do not grow with the run (1 600 default frames had 128 302 buffer
// races: 15.8 MB of report.json and ~100 MB more peak memory, for lines nobody reads).
constexpr size_t kMaxFailureLines = 50;

// Collects a check's failure lines up to kMaxFailureLines; the lines beyond are counted,
// not formatted, and close() adds "<check>: N more <what> not listed".
class FailureLines {
public:
    FailureLines(std::vector<std::string>& lines, std::string check)
        : lines_(lines), check_(std::move(check)) {}
    template <class MakeLine>
    void add(MakeLine&& make_line) {
        if (shown_ < kMaxFailureLines) {
            lines_.push_back(make_line());
            ++shown_;
        } else {
            ++omitted_;
        }
    }
    // Failures that have no line to offer (counted elsewhere, e.g. races kept only as a count).
    void count_more(uint64_t n) { omitted_ += n; }
    void close(const std::string& what);

private:
    std::vector<std::string>& lines_;
    std::string check_;
    size_t shown_ = 0;
    uint64_t omitted_ = 0;
};

// Relative error (%) of each frame's distance against the truth; none where either is missing.
std::vector<std::optional<double>> range_errors_pct(const RunObservations& obs);
// The same for the reference measurement (reference_cm) against the truth.
std::vector<std::optional<double>> reference_errors_pct(const RunObservations& obs);

std::vector<CheckResult> run_checks(const RunObservations& obs);

}  // namespace dm642
