#include "models/emif/traffic.h"

#include <algorithm>
#include <stdexcept>

namespace dm642 {

EmifTrafficMaster::EmifTrafficMaster(sc_core::sc_module_name name, Emif& emif,
                                     std::vector<TrafficRequest> trace, uint8_t priority,
                                     uint16_t stream)
    : sc_core::sc_module(name),
      emif_(emif),
      trace_(std::move(trace)),
      priority_(priority),
      stream_(stream) {
    const uint64_t size = emif_.sdram().geometry().size_bytes;
    for (const TrafficRequest& r : trace_) {
        if (r.bytes == 0 || r.offset >= size || r.bytes > size - r.offset) {
            throw std::invalid_argument(std::string(this->name()) +
                                        ": traffic request outside the SDRAM");
        }
    }
    std::stable_sort(
        trace_.begin(), trace_.end(),
        [](const TrafficRequest& a, const TrafficRequest& b) { return a.time < b.time; });
    SC_THREAD(run);
}

void EmifTrafficMaster::run() {
    const uint32_t burst = emif_.config().burst_bytes;
    BurstRequest req;
    req.master = MasterKind::kTraffic;
    req.priority = priority_;
    req.channel = stream_;
    for (const TrafficRequest& r : trace_) {
        const sc_core::sc_time now = sc_core::sc_time_stamp();
        if (r.time > now) {
            sc_core::wait(r.time - now);
        } else if (r.time < now) {
            ++stats_.late_starts;
        }
        req.is_read = r.is_read;
        // Bursts end at burst-size boundaries, as the EMIF splits b_transport accesses.
        for (uint64_t pos = r.offset; pos < r.offset + r.bytes;) {
            const uint64_t end = std::min<uint64_t>(r.offset + r.bytes, (pos / burst + 1) * burst);
            req.offset = pos;
            req.bytes = static_cast<uint32_t>(end - pos);
            emif_.transfer_burst(req);
            pos = end;
        }
        ++stats_.requests_done;
        stats_.bytes += r.bytes;
        stats_.max_request_latency =
            std::max(stats_.max_request_latency, sc_core::sc_time_stamp() - r.time);
    }
}

}  // namespace dm642
