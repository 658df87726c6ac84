// The C64x L2 memory controller as the CPU (its L1D misses) sees it: 256 KiB of which
// 256 - l2.cache_kb is SRAM at 0x00000000 and the rest caches external memory. SRAM
// accesses and cache hits cost l1d.miss_cycles CPU cycles; an L2 miss in cacheable SDRAM
// fetches a 128-byte line through `ext` as master kL2Cache (so it queues behind the EDMA at
// the EMIF), writing back a dirty victim first. Non-cacheable external accesses pass through
// as master kCpu. The controller keeps tags, not data: data always lives in its home memory
// and moves through transport_dbg, so there are no coherence bugs to model (the firmware's
// cache maintenance is not needed; docs/models/cache.md).
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>
#include <systemc>
#include <tlm>

#include <cstdint>
#include <memory>
#include <vector>

#include "models/cache/cache_tags.h"
#include "models/core/clock.h"
#include "models/core/master_id.h"
#include "models/core/memory.h"
#include "models/core/peripheral.h"
#include "models/core/register.h"

namespace dm642 {

class Config;

constexpr uint64_t kL2Base = 0x00000000;
constexpr uint64_t kL2TotalBytes = 256 * 1024;       // dm642-facts.md 2 (S1, S2, S3)
constexpr uint64_t kCacheRegisterBase = 0x01840000;  // CCFG, dm642-facts.md 2 (S6)
constexpr uint64_t kCacheRegisterWindow = 0x8400;    // up to MAR255 (0x018483FC)
constexpr uint64_t kMarBytes = 16ull << 20;          // each MAR covers 16 MiB (S6)
constexpr uint32_t kFirstEmifaMar = 128;             // MAR128 = 0x80000000 (S6)
constexpr uint32_t kLastEmifaMar = 191;

struct L2Config {
    uint32_t cache_kb = 64;  // 0, 32, 64, 128, 256
    double cpu_clock_mhz = 600;
    uint32_t hit_cycles = 6;  // l1d.miss_cycles
    uint32_t miss_overhead_cycles = 8;
    bool sdram_cacheable = true;  // initial MAR128..143 bit CE
    uint8_t fill_priority = 0;    // priority carried by line fills (CCFG.P, assumption URGENT)

    uint64_t sram_bytes() const { return kL2TotalBytes - uint64_t{cache_kb} * 1024; }
    // Throws std::invalid_argument for a cache_kb the DM642 has no L2MODE for.
    void validate() const;
    static L2Config from(const Config& config);
};

struct L2Stats {
    uint64_t sram_accesses = 0;
    uint64_t cache_hits = 0;
    uint64_t cache_misses = 0;
    uint64_t writebacks = 0;
    uint64_t uncached_accesses = 0;
    uint64_t errors = 0;
    // Time the requesters waited on line fills and write-backs at the EMIF, in ps.
    uint64_t miss_wait_ps = 0;
};

// Penalties for the cost model's fast path, in CPU cycles: l1d.miss_cycles, and for an L2
// miss l2.miss_overhead_cycles + the mean EMIF time of one 128-byte line in a sequential
// stream of fills with the bus otherwise idle (sequential_transfer_cycles over 1 MiB), scaled
// by cpu.clock_mhz / emif.clock_mhz. Contention with the EDMA is not in it.
MissPenalties miss_penalties_from(const Config& config);

// CCFG (L2MODE, read-only here: the split is a platform parameter) and MAR128..MAR191.
class L2Registers : public Peripheral {
public:
    L2Registers(sc_core::sc_module_name name, const ClockDomain& cpu, uint32_t cache_kb,
                bool sdram_cacheable);
    static uint32_t l2mode_of(uint32_t cache_kb);

    Register ccfg;
    std::vector<std::unique_ptr<Register>> mar;  // mar[i] is MAR(128 + i)
};

class L2Controller : public sc_core::sc_module {
public:
    tlm_utils::simple_target_socket<L2Controller> in;      // CPU side, absolute addresses
    tlm_utils::simple_initiator_socket<L2Controller> ext;  // to the board bus, absolute

    L2Controller(sc_core::sc_module_name name, const L2Config& config);

    const L2Config& config() const { return config_; }
    const ClockDomain& clock() const { return cpu_; }
    Memory& sram() { return sram_; }
    // nullptr when cache_kb is 0.
    CacheTags* cache() { return cache_.get(); }
    L2Registers& registers() { return regs_; }
    const L2Stats& stats() const { return stats_; }

    // MAR bit CE for the 16 MiB region holding `address` (false outside EMIF A).
    bool cacheable(uint64_t address) const;

    void transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);
    unsigned int transport_dbg(tlm::tlm_generic_payload& tx);
    bool get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi);

private:
    // Timed external access of `bytes` at `address` as `kind`; adds to delay. False on error.
    bool external(uint64_t address, uint32_t bytes, bool is_write, MasterKind kind,
                  sc_core::sc_time& delay);
    void cached_access(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);

    L2Config config_;
    ClockDomain cpu_;
    Memory sram_;
    // The SRAM is reached by direct calls; the link only keeps its target socket bound.
    tlm_utils::simple_initiator_socket<L2Controller> sram_link_;
    std::unique_ptr<CacheTags> cache_;
    L2Registers regs_;
    std::vector<uint8_t> line_buffer_;
    L2Stats stats_;
};

}  // namespace dm642
