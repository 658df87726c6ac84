// Faults of a scenario on the Board, and what the run detected (docs/scenario-format.md
// "faults", docs/report-format.md "faults"): the scenario's fault list becomes the board's
// injection plan, and after the run the video-input monitor's incidents become the
// `video_input` check and report.json's `faults` section (each injected fault with what was
// seen of it, by component and time).
#pragma once

#include <nlohmann/json.hpp>

#include <vector>

#include "models/board/board.h"
#include "tb/run/checks.h"
#include "tb/scenario/scenario.h"

namespace dm642 {

// The scenario's faults as the board injects them; frame_drop needs none (it is in the
// cameras' drop lists), so the result may be shorter than scenario.faults.
std::vector<BoardFault> board_faults(const Scenario& scenario);

struct FaultReport {
    // "video_input": fails on sync errors, lines the port could not capture, silent input
    // and fields of the wrong length. Missing whole frames are listed, not failed: the
    // firmware's frames_dropped check and expect.max_drops judge what they cost.
    CheckResult check;
    nlohmann::json json;  // report.json "faults"
};

// Call after the simulation, with the board that ran the scenario.
FaultReport check_faults(const Scenario& scenario, Board& board);

}  // namespace dm642
