// Timer register semantics through transport()/debug access at time 0 (no sc_start).
#include <gtest/gtest.h>

#include "tests/support/register_access.h"

#include <cstring>

#include "models/timer/timer.h"

namespace dm642 {
namespace {

using namespace timer_ctl;

using Access = dm642::testing::RegisterAccess;

class TimerRegisters : public ::testing::Test {
protected:
    ClockDomain cpu{"cpu", 600'000'000};
    Timer timer{sc_core::sc_gen_unique_name("timer"), cpu};

    uint32_t read(uint32_t offset) {
        uint32_t v = 0;
        EXPECT_EQ(timer.debug_read32(offset, v), tlm::TLM_OK_RESPONSE);
        return v;
    }
};

TEST_F(TimerRegisters, ResetValuesAreZeroAndTheTimerIsHeld) {
    EXPECT_EQ(read(Timer::kCtlOffset), 0u);
    EXPECT_EQ(read(Timer::kPrdOffset), 0u);
    EXPECT_EQ(read(Timer::kCntOffset), 0u);
    EXPECT_FALSE(timer.counting());
    EXPECT_EQ(timer.period_interrupts(), 0u);
}

TEST_F(TimerRegisters, GoIsSelfClearingAndReadOnlyBitsIgnoreWrites) {
    ASSERT_EQ(timer.debug_write32(Timer::kCtlOffset, 0xFFFFFFFFu), tlm::TLM_OK_RESPONSE);
    const uint32_t ctl = read(Timer::kCtlOffset);
    EXPECT_EQ(ctl & bit(kGo), 0u) << "GO must read back 0";
    EXPECT_EQ(ctl & bit(kDatin), 0u) << "DATIN is read-only (pin not driven)";
    EXPECT_NE(ctl & bit(kHld), 0u);
    EXPECT_NE(ctl & bit(kClksrc), 0u);
    EXPECT_EQ(ctl & 0xFFFFF000u, 0u) << "reserved bits stay 0";
    EXPECT_TRUE(timer.counting()) << "HLD = 1, GO = 1, CLKSRC = 1 starts the counter";
}

TEST_F(TimerRegisters, GoWithoutHldDoesNotStart) {
    timer.debug_write32(Timer::kCtlOffset, bit(kGo) | bit(kClksrc));
    EXPECT_FALSE(timer.counting());
}

TEST_F(TimerRegisters, ExternalClockSourceDoesNotCount) {
    timer.debug_write32(Timer::kCtlOffset, bit(kGo) | bit(kHld));
    EXPECT_FALSE(timer.counting()) << "TINP is not driven by the board";
}

TEST_F(TimerRegisters, CntWriteWhileHeldIsReadBack) {
    timer.debug_write32(Timer::kCntOffset, 1234);
    EXPECT_EQ(read(Timer::kCntOffset), 1234u);
    EXPECT_EQ(timer.counter(), 1234u);
}

TEST_F(TimerRegisters, GoResetsTheCounter) {
    timer.debug_write32(Timer::kPrdOffset, 1000);
    timer.debug_write32(Timer::kCntOffset, 77);
    timer.debug_write32(Timer::kCtlOffset, bit(kGo) | bit(kHld) | bit(kClksrc));
    EXPECT_EQ(timer.counter(), 0u);
    EXPECT_EQ(timer.next_interrupt_time(), cpu.time_of_cycle(8 * 1000));
}

TEST_F(TimerRegisters, HldWithoutGoResumesFromTheHeldCount) {
    timer.debug_write32(Timer::kPrdOffset, 1000);
    timer.debug_write32(Timer::kCntOffset, 600);
    timer.debug_write32(Timer::kCtlOffset, bit(kHld) | bit(kClksrc));
    EXPECT_TRUE(timer.counting());
    EXPECT_EQ(timer.counter(), 600u);
    EXPECT_EQ(timer.next_interrupt_time(), cpu.time_of_cycle(8 * 400));
}

TEST_F(TimerRegisters, CntAbovePrdCountsToTheWrapFirst) {
    timer.debug_write32(Timer::kPrdOffset, 10);
    timer.debug_write32(Timer::kCntOffset, 0xFFFFFFF0u);
    timer.debug_write32(Timer::kCtlOffset, bit(kHld) | bit(kClksrc));
    EXPECT_EQ(timer.next_interrupt_time(), cpu.time_of_cycle(8 * (16 + 10)));
}

TEST_F(TimerRegisters, TransportChargesOneCycleAndReturnsData) {
    timer.debug_write32(Timer::kPrdOffset, 0xCAFE);
    Access a(tlm::TLM_READ_COMMAND, Timer::kPrdOffset);
    timer.transport(a.tx, a.delay);
    EXPECT_EQ(a.tx.get_response_status(), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(a.data, 0xCAFEu);
    EXPECT_EQ(a.delay, cpu.time_of_cycle(1));
}

TEST_F(TimerRegisters, UndecodedOffsetIsAnAddressError) {
    Access a(tlm::TLM_READ_COMMAND, 0xC);
    timer.transport(a.tx, a.delay);
    EXPECT_EQ(a.tx.get_response_status(), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    Access b(tlm::TLM_WRITE_COMMAND, Timer::kWindowBytes);
    timer.transport(b.tx, b.delay);
    EXPECT_EQ(b.tx.get_response_status(), tlm::TLM_ADDRESS_ERROR_RESPONSE);
}

TEST_F(TimerRegisters, NarrowAccessIsABurstError) {
    Access a(tlm::TLM_READ_COMMAND, Timer::kCntOffset, 2);
    timer.transport(a.tx, a.delay);
    EXPECT_EQ(a.tx.get_response_status(), tlm::TLM_BURST_ERROR_RESPONSE);
}

TEST_F(TimerRegisters, ByteEnablesAreRejected) {
    Access a(tlm::TLM_WRITE_COMMAND, Timer::kPrdOffset);
    unsigned char be[4] = {0xFF, 0, 0xFF, 0};
    a.tx.set_byte_enable_ptr(be);
    a.tx.set_byte_enable_length(4);
    timer.transport(a.tx, a.delay);
    EXPECT_EQ(a.tx.get_response_status(), tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
}

TEST_F(TimerRegisters, IgnoreCommandIsACommandError) {
    Access a(tlm::TLM_IGNORE_COMMAND, Timer::kPrdOffset);
    timer.transport(a.tx, a.delay);
    EXPECT_EQ(a.tx.get_response_status(), tlm::TLM_COMMAND_ERROR_RESPONSE);
}

}  // namespace
}  // namespace dm642
