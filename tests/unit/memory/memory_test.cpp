// Generic memory: functional copy, TLM error responses, latency annotation, DMI.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "models/core/memory.h"

#include "models/core/payload.h"

namespace dm642 {
namespace {

TEST(GenericMemory, WriteThenReadRoundTripsAndAnnotatesLatency) {
    const ClockDomain clk("clk", 100'000'000);  // 10 ns cycles
    Memory mem("mem", 4096, clk, MemoryTiming{3, 2, 8});
    std::vector<uint8_t> out(64), in(64);
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = static_cast<uint8_t>(i * 7 + 1);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    tlm::tlm_generic_payload w;
    prepare_payload(w, tlm::TLM_WRITE_COMMAND, 100, out.data(), 64);
    mem.transport(w, delay);
    ASSERT_TRUE(w.is_response_ok());
    // write: 2 latency + 64/8 data cycles = 10 cycles = 100 ns
    EXPECT_EQ(delay, sc_core::sc_time(100, sc_core::SC_NS));
    tlm::tlm_generic_payload r;
    prepare_payload(r, tlm::TLM_READ_COMMAND, 100, in.data(), 64);
    delay = sc_core::SC_ZERO_TIME;
    mem.transport(r, delay);
    ASSERT_TRUE(r.is_response_ok());
    EXPECT_EQ(delay, sc_core::sc_time(110, sc_core::SC_NS));  // 3 + 8 cycles
    EXPECT_EQ(in, out);
    EXPECT_EQ(mem.stats().bytes_read, 64u);
    EXPECT_EQ(mem.stats().bytes_written, 64u);
}

TEST(GenericMemory, OutOfRangeIsAnAddressErrorAndCostsNothing) {
    const ClockDomain clk("clk", 100'000'000);
    Memory mem("mem", 256, clk);
    uint8_t buf[16] = {};
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    tlm::tlm_generic_payload tx;
    prepare_payload(tx, tlm::TLM_READ_COMMAND, 250, buf, 16);
    mem.transport(tx, delay);
    EXPECT_EQ(tx.get_response_status(), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(delay, sc_core::SC_ZERO_TIME);
    tlm::tlm_generic_payload tx2;
    prepare_payload(tx2, tlm::TLM_READ_COMMAND, 1ull << 40, buf, 1);
    mem.transport(tx2, delay);
    EXPECT_EQ(tx2.get_response_status(), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(mem.stats().errors, 2u);
}

TEST(GenericMemory, StreamingWidthShorterThanLengthIsABurstError) {
    const ClockDomain clk("clk", 100'000'000);
    Memory mem("mem", 256, clk);
    uint8_t buf[16] = {};
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    tlm::tlm_generic_payload tx;
    prepare_payload(tx, tlm::TLM_WRITE_COMMAND, 0, buf, 16);
    tx.set_streaming_width(4);
    mem.transport(tx, delay);
    EXPECT_EQ(tx.get_response_status(), tlm::TLM_BURST_ERROR_RESPONSE);
}

TEST(GenericMemory, ByteEnablesMaskTheWrite) {
    const ClockDomain clk("clk", 100'000'000);
    Memory mem("mem", 64, clk);
    const uint8_t init[4] = {1, 2, 3, 4};
    ASSERT_TRUE(mem.write(0, init, 4));
    uint8_t data[4] = {9, 9, 9, 9};
    uint8_t be[2] = {TLM_BYTE_ENABLED, TLM_BYTE_DISABLED};
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    tlm::tlm_generic_payload tx;
    prepare_payload(tx, tlm::TLM_WRITE_COMMAND, 0, data, 4);
    tx.set_byte_enable_ptr(be);
    tx.set_byte_enable_length(2);
    mem.transport(tx, delay);
    ASSERT_TRUE(tx.is_response_ok());
    uint8_t got[4];
    ASSERT_TRUE(mem.read(0, got, 4));
    EXPECT_EQ(got[0], 9);
    EXPECT_EQ(got[1], 2);
    EXPECT_EQ(got[2], 9);
    EXPECT_EQ(got[3], 4);
}

TEST(GenericMemory, DebugAccessLeavesStatisticsAlone) {
    const ClockDomain clk("clk", 100'000'000);
    Memory mem("mem", 64, clk);
    uint8_t buf[8] = {5, 6, 7, 8, 9, 10, 11, 12};
    tlm::tlm_generic_payload tx;
    prepare_payload(tx, tlm::TLM_WRITE_COMMAND, 8, buf, 8);
    EXPECT_EQ(mem.transport_dbg(tx), 8u);
    EXPECT_EQ(mem.stats().writes, 0u);
    uint8_t got = 0;
    ASSERT_TRUE(mem.read(10, &got, 1));
    EXPECT_EQ(got, 7);
    tlm::tlm_generic_payload bad;
    prepare_payload(bad, tlm::TLM_READ_COMMAND, 60, buf, 8);
    EXPECT_EQ(mem.transport_dbg(bad), 0u);
}

TEST(GenericMemory, DmiCoversTheWholeArrayWithTheConfiguredLatency) {
    const ClockDomain clk("clk", 100'000'000);
    Memory mem("mem", 1024, clk, MemoryTiming{4, 2, 0});
    tlm::tlm_generic_payload tx;
    tx.set_address(12);
    tlm::tlm_dmi dmi;
    ASSERT_TRUE(mem.get_direct_mem_ptr(tx, dmi));
    EXPECT_EQ(dmi.get_dmi_ptr(), mem.data());
    EXPECT_EQ(dmi.get_start_address(), 0u);
    EXPECT_EQ(dmi.get_end_address(), 1023u);
    EXPECT_TRUE(dmi.is_read_write_allowed());
    EXPECT_EQ(dmi.get_read_latency(), sc_core::sc_time(40, sc_core::SC_NS));
    EXPECT_EQ(dmi.get_write_latency(), sc_core::sc_time(20, sc_core::SC_NS));
    tx.set_address(1024);
    EXPECT_FALSE(mem.get_direct_mem_ptr(tx, dmi));
}

TEST(GenericMemory, IgnoreCommandIsAcceptedOtherCommandsChecked) {
    const ClockDomain clk("clk", 100'000'000);
    Memory mem("mem", 64, clk);
    uint8_t buf[4] = {};
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    tlm::tlm_generic_payload tx;
    prepare_payload(tx, tlm::TLM_IGNORE_COMMAND, 0, buf, 4);
    mem.transport(tx, delay);
    EXPECT_TRUE(tx.is_response_ok());
    EXPECT_THROW(Memory("zero", 0, clk), std::invalid_argument);
}

}  // namespace
}  // namespace dm642
