// EMIF A register block and CE0 data window, called directly (no sc_start): reset values
// against the EVM board's programmed values, retiming through register writes, TLM errors,
// and the busy-until timeline of b_transport accesses.
#include <gtest/gtest.h>

#include <vector>

#include "models/core/params.h"
#include "models/emif/emif.h"

#include "models/core/payload.h"

namespace dm642 {
namespace {

EmifConfig default_config() {
    return EmifConfig::from(Config{});
}

TEST(EmifRegisters, ResetValuesEncodeTheEvmSetup) {
    Emif emif("emif", default_config());
    uint32_t v = 0;
    ASSERT_EQ(emif.registers().debug_read32(0x18, v), tlm::TLM_OK_RESPONSE);
    // EVM BSL writes SDCTL 0x57115000 (S16); INIT (bit 24) is a write-only trigger.
    EXPECT_EQ(v, 0x57115000u & ~(1u << 24));
    ASSERT_EQ(emif.registers().debug_read32(0x1C, v), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(v & 0xFFFu, 0x81Bu);  // SDTIM.PERIOD = 2075
    ASSERT_EQ(emif.registers().debug_read32(0x20, v), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(v, 0x001FAF4Du);  // SDEXT of the EVM, TCL = 1 (CL 3)
    ASSERT_EQ(emif.registers().debug_read32(0x08, v), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ((v >> 4) & 0xFu, 0xDu);  // CECTL0.MTYPE = SDRAM64
}

TEST(EmifRegisters, WritesRetimeTheSdram) {
    Emif emif("emif", default_config());
    // TRCD field 3 -> 4 cycles, TRP 2 -> 3, TRC 7 -> 8, RFEN 0, same geometry.
    const uint32_t sdctl =
        (1u << 30) | (1u << 28) | (1u << 26) | (3u << 20) | (2u << 16) | (7u << 12);
    ASSERT_EQ(emif.registers().debug_write32(0x18, sdctl), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(emif.sdram().timing().trcd, 4u);
    EXPECT_EQ(emif.sdram().timing().trp, 3u);
    EXPECT_EQ(emif.sdram().timing().trc, 8u);
    EXPECT_FALSE(emif.sdram().timing().refresh_enabled);
    ASSERT_EQ(emif.registers().debug_write32(0x20, 0x001FAF4Cu), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(emif.sdram().timing().cas_latency, 2u);
    ASSERT_EQ(emif.registers().debug_write32(0x1C, 1000), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(emif.sdram().timing().refresh_period_cycles, 1000u);
    // 9 column bits (SDCSZ 0) and 2 banks: the row becomes 4 KiB.
    ASSERT_EQ(emif.registers().debug_write32(0x18, (1u << 28) | (1u << 25)), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(emif.sdram().geometry().banks, 2u);
    EXPECT_EQ(emif.sdram().geometry().row_bytes(), 4096u);
}

TEST(EmifRegisters, BadRegisterAccessesGetTlmErrors) {
    Emif emif("emif", default_config());
    uint32_t word = 0;
    uint8_t half[2] = {};
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    tlm::tlm_generic_payload unmapped;
    prepare_payload(unmapped, tlm::TLM_READ_COMMAND, 0x0C, reinterpret_cast<uint8_t*>(&word), 4);
    emif.registers().transport(unmapped, delay);
    EXPECT_EQ(unmapped.get_response_status(), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    tlm::tlm_generic_payload outside;
    prepare_payload(outside, tlm::TLM_READ_COMMAND, kEmifRegisterWindow,
                    reinterpret_cast<uint8_t*>(&word), 4);
    emif.registers().transport(outside, delay);
    EXPECT_EQ(outside.get_response_status(), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    tlm::tlm_generic_payload narrow;
    prepare_payload(narrow, tlm::TLM_READ_COMMAND, 0x18, half, 2);
    emif.registers().transport(narrow, delay);
    EXPECT_EQ(narrow.get_response_status(), tlm::TLM_BURST_ERROR_RESPONSE);
    tlm::tlm_generic_payload ignore;
    prepare_payload(ignore, tlm::TLM_IGNORE_COMMAND, 0x18, reinterpret_cast<uint8_t*>(&word), 4);
    emif.registers().transport(ignore, delay);
    EXPECT_EQ(ignore.get_response_status(), tlm::TLM_COMMAND_ERROR_RESPONSE);
}

TEST(EmifData, ReadWriteTimelineAndStatistics) {
    Emif emif("emif", default_config());
    std::vector<uint8_t> out(128), in(128);
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = static_cast<uint8_t>(255 - i);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    tlm::tlm_generic_payload w;
    prepare_payload(w, tlm::TLM_WRITE_COMMAND, 0x1000, out.data(), 128);
    emif.transport(w, delay);
    ASSERT_TRUE(w.is_response_ok());
    // Idle bank write: tRCD 2 + 16 beats = 18 ECLK cycles.
    EXPECT_EQ(delay, emif.clock().time_of_cycle(18));
    // Second access issued at the same local time queues behind the first: it starts at 18
    // and is a row hit read: CL 3 + 16 beats -> ends at 37.
    sc_core::sc_time delay2 = sc_core::SC_ZERO_TIME;
    tlm::tlm_generic_payload r;
    prepare_payload(r, tlm::TLM_READ_COMMAND, 0x1000, in.data(), 128);
    MasterIdExtension id;
    id.kind = MasterKind::kL2Cache;
    r.set_extension(&id);
    emif.transport(r, delay2);
    r.clear_extension(&id);
    ASSERT_TRUE(r.is_response_ok());
    EXPECT_EQ(delay2, emif.clock().time_of_cycle(37));
    EXPECT_EQ(in, out);
    const EmifMasterStats& cpu = emif.stats(MasterKind::kCpu);
    const EmifMasterStats& l2 = emif.stats(MasterKind::kL2Cache);
    EXPECT_EQ(cpu.bytes_written, 128u);
    EXPECT_EQ(l2.bytes_read, 128u);
    EXPECT_EQ(l2.busy_cycles, 19u);
    EXPECT_EQ(l2.latency_max_cycles, 37u);  // 18 cycles queueing + 19 service
    const nlohmann::json j = emif.stats_json();
    EXPECT_EQ(j["masters"]["cpu"]["bytes_written"], 128);
    EXPECT_EQ(j["masters"]["l2"]["max_latency_cycles"], 37);
    EXPECT_FALSE(j["masters"].contains("edma"));
    EXPECT_EQ(j["sdram"]["row_idle"], 1);
    EXPECT_EQ(j["sdram"]["row_hits"], 1);
}

TEST(EmifData, LongAccessIsSplitIntoBursts) {
    Emif emif("emif", default_config());
    std::vector<uint8_t> buf(512);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    tlm::tlm_generic_payload r;
    prepare_payload(r, tlm::TLM_READ_COMMAND, 0, buf.data(), 512);
    emif.transport(r, delay);
    ASSERT_TRUE(r.is_response_ok());
    // 4 bursts of 128 B in one row: (2 + 3 + 16) + 3 x (3 + 16) = 78 cycles.
    EXPECT_EQ(delay, emif.clock().time_of_cycle(78));
    EXPECT_EQ(emif.stats(MasterKind::kCpu).bursts, 4u);
}

TEST(EmifData, BadDataAccessesGetTlmErrorsAndNoTime) {
    Emif emif("emif", default_config());
    uint8_t buf[16] = {};
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    tlm::tlm_generic_payload outside;
    prepare_payload(outside, tlm::TLM_READ_COMMAND, (32u << 20) - 8, buf, 16);
    emif.transport(outside, delay);
    EXPECT_EQ(outside.get_response_status(), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    tlm::tlm_generic_payload streaming;
    prepare_payload(streaming, tlm::TLM_WRITE_COMMAND, 0, buf, 16);
    streaming.set_streaming_width(8);
    emif.transport(streaming, delay);
    EXPECT_EQ(streaming.get_response_status(), tlm::TLM_BURST_ERROR_RESPONSE);
    EXPECT_EQ(delay, sc_core::SC_ZERO_TIME);
    EXPECT_EQ(emif.stats(MasterKind::kCpu).errors, 2u);
    EXPECT_EQ(emif.sdram().stats().bursts, 0u);
    BurstRequest bad;
    bad.offset = 32u << 20;
    bad.bytes = 8;
    EXPECT_FALSE(emif.submit_burst(bad, nullptr));
}

TEST(EmifData, DmiGivesTheStorage) {
    Emif emif("emif", default_config());
    tlm::tlm_generic_payload tx;
    tx.set_address(0x100);
    tlm::tlm_dmi dmi;
    ASSERT_TRUE(emif.get_direct_mem_ptr(tx, dmi));
    EXPECT_EQ(dmi.get_dmi_ptr(), emif.storage().data());
    EXPECT_EQ(dmi.get_end_address(), (32u << 20) - 1);
}

}  // namespace
}  // namespace dm642
