// A generic byte-array TLM target: L2 SRAM, and the storage behind the EMIF's SDRAM window.
// Bulk buffers (frames, line buffers) are touched through DMI, so the memory grants a DMI
// pointer to its whole array; timed accesses annotate `delay` with a fixed latency plus a
// per-width data time at the memory's own clock and never wait().
#pragma once

#include <tlm_utils/simple_target_socket.h>
#include <systemc>
#include <tlm>

#include <cstdint>
#include <cstdlib>
#include <memory>

#include "models/core/clock.h"
#include "models/core/huge_pages.h"

namespace dm642 {

struct MemoryTiming {
    uint32_t read_latency_cycles = 1;   // first-access latency of a read, in the memory clock
    uint32_t write_latency_cycles = 1;  // same for a write
    // Bytes moved per clock after the latency; 0 means the size does not matter (one access
    // costs only its latency whatever its length).
    uint32_t bytes_per_cycle = 0;
};

struct MemoryStats {
    uint64_t reads = 0;
    uint64_t writes = 0;
    uint64_t bytes_read = 0;
    uint64_t bytes_written = 0;
    uint64_t errors = 0;
    uint64_t dmi_grants = 0;
};

class Memory : public sc_core::sc_module {
public:
    // Addresses on `in` are offsets from the memory's base (the bus subtracts it).
    tlm_utils::simple_target_socket<Memory> in;

    // Throws std::invalid_argument when size_bytes is 0.
    Memory(sc_core::sc_module_name name, uint64_t size_bytes, const ClockDomain& clock,
           MemoryTiming timing = {});

    uint64_t size() const { return size_; }
    uint8_t* data() { return storage_.get(); }
    const uint8_t* data() const { return storage_.get(); }
    const MemoryTiming& timing() const { return timing_; }
    const MemoryStats& stats() const { return stats_; }
    const ClockDomain& clock() const { return clock_; }

    // Cycles a timed access of `bytes` costs (latency + data cycles), without queueing.
    uint64_t access_cycles(bool is_read, uint64_t bytes) const;

    // Backdoor access for loaders and tests; false when the range is outside the memory.
    bool read(uint64_t offset, void* dst, uint64_t bytes) const;
    bool write(uint64_t offset, const void* src, uint64_t bytes);

    // The socket's callbacks, callable directly from unit tests (no sc_start needed).
    void transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);
    unsigned int transport_dbg(tlm::tlm_generic_payload& tx);
    bool get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi);

    // Functional part of an access (checks + copy), no timing. Sets the response status and
    // returns true on success. Shared by the timed, debug and owner (EMIF) paths.
    bool execute(tlm::tlm_generic_payload& tx);

private:
    struct FreeBytes {
        // Constructors rather than a member initializer: unique_ptr asks whether the deleter
        // is default-constructible while Memory is still incomplete (CWG 1397).
        FreeBytes() noexcept : size(0) {}
        explicit FreeBytes(uint64_t bytes) noexcept : size(bytes) {}
        void operator()(uint8_t* p) const { free_zeroed_pages(p, size); }
        uint64_t size;
    };
    // From the kernel already zero, so the 32 MiB SDRAM costs neither a memset nor a page
    // fault per page until the run touches it (flat memory), and on huge pages where offered:
    // the capture buffers fault in per 2 MiB, not per 4 KiB (models/core/huge_pages.h).
    std::unique_ptr<uint8_t[], FreeBytes> storage_;
    uint64_t size_ = 0;
    const ClockDomain& clock_;
    MemoryTiming timing_;
    MemoryStats stats_;
};

}  // namespace dm642
