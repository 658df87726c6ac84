// The pictures of report.md (docs/report-format.md): gnuplot plots of the frame time against
// the budget and of the video-port FIFO fill over time, and the paper's Fig. 9 steps as PNGs
// for the first ranged frame. Every file is a function of the simulation only (no dates, no
// host data), so two runs of the same scenario write the same bytes.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <systemc>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tb/run/checks.h"

namespace dm642 {

class Board;

// Peak fill of every capture FIFO per time bin, from VideoPort fill observers (the level just
// before each EDMA read, the saw-tooth's peak). Binned as it arrives, so a run holds a few
// bytes per bin, not every sample; and at most kMaxBins bins per FIFO: when a run outgrows
// them (32.768 s at the first width), adjacent bins merge and the width doubles, so memory
// stays flat however long the run (the plot shows at most 2000 points per FIFO anyway).
class FifoFillLog {
public:
    static constexpr double kFirstBinMs = 0.5;
    static constexpr size_t kMaxBins = size_t{1} << 16;
    static constexpr uint32_t kNoSample = 0xFFFFFFFFu;

    // Listens to VP0..VP(ports-1), call before sc_start.
    void attach(Board& board, unsigned ports);
    // One FIFO's series (attach() adds them all): record() finds port P's FIFO F at index
    // P * 3 + F, so series go in that order.
    void add_series(unsigned port, unsigned fifo, uint32_t capacity) {
        series_.push_back({port, fifo, capacity, {}, 0});
    }

    struct Series {
        unsigned port = 0;
        unsigned fifo = 0;  // 0 = Y, 1 = Cb, 2 = Cr
        uint32_t capacity = 0;
        std::vector<uint32_t> peak;  // per bin; kNoSample where the bin had no sample
        uint64_t reads = 0;          // EDMA reads recorded
    };
    const std::vector<Series>& series() const { return series_; }
    // Width of every series' bins now: kFirstBinMs times a power of two.
    double bin_ms() const { return static_cast<double>(bin_ps_) / 1e9; }

    void record(unsigned port, unsigned fifo, const sc_core::sc_time& t, uint32_t level);

private:
    void double_bin_width();

    std::vector<Series> series_;
    // Integer picoseconds: the same bin for the same time on every run and machine.
    uint64_t bin_ps_ = static_cast<uint64_t>(kFirstBinMs * 1e9);
};

struct FigureInputs {
    std::string out_dir;
    double budget_ms = 0;
    int max_disparity = 0;  // top of the Fig. 9 colour scale (algo.max_disparity)
    // The paper's ranging time (mean of ground_truth.reference_ms.dsp), 0 = none.
    double reference_frame_ms = 0;
    // run.figures: false draws nothing, removes the figure files of an earlier run in
    // out_dir, and says so in plots_note (kFiguresOffNote).
    bool draw = true;
};

constexpr const char* kFiguresOffNote = "not drawn (run.figures=false)";

// Writes frame_time.svg and fifo_fill.svg with gnuplot (command: $DM642TB_GNUPLOT, default
// "gnuplot"), and fig9_left.png, fig9_raw.png, fig9_confidence.png, fig9_final.png,
// fig9_scale.png from the first frame that kept its stage maps. Each file is written to a
// temporary name and renamed. Returns report.json's "figures" object: the files written and,
// when gnuplot is missing or fails, a one-line note instead of the plots (the run goes on).
nlohmann::json write_report_figures(const FigureInputs& in, const RunObservations& obs,
                                    const FifoFillLog& fills);

// A disparity map (CV_32FC1, negative = none) as BGR: 0 .. max_disparity on OpenCV's turbo
// scale (blue = far, red = near), black where there is no disparity.
cv::Mat colour_disparity(const cv::Mat& disparity, int max_disparity);

}  // namespace dm642
