// L2 controller on a bench with the bus and the EMIF. Miss counts come from the closed-form
// estimate (itself checked against the tag replay in tests/unit/memory); times are bounded
// by the timing formula of docs/models/cache.md computed from the parameters.
#include <gtest/gtest.h>

#include <tlm_utils/simple_initiator_socket.h>
#include "tests/support/thread_runner.h"

#include <functional>
#include <vector>

#include "models/cache/l2_controller.h"
#include "models/core/bus.h"
#include "models/core/params.h"
#include "models/emif/emif.h"

namespace dm642 {
namespace {

// CPU-side initiator running the test body in an SC_THREAD.
class Cpu : public sc_core::sc_module {
public:
    SC_HAS_PROCESS(Cpu);
    tlm_utils::simple_initiator_socket<Cpu> out{"out"};
    tlm_utils::simple_initiator_socket<Cpu> l2_regs{"l2_regs"};
    tlm_utils::simple_initiator_socket<Cpu> emif_regs{"emif_regs"};
    std::function<void(Cpu&)> body;

    explicit Cpu(sc_core::sc_module_name name) : sc_core::sc_module(name) { SC_THREAD(run); }

    // One timed access; waits out the annotated delay (no temporal decoupling here).
    tlm::tlm_response_status access(tlm::tlm_command cmd, uint64_t address, void* data,
                                    unsigned bytes) {
        tlm::tlm_generic_payload tx;
        tx.set_command(cmd);
        tx.set_address(address);
        tx.set_data_ptr(static_cast<unsigned char*>(data));
        tx.set_data_length(bytes);
        tx.set_streaming_width(bytes);
        tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
        out->b_transport(tx, delay);
        sc_core::wait(delay);
        return tx.get_response_status();
    }

private:
    void run() {
        if (body)
            body(*this);
    }
};

using Runner = dm642::testing::ThreadRunner;

struct Bench {
    Config config;
    EmifConfig emif_cfg;
    L2Config l2_cfg;
    Emif emif;
    L2Controller l2;
    Bus bus;
    Cpu cpu;

    explicit Bench(const Config& c)
        : config(c),
          emif_cfg(EmifConfig::from(c)),
          l2_cfg(L2Config::from(c)),
          emif("emif", emif_cfg),
          l2("l2", l2_cfg),
          bus("bus"),
          cpu("cpu") {
        cpu.out.bind(l2.in);
        cpu.l2_regs.bind(l2.registers().in);
        cpu.emif_regs.bind(emif.registers().in);
        l2.ext.bind(bus.in);
        bus.out.bind(emif.data);
        bus.map(kSdramBase, emif_cfg.geometry.size_bytes, 0, "sdram");
    }
};

Config no_refresh_config() {
    Config c;
    c.set("sdram.refresh_enabled", "false", "test");
    c.set("l2.cache_kb", "64", "test");
    return c;
}

constexpr uint32_t kLine = 128;
constexpr uint32_t kFill = 64;  // the CPU side asks in L1D-line units

// ECLK cycles of `lines` sequential 128-byte line fills from offset 0, bus otherwise idle
// (docs/models/emif.md formula with one burst per line).
uint64_t fill_cycles(const EmifConfig& c, uint64_t lines) {
    const uint64_t bytes = lines * kLine;
    const uint64_t rows = (bytes + c.geometry.row_bytes() - 1) / c.geometry.row_bytes();
    const uint64_t first = std::min<uint64_t>(rows, c.geometry.banks);
    return lines * (c.timing.cas_latency + kLine / c.geometry.bus_bytes) + first * c.timing.trcd +
           (rows - first) * (c.timing.trp + c.timing.trcd);
}

TEST(L2Controller, StreamingReadMissesOncePerLineAndPaysTheLineFills) {
    Bench b(no_refresh_config());
    const uint64_t bytes = 32 * 1024;
    StreamPattern p{kSdramBase, bytes / kFill, kFill, kFill, 2, false};
    sc_core::sc_time elapsed;
    b.cpu.body = [&](Cpu& cpu) {
        std::vector<uint8_t> buf(kFill);
        for (uint32_t pass = 0; pass < p.passes; ++pass) {
            for (uint64_t i = 0; i < p.count; ++i) {
                EXPECT_EQ(cpu.access(tlm::TLM_READ_COMMAND, p.base + i * kFill, buf.data(), kFill),
                          tlm::TLM_OK_RESPONSE);
            }
        }
        elapsed = sc_core::sc_time_stamp();
    };
    sc_core::sc_start();

    const LevelMisses expected = estimate_level_misses(l2_cache_geometry(64), p);
    EXPECT_EQ(expected.misses, bytes / kLine);  // fits in 64 KiB: cold misses only
    EXPECT_EQ(b.l2.stats().cache_misses, expected.misses);
    EXPECT_EQ(b.l2.stats().cache_hits, 2 * p.count - expected.misses);
    EXPECT_EQ(b.emif.stats(MasterKind::kL2Cache).bytes_read, expected.misses * kLine);
    EXPECT_EQ(b.emif.stats(MasterKind::kCpu).bursts, 0u);

    // Time: every access costs l1d.miss_cycles, every miss l2.miss_overhead_cycles plus its
    // line fill at the EMIF; each miss can lose up to one ECLK and one CPU cycle aligning to
    // the other clock, each access one CPU cycle.
    const double cpu_ns = 1e3 / b.l2_cfg.cpu_clock_mhz;
    const double eclk_ns = 1e3 / b.emif_cfg.clock_mhz;
    const double accesses = 2.0 * p.count;
    const double misses = static_cast<double>(expected.misses);
    const double lower = accesses * b.l2_cfg.hit_cycles * cpu_ns +
                         misses * b.l2_cfg.miss_overhead_cycles * cpu_ns +
                         fill_cycles(b.emif_cfg, expected.misses) * eclk_ns;
    const double upper = lower + misses * (eclk_ns + cpu_ns) + accesses * cpu_ns;
    const double measured = elapsed.to_seconds() * 1e9;
    EXPECT_GE(measured, lower);
    EXPECT_LE(measured, upper);
    EXPECT_NEAR(b.l2.stats().miss_wait_ps * 1e-3,
                misses * b.l2_cfg.miss_overhead_cycles * cpu_ns +
                    fill_cycles(b.emif_cfg, expected.misses) * eclk_ns,
                misses * (eclk_ns + cpu_ns));
}

TEST(L2Controller, SramHitsErrorsAndNonCacheableMemory) {
    Bench b(no_refresh_config());
    b.cpu.body = [&](Cpu& cpu) {
        uint64_t word = 0x1122334455667788ull;
        const sc_core::sc_time t0 = sc_core::sc_time_stamp();
        EXPECT_EQ(cpu.access(tlm::TLM_WRITE_COMMAND, 0x1000, &word, 8), tlm::TLM_OK_RESPONSE);
        // 6 CPU cycles at 600 MHz = 10 ns
        EXPECT_EQ(sc_core::sc_time_stamp() - t0, sc_core::sc_time(10, sc_core::SC_NS));
        uint64_t back = 0;
        EXPECT_EQ(cpu.access(tlm::TLM_READ_COMMAND, 0x1000, &back, 8), tlm::TLM_OK_RESPONSE);
        EXPECT_EQ(back, word);
        // 256 - 64 KiB = 192 KiB SRAM: 0x30000.. is the cache part, not memory.
        EXPECT_EQ(cpu.access(tlm::TLM_READ_COMMAND, 0x30000, &back, 8),
                  tlm::TLM_ADDRESS_ERROR_RESPONSE);
        EXPECT_EQ(cpu.access(tlm::TLM_READ_COMMAND, 0x2FFFC, &back, 8),
                  tlm::TLM_ADDRESS_ERROR_RESPONSE);
        // Past the SDRAM (32 MiB) inside CE0: the EMIF window rejects it.
        EXPECT_EQ(cpu.access(tlm::TLM_READ_COMMAND, kSdramBase + (32u << 20), &back, 8),
                  tlm::TLM_ADDRESS_ERROR_RESPONSE);
        // Clear MAR128 (0x80000000..0x80FFFFFF): accesses pass through as the CPU.
        EXPECT_EQ(b.l2.registers().debug_write32(0x8200, 0), tlm::TLM_OK_RESPONSE);
        EXPECT_FALSE(b.l2.cacheable(kSdramBase));
        EXPECT_EQ(cpu.access(tlm::TLM_WRITE_COMMAND, kSdramBase + 0x40, &word, 8),
                  tlm::TLM_OK_RESPONSE);
        EXPECT_EQ(cpu.access(tlm::TLM_READ_COMMAND, kSdramBase + 0x40, &back, 8),
                  tlm::TLM_OK_RESPONSE);
        EXPECT_EQ(back, word);
    };
    sc_core::sc_start();
    EXPECT_EQ(b.l2.stats().sram_accesses, 2u);
    EXPECT_EQ(b.l2.stats().uncached_accesses, 2u);
    EXPECT_EQ(b.l2.stats().cache_misses, 0u);
    EXPECT_EQ(b.emif.stats(MasterKind::kCpu).bytes_written, 8u);
    EXPECT_EQ(b.emif.stats(MasterKind::kCpu).bytes_read, 8u);
    EXPECT_EQ(b.emif.stats(MasterKind::kL2Cache).bursts, 0u);
    uint32_t ccfg = 0;
    ASSERT_EQ(b.l2.registers().debug_read32(0, ccfg), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(ccfg & 7u, 2u);  // L2MODE 64 KiB cache (CSL CACHE_L2Mode for DM642)
}

TEST(L2Controller, DirtyVictimsAreWrittenBackWithoutCorruptingData) {
    Bench b(no_refresh_config());
    const uint64_t bytes = 128 * 1024;  // twice the 64 KiB cache
    b.cpu.body = [&](Cpu& cpu) {
        std::vector<uint8_t> buf(kFill);
        for (uint64_t off = 0; off < bytes; off += kFill) {
            for (uint32_t i = 0; i < kFill; ++i)
                buf[i] = static_cast<uint8_t>((off + i) * 7);
            EXPECT_EQ(cpu.access(tlm::TLM_WRITE_COMMAND, kSdramBase + off, buf.data(), kFill),
                      tlm::TLM_OK_RESPONSE);
        }
    };
    sc_core::sc_start();
    const uint64_t lines = bytes / kLine;
    EXPECT_EQ(b.l2.stats().cache_misses, lines);
    // The second half evicts the first half, all dirty.
    EXPECT_EQ(b.l2.stats().writebacks, lines / 2);
    EXPECT_EQ(b.emif.stats(MasterKind::kL2Cache).bytes_written, lines / 2 * kLine);
    EXPECT_EQ(b.emif.stats(MasterKind::kL2Cache).bytes_read, lines * kLine);
    bool same = true;
    for (uint64_t i = 0; i < bytes; ++i) {
        same = same && b.emif.storage().data()[i] == static_cast<uint8_t>(i * 7);
    }
    EXPECT_TRUE(same);
}

// Line fills compete with an EDMA stream at the EMIF: each fill waits for the EDMA burst in
// flight, so the same CPU pattern takes longer than the isolated upper bound, but each miss
// waits at most one EDMA burst more.
TEST(L2Controller, LineFillsQueueBehindEdmaBursts) {
    Bench b(no_refresh_config());
    const uint64_t bytes = 32 * 1024;
    const uint64_t accesses = bytes / kFill;
    sc_core::sc_time elapsed;
    b.cpu.body = [&](Cpu& cpu) {
        std::vector<uint8_t> buf(kFill);
        for (uint64_t i = 0; i < accesses; ++i) {
            cpu.access(tlm::TLM_READ_COMMAND, kSdramBase + i * kFill, buf.data(), kFill);
        }
        elapsed = sc_core::sc_time_stamp();
    };
    bool edma_running_at_end = false;
    Runner edma("edma", [&] {
        BurstRequest req;
        req.bytes = kLine;
        // A far-away region: different rows, so EDMA and L2 close each other's rows.
        for (uint64_t off = 8u << 20; off < (8u << 20) + 1024 * 1024; off += kLine) {
            req.offset = off;
            b.emif.transfer_burst(req);
            if (elapsed != sc_core::SC_ZERO_TIME)
                return;
        }
        edma_running_at_end = true;
    });
    sc_core::sc_start();
    EXPECT_FALSE(edma_running_at_end);  // the EDMA was still streaming when the CPU finished
    const double cpu_ns = 1e3 / b.l2_cfg.cpu_clock_mhz;
    const double eclk_ns = 1e3 / b.emif_cfg.clock_mhz;
    const double misses = static_cast<double>(bytes / kLine);
    const double isolated_upper = accesses * (b.l2_cfg.hit_cycles + 1) * cpu_ns +
                                  misses * (b.l2_cfg.miss_overhead_cycles + 1) * cpu_ns +
                                  (fill_cycles(b.emif_cfg, bytes / kLine) + misses) * eclk_ns;
    // Worst case per fill: one EDMA row-conflict burst ahead, and its own access a conflict.
    const double conflict = b.emif_cfg.timing.trp + b.emif_cfg.timing.trcd;
    const double edma_burst = conflict + b.emif_cfg.timing.cas_latency + kLine / 8.0;
    const double contended_upper = isolated_upper + misses * (edma_burst + conflict) * eclk_ns;
    const double measured = elapsed.to_seconds() * 1e9;
    EXPECT_GT(measured, isolated_upper);
    EXPECT_LE(measured, contended_upper);
    EXPECT_GT(b.emif.stats(MasterKind::kL2Cache).mean_latency_cycles(),
              b.emif_cfg.timing.cas_latency + kLine / 8.0 + conflict);
}

}  // namespace
}  // namespace dm642
