// Background traffic master: timing of its requests alone (closed form) and its yielding to
// an urgent EDMA stream.
#include <gtest/gtest.h>

#include <tlm_utils/simple_initiator_socket.h>
#include "tests/support/thread_runner.h"

#include <functional>

#include "models/core/params.h"
#include "models/emif/traffic.h"

namespace dm642 {
namespace {

class Ports : public sc_core::sc_module {
public:
    tlm_utils::simple_initiator_socket<Ports> data{"data"};
    tlm_utils::simple_initiator_socket<Ports> regs{"regs"};
    Ports(sc_core::sc_module_name name, Emif& emif) : sc_core::sc_module(name) {
        data.bind(emif.data);
        regs.bind(emif.registers().in);
    }
};

using Runner = dm642::testing::ThreadRunner;

EmifConfig no_refresh() {
    Config c;
    c.set("sdram.refresh_enabled", "false", "test");
    return EmifConfig::from(c);
}

TEST(EmifTraffic, RequestsAloneFollowTheFormulaAndRunLateWhenBusy) {
    const EmifConfig cfg = no_refresh();
    Emif emif("emif", cfg);
    Ports ports("ports", emif);
    const sc_core::sc_time us(1, sc_core::SC_US);
    EmifTrafficMaster traffic("traffic", emif,
                              {{0 * us, 4096, true, 0},
                               {10 * us, 1024, false, 1 << 20},
                               {10 * us + sc_core::sc_time(100, sc_core::SC_NS), 256, true, 8192}});
    sc_core::sc_start();
    EXPECT_EQ(traffic.stats().requests_done, 3u);
    EXPECT_EQ(traffic.stats().late_starts, 1u);  // the 1 KiB write (> 100 ns) was still running
    EXPECT_EQ(emif.stats(MasterKind::kTraffic).bytes_read, 4096u + 256u);
    EXPECT_EQ(emif.stats(MasterKind::kTraffic).bytes_written, 1024u);
    // First request alone: 32 bursts x (CL 3 + 16) + two rows opened in idle banks (tRCD 2).
    // The write at 1 MiB is bank 0 row 128 while row 0 is open: one conflict (tRP + tRCD)
    // and 8 bursts x 16 beats (writes pay no CAS latency).
    const uint64_t first = 32 * 19 + 2 * 2;
    EXPECT_EQ(emif.stats(MasterKind::kTraffic).latency_max_cycles, 2u + 2u + 3u + 16u);
    const uint64_t write = 8 * 16 + 2 + 2;
    const uint64_t write_end = emif.clock().next_cycle_at_or_after(10 * us) + write;
    // The third request (bank 0 row 1: a conflict) starts when the write ends, as two bursts:
    // conflict + CL + 16 beats, then a row hit CL + 16 beats.
    const uint64_t third = (2 + 2 + 3 + 16) + (3 + 16);
    const uint64_t third_end = write_end + third;
    EXPECT_EQ(emif.clock().next_cycle_at_or_after(sc_core::sc_time_stamp()), third_end);
    EXPECT_EQ(emif.stats(MasterKind::kTraffic).busy_cycles, first + write + third);
}

TEST(EmifTraffic, LowPriorityTrafficYieldsToAnUrgentStream) {
    const EmifConfig cfg = no_refresh();
    Emif emif("emif", cfg);
    Ports ports("ports", emif);
    EmifTrafficMaster traffic("traffic", emif, {{sc_core::SC_ZERO_TIME, 1024, true, 16 << 20}});
    uint64_t edma_end = 0;
    Runner edma("edma", [&] {
        BurstRequest req;
        req.priority = 0;
        req.bytes = 128;
        for (uint64_t off = 0; off < 32 * 1024; off += 128) {
            req.offset = off;
            edma_end = emif.transfer_burst(req).end_cycle;
        }
    });
    sc_core::sc_start();
    const uint64_t traffic_end = emif.clock().next_cycle_at_or_after(sc_core::sc_time_stamp());
    // The urgent stream ran as if alone (256 bursts x 19 + 4 idle rows x 2 + 12 conflicts x 4);
    // the traffic's 8 bursts came after it.
    EXPECT_EQ(edma_end, 256u * 19 + 4 * 2 + 12 * 4);
    EXPECT_EQ(traffic_end, edma_end + (2 + 2 + 3 + 16) + 7 * 19);
    EXPECT_GT(traffic.stats().max_request_latency, emif.clock().time_of_cycle(edma_end));
}

}  // namespace
}  // namespace dm642
