// The run's checkers (DESIGN.md 3 step 4): what a finished simulation is judged on. Each check
// is a pure function of what the run observed, so report.json and the exit code agree by
// construction: exit 1 iff some CheckResult has pass = false.
#pragma once

#include <systemc>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tb/firmware/ranging_firmware.h"

namespace dm642 {

// One FIFO of one video port that dropped bytes for lack of room.
struct FifoOverrun {
    unsigned port = 0;
    const char* fifo = "Y";  // "Y", "Cb", "Cr"
    uint64_t dropped_bytes = 0;
    sc_core::sc_time first;  // the first dropped byte
};

struct RunObservations {
    std::vector<FrameResult> frames;
    double budget_ms = 0;
    std::vector<FifoOverrun> overruns;
    uint64_t frames_dropped = 0;
    std::vector<BufferRace> races;
    // Per frame (same order as frames): the ground-truth distance, when the scenario has one.
    std::vector<std::optional<double>> truth_cm;
    // Gates (scenario expect.*).
    uint64_t max_overruns = 0;
    uint64_t max_races = 0;
    std::optional<uint64_t> max_drops;   // none = drops are reported, not gated
    std::optional<double> accuracy_pct;  // minimum mean accuracy (100 - error %)
};

struct CheckResult {
    std::string name;  // "budget", "fifo_overruns", "frames_dropped", "buffer_races", "accuracy"
    bool pass = true;
    std::string detail;                 // one line for report.json
    std::vector<std::string> failures;  // one line per failure: component and time
};

// Relative error (%) of each frame's distance against the truth; none where either is missing.
std::vector<std::optional<double>> range_errors_pct(const RunObservations& obs);

std::vector<CheckResult> run_checks(const RunObservations& obs);

}  // namespace dm642
