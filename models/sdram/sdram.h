// SDRAM device timing state behind EMIF A CE0: banks with their open rows, CAS latency, tRCD,
// tRP, tRC and auto-refresh. Plain C++ (no SystemC): the EMIF asks it for the cycle at which
// a burst can start and ends, so a burst's timing is computed, never stepped beat by beat.
// All times are ECLK cycles counted from t = 0 (ClockDomain converts them to sc_time).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace dm642 {

class Config;

struct SdramGeometry {
    uint32_t banks = 4;      // SDCTL.SDBSZ
    uint32_t row_bits = 12;  // SDCTL.SDRSZ
    uint32_t col_bits = 8;   // SDCTL.SDCSZ
    uint32_t bus_bytes = 8;  // EMIF data width / 8 (one column = one bus word)
    uint64_t size_bytes = 32ull << 20;

    // One row of one bank: 2^col_bits bus words (2 KiB for 8 column bits on 64 bits).
    uint64_t row_bytes() const { return (uint64_t{1} << col_bits) * bus_bytes; }
};

struct SdramTiming {
    uint32_t cas_latency = 3;  // READ to first data
    uint32_t trcd = 2;         // ACTV to READ/WRITE
    uint32_t trp = 2;          // PRE to ACTV
    uint32_t trc = 6;          // REFR to ACTV: the refresh steals this many cycles
    bool refresh_enabled = true;
    uint64_t refresh_period_cycles = 2075;  // SDTIM.PERIOD
};

// Reads sdram.* (and emif.width_bits, emif.clock_mhz for the refresh period).
SdramGeometry sdram_geometry_from(const Config& config);
SdramTiming sdram_timing_from(const Config& config);

// Closed form of docs/models/sdram.md: ECLK cycles to stream `bytes` from a row-aligned
// offset in bursts of `burst_bytes` (dividing the row size) with the bus otherwise idle,
// refresh included when enabled. For the cost model's L2-miss and EDMA time estimates.
double sequential_transfer_cycles(const SdramGeometry& g, const SdramTiming& t, uint64_t bytes,
                                  uint32_t burst_bytes, bool is_read);

struct SdramAddress {
    uint32_t bank = 0;
    uint32_t row = 0;
    uint32_t col = 0;
};

// What one burst cost. A burst may span a row boundary; it then has one activation per row.
struct SdramBurst {
    uint64_t start_cycle = 0;    // first command cycle (after any refresh it was pushed behind)
    uint64_t end_cycle = 0;      // cycle after the last data beat; the bus is free from here
    uint32_t row_hits = 0;       // row segments that found their row open
    uint32_t row_idle = 0;       // segments that activated a row in a precharged bank (tRCD)
    uint32_t row_conflicts = 0;  // segments that closed another row first (tRP + tRCD)
    uint32_t refreshes = 0;      // refreshes performed just before this burst
    uint64_t data_cycles = 0;    // bus beats
};

// When a burst held the data bus: what the EMIF's TLM path needs of an SdramBurst.
struct SdramSpan {
    uint64_t start_cycle = 0;
    uint64_t end_cycle = 0;
};

// What a run of bursts cost (Sdram::time_run): what the EMIF's statistics need of it.
struct SdramRun {
    uint64_t end_cycle = 0;    // the last burst's end
    uint64_t bursts = 0;       // bursts the run was split into
    uint64_t busy_cycles = 0;  // sum of the bursts' spans (start to end)
    // Largest end minus arrival of one burst; the first burst arrives at the run's arrival,
    // each further one at its predecessor's end.
    uint64_t max_latency_cycles = 0;
};

struct SdramStats {
    uint64_t bursts = 0;
    uint64_t row_hits = 0;
    uint64_t row_idle = 0;
    uint64_t row_conflicts = 0;
    uint64_t refreshes = 0;
    uint64_t refresh_cycles = 0;  // cycles the bus was held by refresh
    uint64_t data_cycles = 0;
    uint64_t busy_cycles = 0;  // activation + CAS + data cycles of all bursts
};

class Sdram {
public:
    // Throws std::invalid_argument on an impossible geometry (0 banks, width not 1..8 bytes).
    Sdram(SdramGeometry geometry, SdramTiming timing);

    const SdramGeometry& geometry() const { return geometry_; }
    const SdramTiming& timing() const { return timing_; }
    const SdramStats& stats() const { return stats_; }

    // Register writes (SDCTL, SDTIM, SDEXT) change the timing at run time; the refresh
    // schedule keeps its phase.
    void set_timing(const SdramTiming& timing);
    // SDCTL geometry fields; the size stays. Closes every row (the address map changed).
    void set_geometry(uint32_t banks, uint32_t row_bits, uint32_t col_bits);
    uint64_t next_refresh_cycle() const { return next_refresh_cycle_; }

    // Column in the low bits, then bank, then row (assumption, docs/models/sdram.md).
    SdramAddress decode(uint64_t offset) const;

    // Cycle from which the data bus is free.
    uint64_t busy_until() const { return busy_until_; }

    // Serves one burst of `bytes` at `offset`, starting no earlier than `earliest_cycle` and
    // not before the bus is free; performs the refreshes that fall due before it. Updates the
    // open rows and the bus timeline. bytes must be > 0 and offset + bytes <= size.
    SdramBurst access(uint64_t earliest_cycle, uint64_t offset, uint64_t bytes, bool is_read);

    // access() for a caller that needs only the span (the EMIF's TLM path: every EDMA burst
    // and line fill, ~10^6 calls per traces/default run): the same state changes, without
    // building the per-burst record on the common path (a burst inside one row, no refresh
    // due, power-of-two geometry). Inline: the EMIF calls it per chunk, and the call was a
    // fifth of its cost.
    SdramSpan time_burst(uint64_t earliest_cycle, uint64_t offset, uint64_t bytes, bool is_read) {
        const uint64_t start = std::max(earliest_cycle, busy_until_);
        // The common case in a straight line, with the arithmetic of access()'s loop for one
        // row segment (SdramTimeBurst.IsAccessWithoutTheRecord compares the two call by call).
        const uint64_t last = offset + bytes - 1;
        if (!shifts_only_ || next_refresh_cycle_ <= start || bytes == 0 ||
            offset >= geometry_.size_bytes || bytes > geometry_.size_bytes - offset ||
            (offset >> row_shift_) != (last >> row_shift_)) {
            return time_burst_general(earliest_cycle, offset, bytes, is_read);
        }
        const auto bank = static_cast<uint32_t>((offset >> bank_position_) & bank_mask_);
        const auto row = static_cast<uint32_t>((offset >> row_position_) & row_mask_);
        const uint64_t beats = (last >> bus_shift_) - (offset >> bus_shift_) + 1;
        uint32_t& open = open_row_[bank];
        uint64_t cycles = beats + (is_read ? timing_.cas_latency : 0);
        if (open == row + 1) {
            ++stats_.row_hits;
        } else if (open == 0) {
            ++stats_.row_idle;
            cycles += timing_.trcd;
        } else {
            ++stats_.row_conflicts;
            cycles += timing_.trp + timing_.trcd;
        }
        open = row + 1;
        ++stats_.bursts;
        stats_.data_cycles += beats;
        stats_.busy_cycles += cycles;
        busy_until_ = start + cycles;
        return {start, busy_until_};
    }

    // time_burst() for each `burst_bytes`-aligned chunk of [offset, offset + length), each
    // arriving at its predecessor's end, the first at `arrival_cycle`: what the EMIF serves
    // for one TLM access. The row hits that follow a chunk in its row are counted in one
    // step (a line fill run is 4 chunks on average, a CPU copy more), which gives the same
    // state and the same run as the chunk-by-chunk calls (SdramTimeRun tests compare them).
    // burst_bytes must be > 0.
    SdramRun time_run(uint64_t arrival_cycle, uint64_t offset, uint64_t length,
                      uint32_t burst_bytes, bool is_read);

    // What access() would cost from `start_cycle` with the current bank state, ignoring
    // refresh and the timeline (for the cost model and tests); no state change.
    uint64_t burst_cycles(uint64_t offset, uint64_t bytes, bool is_read) const;

    void close_all_rows();

private:
    // time_burst() off its straight line: access() and the span of its record.
    SdramSpan time_burst_general(uint64_t earliest_cycle, uint64_t offset, uint64_t bytes,
                                 bool is_read);
    void refresh_until(uint64_t& start_cycle);
    // Cycles to open `row` in a bank whose open_row_ entry is `open`: 0 on a row hit, tRCD in
    // a precharged bank, tRP + tRCD on a conflict (access() and burst_cycles() agree by this).
    uint64_t activation_cycles(uint32_t open, uint32_t row) const;
    // One row segment of burst b: opens `row` in `bank` (counting a hit, an idle bank or a
    // conflict in b) and returns the activation cycles.
    uint64_t activate(uint32_t bank, uint32_t row, SdramBurst& b);
    // Ends b `cycles` after its start: the bus timeline and the statistics.
    SdramBurst finish(SdramBurst& b, uint64_t cycles);
    // Division by the bus width, the row size and the bank count: shifts when they are
    // powers of two (every DM642 configuration), divisions otherwise. access() runs once per
    // burst, so the divisions were a visible share of a run.
    void update_shifts();
    uint64_t words_of(uint64_t offset) const {
        return bus_shift_ >= 0 ? offset >> bus_shift_ : offset / geometry_.bus_bytes;
    }
    uint64_t row_index(uint64_t offset) const {
        return row_shift_ >= 0 ? offset >> row_shift_ : offset / geometry_.row_bytes();
    }

    SdramGeometry geometry_;
    SdramTiming timing_;
    // open_row_[bank] = row + 1, 0 = precharged.
    std::vector<uint32_t> open_row_;
    uint64_t busy_until_ = 0;
    uint64_t next_refresh_cycle_;
    SdramStats stats_;
    int bus_shift_ = -1;  // -1: not a power of two
    int row_shift_ = -1;
    int bank_shift_ = -1;
    bool shifts_only_ = false;  // all three are powers of two: time_burst() has a fast path
    // With shifts_only_: where the bank and row fields start in a byte offset, and their masks.
    int bank_position_ = 0;
    int row_position_ = 0;
    uint64_t bank_mask_ = 0;
    uint64_t row_mask_ = 0;
};

}  // namespace dm642
