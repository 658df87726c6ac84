// What `dm642tb run` puts in timeline.json (Chrome trace event format) and waves.vcd
// (DESIGN.md 5.4), as plain data, and the two writers. No SystemC here: the recorder
// (tb/run/trace_recorder.h) fills a TraceData during the simulation, and the writers are pure
// functions of it, so they are tested on hand-made data and their bytes depend on nothing but
// the simulated events (no host time, fixed number formatting).
//
// Times are picoseconds of simulated time from t = 0 (the kernel's resolution), so nothing is
// rounded until the writers print them.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace dm642 {

struct TraceData {
    // One execution context of the C64x core (a DSP/BIOS HWI, SWI or TSK).
    struct Context {
        std::string name;
        std::string kind;  // "HWI", "SWI" or "TSK"
        int priority = 0;
    };
    // A contiguous time the context owned the CPU with one activity label.
    struct Span {
        uint32_t context = 0;  // index into contexts
        uint32_t label = 0;    // index into labels
        uint64_t begin_ps = 0;
        uint64_t end_ps = 0;
    };
    // One finished EDMA transfer request.
    struct Transfer {
        unsigned channel = 0;  // 0..63, 64 = QDMA
        unsigned queue = 0;    // 0 urgent .. 3 low
        uint64_t event_ps = 0;
        uint64_t start_ps = 0;  // first read issued
        uint64_t end_ps = 0;    // last write done
        uint64_t bytes = 0;
        bool final = false;  // the transfer's last TR (TCINT)
        bool error = false;
    };
    // A video port FIFO (a counter track, a VCD vector).
    struct Fifo {
        unsigned port = 0;
        unsigned component = 0;  // 0 Y, 1 Cb, 2 Cr
        unsigned channel = 0;    // the EDMA channel that drains it
        uint32_t capacity = 0;   // bytes
    };
    struct FillSample {
        uint32_t fifo = 0;  // index into fifos
        uint64_t t_ps = 0;
        uint32_t level = 0;  // bytes
    };
    // An edge of a system event at the interrupt selector (irq_event ids).
    struct IrqEdge {
        unsigned event_id = 0;
        uint64_t t_ps = 0;
    };
    // The core's interrupt flag register after a change.
    struct IfrChange {
        uint64_t t_ps = 0;
        uint32_t ifr = 0;
    };
    // One published ranging (FrameResult), between its two CLK_gethtime reads.
    struct Frame {
        uint64_t index = 0;
        uint64_t begin_ps = 0;
        uint64_t end_ps = 0;
        double ranging_ms = 0;
        int64_t features = 0;
    };
    // A ring slot of one camera owned by the ranging task.
    struct Ownership {
        unsigned camera = 0;
        unsigned buffer = 0;
        uint64_t begin_ps = 0;
        uint64_t end_ps = 0;
    };
    // An EDMA write into a buffer the task owned (the race checker's finding).
    struct Race {
        unsigned camera = 0;
        unsigned buffer = 0;
        unsigned channel = 0;
        uint64_t t_ps = 0;
    };

    std::vector<Context> contexts;
    std::vector<std::string> labels;
    std::vector<Span> spans;
    std::vector<Transfer> transfers;
    std::vector<Fifo> fifos;
    std::vector<FillSample> fills;
    std::vector<IrqEdge> irqs;
    std::vector<unsigned> irq_lines;  // event ids always declared in the VCD (the board's wiring)
    std::vector<IfrChange> ifr;
    std::vector<Frame> frames;
    std::vector<Ownership> ownership;
    std::vector<Race> races;
    uint64_t end_ps = 0;  // simulated time at the end of the run
    // timeline.json keeps, per FIFO and window of this length, the lowest and the highest
    // level (in time order); 0 = every sample. waves.vcd always has every sample.
    uint64_t fill_window_ps = 0;
};

// Name of a system event id ("EDMA_INT", "TINT0", ...; "EVT<n>" for ids without one).
std::string irq_event_name(unsigned event_id);
// "VP0 Y", "VP1 Cb", ...
std::string fifo_label(const TraceData::Fifo& fifo);
// "12.346": microseconds with three decimals, rounded to the nanosecond (the resolution the
// trace viewers import JSON timestamps at).
std::string format_us(uint64_t ps);
// Per FIFO, the lowest and the highest sample of each window of `window_ps` (in time order,
// one sample when they coincide); every sample when window_ps is 0.
std::vector<TraceData::FillSample> decimate_fills(const std::vector<TraceData::FillSample>& fills,
                                                  size_t fifos, uint64_t window_ps);

// The Chrome trace event JSON object (one event per line): process "DM642"; a thread per CPU
// context (task and ISR spans, "X", named by activity), the frames and buffer ownership, the
// interrupt edges ("i"), one thread per EDMA channel (a "X" per TR), a counter ("C") per FIFO
// (decimated per fill_window_ps). Each writer hands its text to `sink` in pieces of ~1 MiB,
// so a long trace window is never held whole as one string.
using TextSink = std::function<void(std::string_view)>;
void write_timeline_json(const TraceData& data, const TextSink& sink);

// A VCD file (timescale 1 ps): IRQ edges as `event` variables, the core's IFR, one running
// flag per CPU context, one level per FIFO. Changes are written in time order, one value per
// variable and time (the last one recorded), only when the value changes.
void write_waves_vcd(const TraceData& data, const TextSink& sink);

// The same texts whole.
std::string make_timeline_json(const TraceData& data);
std::string make_waves_vcd(const TraceData& data);

}  // namespace dm642
