// The board's address map through its Bus: every window of address_map.h is mapped (sized
// per the configuration), answers a debug read at its first and last word, and addresses
// just outside the windows get TLM_ADDRESS_ERROR_RESPONSE from a timed b_transport.
#include <gtest/gtest.h>

#include <systemc>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "models/board/address_map.h"
#include "models/board/board.h"
#include "models/board/capture_plan.h"
#include "models/core/params.h"

using namespace dm642;

namespace {

// Runs `checks` in a thread at t = 0 (after elaboration, when the Bus's bindings are final).
void run_at_time_zero(std::function<void()> checks) {
    sc_core::sc_spawn(std::move(checks), "checks");
    sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_US));
}

const Board::MappedRegion* find(const Board& board, RegionId id) {
    for (const Board::MappedRegion& m : board.address_map()) {
        if (m.region->id == id)
            return &m;
    }
    return nullptr;
}

Board::Options no_os() {
    Board::Options o;
    o.with_os = false;
    return o;
}

}  // namespace

TEST(BoardAddressMap, EveryWindowAnswersAndTheGapsAreAddressErrors) {
    Config cfg;  // l2.cache_kb = 64 -> 192 KiB SRAM; sdram.size_mb = 32
    Board board("board", cfg, no_os());
    std::cout << board.address_map_text();

    // Every table row is mapped, at its base, in table order.
    ASSERT_EQ(board.address_map().size(), kAddressRegionCount);
    EXPECT_EQ(board.bus().mappings().size(), kAddressRegionCount);
    for (unsigned i = 0; i < kAddressRegionCount; ++i) {
        const Board::MappedRegion& m = board.address_map()[i];
        EXPECT_EQ(m.region, &kAddressMap[i]);
        EXPECT_EQ(m.base, kAddressMap[i].base);
        EXPECT_EQ(board.bus().mappings()[i].base, m.base);
        EXPECT_EQ(board.bus().mappings()[i].size, m.size);
    }
    EXPECT_EQ(find(board, RegionId::kL2Sram)->size, 192u * 1024);
    EXPECT_EQ(find(board, RegionId::kSdramCe0)->size, 32u << 20);
    EXPECT_EQ(find(board, RegionId::kEmifRegisters)->size, 0x40000u);

    // No two bus windows overlap.
    const auto& maps = board.bus().mappings();
    for (size_t a = 0; a < maps.size(); ++a) {
        for (size_t b = a + 1; b < maps.size(); ++b) {
            const bool overlap = maps[a].base < maps[b].base + maps[b].size &&
                                 maps[b].base < maps[a].base + maps[a].size;
            EXPECT_FALSE(overlap) << maps[a].name << " / " << maps[b].name;
        }
    }
    // Mapping a window over an existing one is a logic error (the Bus refuses it).
    EXPECT_THROW(board.bus().map(0x01A00100, 4, 0, "overlapping"), std::logic_error);

    run_at_time_zero([&] {
        for (const Board::MappedRegion& m : board.address_map()) {
            for (const uint64_t at : {m.base, m.base + m.size - 4}) {
                uint32_t word = 0xDEADBEEF;
                tlm::tlm_response_status st = tlm::TLM_INCOMPLETE_RESPONSE;
                board.debug_read(at, &word, 4, &st);
                // Register windows decode only their registers; their first word always is
                // one. Memories and FIFO windows answer everywhere.
                const bool register_window =
                    m.region->sizing == RegionSize::kFixed && m.region->id != RegionId::kVp0Fifo &&
                    m.region->id != RegionId::kVp1Fifo && m.region->id != RegionId::kVp2Fifo;
                if (at == m.base || !register_window) {
                    EXPECT_EQ(st, tlm::TLM_OK_RESPONSE)
                        << m.region->name << std::hex << " at 0x" << at;
                }
            }
        }
        // Known register values through the bus: MUXH reset (csl_irqhal.h), EMIF CECTL0
        // MTYPE SDRAM64, the L2MODE of 64 KiB cache (2), PQAR0 reset 2.
        uint32_t v = 0;
        board.debug_read(InterruptSelector::kBase, &v, 4);
        EXPECT_EQ(v, InterruptSelector::kMuxhReset);
        board.debug_read(kEmifRegisterBase + 0x08, &v, 4);
        EXPECT_EQ((v >> 4) & 0xF, 0xDu);
        board.debug_read(kCacheRegisterBase, &v, 4);
        EXPECT_EQ(v & 7u, 2u);
        board.debug_read(kEdmaParamBase + edma_reg::kPqar0, &v, 4);
        EXPECT_EQ(v & 7u, 2u);
        // SDRAM and L2 SRAM hold what is written through the bus.
        const uint32_t pattern = 0x5A5AA5A5;
        board.debug_write(kSdramBase + 0x1234, &pattern, 4);
        EXPECT_EQ(board.sdram().data()[0x1234], 0xA5);
        board.debug_write(0x100, &pattern, 4);
        board.debug_read(0x100, &v, 4);
        EXPECT_EQ(v, pattern);

        // Just outside the windows, and regions the board does not model.
        const uint64_t unmapped[] = {
            192u * 1024,               // the cache part of L2 is not addressable
            0x01840000 + 0x8400,       // past MAR255
            0x01A10000,                // past the EDMA window
            0x01B00000,                // hole between timer 2 and the VP registers
            0x01C4C000,                // past VP2's registers
            0x02000040,                // past the QDMA registers
            0x74000018,                // past VP0's FIFO window
            0x76000000,                // VP0 channel B (not modelled)
            0x80000000 + (32u << 20),  // past the 32 MiB SDRAM
            0x90000000,                // CE1 (flash, not modelled)
            0xB0000000,                // CE3 (CPLD, not modelled)
        };
        for (const uint64_t a : unmapped) {
            uint32_t word = 0;
            sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
            EXPECT_EQ(board.transport(tlm::TLM_READ_COMMAND, a, &word, 4, delay),
                      tlm::TLM_ADDRESS_ERROR_RESPONSE)
                << std::hex << "0x" << a;
            tlm::tlm_response_status st = tlm::TLM_OK_RESPONSE;
            EXPECT_EQ(board.debug_read(a, &word, 4, &st), 0u);
            EXPECT_EQ(st, tlm::TLM_ADDRESS_ERROR_RESPONSE) << std::hex << "0x" << a;
        }
        // Every timed miss was refused by the Bus's decoder itself (the L2 window is mapped
        // with the SRAM size only, so the cache part never reaches the L2 controller).
        EXPECT_EQ(board.bus().decode_errors(), std::size(unmapped));
    });
}

TEST(BoardAddressMap, AllCacheL2LeavesNoSramWindowAndAllSramMapsTheWholeL2) {
    Config cfg;
    cfg.set("l2.cache_kb", "256", "test");
    cfg.set("sdram.size_mb", "64", "test");
    Board board("board", cfg, no_os());
    for (const Board::MappedRegion& m : board.address_map())
        EXPECT_NE(m.region->id, RegionId::kL2Sram);
    EXPECT_EQ(board.address_map().size(), kAddressRegionCount - 1);
    EXPECT_EQ(find(board, RegionId::kSdramCe0)->size, 64u << 20);
    run_at_time_zero([&] {
        uint32_t v = 0;
        tlm::tlm_response_status st = tlm::TLM_OK_RESPONSE;
        board.debug_read(0x0, &v, 4, &st);
        EXPECT_EQ(st, tlm::TLM_ADDRESS_ERROR_RESPONSE);
    });
}

TEST(BoardAddressMap, CpuReachesPeripheralsThroughItsL2Controller) {
    Config cfg;
    cfg.set("l2.cache_kb", "0", "test");
    Board board("board", cfg, no_os());
    EXPECT_EQ(find(board, RegionId::kL2Sram)->size, 256u * 1024);
    ExecContext& ctx = board.cpu().create_context("probe", 1, ContextKind::kTask);
    run_at_time_zero([&] {
        board.cpu().make_ready(ctx);
        board.cpu().wait_dispatch(ctx);
        uint32_t v = 0;
        // Timer 1 PRD write and read back, the EDMA PQAR0 reset value, an unmapped address.
        uint32_t prd = 12345;
        EXPECT_EQ(board.cpu().transport(ctx, tlm::TLM_WRITE_COMMAND, Timer::kBase[1] + 4, &prd, 4),
                  tlm::TLM_OK_RESPONSE);
        EXPECT_EQ(board.timer(1).period(), 12345u);
        EXPECT_EQ(board.cpu().transport(ctx, tlm::TLM_READ_COMMAND,
                                        kEdmaParamBase + edma_reg::kPqar0, &v, 4),
                  tlm::TLM_OK_RESPONSE);
        EXPECT_EQ(v & 7u, 2u);
        EXPECT_EQ(board.cpu().transport(ctx, tlm::TLM_READ_COMMAND, 0x90000000, &v, 4),
                  tlm::TLM_ADDRESS_ERROR_RESPONSE);
        // An SDRAM word written by the CPU (uncached: l2.cache_kb = 0) lands in the EMIF's
        // storage and is counted for the CPU at the EMIF.
        uint32_t w = 0xCAFEF00D;
        EXPECT_EQ(board.cpu().transport(ctx, tlm::TLM_WRITE_COMMAND, kSdramBase + 64, &w, 4),
                  tlm::TLM_OK_RESPONSE);
        uint32_t back = 0;
        board.sdram().read(64, &back, 4);
        EXPECT_EQ(back, w);
        EXPECT_EQ(board.emif().stats(MasterKind::kCpu).bytes_written, 4u);
        board.cpu().block(ctx);
    });
    EXPECT_GT(ctx.stats().stall_cycles, 0u);
}

TEST(BoardAddressMap, CachedSdramReadIsAnL2LineFillAtTheEmif) {
    Config cfg;  // l2.cache_kb = 64, l2.sdram_cacheable = true
    Board board("board", cfg, no_os());
    ExecContext& ctx = board.cpu().create_context("probe", 1, ContextKind::kTask);
    board.sdram().data()[0x2000] = 0x77;
    run_at_time_zero([&] {
        board.cpu().make_ready(ctx);
        board.cpu().wait_dispatch(ctx);
        uint8_t v = 0;
        EXPECT_EQ(board.cpu().transport(ctx, tlm::TLM_READ_COMMAND, kSdramBase + 0x2000, &v, 1),
                  tlm::TLM_OK_RESPONSE);
        EXPECT_EQ(v, 0x77);
        // The same 128-byte line again: an L2 hit, no second fill.
        EXPECT_EQ(board.cpu().transport(ctx, tlm::TLM_READ_COMMAND, kSdramBase + 0x2040, &v, 1),
                  tlm::TLM_OK_RESPONSE);
        board.cpu().block(ctx);
    });
    EXPECT_EQ(board.l2().stats().cache_misses, 1u);
    EXPECT_EQ(board.l2().stats().cache_hits, 1u);
    EXPECT_EQ(board.emif().stats(MasterKind::kL2Cache).bytes_read, 128u);
    EXPECT_EQ(board.emif().stats(MasterKind::kCpu).bursts, 0u);
}

TEST(BoardAddressMap, TheBoardPageListsEveryRegionAtItsBase) {
    std::ifstream in(std::string(DM642_SOURCE_DIR) + "/docs/models/board.md");
    ASSERT_TRUE(in.good());
    std::vector<std::string> rows;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("| ", 0) == 0)
            rows.push_back(line);
    }
    for (const AddressRegion& r : kAddressMap) {
        char base[16];
        std::snprintf(base, sizeof base, "0x%08llX", static_cast<unsigned long long>(r.base));
        const std::string head = std::string("| ") + r.name + " | " + base + " |";
        const bool listed = std::any_of(rows.begin(), rows.end(), [&](const std::string& row) {
            return row.rfind(head, 0) == 0;
        });
        EXPECT_TRUE(listed) << head;
    }
}

TEST(BoardCapturePlan, OneLinePerEventRingsAndAThresholdThatSplitsAChromaLineIsRefused) {
    Config cfg;
    const CapturePlan plan = plan_capture(cfg);
    ASSERT_EQ(plan.fifos.size(), 6u);
    EXPECT_EQ(plan.param_writes.size(), 6u * (3 + 1));
    for (const CaptureFifoPlan& f : plan.fifos) {
        EXPECT_EQ(f.channel, kVpEdmaEvent[f.port][f.component]);
        EXPECT_EQ(f.block_bytes, f.component == 0 ? 360u : 184u);
        EXPECT_EQ(f.events_per_field, 288u);
        ASSERT_EQ(f.buffers.size(), 3u);
    }
    // The channel entry starts as the ring's first entry, which links to the second.
    const auto& [entry, value] = plan.param_writes[3];
    EXPECT_EQ(entry, 16u);
    EXPECT_EQ(value.link(), edma_link_to(kEdmaFirstLinkEntry + 1));
    EXPECT_EQ(value.frmcnt(), 287u);
    EXPECT_EQ(value.elecnt(), 90u);
    EXPECT_TRUE(value.options().tcint);
    EXPECT_FALSE(value.options().frame_sync);
    // Two scaled Y lines per event: Cb/Cr blocks of 360 B do not divide a 288 x 184 B field.
    cfg.set("vp.threshold_bytes", "720", "test");
    EXPECT_THROW(plan_capture(cfg), std::invalid_argument);
}
