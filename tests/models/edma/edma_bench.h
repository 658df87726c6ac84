// Bench for the EDMA model tests: the EDMA, a Bus, byte-array memories with a simple known
// timing and a FIFO-like source (the shape of a video-port data window), plus an EDMA_INT
// receiver. One bench per test process; the stimulus runs in an SC_THREAD and ends with
// sc_stop().
#pragma once

#include <gtest/gtest.h>

#include <tlm_utils/simple_target_socket.h>
#include <systemc>
#include <tlm>

#include <cstring>
#include <functional>
#include <memory>
#include <vector>

#include "models/core/bus.h"
#include "models/core/clock.h"
#include "models/core/event_line.h"
#include "models/core/master_id.h"
#include "models/edma/edma.h"

namespace dm642::test {

// What a target saw of one transaction.
struct SeenAccess {
    bool is_read = false;
    uint64_t address = 0;
    uint32_t length = 0;
    uint32_t streaming_width = 0;
    bool has_master = false;
    MasterIdExtension master;
    sc_core::sc_time time;
};

// Byte array with latency + bytes/width cycles per access at its own clock. Fixed-address
// (streaming) accesses touch the first `streaming_width` bytes repeatedly, as TLM defines.
class ByteMemory : public sc_core::sc_module {
public:
    tlm_utils::simple_target_socket<ByteMemory> in;
    std::vector<uint8_t> bytes;
    std::vector<SeenAccess> seen;

    ByteMemory(sc_core::sc_module_name name, size_t size, const ClockDomain& clock,
               uint32_t latency_cycles, uint32_t bytes_per_cycle)
        : sc_module(name),
          in("in"),
          bytes(size, 0),
          clock_(clock),
          latency_(latency_cycles),
          width_(bytes_per_cycle) {
        in.register_b_transport(this, &ByteMemory::b_transport);
    }

    uint64_t cycles(uint32_t length) const { return latency_ + (length + width_ - 1) / width_; }

private:
    void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
        const uint64_t a = tx.get_address();
        const uint32_t n = tx.get_data_length();
        const uint32_t w = tx.get_streaming_width() == 0 ? n : tx.get_streaming_width();
        SeenAccess s;
        s.is_read = tx.is_read();
        s.address = a;
        s.length = n;
        s.streaming_width = w;
        s.time = sc_core::sc_time_stamp() + delay;
        const MasterIdExtension* ext = nullptr;
        tx.get_extension(ext);
        if (ext != nullptr) {
            s.has_master = true;
            s.master = *ext;
        }
        seen.push_back(s);
        if (a + std::min(n, w) > bytes.size()) {
            tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
            return;
        }
        for (uint32_t i = 0; i < n; ++i) {
            uint8_t& cell = bytes[a + (i % w)];
            if (tx.is_read()) {
                tx.get_data_ptr()[i] = cell;
            } else {
                cell = tx.get_data_ptr()[i];
            }
        }
        delay += clock_.delay_for(sc_core::sc_time_stamp() + delay, cycles(n));
        tx.set_response_status(tlm::TLM_OK_RESPONSE);
    }

    const ClockDomain& clock_;
    uint32_t latency_;
    uint32_t width_;
};

// A read-only stream: every read returns the next bytes of an incrementing pattern whatever
// the address (a capture FIFO's data window). Counts element-size beats.
class StreamSource : public sc_core::sc_module {
public:
    tlm_utils::simple_target_socket<StreamSource> in;
    uint64_t produced = 0;
    std::vector<SeenAccess> seen;

    StreamSource(sc_core::sc_module_name name, const ClockDomain& clock, uint32_t latency_cycles)
        : sc_module(name), in("in"), clock_(clock), latency_(latency_cycles) {
        in.register_b_transport(this, &StreamSource::b_transport);
    }

    static uint8_t pattern(uint64_t i) { return static_cast<uint8_t>((i * 7 + 3) & 0xFF); }

private:
    void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
        SeenAccess s;
        s.is_read = tx.is_read();
        s.address = tx.get_address();
        s.length = tx.get_data_length();
        s.streaming_width = tx.get_streaming_width();
        seen.push_back(s);
        if (!tx.is_read()) {
            tx.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
            return;
        }
        for (uint32_t i = 0; i < tx.get_data_length(); ++i) {
            tx.get_data_ptr()[i] = pattern(produced++);
        }
        delay += clock_.delay_for(sc_core::sc_time_stamp() + delay, latency_);
        tx.set_response_status(tlm::TLM_OK_RESPONSE);
    }

    const ClockDomain& clock_;
    uint32_t latency_;
};

// EDMA_INT receiver: records pulse times and can act as an ISR.
class IrqProbe : public EventReceiver {
public:
    std::vector<sc_core::sc_time> times;
    std::function<void()> isr;
    void on_event(unsigned) override {
        times.push_back(sc_core::sc_time_stamp());
        if (isr)
            isr();
    }
};

constexpr uint64_t kL2Base = 0x00000000;
constexpr uint64_t kSdramBase = 0x80000000;
constexpr uint64_t kFifoBase = 0x74000000;
constexpr uint32_t kMemBytes = 1 << 20;

// Clocks: EDMA 300 MHz (CPU/2); memories 100 MHz, 2 cycles latency, 8 bytes/cycle.
class EdmaBench : public sc_core::sc_module {
public:
    SC_HAS_PROCESS(EdmaBench);
    ClockDomain edma_clock{"edma", 300'000'000};
    ClockDomain mem_clock{"mem", 100'000'000};
    Bus bus{"bus"};
    Edma edma;
    ByteMemory l2{"l2", kMemBytes, mem_clock, 2, 8};
    ByteMemory sdram{"sdram", kMemBytes, mem_clock, 2, 8};
    StreamSource fifo{"fifo", mem_clock, 1};
    IrqProbe irq;
    std::vector<EdmaTrRecord> records;
    std::function<void(EdmaBench&)> stimulus;
    tlm_utils::simple_initiator_socket<EdmaBench> cpu{"cpu"};  // register accesses

    explicit EdmaBench(sc_core::sc_module_name name, const EdmaConfig& config = {})
        : sc_module(name), edma("edma", edma_clock, with_clock(config)) {
        edma.out.bind(bus.in);
        cpu.bind(bus.in);
        bus.out.bind(edma.in);
        bus.out.bind(edma.qdma.in);
        bus.out.bind(l2.in);
        bus.out.bind(sdram.in);
        bus.out.bind(fifo.in);
        bus.map(kEdmaParamBase, edma_reg::kWindowBytes, 0, "edma");
        bus.map(kQdmaBase, edma_reg::kQdmaWindowBytes, 1, "qdma");
        bus.map(kL2Base, kMemBytes, 2, "l2");
        bus.map(kSdramBase, kMemBytes, 3, "sdram");
        bus.map(kFifoBase, 0x1000, 4, "fifo");
        edma.irq.bind(irq, 8);
        edma.set_tr_observer([this](const EdmaTrRecord& r) { records.push_back(r); });
        SC_THREAD(run);
    }

    // A CPU register write through the bus (timed), from the stimulus thread.
    tlm::tlm_response_status cpu_write(uint64_t address, uint32_t value) {
        tlm::tlm_generic_payload tx;
        tx.set_command(tlm::TLM_WRITE_COMMAND);
        tx.set_address(address);
        tx.set_data_ptr(reinterpret_cast<unsigned char*>(&value));
        tx.set_data_length(4);
        tx.set_streaming_width(4);
        tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
        cpu->b_transport(tx, delay);
        wait(delay);
        return tx.get_response_status();
    }

    // Waits until every queue is empty (polling at 1 us is fine in a test stimulus).
    void drain() {
        for (;;) {
            if (edma.events_awaiting_priority() != 0) {
                wait(sc_core::SC_ZERO_TIME);  // submitted a delta after they were latched
                continue;
            }
            bool busy = false;
            for (unsigned q = 0; q < kEdmaQueues; ++q)
                busy |= edma.queue_length(q) != 0;
            if (!busy)
                return;
            wait(sc_core::sc_time(1, sc_core::SC_US));
        }
    }

    void fill(ByteMemory& m, uint64_t offset, size_t n, uint8_t seed) {
        for (size_t i = 0; i < n; ++i)
            m.bytes[offset + i] = static_cast<uint8_t>(seed + i * 13);
    }

private:
    EdmaConfig with_clock(EdmaConfig c) {
        c.clock_hz = 300'000'000;
        return c;
    }
    void run() {
        if (stimulus)
            stimulus(*this);
        sc_core::sc_stop();
    }
};

// Builds the bench, runs the stimulus to completion (one sc_start per process).
inline void run_bench(EdmaBench& bench, std::function<void(EdmaBench&)> stimulus) {
    bench.stimulus = std::move(stimulus);
    sc_core::sc_start();
}

inline EdmaParam make_param(const EdmaOptions& o, uint32_t src, uint32_t dst, uint32_t frmcnt,
                            uint32_t elecnt, int32_t frmidx = 0, int32_t eleidx = 0,
                            uint32_t elerld = 0, uint32_t link = 0) {
    EdmaParam p;
    p.opt = encode_opt(o);
    p.src = src;
    p.dst = dst;
    p.set_counts(frmcnt, elecnt);
    p.set_indexes(frmidx, eleidx);
    p.set_reload(elerld, link);
    return p;
}

}  // namespace dm642::test
