// A 1 MiB EDMA copy SDRAM -> on-chip memory through a Bus and the EMIF/SDRAM model, against
// the EMIF's closed-form stream formula (docs/models/emif.md "Timing formula") extended by what the
// EDMA adds per burst: the on-chip write and the wait for the next ECLK edge before the next read.
// Two processes (with and without refresh) so the refresh-free case can be checked exactly.
#include <gtest/gtest.h>

#include "tests/support/emif_formula.h"

#include <tlm_utils/simple_initiator_socket.h>
#include <systemc>

#include <cmath>

#include "models/core/bus.h"
#include "models/core/memory.h"
#include "models/core/params.h"
#include "models/edma/edma.h"
#include "models/emif/emif.h"

using namespace dm642;

namespace {

constexpr uint64_t kMiB = 1 << 20;
constexpr uint64_t kDst = 0x00000000;  // on-chip memory at the L2 base

using dm642::testing::emif_refresh_cost_cycles;
using dm642::testing::emif_sequential_read_cycles;

// The pieces the board provides: the register sockets must be bound.
class Board : public sc_core::sc_module {
public:
    SC_HAS_PROCESS(Board);
    Config config;
    ClockDomain cpu_clock{"cpu", 600'000'000};
    EdmaConfig edma_config;
    ClockDomain edma_clock;
    Bus bus{"bus"};
    Edma edma;
    EmifConfig emif_config;
    Emif emif;
    Memory l2;
    tlm_utils::simple_initiator_socket<Board> emif_regs{"emif_regs"};
    std::vector<EdmaTrRecord> records;

    Board(sc_core::sc_module_name name, bool refresh)
        : sc_module(name),
          config(make_config(refresh)),
          edma_config(EdmaConfig::from_config(config)),
          edma_clock("edma", edma_config.clock_hz),
          edma("edma", edma_clock, edma_config),
          emif_config(EmifConfig::from(config)),
          emif("emif", emif_config),
          l2("l2", kMiB, cpu_clock) {
        edma.out.bind(bus.in);
        bus.out.bind(emif.data);
        bus.out.bind(l2.in);
        bus.out.bind(edma.in);
        bus.out.bind(edma.qdma.in);
        emif_regs.bind(emif.registers().in);
        bus.map(kSdramBase, emif_config.geometry.size_bytes, 0, "sdram");
        bus.map(kDst, kMiB, 1, "l2");
        bus.map(kEdmaParamBase, edma_reg::kWindowBytes, 2, "edma");
        bus.map(kQdmaBase, edma_reg::kQdmaWindowBytes, 3, "qdma");
        edma.set_tr_observer([this](const EdmaTrRecord& r) { records.push_back(r); });
        for (uint64_t i = 0; i < kMiB; ++i) {
            emif.storage().data()[i] = static_cast<uint8_t>(i * 29 + (i >> 12));
        }
        // 1 MiB as a 2D block: 64 arrays of 16 KiB (FRMIDX is a signed 16-bit field).
        EdmaOptions o;
        o.priority = 2;
        o.src_2d = o.dst_2d = true;
        o.sum = o.dum = EdmaAddressMode::kIncrement;
        o.frame_sync = true;
        o.tcint = true;
        o.tcc = 5;
        EdmaParam p;
        p.opt = encode_opt(o);
        p.src = static_cast<uint32_t>(kSdramBase);
        p.dst = static_cast<uint32_t>(kDst);
        p.set_counts(63, 4096);
        p.set_indexes(16384, 0);
        edma.set_param(5, p);
        SC_THREAD(run);
    }

private:
    static Config make_config(bool refresh) {
        Config c;
        if (!refresh)
            c.set("sdram.refresh_enabled", "false", "test");
        return c;
    }
    void run() {
        edma.write_esr(1u << 5);
        while (edma.channel_stats(5).completions == 0)
            wait(sc_core::sc_time(10, sc_core::SC_US));
        sc_core::sc_stop();
    }
};

struct Expected {
    double cycles;
    uint64_t bursts;
};

Expected expected_cycles(const Board& b, bool refresh) {
    const uint32_t burst = b.edma_config.burst_bytes;
    const uint64_t bursts = kMiB / burst;
    // The on-chip write of a burst, then the next read waits for the next ECLK edge: whole
    // ECLK cycles per burst.
    const double write_ps =
        static_cast<double>(b.cpu_clock.duration(b.l2.access_cycles(false, burst)).value());
    const double eclk_ps = 1e12 / (b.emif_config.clock_mhz * 1e6);
    const double write_eclk = std::ceil(write_ps / eclk_ps);
    double t = static_cast<double>(emif_sequential_read_cycles(b.emif_config, kMiB, burst)) +
               static_cast<double>(bursts) * write_eclk;
    if (refresh) {
        t /= 1.0 - emif_refresh_cost_cycles(b.emif_config, burst) /
                       static_cast<double>(b.emif_config.timing.refresh_period_cycles);
    }
    // TR set-up: a few EDMA cycles, expressed in ECLK.
    t += b.edma_clock.duration(b.edma_config.tr_latency_cycles).to_seconds() *
         b.emif_config.clock_mhz * 1e6;
    return {t, bursts};
}

void check(bool refresh, double tolerance) {
    Board b("board", refresh);
    sc_core::sc_start();
    ASSERT_EQ(b.records.size(), 1u);
    EXPECT_TRUE(std::equal(b.l2.data(), b.l2.data() + kMiB, b.emif.storage().data()));
    const Expected e = expected_cycles(b, refresh);
    const double measured_s = (b.records[0].end_time - b.records[0].event_time).to_seconds();
    const double measured_cycles = measured_s * b.emif_config.clock_mhz * 1e6;
    EXPECT_NEAR(measured_cycles, e.cycles, tolerance * e.cycles);
    EXPECT_EQ(b.edma.channel_stats(5).bursts, e.bursts);
    EXPECT_EQ(b.emif.stats(MasterKind::kEdma).bytes_read, kMiB);
    std::printf(
        "1 MiB SDRAM->L2 (%s refresh): %.1f us simulated, %.0f ECLK cycles, formula "
        "%.0f (%.2f%%), %.1f MB/s\n",
        refresh ? "with" : "without", measured_s * 1e6, measured_cycles, e.cycles,
        100.0 * (measured_cycles - e.cycles) / e.cycles, kMiB / measured_s / 1e6);
    ::testing::Test::RecordProperty("simulated_us", std::to_string(measured_s * 1e6));
}

}  // namespace

TEST(EdmaEmif, OneMebibyteCopyWithoutRefreshMatchesTheFormulaClosely) {
    check(false, 0.001);
}

TEST(EdmaEmif, OneMebibyteCopyWithRefreshIsWithinFivePercentOfTheFormula) {
    check(true, 0.05);
}
