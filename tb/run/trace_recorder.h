// The recorder behind `dm642tb run`'s timeline.json and waves.vcd (DESIGN.md 5.4): built
// after the firmware and before sc_start, it listens to the Board's models through their
// observer hooks and keeps a TraceData (tb/run/trace_format.h):
//   - CPU spans per context with their activity label (C64xCore span listeners),
//   - every EDMA transfer request (Edma TR observers),
//   - each capture FIFO's level around every EDMA read (VideoPort fill observers), coalesced
//     per TR to the TR's peak and its final level (the saw-tooth's top and bottom), so the
//     size grows with TRs, not with bursts,
//   - system event edges at the interrupt selector and the core's IFR.
// After the simulation, finish() closes the CPU owner's open span and adds the firmware's
// published frames, buffer ownership and races; write() writes both files atomically.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <unordered_map>
#include <vector>

#include "tb/run/trace_format.h"

namespace sc_core {
class sc_time;
}

namespace dm642 {

class Board;
class Config;
class ExecContext;
class RangingFirmware;
struct EdmaTrRecord;
struct FrameResult;

class TraceRecorder {
public:
    // Reads run.trace (false: attaches nothing, writes nothing), run.trace_ms (the recorded
    // window from t = 0) and run.timeline_fill_us (the timeline's FIFO counter window).
    TraceRecorder(Board& board, RangingFirmware& firmware, const Config& config);
    TraceRecorder(const TraceRecorder&) = delete;
    TraceRecorder& operator=(const TraceRecorder&) = delete;

    // Call once after the last sc_start.
    void finish(const std::vector<FrameResult>& frames);
    // Complete only after finish(): until then spans, transfers and fills sit in the deques
    // below, and frames, ownership and races are not collected yet.
    const TraceData& data() const { return data_; }
    // timeline.json and waves.vcd in `dir`, each through write_text_atomic; with run.trace
    // false, removes those of an earlier run instead.
    void write(const std::string& dir) const;

private:
    struct Pending {
        std::vector<TraceData::FillSample> samples;
    };
    void on_span(const ExecContext& ctx, const sc_core::sc_time& begin,
                 const sc_core::sc_time& end);
    void on_tr(const EdmaTrRecord& r);
    void on_fill(unsigned port, unsigned component, const sc_core::sc_time& t,
                 uint32_t level_before, uint32_t level_after);
    void flush_fill(size_t fifo, bool coalesce);
    uint32_t label_index(const std::string& label);
    void sync_contexts();

    Board& board_;
    const RangingFirmware& firmware_;
    TraceData data_;
    // The three tracks that grow with every TR are collected in deques and copied into data_
    // once by finish(): a growing vector copied and re-faulted its content at each doubling,
    // inside the simulation (3% of its CPU time on traces/default).
    std::deque<TraceData::Span> spans_;
    std::deque<TraceData::Transfer> transfers_;
    std::deque<TraceData::FillSample> fills_;
    std::unordered_map<const ExecContext*, uint32_t> context_index_;
    std::unordered_map<std::string, uint32_t> label_index_;
    std::array<int, 64> channel_fifo_{};         // EDMA channel -> index into data_.fifos, -1 none
    std::vector<std::array<int, 3>> port_fifo_;  // [port][component] -> fifo index, -1 none
    std::vector<Pending> pending_;               // per fifo: samples since its last TR
    // Events at or after this time are not recorded (run.trace_ms; max = no window).
    uint64_t window_end_ps_ = UINT64_MAX;
    bool in_window(uint64_t t_ps) const { return t_ps < window_end_ps_; }
    bool enabled_ = true;
    bool finished_ = false;
};

}  // namespace dm642
