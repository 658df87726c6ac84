// EMIF benches. The expected times come from the closed-form formula of docs/models/emif.md,
// computed here from the timing parameters, not from the model's code.
#include <gtest/gtest.h>

#include "tests/support/emif_formula.h"
#include "tests/support/same_fields.h"
#include "tests/support/sdram_state.h"
#include "tests/support/thread_runner.h"

#include <cmath>
#include <functional>
#include <vector>

#include <tlm_utils/simple_initiator_socket.h>

#include "models/core/master_id.h"
#include "models/core/memory.h"
#include "models/core/params.h"
#include "models/emif/emif.h"

namespace dm642 {
namespace {

using Runner = dm642::testing::ThreadRunner;

// The board-side initiators: SystemC requires the EMIF's two target sockets to be bound.
class BoardPorts : public sc_core::sc_module {
public:
    tlm_utils::simple_initiator_socket<BoardPorts> data{"data"};
    tlm_utils::simple_initiator_socket<BoardPorts> regs{"regs"};
    BoardPorts(sc_core::sc_module_name name, Emif& emif) : sc_core::sc_module(name) {
        data.bind(emif.data);
        regs.bind(emif.registers().in);
    }
};

class MemoryPort : public sc_core::sc_module {
public:
    tlm_utils::simple_initiator_socket<MemoryPort> out{"out"};
    MemoryPort(sc_core::sc_module_name name, Memory& mem) : sc_core::sc_module(name) {
        out.bind(mem.in);
    }
};

constexpr uint64_t kMiB = 1 << 20;
constexpr uint32_t kBurst = 128;

using dm642::testing::emif_refresh_cost_cycles;
using dm642::testing::emif_sequential_read_cycles;

struct StreamResult {
    uint64_t end_cycle = 0;
    sc_core::sc_time end_time;
    bool data_ok = false;
};

// Streams `bytes` from SDRAM offset 0 into `dst` as the EDMA does: one burst at a time, the
// next issued when the previous completes.
void stream(Emif& emif, Memory& dst, uint64_t bytes, StreamResult& result) {
    std::vector<uint8_t> buf(kBurst);
    BurstRequest req;
    req.master = MasterKind::kEdma;
    req.priority = 2;
    req.is_read = true;
    req.bytes = kBurst;
    req.data = buf.data();
    for (uint64_t off = 0; off < bytes; off += kBurst) {
        req.offset = off;
        const BurstCompletion c = emif.transfer_burst(req);
        dst.write(off, buf.data(), kBurst);
        result.end_cycle = c.end_cycle;
    }
    result.end_time = sc_core::sc_time_stamp();
    result.data_ok = std::equal(dst.data(), dst.data() + bytes, emif.storage().data());
}

void fill_pattern(Emif& emif, uint64_t bytes) {
    for (uint64_t i = 0; i < bytes; ++i)
        emif.storage().data()[i] = static_cast<uint8_t>(i * 13 + (i >> 11));
}

TEST(EmifStream, OneMegabyteSdramToMemoryMatchesTheFormulaAndRefreshShare) {
    Config with_refresh;
    Config without_refresh;
    without_refresh.set("sdram.refresh_enabled", "false", "test");
    const EmifConfig cfg_r = EmifConfig::from(with_refresh);
    const EmifConfig cfg_n = EmifConfig::from(without_refresh);
    Emif emif_r("emif_r", cfg_r);
    Emif emif_n("emif_n", cfg_n);
    BoardPorts ports_r("ports_r", emif_r);
    BoardPorts ports_n("ports_n", emif_n);
    const ClockDomain cpu("cpu", 600'000'000);
    Memory l2_r("l2_r", kMiB, cpu);
    Memory l2_n("l2_n", kMiB, cpu);
    MemoryPort l2_r_port("l2_r_port", l2_r);
    MemoryPort l2_n_port("l2_n_port", l2_n);
    fill_pattern(emif_r, kMiB);
    fill_pattern(emif_n, kMiB);
    StreamResult r, n;
    Runner run_r("run_r", [&] { stream(emif_r, l2_r, kMiB, r); });
    Runner run_n("run_n", [&] { stream(emif_n, l2_n, kMiB, n); });
    sc_core::sc_start();

    EXPECT_TRUE(r.data_ok);
    EXPECT_TRUE(n.data_ok);
    // Without refresh the formula is exact: 8192 x 19 + 4 x 2 + 508 x 4 = 157688 cycles.
    const uint64_t t0 = emif_sequential_read_cycles(cfg_n, kMiB, kBurst);
    EXPECT_EQ(t0, 157688u);
    EXPECT_EQ(n.end_cycle, t0);
    EXPECT_EQ(n.end_time, emif_n.clock().time_of_cycle(t0));
    // With refresh: T = T0 / (1 - c / P), c the cost of one refresh, P the period.
    const double c = emif_refresh_cost_cycles(cfg_r, kBurst);
    const double period = static_cast<double>(cfg_r.timing.refresh_period_cycles);
    const double expected = static_cast<double>(t0) / (1.0 - c / period);
    const double measured = static_cast<double>(r.end_cycle);
    EXPECT_NEAR(measured, expected, 0.05 * expected);
    // Simulated time at 133 MHz: about 1.19 ms for 1 MiB (880 MB/s of the 1064 MB/s peak).
    const double seconds = r.end_time.to_seconds();
    EXPECT_NEAR(seconds, expected / 133e6, 0.05 * expected / 133e6);
    RecordProperty("cycles_with_refresh", std::to_string(r.end_cycle));
    RecordProperty("cycles_formula", std::to_string(expected));

    // The refresh share: one refresh per period, each costing about c.
    const uint64_t refreshes = emif_r.sdram().stats().refreshes;
    EXPECT_NEAR(static_cast<double>(refreshes), measured / period, 1.0);
    const double drop = static_cast<double>(r.end_cycle - n.end_cycle);
    EXPECT_NEAR(drop, refreshes * c, 0.1 * refreshes * c);
    EXPECT_NEAR(drop / measured, c / period, 0.1 * c / period);
    EXPECT_EQ(emif_n.sdram().stats().refreshes, 0u);

    // Statistics: one master, back to back, never queued.
    const EmifMasterStats& s = emif_n.stats(MasterKind::kEdma);
    EXPECT_EQ(s.bytes_read, kMiB);
    EXPECT_EQ(s.bursts, kMiB / kBurst);
    EXPECT_EQ(s.busy_cycles, t0);
    EXPECT_EQ(s.latency_max_cycles, 2u + 2u + 3u + 16u);  // a row-conflict burst
    EXPECT_NEAR(s.mean_latency_cycles(), static_cast<double>(t0) / s.bursts, 1e-9);
}

// Long low-priority stream, an urgent burst in the middle: the urgent one waits at most for
// the burst in flight (plus a refresh that falls due), never for the rest of the stream.
TEST(EmifArbitration, UrgentBurstWaitsAtMostOneLowPriorityBurst) {
    const EmifConfig cfg = EmifConfig::from(Config{});
    Emif emif("emif", cfg);
    BoardPorts ports("ports", emif);
    BurstCompletion urgent;
    uint64_t low_end = 0;
    Runner low("low", [&] {
        BurstRequest req;
        req.priority = 3;
        req.bytes = kBurst;
        for (uint64_t off = 0; off < 256 * 1024; off += kBurst) {
            req.offset = off;
            low_end = emif.transfer_burst(req).end_cycle;
        }
    });
    Runner hi("hi", [&] {
        sc_core::wait(sc_core::sc_time(100, sc_core::SC_US));
        BurstRequest req;
        req.priority = 0;
        req.channel = 7;
        req.bytes = kBurst;
        req.offset = 16 * kMiB;  // another bank and row: a conflict-free but cold access
        urgent = emif.transfer_burst(req);
    });
    sc_core::sc_start();
    const uint64_t longest_low = cfg.timing.trp + cfg.timing.trcd + cfg.timing.cas_latency + 16;
    const uint64_t own = cfg.timing.trp + cfg.timing.trcd + cfg.timing.cas_latency + 16;
    EXPECT_LE(urgent.start_cycle - urgent.arrival_cycle, longest_low + cfg.timing.trc);
    EXPECT_LE(urgent.end_cycle - urgent.arrival_cycle, longest_low + cfg.timing.trc + own);
    EXPECT_GT(low_end, urgent.end_cycle);  // the stream really was running around it
    const EmifMasterStats& s = emif.stats(MasterKind::kEdma);
    EXPECT_EQ(s.bytes_read, 256u * 1024 + kBurst);
    EXPECT_GT(emif.utilization(), 0.9);  // back-to-back stream keeps the bus busy
}

// Two masters streaming back to back with transfer_burst: the urgent stream keeps the bus
// (it re-requests within the delta its burst completes), the low one gets the leftovers.
TEST(EmifArbitration, UrgentStreamIsNotInterleavedWithALowStream) {
    Config c;
    c.set("sdram.refresh_enabled", "false", "test");
    const EmifConfig cfg = EmifConfig::from(c);
    Emif emif("emif", cfg);
    BoardPorts ports("ports", emif);
    const uint64_t bytes = 64 * 1024;
    uint64_t urgent_end = 0, low_end = 0, low_first_end = 0;
    auto streamer = [&](uint8_t priority, uint64_t base, uint64_t& end, uint64_t* first_end) {
        BurstRequest req;
        req.priority = priority;
        req.bytes = kBurst;
        for (uint64_t off = 0; off < bytes; off += kBurst) {
            req.offset = base + off;
            end = emif.transfer_burst(req).end_cycle;
            if (first_end != nullptr && off == 0)
                *first_end = end;
        }
    };
    Runner low("low", [&] { streamer(3, 4 * kMiB, low_end, &low_first_end); });
    Runner urgent("urgent", [&] { streamer(0, 0, urgent_end, nullptr); });
    sc_core::sc_start();
    const uint64_t alone = emif_sequential_read_cycles(cfg, bytes, kBurst);
    // Both asked at t = 0 and were decided together: the urgent stream runs as if alone,
    // the low stream's first burst completes only after it.
    EXPECT_EQ(urgent_end, alone);
    EXPECT_GT(low_first_end, urgent_end);
    EXPECT_GE(low_end, 2 * alone - 4 * (cfg.timing.trp + cfg.timing.trcd));
}

// Two requests pending when the bus frees up: priority order, whatever the call order.
void contention(EmifArbitration mode, bool& urgent_first) {
    EmifConfig cfg = EmifConfig::from(Config{});
    cfg.arbitration = mode;
    Emif emif("emif", cfg);
    BoardPorts ports("ports", emif);
    BurstCompletion lo, hi;
    Runner blocker("blocker", [&] {
        BurstRequest req;
        req.priority = 3;
        req.bytes = 1024;  // keeps the bus busy while both others arrive
        emif.transfer_burst(req);
    });
    Runner low("low", [&] {
        sc_core::wait(sc_core::sc_time(10, sc_core::SC_NS));
        BurstRequest req;
        req.priority = 3;
        req.bytes = kBurst;
        req.offset = 4096;
        lo = emif.transfer_burst(req);
    });
    Runner urgent("urgent", [&] {
        sc_core::wait(sc_core::sc_time(20, sc_core::SC_NS));
        BurstRequest req;
        req.priority = 0;
        req.bytes = kBurst;
        req.offset = 8192;
        hi = emif.transfer_burst(req);
    });
    sc_core::sc_start();
    urgent_first = hi.start_cycle < lo.start_cycle;
}

TEST(EmifArbitration, PriorityBeatsArrivalOrder) {
    bool urgent_first = false;
    contention(EmifArbitration::kPriority, urgent_first);
    EXPECT_TRUE(urgent_first);
}

TEST(EmifArbitration, FifoModeServesArrivalOrder) {
    bool urgent_first = true;
    contention(EmifArbitration::kFifo, urgent_first);
    EXPECT_FALSE(urgent_first);
}

// A CPU access (b_transport) during an EDMA stream queues behind the burst in flight only.
TEST(EmifArbitration, CpuAccessDuringStreamWaitsForOneBurst) {
    const EmifConfig cfg = EmifConfig::from(Config{});
    Emif emif("emif", cfg);
    BoardPorts ports("ports", emif);
    sc_core::sc_time cpu_delay;
    uint64_t arrival = 0;
    Runner edma("edma", [&] {
        BurstRequest req;
        req.bytes = kBurst;
        for (uint64_t off = 0; off < 64 * 1024; off += kBurst) {
            req.offset = off;
            emif.transfer_burst(req);
        }
    });
    Runner cpu("cpu", [&] {
        sc_core::wait(sc_core::sc_time(20, sc_core::SC_US));
        uint64_t word = 0;
        tlm::tlm_generic_payload tx;
        tx.set_command(tlm::TLM_READ_COMMAND);
        tx.set_address(8 * kMiB);
        tx.set_data_ptr(reinterpret_cast<unsigned char*>(&word));
        tx.set_data_length(8);
        tx.set_streaming_width(8);
        arrival = emif.clock().next_cycle_at_or_after(sc_core::sc_time_stamp());
        cpu_delay = sc_core::SC_ZERO_TIME;
        ports.data->b_transport(tx, cpu_delay);
        EXPECT_TRUE(tx.is_response_ok());
    });
    sc_core::sc_start();
    const uint64_t waited =
        emif.clock().next_cycle_at_or_after(emif.clock().time_of_cycle(arrival) + cpu_delay) -
        arrival;
    const uint64_t own = cfg.timing.trp + cfg.timing.trcd + cfg.timing.cas_latency + 1;
    const uint64_t longest_burst = cfg.timing.trp + cfg.timing.trcd + cfg.timing.cas_latency + 16;
    EXPECT_LE(waited, own + longest_burst + cfg.timing.trc);
    EXPECT_GE(waited, cfg.timing.trcd + cfg.timing.cas_latency + 1u);
    EXPECT_EQ(emif.stats(MasterKind::kCpu).bytes_read, 8u);
    EXPECT_EQ(emif.stats(MasterKind::kEdma).bytes_read, 64u * 1024);
}

// Two ways of serving the same accesses left one master's statistics alike.
::testing::AssertionResult same_master_stats(const EmifMasterStats& got,
                                             const EmifMasterStats& want) {
    return testing::same_fields({
        {"bursts", got.bursts, want.bursts},
        {"bytes_read", got.bytes_read, want.bytes_read},
        {"bytes_written", got.bytes_written, want.bytes_written},
        {"busy_cycles", got.busy_cycles, want.busy_cycles},
        {"latency_sum_cycles", got.latency_sum_cycles, want.latency_sum_cycles},
        {"latency_max_cycles", got.latency_max_cycles, want.latency_max_cycles},
        {"errors", got.errors, want.errors},
    });
}

// The firmware sends back-to-back L2 line fills of adjacent lines as one read. That is exact
// only if the EMIF times one access of N lines like N accesses issued back to back (each
// arriving at the previous one's end): the same end, bursts, row hits/misses and refreshes.
// The lines here cross an SDRAM row and a refresh falls due among them.
TEST(EmifTransport, AdjacentLinesInOneReadTimeLikeBackToBackReads) {
    const EmifConfig cfg = EmifConfig::from(Config{});
    constexpr uint64_t kLine = 128, kLines = 6;
    ASSERT_EQ(kLine % cfg.burst_bytes, 0u);
    Emif split("split", cfg), merged("merged", cfg);
    BoardPorts split_ports("split_ports", split), merged_ports("merged_ports", merged);
    const uint64_t base = 3 * cfg.geometry.row_bytes() - 3 * kLine;
    std::vector<uint8_t> buf(kLines * kLine);
    auto read = [&buf](BoardPorts& ports, uint64_t address, uint64_t bytes, sc_core::sc_time& d) {
        tlm::tlm_generic_payload tx;
        tx.set_command(tlm::TLM_READ_COMMAND);
        tx.set_address(address);
        tx.set_data_ptr(buf.data());
        tx.set_data_length(static_cast<unsigned>(bytes));
        tx.set_streaming_width(static_cast<unsigned>(bytes));
        ports.data->b_transport(tx, d);
        EXPECT_TRUE(tx.is_response_ok());
    };
    sc_core::sc_time split_delay, merged_delay;
    Runner reader("reader", [&] {
        // Start a few cycles before the first refresh is due, so it lands among the lines.
        sc_core::wait(split.clock().time_of_cycle(split.sdram().next_refresh_cycle() - 20));
        for (uint64_t i = 0; i < kLines; ++i)
            read(split_ports, base + i * kLine, kLine, split_delay);
        read(merged_ports, base, kLines * kLine, merged_delay);
    });
    sc_core::sc_start();
    EXPECT_GT(split_delay, sc_core::SC_ZERO_TIME);
    EXPECT_EQ(split_delay, merged_delay);
    EXPECT_EQ(split.stats(MasterKind::kCpu).bursts, kLines * kLine / cfg.burst_bytes);
    EXPECT_TRUE(same_master_stats(merged.stats(MasterKind::kCpu), split.stats(MasterKind::kCpu)));
    const SdramStats& sa = split.sdram().stats();
    EXPECT_GE(sa.refreshes, 1u);
    EXPECT_GE(sa.row_idle + sa.row_conflicts, 2u) << "the lines open a second row";
    EXPECT_TRUE(testing::same_sdram_state(merged.sdram(), split.sdram()));
}

// time_access() is b_transport without the data: the same delays, the same per-master and
// SDRAM statistics over a mix of reads and writes (chunks, row crossings, refreshes, queueing
// behind earlier accesses), no byte moved; outside CE0 it fails and counts an error.
TEST(EmifTimeAccess, IsTransportWithoutTheData) {
    const EmifConfig cfg = EmifConfig::from(Config{});
    Emif with_data("with_data", cfg), timing_only("timing_only", cfg);
    BoardPorts data_ports("data_ports", with_data), timing_ports("timing_ports", timing_only);
    std::vector<uint8_t> buf(4096, 0x5a);
    uint64_t lcg = 99;
    auto next = [&lcg] {
        lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
        return lcg >> 33;
    };
    int mismatches = 0;
    Runner master("master", [&] {
        for (int i = 0; i < 2000; ++i) {
            const uint64_t bytes = 1 + next() % buf.size();
            const uint64_t offset = next() % (cfg.geometry.size_bytes - bytes);
            const bool is_read = next() % 3 != 0;
            // Some accesses queue behind the previous one, some find the bus idle.
            const sc_core::sc_time start = with_data.clock().time_of_cycle(next() % 300);
            sc_core::sc_time d1 = start, d2 = start;
            tlm::tlm_generic_payload tx;
            tx.set_command(is_read ? tlm::TLM_READ_COMMAND : tlm::TLM_WRITE_COMMAND);
            tx.set_address(offset);
            tx.set_data_ptr(buf.data());
            tx.set_data_length(static_cast<unsigned>(bytes));
            tx.set_streaming_width(static_cast<unsigned>(bytes));
            MasterIdExtension id;
            id.kind = MasterKind::kL2Cache;
            tx.set_extension(&id);
            data_ports.data->b_transport(tx, d1);
            tx.clear_extension(&id);
            EXPECT_TRUE(tx.is_response_ok());
            EXPECT_TRUE(timing_only.time_access(MasterKind::kL2Cache, offset, bytes, is_read, d2));
            mismatches += d1 != d2;
            if (i % 16 == 0)
                sc_core::wait(d1);
        }
    });
    sc_core::sc_start();
    EXPECT_EQ(mismatches, 0);
    EXPECT_GT(with_data.stats(MasterKind::kL2Cache).bytes_written, 0u);
    EXPECT_TRUE(same_master_stats(timing_only.stats(MasterKind::kL2Cache),
                                  with_data.stats(MasterKind::kL2Cache)));
    EXPECT_GT(with_data.sdram().stats().refreshes, 10u);
    EXPECT_GT(with_data.sdram().stats().row_conflicts, 100u);
    EXPECT_TRUE(testing::same_sdram_state(timing_only.sdram(), with_data.sdram()));
    // No byte moved through the timing-only EMIF's storage.
    EXPECT_EQ(timing_only.storage().stats().writes, 0u);
    EXPECT_EQ(timing_only.storage().stats().reads, 0u);
    EXPECT_GT(with_data.storage().stats().writes, 0u);

    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    EXPECT_FALSE(
        timing_only.time_access(MasterKind::kL2Cache, cfg.geometry.size_bytes - 4, 8, true, delay));
    EXPECT_FALSE(timing_only.time_access(MasterKind::kL2Cache, 0, 0, true, delay));
    EXPECT_EQ(delay, sc_core::SC_ZERO_TIME);
    EXPECT_EQ(timing_only.stats(MasterKind::kL2Cache).errors, 2u);
}

}  // namespace
}  // namespace dm642
