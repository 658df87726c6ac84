// L2 controller parts that need no elaboration: register reset values per L2 split, MAR
// decoding, the SRAM path's latency and the address errors of the cache part.
#include <gtest/gtest.h>

#include "models/cache/l2_controller.h"

namespace dm642 {
namespace {

TEST(L2Registers, CcfgL2ModeFollowsTheSplitAndIgnoresWrites) {
    const ClockDomain cpu("cpu", 600'000'000);
    // CSL CACHE_L2Mode for DM642: 0K, 32K, 64K, 128K, 256K cache -> L2MODE 0, 1, 2, 3, 7.
    const uint32_t kb[] = {0, 32, 64, 128, 256};
    const uint32_t mode[] = {0, 1, 2, 3, 7};
    for (int i = 0; i < 5; ++i) {
        L2Registers regs(sc_core::sc_gen_unique_name("regs"), cpu, kb[i], true);
        uint32_t v = 0;
        ASSERT_EQ(regs.debug_read32(0, v), tlm::TLM_OK_RESPONSE);
        EXPECT_EQ(v & 7u, mode[i]);
        ASSERT_EQ(regs.debug_write32(0, 0x5), tlm::TLM_OK_RESPONSE);
        ASSERT_EQ(regs.debug_read32(0, v), tlm::TLM_OK_RESPONSE);
        EXPECT_EQ(v & 7u, mode[i]);
    }
}

TEST(L2Registers, MarsCoverCe0AndRejectOtherOffsets) {
    const ClockDomain cpu("cpu", 600'000'000);
    L2Registers regs("regs", cpu, 64, true);
    uint32_t v = 0;
    ASSERT_EQ(regs.debug_read32(0x8200, v), tlm::TLM_OK_RESPONSE);  // MAR128
    EXPECT_EQ(v, 1u);
    ASSERT_EQ(regs.debug_read32(0x8200 + 4 * 15, v), tlm::TLM_OK_RESPONSE);  // MAR143
    EXPECT_EQ(v, 1u);
    ASSERT_EQ(regs.debug_read32(0x8200 + 4 * 16, v), tlm::TLM_OK_RESPONSE);  // MAR144 (CE1)
    EXPECT_EQ(v, 0u);
    ASSERT_EQ(regs.debug_write32(0x8200, 0xFFFFFFFFu), tlm::TLM_OK_RESPONSE);
    ASSERT_EQ(regs.debug_read32(0x8200, v), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(v, 1u);                                                          // only bit 0 exists
    EXPECT_EQ(regs.debug_read32(0x8000, v), tlm::TLM_ADDRESS_ERROR_RESPONSE);  // MAR0
    EXPECT_EQ(regs.debug_read32(0x4000, v), tlm::TLM_ADDRESS_ERROR_RESPONSE);
}

TEST(L2ControllerUnit, SramPathAndCachePartWithoutElaboration) {
    L2Config cfg;
    cfg.cache_kb = 128;
    L2Controller l2("l2", cfg);
    EXPECT_EQ(cfg.sram_bytes(), 128u * 1024);
    EXPECT_TRUE(l2.cacheable(0x80000000));
    EXPECT_TRUE(l2.cacheable(0x8FFFFFFF));
    EXPECT_FALSE(l2.cacheable(0x90000000));  // CE1: MAR144 off by default
    EXPECT_FALSE(l2.cacheable(0x1000));
    uint32_t word = 42;
    tlm::tlm_generic_payload tx;
    tx.set_command(tlm::TLM_WRITE_COMMAND);
    tx.set_address(0x1FFFC);
    tx.set_data_ptr(reinterpret_cast<unsigned char*>(&word));
    tx.set_data_length(4);
    tx.set_streaming_width(4);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    l2.transport(tx, delay);
    EXPECT_TRUE(tx.is_response_ok());
    EXPECT_EQ(delay, l2.clock().time_of_cycle(cfg.hit_cycles));
    tx.set_address(0x20000);  // first byte of the 128 KiB cache part
    tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    delay = sc_core::SC_ZERO_TIME;
    l2.transport(tx, delay);
    EXPECT_EQ(tx.get_response_status(), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(delay, sc_core::SC_ZERO_TIME);
    tlm::tlm_dmi dmi;
    tx.set_address(0x100);
    EXPECT_TRUE(l2.get_direct_mem_ptr(tx, dmi));
    EXPECT_EQ(dmi.get_end_address(), 128u * 1024 - 1);
    tx.set_address(0x80000000);
    EXPECT_FALSE(l2.get_direct_mem_ptr(tx, dmi));
    L2Config bad;
    bad.cache_kb = 48;
    EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace dm642
