// Interrupt selector registers and routing, called directly (no sc_start).
#include <gtest/gtest.h>

#include <vector>

#include "models/intc/interrupt_selector.h"

namespace dm642 {
namespace {

struct CpuLog : CpuInterruptInput {
    std::vector<unsigned> raised;
    void raise_interrupt(unsigned cpu_int) override { raised.push_back(cpu_int); }
};

class InterruptSelectorRegs : public ::testing::Test {
protected:
    ClockDomain cpu{"cpu", 600'000'000};
    InterruptSelector intc{sc_core::sc_gen_unique_name("intc"), cpu};
    CpuLog log;
    void SetUp() override { intc.bind_cpu(log); }

    tlm::tlm_response_status access(tlm::tlm_command cmd, uint64_t offset, uint32_t& data,
                                    unsigned length = 4) {
        tlm::tlm_generic_payload tx;
        tx.set_command(cmd);
        tx.set_address(offset);
        tx.set_data_ptr(reinterpret_cast<unsigned char*>(&data));
        tx.set_data_length(length);
        tx.set_streaming_width(length);
        sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
        intc.transport(tx, delay);
        return tx.get_response_status();
    }
};

TEST_F(InterruptSelectorRegs, ResetMappingFollowsTheCslDefaults) {
    const int expected[12] = {4, 5, 6, 7, 8, 9, 3, 10, 11, 0, 1, 2};  // INT4..INT15
    for (unsigned n = 4; n <= 15; ++n)
        EXPECT_EQ(intc.selected_event(n), expected[n - 4]) << n;
    EXPECT_EQ(intc.selected_event(3), -1);
    uint32_t muxh = 0, muxl = 0;
    ASSERT_EQ(access(tlm::TLM_READ_COMMAND, InterruptSelector::kMuxhOffset, muxh),
              tlm::TLM_OK_RESPONSE);
    ASSERT_EQ(access(tlm::TLM_READ_COMMAND, InterruptSelector::kMuxlOffset, muxl),
              tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(muxh, 0x08202D43u);
    EXPECT_EQ(muxl, 0x250718A4u);
}

TEST_F(InterruptSelectorRegs, DefaultRoutingTint0ReachesInt14AndEdmaIntInt8) {
    intc.on_event(irq_event::kTint0);
    intc.on_event(irq_event::kEdmaInt);
    EXPECT_EQ(log.raised, (std::vector<unsigned>{14, 8}));
}

TEST_F(InterruptSelectorRegs, MuxWriteRemapsAnEvent) {
    // IRQ_map(IRQ_EVT_VINT0, 12): INTSEL12 is MUXH bits 14:10.
    uint32_t muxh = (InterruptSelector::kMuxhReset & ~(0x1Fu << 10)) | (irq_event::kVint0 << 10);
    ASSERT_EQ(access(tlm::TLM_WRITE_COMMAND, InterruptSelector::kMuxhOffset, muxh),
              tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(intc.selected_event(12), static_cast<int>(irq_event::kVint0));
    intc.on_event(irq_event::kVint0);
    EXPECT_EQ(log.raised, (std::vector<unsigned>{12}));
    intc.on_event(irq_event::kEmuRtdxTx);  // event 11 lost its interrupt
    EXPECT_EQ(log.raised.size(), 1u);
    EXPECT_EQ(intc.selector_stats().events_unrouted, 1u);
}

TEST_F(InterruptSelectorRegs, OneEventMayFeedTwoInterrupts) {
    intc.map(irq_event::kTint2, 4);
    intc.map(irq_event::kTint2, 9);
    intc.on_event(irq_event::kTint2);
    EXPECT_EQ(log.raised, (std::vector<unsigned>{4, 9}));
}

TEST_F(InterruptSelectorRegs, ReservedBitsReadZero) {
    uint32_t all = 0xFFFFFFFFu;
    ASSERT_EQ(access(tlm::TLM_WRITE_COMMAND, InterruptSelector::kMuxlOffset, all),
              tlm::TLM_OK_RESPONSE);
    uint32_t back = 0;
    access(tlm::TLM_READ_COMMAND, InterruptSelector::kMuxlOffset, back);
    EXPECT_EQ(back, 0x7FFF7FFFu);
    uint32_t pol = 0xFFFFFFFFu;
    access(tlm::TLM_WRITE_COMMAND, InterruptSelector::kExtpolOffset, pol);
    access(tlm::TLM_READ_COMMAND, InterruptSelector::kExtpolOffset, back);
    EXPECT_EQ(back, 0xFu);
}

TEST_F(InterruptSelectorRegs, InvalidAndUnroutedEventsAreCountedNotRaised) {
    intc.on_event(40);
    intc.on_event(irq_event::kVint1);  // not selected at reset
    EXPECT_TRUE(log.raised.empty());
    EXPECT_EQ(intc.selector_stats().events_invalid, 1u);
    EXPECT_EQ(intc.selector_stats().events_unrouted, 1u);
    EXPECT_EQ(intc.selector_stats().events_in, 2u);
}

TEST_F(InterruptSelectorRegs, BadAccessesGetTlmErrors) {
    uint32_t v = 0;
    EXPECT_EQ(access(tlm::TLM_READ_COMMAND, 0xC, v), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(access(tlm::TLM_READ_COMMAND, InterruptSelector::kWindowBytes, v),
              tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(access(tlm::TLM_READ_COMMAND, 0x0, v, 2), tlm::TLM_BURST_ERROR_RESPONSE);
    EXPECT_EQ(access(tlm::TLM_IGNORE_COMMAND, 0x0, v), tlm::TLM_COMMAND_ERROR_RESPONSE);
}

}  // namespace
}  // namespace dm642
