#include <gtest/gtest.h>

#include "tests/support/register_access.h"

#include "models/core/peripheral.h"

namespace {

class TwoRegisterDevice : public dm642::Peripheral {
public:
    dm642::Register ctl{"CTL", 0x0, 0x00000001};
    dm642::Register status{"STAT", 0x4, 0xA5, dm642::Access::kReadOnly};
    dm642::Register masked{"MSK", 0x8, 0, dm642::Access::kReadWrite, 0x0000FFFF};
    int reads_of_status = 0;

    TwoRegisterDevice(sc_core::sc_module_name name, const dm642::ClockDomain& clk)
        : Peripheral(name, 0x100, clk, 2, 3) {
        add_register(ctl);
        add_register(status);
        add_register(masked);
        status.on_read([this](uint32_t v) {
            ++reads_of_status;
            return v;
        });
    }
};

using Access = dm642::testing::RegisterAccess;

}  // namespace

class PeripheralTest : public ::testing::Test {
protected:
    dm642::ClockDomain clk{"clk", 100'000'000};
    TwoRegisterDevice dev{sc_core::sc_gen_unique_name("dev"), clk};

    tlm::tlm_response_status run(Access& a) {
        dev.transport(a.tx, a.delay);
        return a.tx.get_response_status();
    }
};

TEST_F(PeripheralTest, ReadsResetValueAndChargesReadLatency) {
    Access a(tlm::TLM_READ_COMMAND, 0x0);
    EXPECT_EQ(run(a), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(a.data, 1u);
    EXPECT_EQ(a.delay, sc_core::sc_time(20, sc_core::SC_NS));
}

TEST_F(PeripheralTest, WriteHonoursMaskAndChargesWriteLatency) {
    Access a(tlm::TLM_WRITE_COMMAND, 0x8);
    a.data = 0x12345678;
    EXPECT_EQ(run(a), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(dev.masked.value(), 0x5678u);
    EXPECT_EQ(a.delay, sc_core::sc_time(30, sc_core::SC_NS));
}

TEST_F(PeripheralTest, UnmappedOffsetGetsAddressError) {
    Access a(tlm::TLM_READ_COMMAND, 0xC);
    EXPECT_EQ(run(a), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    Access outside(tlm::TLM_READ_COMMAND, 0x200);
    EXPECT_EQ(run(outside), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    Access unaligned(tlm::TLM_READ_COMMAND, 0x2);
    EXPECT_EQ(run(unaligned), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(dev.stats().address_errors, 3u);
}

TEST_F(PeripheralTest, WriteToReadOnlyRegisterGetsCommandError) {
    Access a(tlm::TLM_WRITE_COMMAND, 0x4);
    a.data = 0;
    EXPECT_EQ(run(a), tlm::TLM_COMMAND_ERROR_RESPONSE);
    EXPECT_EQ(dev.status.value(), 0xA5u);
}

TEST_F(PeripheralTest, WrongSizeGetsBurstErrorAndIgnoreCommandIsRejected) {
    Access wide(tlm::TLM_READ_COMMAND, 0x0, 8);
    uint64_t buffer = 0;
    wide.tx.set_data_ptr(reinterpret_cast<unsigned char*>(&buffer));
    EXPECT_EQ(run(wide), tlm::TLM_BURST_ERROR_RESPONSE);
    Access ignore(tlm::TLM_IGNORE_COMMAND, 0x0);
    EXPECT_EQ(run(ignore), tlm::TLM_COMMAND_ERROR_RESPONSE);
}

TEST_F(PeripheralTest, DebugReadHasNoSideEffects) {
    uint32_t v = 0;
    EXPECT_EQ(dev.debug_read32(0x4, v), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(v, 0xA5u);
    EXPECT_EQ(dev.reads_of_status, 0);
    Access a(tlm::TLM_READ_COMMAND, 0x4);
    run(a);
    EXPECT_EQ(dev.reads_of_status, 1);
}

TEST(Register, FieldHelpers) {
    EXPECT_EQ(dm642::field_mask(4, 4), 0xF0u);
    EXPECT_EQ(dm642::get_field(0xABCD, 8, 4), 0xBu);
    EXPECT_EQ(dm642::set_field(0xABCD, 8, 4, 0x1), 0xA1CDu);
    EXPECT_EQ(dm642::field_mask(0, 32), 0xFFFFFFFFu);
}
