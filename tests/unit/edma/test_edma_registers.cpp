// Register map, PaRAM window and channel-controller behaviour: accesses go straight to
// transport(); submissions are observed in the queues and the updated PaRAM. Events of one
// instant are submitted a delta later, sorted by channel (Edma::prioritize), so a test lets
// one delta pass (settle) before it looks at the queues.
#include <gtest/gtest.h>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <cstring>

#include "models/core/params.h"
#include "models/edma/edma.h"

using namespace dm642;

namespace {

struct Probe {
    tlm::tlm_generic_payload tx;
    uint8_t data[16] = {};
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    Probe(tlm::tlm_command cmd, uint64_t address, unsigned length = 4, uint32_t value = 0) {
        tx.set_command(cmd);
        tx.set_address(address);
        tx.set_data_ptr(data);
        tx.set_data_length(length);
        tx.set_streaming_width(length);
        tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        std::memcpy(data, &value, 4);
    }
    uint32_t word() const {
        uint32_t v;
        std::memcpy(&v, data, 4);
        return v;
    }
};

EdmaParam frame_param(unsigned pri, uint32_t src, uint32_t dst, uint32_t bytes) {
    EdmaOptions o;
    o.priority = pri;
    o.sum = EdmaAddressMode::kIncrement;
    o.dum = EdmaAddressMode::kIncrement;
    o.frame_sync = true;
    EdmaParam p;
    p.opt = encode_opt(o);
    p.src = src;
    p.dst = dst;
    p.set_counts(0, bytes / 4);
    return p;
}

}  // namespace

// The sockets the EDMA needs bound before a delta can run; nothing is sent through them.
struct Sockets : sc_core::sc_module {
    tlm_utils::simple_target_socket<Sockets> target{"target"};
    tlm_utils::simple_initiator_socket<Sockets> to_regs{"to_regs"}, to_qdma{"to_qdma"};
    explicit Sockets(sc_core::sc_module_name name) : sc_core::sc_module(name) {
        target.register_b_transport(this, &Sockets::b_transport);
    }
    void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time&) {
        tx.set_response_status(tlm::TLM_OK_RESPONSE);
    }
};

class EdmaRegs : public ::testing::Test {
protected:
    ClockDomain clk{"edma", 300'000'000};
    Edma edma{sc_core::sc_gen_unique_name("edma"), clk};
    Sockets sockets{sc_core::sc_gen_unique_name("sockets")};

    EdmaRegs() {
        edma.out.bind(sockets.target);
        sockets.to_regs.bind(edma.in);
        sockets.to_qdma.bind(edma.qdma.in);
    }

    tlm::tlm_response_status run(Probe& a) {
        edma.transport(a.tx, a.delay);
        return a.tx.get_response_status();
    }
    uint32_t read(uint32_t offset) {
        Probe a(tlm::TLM_READ_COMMAND, offset);
        EXPECT_EQ(run(a), tlm::TLM_OK_RESPONSE) << std::hex << offset;
        return a.word();
    }
    void write(uint32_t offset, uint32_t value) {
        Probe a(tlm::TLM_WRITE_COMMAND, offset, 4, value);
        EXPECT_EQ(run(a), tlm::TLM_OK_RESPONSE) << std::hex << offset;
    }
    // Runs the deltas of this instant (and 1 ps, far less than a TR's set-up): the latched
    // events are submitted. sc_start(SC_ZERO_TIME) runs one delta, which only makes
    // prioritize() runnable when the events were latched between two sc_start calls.
    static void settle() { sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_PS)); }
};

TEST_F(EdmaRegs, RegistersSitAtTheCslAddresses) {
    // csl_edmahal.h _EDMA_*_ADDR minus 0x01A00000.
    const struct {
        const char* name;
        uint32_t address;
    } map[] = {{"EPRH", 0x01A0FF9C},  {"CIPRH", 0x01A0FFA4}, {"CIERH", 0x01A0FFA8},
               {"CCERH", 0x01A0FFAC}, {"ERH", 0x01A0FFB0},   {"EERH", 0x01A0FFB4},
               {"ECRH", 0x01A0FFB8},  {"ESRH", 0x01A0FFBC},  {"PQAR0", 0x01A0FFC0},
               {"PQAR1", 0x01A0FFC4}, {"PQAR2", 0x01A0FFC8}, {"PQAR3", 0x01A0FFCC},
               {"EPRL", 0x01A0FFDC},  {"PQSR", 0x01A0FFE0},  {"CIPRL", 0x01A0FFE4},
               {"CIERL", 0x01A0FFE8}, {"CCERL", 0x01A0FFEC}, {"ERL", 0x01A0FFF0},
               {"EERL", 0x01A0FFF4},  {"ECRL", 0x01A0FFF8},  {"ESRL", 0x01A0FFFC}};
    for (const auto& m : map) {
        Register* r = edma.find_register(m.name);
        ASSERT_NE(r, nullptr) << m.name;
        EXPECT_EQ(r->offset(), m.address - kEdmaParamBase) << m.name;
    }
}

TEST_F(EdmaRegs, ResetValues) {
    EXPECT_EQ(read(edma_reg::kPqar0), 2u);
    EXPECT_EQ(read(edma_reg::kPqar0 + 4), 6u);
    EXPECT_EQ(read(edma_reg::kPqar0 + 8), 2u);
    EXPECT_EQ(read(edma_reg::kPqar0 + 12), 6u);
    EXPECT_EQ(read(edma_reg::kPqsr), 0xFu);  // all four queues empty
    EXPECT_EQ(read(edma_reg::kErl), 0u);
    EXPECT_EQ(read(edma_reg::kCiprl), 0u);
}

TEST_F(EdmaRegs, PaRamWordsReadBackAndChargeOneEdmaCycle) {
    Probe w(tlm::TLM_WRITE_COMMAND, 5 * 24 + 4, 4, 0x80001234u);
    ASSERT_EQ(run(w), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(edma.param(5).src, 0x80001234u);
    EXPECT_EQ(w.delay, clk.duration(1));
    EdmaParam p = frame_param(1, 0x10, 0x20, 64);
    edma.set_param(200, p);
    Probe r(tlm::TLM_READ_COMMAND, 200 * 24, 16);  // multi-word read of one entry
    ASSERT_EQ(run(r), tlm::TLM_OK_RESPONSE);
    uint32_t words[4];
    std::memcpy(words, r.data, 16);
    EXPECT_EQ(words[0], p.opt);
    EXPECT_EQ(words[1], 0x10u);
    EXPECT_EQ(words[2], p.cnt);
    EXPECT_EQ(words[3], 0x20u);
}

TEST_F(EdmaRegs, BadPaRamAccessesGetTlmErrors) {
    Probe unaligned(tlm::TLM_READ_COMMAND, 0x102);
    EXPECT_EQ(run(unaligned), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    Probe half(tlm::TLM_WRITE_COMMAND, 0x100, 2);
    EXPECT_EQ(run(half), tlm::TLM_BURST_ERROR_RESPONSE);
    Probe straddle(tlm::TLM_READ_COMMAND, kEdmaParamBytes - 4, 8);
    EXPECT_EQ(run(straddle), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    Probe gap(tlm::TLM_READ_COMMAND, 0x2000);  // between PaRAM and the registers
    EXPECT_EQ(run(gap), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    Probe outside(tlm::TLM_READ_COMMAND, edma_reg::kWindowBytes);
    EXPECT_EQ(run(outside), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    Probe be(tlm::TLM_WRITE_COMMAND, 0x100);
    uint8_t mask[4] = {0xFF, 0, 0xFF, 0};
    be.tx.set_byte_enable_ptr(mask);
    be.tx.set_byte_enable_length(4);
    EXPECT_EQ(run(be), tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    Probe ignore(tlm::TLM_IGNORE_COMMAND, 0x100);
    EXPECT_EQ(run(ignore), tlm::TLM_COMMAND_ERROR_RESPONSE);
    EXPECT_EQ(edma.param(10).opt, 0u);  // nothing was written by the failed accesses
}

TEST_F(EdmaRegs, BadRegisterAccessesGetTlmErrors) {
    Probe wide(tlm::TLM_READ_COMMAND, edma_reg::kErl, 8);
    EXPECT_EQ(run(wide), tlm::TLM_BURST_ERROR_RESPONSE);
    Probe er_write(tlm::TLM_WRITE_COMMAND, edma_reg::kErl, 4, 1);
    EXPECT_EQ(run(er_write), tlm::TLM_COMMAND_ERROR_RESPONSE);
    EXPECT_EQ(edma.er(), 0u);
    Probe pqsr_write(tlm::TLM_WRITE_COMMAND, edma_reg::kPqsr, 4, 0);
    EXPECT_EQ(run(pqsr_write), tlm::TLM_COMMAND_ERROR_RESPONSE);
    Probe hole(tlm::TLM_READ_COMMAND, 0xFFA0);  // no register there
    EXPECT_EQ(run(hole), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    Probe misaligned(tlm::TLM_READ_COMMAND, edma_reg::kEerl + 1);
    EXPECT_EQ(run(misaligned), tlm::TLM_ADDRESS_ERROR_RESPONSE);
}

TEST_F(EdmaRegs, EventsLatchInErAndASecondOneIsCountedAsMissed) {
    edma.set_param(5, frame_param(2, 0x1000, 0x2000, 64));
    edma.on_event(5);
    EXPECT_EQ(read(edma_reg::kErl), 1u << 5);
    edma.on_event(5);
    EXPECT_EQ(edma.channel_stats(5).events, 2u);
    EXPECT_EQ(edma.channel_stats(5).missed_events, 1u);
    EXPECT_EQ(edma.queue_length(2), 0u);  // EER bit clear: nothing submitted
    settle();
    EXPECT_EQ(edma.queue_length(2), 0u);  // still nothing after the delta
    write(edma_reg::kEerl, 1u << 5);      // enabling services the latched event
    EXPECT_EQ(edma.er(), 0u);
    EXPECT_EQ(edma.queue_length(2), 1u);
    EXPECT_EQ(read(edma_reg::kPqsr), 0xFu & ~(1u << 2));
}

TEST_F(EdmaRegs, HighChannelsUseTheHighHalfRegisters) {
    edma.set_param(57, frame_param(1, 0x1000, 0x2000, 64));
    edma.on_event(57);
    EXPECT_EQ(read(edma_reg::kErh), 1u << (57 - 32));
    EXPECT_EQ(read(edma_reg::kErl), 0u);
    write(edma_reg::kEcrh, 1u << (57 - 32));
    EXPECT_EQ(edma.er(), 0u);
    EXPECT_EQ(read(edma_reg::kEcrh), 0u);
    write(edma_reg::kEerh, 1u << (57 - 32));
    EXPECT_EQ(edma.eer(), 1ull << 57);
    EXPECT_EQ(edma.queue_length(1), 0u);  // the cleared event is gone
}

TEST_F(EdmaRegs, EsrTriggersWithoutEer) {
    edma.set_param(3, frame_param(3, 0x1000, 0x2000, 64));
    write(edma_reg::kEsrl, 1u << 3);
    EXPECT_EQ(edma.er(), 1u << 3);  // latched in this instant, submitted a delta later
    settle();
    EXPECT_EQ(edma.queue_length(3), 1u);
    EXPECT_EQ(edma.er(), 0u);
    EXPECT_EQ(read(edma_reg::kEsrl), 0u);
}

TEST_F(EdmaRegs, FullQueueDefersSubmissionUntilPqarGrows) {
    for (unsigned ch = 0; ch < 3; ++ch) {
        edma.set_param(ch, frame_param(2, 0x1000, 0x2000, 64));
    }
    edma.write_eer(0x7);
    for (unsigned ch = 0; ch < 3; ++ch)
        edma.on_event(ch);
    settle();
    EXPECT_EQ(edma.queue_length(2), 2u);  // PQAR2 = 2: channels 0 and 1, lowest first
    EXPECT_EQ(edma.er(), 1u << 2);
    EXPECT_EQ(edma.queue_stats(2).blocked, 1u);
    write(edma_reg::kPqar0 + 8, 3);
    EXPECT_EQ(edma.queue_length(2), 3u);
    EXPECT_EQ(edma.er(), 0u);
}

TEST_F(EdmaRegs, ElementSyncAdvancesOneElementAndReloadsAtFrameEnd) {
    EdmaOptions o;
    o.priority = 1;
    o.esize = EdmaElementSize::k16Bit;
    o.sum = EdmaAddressMode::kIndex;
    o.dum = EdmaAddressMode::kIncrement;
    EdmaParam p;
    p.opt = encode_opt(o);
    p.src = 0x1000;
    p.dst = 0x2000;
    p.set_counts(1, 2);      // 2 frames of 2 elements
    p.set_indexes(100, 10);  // ELEIDX 10 between elements, FRMIDX 100 at a frame end
    p.set_reload(2, 0);
    edma.set_param(7, p);
    edma.write_eer(1u << 7);

    edma.on_event(7);
    settle();
    EXPECT_EQ(edma.param(7).elecnt(), 1u);
    EXPECT_EQ(edma.param(7).frmcnt(), 1u);
    EXPECT_EQ(edma.param(7).src, 0x100Au);
    EXPECT_EQ(edma.param(7).dst, 0x2002u);
    edma.on_event(7);  // end of frame 0: ELECNT from ELERLD, FRMCNT - 1, FRMIDX step
    settle();
    EXPECT_EQ(edma.param(7).elecnt(), 2u);
    EXPECT_EQ(edma.param(7).frmcnt(), 0u);
    EXPECT_EQ(edma.param(7).src, 0x100Au + 100u);
    EXPECT_EQ(edma.param(7).dst, 0x2004u);
    edma.on_event(7);
    settle();
    EXPECT_EQ(edma.param(7).src, 0x100Au + 110u);
    edma.on_event(7);  // the final element; no LINK: the entry is exhausted
    settle();
    EXPECT_EQ(edma.param(7).cnt, 0u);
    EXPECT_EQ(edma.queue_length(1), 4u);
    edma.on_event(7);
    settle();
    EXPECT_EQ(edma.channel_stats(7).null_events, 1u);
    EXPECT_EQ(edma.queue_length(1), 4u);
}

TEST_F(EdmaRegs, ArraySyncStepsByFrmidxAndLinksAtTheEnd) {
    EdmaOptions o;
    o.priority = 2;
    o.dst_2d = true;
    o.dum = EdmaAddressMode::kIncrement;
    o.link = true;
    EdmaParam p;
    p.opt = encode_opt(o);
    p.src = 0x74000000;  // a FIFO window, fixed source
    p.dst = 0x80000000;
    p.set_counts(1, 180);
    p.set_indexes(720, 0);
    p.set_reload(0, edma_link_to(70));
    EdmaParam next = p;
    next.dst = 0x80100000;
    edma.set_param(16, p);
    edma.set_param(70, next);
    write(edma_reg::kPqar0 + 8, 7);
    edma.write_eer(1u << 16);
    edma.on_event(16);
    settle();
    EXPECT_EQ(edma.param(16).frmcnt(), 0u);
    EXPECT_EQ(edma.param(16).dst, 0x80000000u + 720u);
    EXPECT_EQ(edma.param(16).src, 0x74000000u);
    edma.on_event(16);
    settle();
    EXPECT_EQ(edma.param(16), next);  // reloaded from the LINK entry
    EXPECT_EQ(edma.channel_stats(16).link_errors, 0u);
}

TEST_F(EdmaRegs, LinkOutsideThePaRamIsCountedAndNotFollowed) {
    EdmaParam p = frame_param(2, 0x1000, 0x2000, 64);
    EdmaOptions o = p.options();
    o.link = true;
    p.opt = encode_opt(o);
    p.set_reload(0, 25);  // not the start of an entry
    edma.set_param(4, p);
    edma.write_esr(1u << 4);
    settle();
    EXPECT_EQ(edma.channel_stats(4).link_errors, 1u);
    EXPECT_EQ(edma.param(4).cnt, 0u);
}

TEST_F(EdmaRegs, DisabledEdmaLatchesButSubmitsNothing) {
    edma.set_param(12, frame_param(0, 0x1000, 0x2000, 64));
    edma.write_eer(1u << 12);
    edma.set_enabled(false);
    edma.on_event(12);
    edma.on_event(12);
    settle();
    EXPECT_EQ(edma.queue_length(0), 0u);
    EXPECT_EQ(edma.channel_stats(12).missed_events, 1u);
    edma.set_enabled(true);
    EXPECT_EQ(edma.queue_length(0), 1u);
}

TEST_F(EdmaRegs, UnknownEventsAreCountedAndIgnored) {
    edma.on_event(64);
    edma.on_event(1000);
    EXPECT_EQ(edma.unknown_events(), 2u);
    EXPECT_EQ(edma.er(), 0u);
}

TEST_F(EdmaRegs, QdmaPseudoRegisterWriteSubmits) {
    auto qwrite = [&](uint32_t offset, uint32_t value) {
        Probe a(tlm::TLM_WRITE_COMMAND, offset, 4, value);
        edma.qdma.transport(a.tx, a.delay);
        return a.tx.get_response_status();
    };
    EdmaParam p = frame_param(3, 0x00001000, 0x80000000, 256);
    ASSERT_EQ(qwrite(edma_reg::kQopt, p.opt), tlm::TLM_OK_RESPONSE);
    ASSERT_EQ(qwrite(edma_reg::kQsrc, p.src), tlm::TLM_OK_RESPONSE);
    ASSERT_EQ(qwrite(edma_reg::kQcnt, p.cnt), tlm::TLM_OK_RESPONSE);
    ASSERT_EQ(qwrite(edma_reg::kQidx, 0), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(edma.queue_length(3), 0u);  // the plain registers only hold the request
    ASSERT_EQ(qwrite(edma_reg::kQsdst, p.dst), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(edma.queue_length(3), 1u);
    EXPECT_EQ(edma.qdma.request().dst, 0x80000000u);  // the pseudo write also set QDST
    EXPECT_EQ(edma.channel_stats(Edma::kQdmaChannel).events, 1u);
    EXPECT_EQ(qwrite(0x14, 0), tlm::TLM_ADDRESS_ERROR_RESPONSE);  // no QRLD on the QDMA
    EXPECT_EQ(qwrite(edma_reg::kQdmaWindowBytes, 0), tlm::TLM_ADDRESS_ERROR_RESPONSE);
}

TEST(EdmaConfigTest, ReadsThePlatformParameters) {
    Config config;
    config.set("cpu.clock_mhz", "720", "test");
    config.set("edma.burst_bytes", "128", "test");
    const EdmaConfig c = EdmaConfig::from_config(config);
    EXPECT_EQ(c.clock_hz, 360'000'000u);  // CPU/2 by default
    EXPECT_EQ(c.burst_bytes, 128u);
    EXPECT_EQ(c.tr_latency_cycles, 4u);
    EXPECT_TRUE(c.enabled);
}

TEST_F(EdmaRegs, StatsJsonListsActiveChannelsAndAllQueues) {
    edma.set_param(5, frame_param(2, 0x1000, 0x2000, 64));
    edma.on_event(5);
    edma.on_event(5);
    const nlohmann::json j = edma.stats_json();
    ASSERT_TRUE(j["channels"].contains("5"));
    EXPECT_FALSE(j["channels"].contains("6"));
    EXPECT_EQ(j["channels"]["5"]["events"], 2);
    EXPECT_EQ(j["channels"]["5"]["missed_events"], 1);
    ASSERT_EQ(j["queues"].size(), 4u);
    EXPECT_EQ(j["queues"][0]["name"], "urgent");
    EXPECT_EQ(j["queues"][3]["name"], "low");
}

TEST(EdmaConfigTest, TimingParametersAreDeclaredAsAssumptions) {
    const ParamSchema& schema = platform_param_schema();
    for (const char* name : {"edma.clock_divider", "edma.burst_bytes", "edma.tr_latency_cycles",
                             "edma.burst_overhead_cycles"}) {
        const ParamSpec* spec = schema.find(name);
        ASSERT_NE(spec, nullptr) << name;
        EXPECT_NE(spec->source.find("assumption"), std::string::npos) << name;
    }
    Config config;
    EXPECT_THROW(config.set("edma.burst_bytes", "2", "test"), std::exception);  // below 4
}
