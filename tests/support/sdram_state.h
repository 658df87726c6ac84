// Whether two SDRAM devices ended in the same state: the tests that check one way of timing
// bursts against another (access / time_burst / time_run, b_transport / time_access).
#pragma once

#include <gtest/gtest.h>

#include "models/sdram/sdram.h"
#include "tests/support/same_fields.h"

namespace dm642::testing {

// The bus timeline, the refresh schedule and every statistic agree; the failure names the
// first field that differs.
inline ::testing::AssertionResult same_sdram_state(const Sdram& got, const Sdram& want) {
    const SdramStats& x = want.stats();
    const SdramStats& y = got.stats();
    return same_fields({
        {"busy_until", got.busy_until(), want.busy_until()},
        {"next_refresh_cycle", got.next_refresh_cycle(), want.next_refresh_cycle()},
        {"bursts", y.bursts, x.bursts},
        {"row_hits", y.row_hits, x.row_hits},
        {"row_idle", y.row_idle, x.row_idle},
        {"row_conflicts", y.row_conflicts, x.row_conflicts},
        {"refreshes", y.refreshes, x.refreshes},
        {"refresh_cycles", y.refresh_cycles, x.refresh_cycles},
        {"data_cycles", y.data_cycles, x.data_cycles},
        {"busy_cycles", y.busy_cycles, x.busy_cycles},
    });
}

}  // namespace dm642::testing
