// Base of every memory-mapped peripheral: decodes a TLM target socket onto a register map,
// charges read/write latencies at the peripheral's clock and answers bad accesses with TLM
// error responses (never asserts), so a firmware bug shows up as a testable response status.
#pragma once

#include <tlm_utils/simple_target_socket.h>
#include <systemc>
#include <tlm>

#include <cstdint>
#include <map>

#include "models/core/clock.h"
#include "models/core/register.h"

namespace dm642 {

struct PeripheralStats {
    uint64_t reads = 0;
    uint64_t writes = 0;
    uint64_t address_errors = 0;
    uint64_t command_errors = 0;
    uint64_t burst_errors = 0;
    uint64_t byte_enable_errors = 0;
};

class Peripheral : public sc_core::sc_module {
public:
    // Addresses on `in` are offsets from the peripheral's base; the bus subtracts the base.
    tlm_utils::simple_target_socket<Peripheral> in;

    Peripheral(sc_core::sc_module_name name, uint64_t window_bytes, const ClockDomain& clock,
               uint32_t read_latency_cycles = 1, uint32_t write_latency_cycles = 1);

    uint64_t window_bytes() const { return window_bytes_; }
    const PeripheralStats& stats() const { return stats_; }
    const ClockDomain& clock() const { return clock_; }

    // Register lookup for tests and for the board's debug dump; nullptr when unmapped.
    Register* find_register(uint32_t offset);
    Register* find_register(const std::string& name);

    // Plain access without timing (debug path, also used by unit tests).
    tlm::tlm_response_status debug_read32(uint32_t offset, uint32_t& value);
    tlm::tlm_response_status debug_write32(uint32_t offset, uint32_t value);

    void reset_registers();

    // The socket's b_transport, callable directly from unit tests (no sc_start needed).
    void transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);

protected:
    // Throws std::logic_error if the register overlaps another or lies outside the window.
    void add_register(Register& reg);

    // Windows that are not plain registers (FIFO data ports, parameter RAM). Return true when
    // the offset belongs to such a window; then set tx's response status yourself.
    virtual bool window_access(tlm::tlm_generic_payload& tx, uint64_t offset, bool debug);

    // Latency of an access in this peripheral's clock; models may override per offset.
    virtual uint32_t access_latency_cycles(bool is_read, uint64_t offset) const;

private:
    unsigned int transport_dbg(tlm::tlm_generic_payload& tx);
    void access(tlm::tlm_generic_payload& tx, bool debug);

    uint64_t window_bytes_;
    const ClockDomain& clock_;
    uint32_t read_latency_cycles_;
    uint32_t write_latency_cycles_;
    std::map<uint32_t, Register*> registers_;
    PeripheralStats stats_;
};

}  // namespace dm642
