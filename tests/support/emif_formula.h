// The closed forms of docs/models/emif.md ("Timing formula"), written out independently of
// the model's timeline so the benches can check the model against the documented derivation.
#pragma once

#include <algorithm>
#include <cstdint>

#include "models/emif/emif.h"

namespace dm642::testing {

// ECLK cycles of a sequential read of `bytes` in `burst`-byte bursts from offset 0 with the bus
// otherwise idle and no refresh: every burst pays CL + burst/width beats; each row change pays
// an activation, tRCD for the first row of each bank, tRP + tRCD afterwards.
inline uint64_t emif_sequential_read_cycles(const EmifConfig& c, uint64_t bytes, uint32_t burst) {
    const uint64_t bursts = bytes / burst;
    const uint64_t beats = burst / c.geometry.bus_bytes;
    const uint64_t rows = bytes / c.geometry.row_bytes();
    const uint64_t first_rows = std::min<uint64_t>(rows, c.geometry.banks);
    return bursts * (c.timing.cas_latency + beats) + first_rows * c.timing.trcd +
           (rows - first_rows) * (c.timing.trp + c.timing.trcd);
}

// Cost of one refresh to a sequential stream: precharge all (tRP) and tRC; re-opening the row
// it closed (tRCD, when it lands mid-row); minus the precharges it saves, since every other
// bank's next activation now finds the bank idle (and the next bank's too when it lands on a
// row change). b = bursts per row.
inline double emif_refresh_cost_cycles(const EmifConfig& c, uint32_t burst) {
    const double b = static_cast<double>(c.geometry.row_bytes()) / burst;
    const double banks = c.geometry.banks;
    return c.timing.trp + c.timing.trc + c.timing.trcd * (b - 1) / b - c.timing.trp * (banks - 1) -
           c.timing.trp / b;
}

}  // namespace dm642::testing
