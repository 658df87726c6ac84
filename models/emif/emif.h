// EMIF A of the DM642 with SDRAM on CE0 (0x80000000). Two TLM targets the board maps
// separately: the register block (EmifRegisters at 0x01800000) and the CE0 data window
// (`data`). Timing is a busy-until timeline of the SDRAM data bus in ECLK cycles: a burst
// starts at max(arrival, bus free), so masters delay each other at burst granularity.
//
// Two ways in:
//  - submit_burst()/transfer_burst(): DMA-style masters (EDMA, QDMA, traffic) issue one burst
//    at a time; pending bursts are arbitrated by priority when the bus frees up, so a long
//    low-priority transfer delays an urgent one by at most one burst. One event per burst.
//  - data.b_transport: CPU, L2 line fills, anything LT. The access reserves the timeline at
//    its arrival time (sc_time_stamp() + delay) and `delay` is annotated with the queueing and
//    service time; it never waits.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>
#include <systemc>
#include <tlm>

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <nlohmann/json.hpp>

#include "models/core/clock.h"
#include "models/core/master_id.h"
#include "models/core/memory.h"
#include "models/core/peripheral.h"
#include "models/core/register.h"
#include "models/sdram/sdram.h"

namespace dm642 {

class Config;

constexpr uint64_t kEmifRegisterBase = 0x01800000;  // dm642-facts.md 3, S6 csl_emifahal.h
constexpr uint64_t kEmifRegisterWindow = 0x40000;   // assumption: C64x EMIF A register space
constexpr uint64_t kSdramBase = 0x80000000;         // CE0, dm642-facts.md 3 (MAR128)

enum class EmifArbitration { kPriority, kFifo };

struct EmifConfig {
    double clock_mhz = 133;
    SdramGeometry geometry;
    SdramTiming timing;
    uint32_t burst_bytes = 128;  // b_transport accesses are split into bursts of this size
    EmifArbitration arbitration = EmifArbitration::kPriority;
    uint32_t register_latency_cycles = 1;

    // emif.*, sdram.*; throws what Config throws for a missing name.
    static EmifConfig from(const Config& config);
};

struct BurstRequest {
    MasterKind master = MasterKind::kEdma;
    uint8_t priority = 2;  // 0 = urgent .. 3 = low (EDMA OPT.PRI)
    uint16_t channel = 0;
    bool is_read = true;  // true: SDRAM -> master; false: master -> SDRAM
    uint64_t offset = 0;  // from kSdramBase
    uint32_t bytes = 0;
    // Optional payload, copied when the burst is granted; nullptr for timing-only traffic.
    uint8_t* data = nullptr;
};

struct BurstCompletion {
    BurstRequest request;
    uint64_t arrival_cycle = 0;
    uint64_t start_cycle = 0;
    uint64_t end_cycle = 0;
    SdramBurst sdram;
};

using BurstCallback = std::function<void(const BurstCompletion&)>;

struct EmifMasterStats {
    uint64_t bursts = 0;
    uint64_t bytes_read = 0;
    uint64_t bytes_written = 0;
    uint64_t busy_cycles = 0;         // bus cycles spent on this master's bursts
    uint64_t latency_sum_cycles = 0;  // arrival to completion, queueing included
    uint64_t latency_max_cycles = 0;
    uint64_t errors = 0;

    double mean_latency_cycles() const {
        return bursts == 0 ? 0.0 : static_cast<double>(latency_sum_cycles) / bursts;
    }
    double utilization(uint64_t elapsed_cycles) const {
        return elapsed_cycles == 0 ? 0.0 : static_cast<double>(busy_cycles) / elapsed_cycles;
    }
};

// SDCTL/SDTIM/SDEXT and the CE control registers. Writes to the SDRAM registers retime the
// SDRAM device; reset values encode the configured parameters, as if the boot code (the
// EVM BSL) had already programmed them.
class EmifRegisters : public Peripheral {
public:
    EmifRegisters(sc_core::sc_module_name name, const ClockDomain& eclk, Sdram& sdram,
                  uint32_t latency_cycles);

    // Field encodings (csl_emifahal.h): encode the device's state, decode a register value.
    static uint32_t encode_sdctl(const SdramGeometry& g, const SdramTiming& t);
    static uint32_t encode_sdtim(const SdramTiming& t);
    static uint32_t encode_sdext(const SdramTiming& t);

    Register gblctl, cectl1, cectl0, cectl2, cectl3, sdctl, sdtim, sdext;
    Register cesec1, cesec0, cesec2, cesec3;

private:
    uint32_t write_sdctl(uint32_t value);
    uint32_t write_sdtim(uint32_t value);
    uint32_t write_sdext(uint32_t value);

    Sdram& sdram_;
};

class Emif : public sc_core::sc_module {
public:
    SC_HAS_PROCESS(Emif);
    tlm_utils::simple_target_socket<Emif> data;  // CE0 window; offsets from kSdramBase

    Emif(sc_core::sc_module_name name, const EmifConfig& config);

    const EmifConfig& config() const { return config_; }
    const ClockDomain& clock() const { return eclk_; }
    EmifRegisters& registers() { return regs_; }
    Memory& storage() { return storage_; }
    Sdram& sdram() { return sdram_; }
    const Sdram& sdram() const { return sdram_; }

    // Queues one burst; `done` runs in the EMIF's process at the completion time. Returns
    // false (and never calls `done`) when the range lies outside CE0 or bytes is 0.
    bool submit_burst(const BurstRequest& request, BurstCallback done);
    // For SC_THREADs: submit, wait until the burst completes, return its timing.
    // Throws std::out_of_range for a bad range.
    BurstCompletion transfer_burst(const BurstRequest& request);
    size_t pending_bursts() const { return pending_.size(); }

    void transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);
    // What transport() does to the bus for an access of `length` bytes at `offset` (from
    // kSdramBase), arriving `delay` after now, without moving data: timed, queued behind the
    // bus and counted for `master` alike; `delay` becomes the access's end. For on-chip
    // masters whose bytes the model does not carry (the L2 controller's line fills: the
    // kernels read the pixels natively). Returns false, and counts an error, outside CE0.
    bool time_access(MasterKind master, uint64_t offset, uint64_t length, bool is_read,
                     sc_core::sc_time& delay);
    unsigned int transport_dbg(tlm::tlm_generic_payload& tx);
    bool get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi);

    const EmifMasterStats& stats(MasterKind kind) const {
        return stats_[static_cast<size_t>(kind)];
    }
    // ECLK cycles from t = 0 to now.
    uint64_t elapsed_cycles() const;
    // Share of elapsed ECLK cycles the data bus carried bursts (refresh excluded).
    double utilization() const;
    nlohmann::json stats_json() const;

private:
    struct Pending {
        BurstRequest request;
        BurstCallback done;
        uint64_t arrival_cycle;
        uint64_t sequence;
    };

    void arbitrate();
    void complete();
    BurstCompletion serve(const BurstRequest& request, uint64_t arrival_cycle);
    // Per-master statistics of one burst served by serve() (time_chunks() sums a run).
    void account(MasterKind master, bool is_read, uint32_t bytes, uint64_t arrival_cycle,
                 uint64_t start_cycle, uint64_t end_cycle);
    bool in_window(uint64_t offset, uint64_t bytes) const;
    // The bus part of transport() and time_access(): chunks, timing, statistics, delay.
    void time_chunks(MasterKind master, uint64_t offset, uint64_t length, bool is_read,
                     sc_core::sc_time& delay);

    EmifConfig config_;
    ClockDomain eclk_;
    Sdram sdram_;
    Memory storage_;
    // The storage is reached by direct calls (no second timing layer); this link only
    // satisfies SystemC's rule that every target socket is bound.
    tlm_utils::simple_initiator_socket<Emif> storage_link_;
    EmifRegisters regs_;
    std::deque<Pending> pending_;
    bool in_flight_ = false;
    BurstCompletion in_flight_completion_;
    BurstCallback in_flight_done_;
    uint64_t sequence_ = 0;
    sc_core::sc_event arbitrate_event_;
    sc_core::sc_event complete_event_;
    std::array<EmifMasterStats, 5> stats_{};
};

}  // namespace dm642
