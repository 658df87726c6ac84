// Background EMIF traffic as another bus master (DESIGN.md 5.5: a trace of time, bytes,
// read/write). Each request is issued at its time as bursts of emif.burst_bytes through the
// EMIF's burst API, so it competes with the EDMA by priority at burst granularity. Requests
// are served in order; one that is still running when the next falls due delays it (the
// master has one outstanding request, like a peripheral DMA).
#pragma once

#include <systemc>

#include <cstdint>
#include <vector>

#include "models/emif/emif.h"

namespace dm642 {

struct TrafficRequest {
    sc_core::sc_time time;  // issue time (absolute)
    uint32_t bytes = 0;
    bool is_read = true;
    uint64_t offset = 0;  // from kSdramBase
};

struct TrafficStats {
    uint64_t requests_done = 0;
    uint64_t bytes = 0;
    uint64_t late_starts = 0;  // requests issued after their time (the previous one ran over)
    sc_core::sc_time max_request_latency = sc_core::SC_ZERO_TIME;  // issue time -> last burst
};

class EmifTrafficMaster : public sc_core::sc_module {
public:
    SC_HAS_PROCESS(EmifTrafficMaster);

    // priority: 0 = urgent .. 3 = low (default low: background traffic yields to the EDMA).
    EmifTrafficMaster(sc_core::sc_module_name name, Emif& emif, std::vector<TrafficRequest> trace,
                      uint8_t priority = 3, uint16_t stream = 0);

    const TrafficStats& stats() const { return stats_; }

private:
    void run();

    Emif& emif_;
    std::vector<TrafficRequest> trace_;
    uint8_t priority_;
    uint16_t stream_;
    TrafficStats stats_;
};

}  // namespace dm642
