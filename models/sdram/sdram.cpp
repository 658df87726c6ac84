#include "models/sdram/sdram.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/core/params.h"

namespace dm642 {

SdramGeometry sdram_geometry_from(const Config& config) {
    SdramGeometry g;
    g.banks = static_cast<uint32_t>(config.get_int("sdram.banks"));
    g.row_bits = static_cast<uint32_t>(config.get_int("sdram.row_bits"));
    g.col_bits = static_cast<uint32_t>(config.get_int("sdram.col_bits"));
    g.bus_bytes = static_cast<uint32_t>(config.get_int("emif.width_bits") / 8);
    g.size_bytes = static_cast<uint64_t>(config.get_int("sdram.size_mb")) << 20;
    return g;
}

SdramTiming sdram_timing_from(const Config& config) {
    SdramTiming t;
    t.cas_latency = static_cast<uint32_t>(config.get_int("sdram.cas_latency"));
    t.trcd = static_cast<uint32_t>(config.get_int("sdram.trcd"));
    t.trp = static_cast<uint32_t>(config.get_int("sdram.trp"));
    t.trc = static_cast<uint32_t>(config.get_int("sdram.trc"));
    t.refresh_enabled = config.get_bool("sdram.refresh_enabled");
    const double cycles =
        config.get_double("sdram.refresh_us") * config.get_double("emif.clock_mhz");
    t.refresh_period_cycles = static_cast<uint64_t>(std::llround(std::max(1.0, cycles)));
    return t;
}

double sequential_transfer_cycles(const SdramGeometry& g, const SdramTiming& t, uint64_t bytes,
                                  uint32_t burst_bytes, bool is_read) {
    if (bytes == 0 || burst_bytes == 0)
        return 0.0;
    const double bursts = std::ceil(static_cast<double>(bytes) / burst_bytes);
    const double beats = std::ceil(static_cast<double>(burst_bytes) / g.bus_bytes);
    const double rows = std::ceil(static_cast<double>(bytes) / g.row_bytes());
    const double first = std::min<double>(rows, g.banks);
    const double cas = is_read ? t.cas_latency : 0;
    const double t0 = bursts * (cas + beats) + first * t.trcd + (rows - first) * (t.trp + t.trcd);
    if (!t.refresh_enabled)
        return t0;
    const double b = static_cast<double>(g.row_bytes()) / burst_bytes;
    const double c = t.trp + t.trc + t.trcd * (b - 1) / b - t.trp * (g.banks - 1.0) - t.trp / b;
    return t0 / (1.0 - c / static_cast<double>(t.refresh_period_cycles));
}

Sdram::Sdram(SdramGeometry geometry, SdramTiming timing)
    : geometry_(geometry), timing_(timing), next_refresh_cycle_(timing.refresh_period_cycles) {
    if (geometry_.banks == 0 || geometry_.bus_bytes == 0 || geometry_.bus_bytes > 8 ||
        geometry_.size_bytes == 0) {
        throw std::invalid_argument("sdram: impossible geometry");
    }
    if (timing_.refresh_period_cycles == 0) {
        throw std::invalid_argument("sdram: refresh period must be positive");
    }
    open_row_.assign(geometry_.banks, 0);
    update_shifts();
}

namespace {

int log2_exact(uint64_t v) {
    if (v == 0 || (v & (v - 1)) != 0)
        return -1;
    int s = 0;
    while ((uint64_t{1} << s) != v)
        ++s;
    return s;
}

}  // namespace

void Sdram::update_shifts() {
    bus_shift_ = log2_exact(geometry_.bus_bytes);
    row_shift_ = log2_exact(geometry_.row_bytes());
    bank_shift_ = log2_exact(geometry_.banks);
    shifts_only_ = bus_shift_ >= 0 && row_shift_ >= 0 && bank_shift_ >= 0;
    if (shifts_only_) {
        bank_position_ = bus_shift_ + static_cast<int>(geometry_.col_bits);
        row_position_ = bank_position_ + bank_shift_;
        bank_mask_ = geometry_.banks - 1;
        row_mask_ = (uint64_t{1} << geometry_.row_bits) - 1;
    }
}

void Sdram::set_timing(const SdramTiming& timing) {
    if (timing.refresh_period_cycles == 0) {
        throw std::invalid_argument("sdram: refresh period must be positive");
    }
    // A new period applies from the next refresh on, as the hardware reloads its counter.
    if (timing.refresh_period_cycles != timing_.refresh_period_cycles) {
        next_refresh_cycle_ = busy_until_ + timing.refresh_period_cycles;
    }
    timing_ = timing;
}

void Sdram::set_geometry(uint32_t banks, uint32_t row_bits, uint32_t col_bits) {
    if (banks == 0)
        throw std::invalid_argument("sdram: impossible geometry");
    geometry_.banks = banks;
    geometry_.row_bits = row_bits;
    geometry_.col_bits = col_bits;
    open_row_.assign(banks, 0);
    update_shifts();
}

SdramAddress Sdram::decode(uint64_t offset) const {
    const uint64_t word = words_of(offset);
    SdramAddress a;
    a.col = static_cast<uint32_t>(word & ((uint64_t{1} << geometry_.col_bits) - 1));
    const uint64_t above = word >> geometry_.col_bits;
    const uint64_t row_mask = (uint64_t{1} << geometry_.row_bits) - 1;
    if (bank_shift_ >= 0) {
        a.bank = static_cast<uint32_t>(above & (geometry_.banks - 1));
        a.row = static_cast<uint32_t>((above >> bank_shift_) & row_mask);
    } else {
        a.bank = static_cast<uint32_t>(above % geometry_.banks);
        a.row = static_cast<uint32_t>((above / geometry_.banks) & row_mask);
    }
    return a;
}

void Sdram::close_all_rows() {
    std::fill(open_row_.begin(), open_row_.end(), 0u);
}

void Sdram::refresh_until(uint64_t& start_cycle) {
    if (!timing_.refresh_enabled) {
        // Keep the phase so re-enabling does not fire a burst of back-logged refreshes.
        if (next_refresh_cycle_ <= start_cycle) {
            const uint64_t p = timing_.refresh_period_cycles;
            next_refresh_cycle_ += ((start_cycle - next_refresh_cycle_) / p + 1) * p;
        }
        return;
    }
    const uint64_t p = timing_.refresh_period_cycles;
    // Refreshes that fell due while the bus was idle ran at their slot; skip all but the last
    // in bulk so a long idle gap costs no loop iterations.
    if (next_refresh_cycle_ >= busy_until_ && next_refresh_cycle_ + p <= start_cycle) {
        const uint64_t skipped = (start_cycle - next_refresh_cycle_) / p;
        stats_.refreshes += skipped;
        stats_.refresh_cycles += skipped * timing_.trc;
        next_refresh_cycle_ += skipped * p;
        busy_until_ = std::max(busy_until_, next_refresh_cycle_ - p + timing_.trc);
        close_all_rows();
    }
    while (next_refresh_cycle_ <= start_cycle) {
        // A refresh that falls due during a burst waits for the burst to finish. Refresh
        // needs every bank idle, so open rows are closed first (precharge all, tRP).
        const uint64_t begin = std::max(next_refresh_cycle_, busy_until_);
        const bool any_open =
            std::any_of(open_row_.begin(), open_row_.end(), [](uint32_t r) { return r != 0; });
        const uint64_t cost = (any_open ? timing_.trp : 0) + timing_.trc;
        busy_until_ = begin + cost;
        start_cycle = std::max(start_cycle, busy_until_);
        close_all_rows();
        ++stats_.refreshes;
        stats_.refresh_cycles += cost;
        next_refresh_cycle_ += p;
    }
}

uint64_t Sdram::burst_cycles(uint64_t offset, uint64_t bytes, bool is_read) const {
    if (bytes == 0)
        return 0;
    std::vector<uint32_t> rows = open_row_;
    uint64_t cycles = 0;
    const uint64_t row_bytes = geometry_.row_bytes();
    uint64_t pos = offset;
    const uint64_t end = offset + bytes;
    while (pos < end) {
        const uint64_t seg_end = std::min(end, (row_index(pos) + 1) * row_bytes);
        const SdramAddress a = decode(pos);
        cycles += activation_cycles(rows[a.bank], a.row);
        rows[a.bank] = a.row + 1;
        if (is_read)
            cycles += timing_.cas_latency;
        cycles += words_of(seg_end - 1) - words_of(pos) + 1;
        pos = seg_end;
    }
    return cycles;
}

SdramBurst Sdram::access(uint64_t earliest_cycle, uint64_t offset, uint64_t bytes, bool is_read) {
    if (bytes == 0 || offset >= geometry_.size_bytes || bytes > geometry_.size_bytes - offset) {
        throw std::out_of_range("sdram: burst outside the device");
    }
    SdramBurst b;
    uint64_t start = std::max(earliest_cycle, busy_until_);
    const uint64_t refreshes_before = stats_.refreshes;
    // refresh_until() changes nothing before the next refresh is due (the common case).
    if (next_refresh_cycle_ <= start)
        refresh_until(start);
    b.refreshes = static_cast<uint32_t>(stats_.refreshes - refreshes_before);
    b.start_cycle = start;

    uint64_t cycles = 0;
    const uint64_t row_bytes = geometry_.row_bytes();
    uint64_t pos = offset;
    const uint64_t end = offset + bytes;
    while (pos < end) {
        const uint64_t seg_end = std::min(end, (row_index(pos) + 1) * row_bytes);
        const SdramAddress a = decode(pos);
        cycles += activate(a.bank, a.row, b);
        if (is_read)
            cycles += timing_.cas_latency;
        const uint64_t beats = words_of(seg_end - 1) - words_of(pos) + 1;
        b.data_cycles += beats;
        cycles += beats;
        pos = seg_end;
    }
    return finish(b, cycles);
}

SdramSpan Sdram::time_burst_general(uint64_t earliest_cycle, uint64_t offset, uint64_t bytes,
                                    bool is_read) {
    const SdramBurst b = access(earliest_cycle, offset, bytes, is_read);
    return {b.start_cycle, b.end_cycle};
}

SdramRun Sdram::time_run(uint64_t arrival_cycle, uint64_t offset, uint64_t length,
                         uint32_t burst_bytes, bool is_read) {
    SdramRun run;
    run.end_cycle = arrival_cycle;
    const uint64_t stop = offset + length;
    uint64_t pos = offset;
    // Divisions by the burst size are shifts when it is a power of two (the default 128):
    // a 64-bit division costs tens of cycles, and this runs per EDMA burst and line fill.
    const bool burst_pow2 = (burst_bytes & (burst_bytes - 1)) == 0;
    const int burst_shift = burst_pow2 ? __builtin_ctz(burst_bytes) : 0;
    auto bursts_in = [&](uint64_t bytes) {
        return burst_pow2 ? bytes >> burst_shift : bytes / burst_bytes;
    };
    uint64_t chunk_end = std::min(stop, (bursts_in(pos) + 1) * burst_bytes);
    if (chunk_end == stop && length > 0) {  // one chunk (every EDMA burst at the defaults)
        const SdramSpan span = time_burst(arrival_cycle, offset, length, is_read);
        return {span.end_cycle, 1, span.end_cycle - span.start_cycle,
                span.end_cycle - arrival_cycle};
    }
    // A full chunk in the row its predecessor left open: a row hit of a fixed cost.
    const uint64_t full_beats = words_of(burst_bytes);
    const uint64_t hit_cycles = full_beats + (is_read ? timing_.cas_latency : 0);
    const bool full_chunks_are_whole_words =
        shifts_only_ && (burst_bytes & (geometry_.bus_bytes - 1)) == 0;
    while (pos < stop) {
        const SdramSpan span = time_burst(run.end_cycle, pos, chunk_end - pos, is_read);
        run.busy_cycles += span.end_cycle - span.start_cycle;
        run.max_latency_cycles = std::max(run.max_latency_cycles, span.end_cycle - run.end_cycle);
        ++run.bursts;
        run.end_cycle = span.end_cycle;
        const uint64_t row = row_index(chunk_end - 1);
        pos = chunk_end;
        chunk_end = std::min(stop, pos + burst_bytes);
        if (!full_chunks_are_whole_words || pos >= stop || next_refresh_cycle_ <= run.end_cycle)
            continue;
        // The full chunks that follow inside the same row (none when pos starts the next
        // one), before the next refresh falls due (time_burst refreshes first when a burst
        // would start at or after it), and inside the device (beyond it time_burst throws).
        const uint64_t row_end = (row + 1) << row_shift_;
        const uint64_t limit = std::min({stop, row_end, geometry_.size_bytes});
        uint64_t hits = limit > pos ? bursts_in(limit - pos) : 0;
        if (hits == 0)
            continue;
        // Hit j starts at end + j * hit_cycles, which must stay before the refresh.
        const uint64_t to_refresh = next_refresh_cycle_ - run.end_cycle;
        if ((hits - 1) * hit_cycles >= to_refresh)
            hits = (to_refresh + hit_cycles - 1) / hit_cycles;
        stats_.bursts += hits;
        stats_.row_hits += hits;
        stats_.data_cycles += hits * full_beats;
        stats_.busy_cycles += hits * hit_cycles;
        busy_until_ = run.end_cycle + hits * hit_cycles;
        run.busy_cycles += hits * hit_cycles;
        run.max_latency_cycles = std::max(run.max_latency_cycles, hit_cycles);
        run.bursts += hits;
        run.end_cycle = busy_until_;
        pos += hits * burst_bytes;
        chunk_end = std::min(stop, pos + burst_bytes);
    }
    return run;
}

uint64_t Sdram::activation_cycles(uint32_t open, uint32_t row) const {
    if (open == row + 1)
        return 0;                                         // row hit
    return (open == 0 ? 0 : timing_.trp) + timing_.trcd;  // idle bank: tRCD; conflict: + tRP
}

uint64_t Sdram::activate(uint32_t bank, uint32_t row, SdramBurst& b) {
    uint32_t& open = open_row_[bank];
    if (open == row + 1)
        ++b.row_hits;
    else if (open == 0)
        ++b.row_idle;
    else
        ++b.row_conflicts;
    const uint64_t cycles = activation_cycles(open, row);
    open = row + 1;
    return cycles;
}

SdramBurst Sdram::finish(SdramBurst& b, uint64_t cycles) {
    b.end_cycle = b.start_cycle + cycles;
    busy_until_ = b.end_cycle;
    ++stats_.bursts;
    stats_.row_hits += b.row_hits;
    stats_.row_idle += b.row_idle;
    stats_.row_conflicts += b.row_conflicts;
    stats_.data_cycles += b.data_cycles;
    stats_.busy_cycles += cycles;
    return b;
}

}  // namespace dm642
