// EDMA model tests: real bytes through a Bus, timing from the targets' annotated delays.
// Each TEST is its own process under ctest (gtest_discover_tests), so each builds one bench
// and calls sc_start once.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/models/edma/edma_bench.h"

using namespace dm642;
using namespace dm642::test;
using sc_core::SC_NS;
using sc_core::sc_time;
using sc_core::SC_US;

namespace {

EdmaOptions opts(unsigned pri, EdmaElementSize es, EdmaAddressMode sum, EdmaAddressMode dum,
                 bool fs) {
    EdmaOptions o;
    o.priority = pri;
    o.esize = es;
    o.sum = sum;
    o.dum = dum;
    o.frame_sync = fs;
    return o;
}

constexpr auto kInc = EdmaAddressMode::kIncrement;
constexpr auto kFix = EdmaAddressMode::kFixed;

}  // namespace

TEST(EdmaModel, OneDimensionalCopyMovesExactlyTheBytesWithTargetTiming) {
    EdmaBench b("bench");
    const uint32_t n = 1000;  // not a multiple of the 64-byte burst
    b.fill(b.l2, 0x100, n, 5);
    EdmaOptions o = opts(1, EdmaElementSize::k8Bit, kInc, kInc, true);
    o.tcint = true;
    o.tcc = 9;
    b.edma.set_param(9, make_param(o, kL2Base + 0x100, kSdramBase + 0x200, 0, n));
    b.edma.write_cier(1u << 9);
    sc_time done;
    run_bench(b, [&](EdmaBench& b) {
        b.edma.write_esr(1u << 9);
        b.drain();
        done = b.records.at(0).end_time;
    });
    EXPECT_TRUE(std::equal(b.l2.bytes.begin() + 0x100, b.l2.bytes.begin() + 0x100 + n,
                           b.sdram.bytes.begin() + 0x200));
    EXPECT_EQ(b.sdram.bytes[0x1FF], 0);  // nothing outside the destination range
    EXPECT_EQ(b.sdram.bytes[0x200 + n], 0);
    const EdmaChannelStats& s = b.edma.channel_stats(9);
    EXPECT_EQ(s.bytes, n);
    EXPECT_EQ(s.bursts, 16u);  // ceil(1000 / 64)
    EXPECT_EQ(s.completions, 1u);
    EXPECT_EQ(b.edma.cipr(), 1u << 9);
    EXPECT_EQ(b.irq.times.size(), 1u);
    // Timing: TR set-up (4 EDMA cycles), then per burst a read and a write whose delays the
    // memories annotate (2 + ceil(bytes/8) cycles at 100 MHz, from the next clock edge).
    sc_time t = b.edma_clock.time_of_cycle(4);
    for (uint32_t done_bytes = 0; done_bytes < n; done_bytes += 64) {
        const uint32_t k = std::min<uint32_t>(64, n - done_bytes);
        t += b.mem_clock.delay_for(t, b.l2.cycles(k));
        t += b.mem_clock.delay_for(t, b.sdram.cycles(k));
    }
    EXPECT_EQ(done, t);
    EXPECT_EQ(b.irq.times.at(0), t);
    // Each burst is one read and one write transaction, tagged with the master id.
    ASSERT_EQ(b.l2.seen.size(), 16u);
    ASSERT_EQ(b.sdram.seen.size(), 16u);
    EXPECT_TRUE(b.sdram.seen[0].has_master);
    EXPECT_EQ(b.sdram.seen[0].master.kind, MasterKind::kEdma);
    EXPECT_EQ(b.sdram.seen[0].master.priority, 1u);
    EXPECT_EQ(b.sdram.seen[0].master.channel, 9u);
    EXPECT_EQ(b.sdram.seen[15].length, n - 15 * 64);
}

TEST(EdmaModel, TwoDimensionalBlockExtractsASubImage) {
    EdmaBench b("bench");
    // 16-bit image 64 px wide (pitch 128 B); copy an 8x5 block at (3, 2) into packed memory
    // with a 2D source (FRMIDX = pitch) and a 1D incrementing destination, block-synced.
    const uint32_t pitch = 128, w = 8, h = 5;
    b.fill(b.sdram, 0, pitch * 16, 1);
    EdmaOptions o = opts(2, EdmaElementSize::k16Bit, kInc, kInc, true);
    o.src_2d = true;
    const uint32_t src = kSdramBase + 2 * pitch + 3 * 2;
    b.edma.set_param(1, make_param(o, src, kL2Base + 0x4000, h - 1, w, pitch));
    run_bench(b, [&](EdmaBench& b) {
        b.edma.write_esr(1u << 1);
        b.drain();
    });
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w * 2; ++x) {
            ASSERT_EQ(b.l2.bytes[0x4000 + y * w * 2 + x], b.sdram.bytes[(2 + y) * pitch + 6 + x])
                << "y " << y << " x " << x;
        }
    }
    EXPECT_EQ(b.l2.bytes[0x4000 + w * h * 2], 0);
    EXPECT_EQ(b.edma.channel_stats(1).bytes, w * h * 2);
    EXPECT_EQ(b.edma.channel_stats(1).requests, 1u);  // one event, one TR: the whole block
    EXPECT_EQ(b.edma.channel_stats(1).bursts, h);     // a burst never crosses a line
}

TEST(EdmaModel, ElementSyncAndFrameSyncNeedTheRightNumberOfEvents) {
    EdmaBench b("bench");
    b.fill(b.l2, 0, 4096, 9);
    const auto es = EdmaElementSize::k16Bit;
    // ch 0: 1D element sync, 2 frames x 4 elements -> 8 events.
    b.edma.set_param(
        0, make_param(opts(1, es, kInc, kInc, false), 0x000, kSdramBase + 0x000, 1, 4, 0, 0, 4));
    // ch 1: 1D frame sync, same shape -> 2 events.
    b.edma.set_param(1, make_param(opts(1, es, kInc, kInc, true), 0x100, kSdramBase + 0x100, 1, 4));
    // ch 2: 2D array sync, 3 arrays x 4 elements (FRMIDX 32: gaps between lines) -> 3 events.
    EdmaOptions a = opts(1, es, kInc, kInc, false);
    a.src_2d = a.dst_2d = true;
    b.edma.set_param(2, make_param(a, 0x200, kSdramBase + 0x200, 2, 4, 32));
    // ch 3: 2D block sync, same shape -> 1 event.
    EdmaOptions k = a;
    k.frame_sync = true;
    b.edma.set_param(3, make_param(k, 0x300, kSdramBase + 0x300, 2, 4, 32));
    b.edma.write_eer(0xF);
    std::vector<uint64_t> completions_after_short;
    run_bench(b, [&](EdmaBench& b) {
        auto events = [&](unsigned ch, int count) {
            for (int i = 0; i < count; ++i) {
                b.edma.on_event(ch);
                b.drain();
            }
        };
        events(0, 7);
        events(1, 1);
        events(2, 2);
        for (unsigned ch = 0; ch < 3; ++ch) {
            completions_after_short.push_back(b.edma.channel_stats(ch).completions);
        }
        events(0, 1);
        events(1, 1);
        events(2, 1);
        events(3, 1);
    });
    EXPECT_EQ(completions_after_short, (std::vector<uint64_t>{0, 0, 0}));
    const uint64_t expected_requests[] = {8, 2, 3, 1};
    for (unsigned ch = 0; ch < 4; ++ch) {
        EXPECT_EQ(b.edma.channel_stats(ch).completions, 1u) << ch;
        EXPECT_EQ(b.edma.channel_stats(ch).requests, expected_requests[ch]) << ch;
    }
    EXPECT_EQ(b.edma.channel_stats(0).bytes, 16u);
    EXPECT_EQ(b.edma.channel_stats(2).bytes, 24u);
    // Data: 1D channels contiguous, 2D channels: three 8-byte lines 32 bytes apart.
    for (uint32_t i = 0; i < 16; ++i) {
        EXPECT_EQ(b.sdram.bytes[i], b.l2.bytes[i]);
        EXPECT_EQ(b.sdram.bytes[0x100 + i], b.l2.bytes[0x100 + i]);
    }
    for (uint32_t line = 0; line < 3; ++line) {
        for (uint32_t i = 0; i < 8; ++i) {
            EXPECT_EQ(b.sdram.bytes[0x200 + line * 32 + i], b.l2.bytes[0x200 + line * 32 + i]);
            EXPECT_EQ(b.sdram.bytes[0x300 + line * 32 + i], b.l2.bytes[0x300 + line * 32 + i]);
        }
        EXPECT_EQ(b.sdram.bytes[0x200 + line * 32 + 8], 0);  // the gap stays untouched
    }
}

TEST(EdmaModel, LinkedRingOfThreeFrameBuffersWrapsAround) {
    EdmaBench b("bench");
    // Capture-like: fixed FIFO source, 2D destination, one 32-byte line per event, 4 lines
    // per frame; entries 70 -> 71 -> 72 -> 70 hold the three buffers; the channel starts as 70.
    const uint32_t line = 32, lines = 4, frame = line * lines;
    const uint32_t buffers[3] = {0x10000, 0x20000, 0x30000};
    EdmaOptions o = opts(2, EdmaElementSize::k32Bit, kFix, kInc, false);
    o.dst_2d = true;
    o.link = true;
    o.tcint = true;
    o.tcc = 20;
    for (unsigned i = 0; i < 3; ++i) {
        b.edma.set_param(70 + i, make_param(o, kFifoBase, kSdramBase + buffers[i], lines - 1,
                                            line / 4, line, 0, 0, edma_link_to(70 + (i + 1) % 3)));
    }
    b.edma.set_param(20, b.edma.param(70));
    b.edma.write_eer(1u << 20);
    b.edma.write_cier(1u << 20);
    b.irq.isr = [&] { b.edma.clear_cipr(1u << 20); };
    run_bench(b, [&](EdmaBench& b) {
        for (unsigned ev = 0; ev < 4 * lines; ++ev) {
            b.edma.on_event(20);
            b.drain();
        }
    });
    // Frame f (0-based) carries stream bytes [f*frame, (f+1)*frame).
    auto holds_frame = [&](uint32_t buffer, uint32_t f) {
        for (uint32_t i = 0; i < frame; ++i) {
            if (b.sdram.bytes[buffer + i] != StreamSource::pattern(f * frame + i))
                return false;
        }
        return true;
    };
    EXPECT_TRUE(holds_frame(buffers[0], 3));  // the fourth frame wrapped into buffer A
    EXPECT_TRUE(holds_frame(buffers[1], 1));
    EXPECT_TRUE(holds_frame(buffers[2], 2));
    EXPECT_FALSE(holds_frame(buffers[0], 0));
    EXPECT_EQ(b.edma.channel_stats(20).completions, 4u);
    EXPECT_EQ(b.irq.times.size(), 4u);
    EXPECT_EQ(b.edma.cipr(), 0u);                   // the "ISR" cleared each one
    EXPECT_EQ(b.edma.param(20), b.edma.param(71));  // reloaded from the next link in the ring
    // The fixed FIFO address is a streaming burst of 4-byte beats.
    EXPECT_EQ(b.fifo.seen.at(0).streaming_width, 4u);
    EXPECT_EQ(b.fifo.seen.at(0).length, line);
    EXPECT_EQ(b.fifo.seen.at(0).address, 0u);
}

TEST(EdmaModel, ChainingStartsTheNextChannelAfterCompletion) {
    EdmaBench b("bench");
    b.fill(b.l2, 0, 512, 3);
    EdmaOptions a = opts(2, EdmaElementSize::k32Bit, kInc, kInc, true);
    a.tcint = true;
    a.tcc = 11;  // names channel 11
    b.edma.set_param(10, make_param(a, 0x000, kSdramBase + 0x000, 0, 64));
    EdmaOptions c = opts(2, EdmaElementSize::k32Bit, kInc, kInc, true);
    b.edma.set_param(11, make_param(c, 0x100, kSdramBase + 0x100, 0, 64));
    b.edma.write_ccer(1u << 11);  // channel 11 is not in EER: only the chain starts it
    run_bench(b, [&](EdmaBench& b) {
        b.edma.write_esr(1u << 10);
        b.drain();
    });
    ASSERT_EQ(b.records.size(), 2u);
    EXPECT_EQ(b.records[0].channel, 10u);
    EXPECT_EQ(b.records[1].channel, 11u);
    EXPECT_GE(b.records[1].start_time, b.records[0].end_time);
    EXPECT_EQ(b.edma.channel_stats(11).chained_events, 1u);
    EXPECT_TRUE(std::equal(b.l2.bytes.begin() + 0x100, b.l2.bytes.begin() + 0x200,
                           b.sdram.bytes.begin() + 0x100));
    EXPECT_EQ(b.edma.cipr(), 1u << 11);  // A's completion code is posted too
}

TEST(EdmaModel, NoChainWithoutCcer) {
    EdmaBench b("bench");
    EdmaOptions a = opts(2, EdmaElementSize::k32Bit, kInc, kInc, true);
    a.tcint = true;
    a.tcc = 11;
    b.edma.set_param(10, make_param(a, 0x000, kSdramBase, 0, 64));
    b.edma.set_param(11, make_param(a, 0x100, kSdramBase + 0x100, 0, 64));
    run_bench(b, [&](EdmaBench& b) {
        b.edma.write_esr(1u << 10);
        b.drain();
    });
    EXPECT_EQ(b.records.size(), 1u);
    EXPECT_EQ(b.edma.channel_stats(11).events, 0u);
}

TEST(EdmaModel, UrgentIsServedBeforeLowWhenBothArePending) {
    EdmaBench b("bench");
    b.fill(b.l2, 0, 8192, 1);
    b.edma.set_param(3, make_param(opts(3, EdmaElementSize::k32Bit, kInc, kInc, true), 0x0000,
                                   kSdramBase, 0, 1024));
    b.edma.set_param(4, make_param(opts(0, EdmaElementSize::k32Bit, kInc, kInc, true), 0x1000,
                                   kSdramBase + 0x1000, 0, 1024));
    run_bench(b, [&](EdmaBench& b) {
        b.edma.write_esr((1u << 3) | (1u << 4));  // channel 3 (low) is latched first
        b.drain();
    });
    ASSERT_EQ(b.records.size(), 2u);
    EXPECT_EQ(b.records[0].channel, 4u);
    EXPECT_EQ(b.records[0].queue, 0u);
    EXPECT_LE(b.records[0].end_time, b.records[1].start_time);
    EXPECT_EQ(b.edma.queue_stats(0).bytes, 4096u);
    EXPECT_EQ(b.edma.queue_stats(3).bytes, 4096u);
}

// Events of one instant reach the queue lowest channel first, whatever order their sources
// ran in (SystemC leaves the order of processes due at the same time open); an event a
// moment later queues behind them. One bench per process, so one call order per test.
void expect_lowest_channel_first(bool high_first) {
    EdmaBench b("bench");
    b.fill(b.l2, 0, 8192, 1);
    for (const unsigned ch : {3u, 9u, 12u}) {
        b.edma.set_param(ch, make_param(opts(2, EdmaElementSize::k32Bit, kInc, kInc, true),
                                        ch * 0x100, kSdramBase + ch * 0x100, 0, 64));
    }
    b.edma.write_eer((1u << 3) | (1u << 9) | (1u << 12));
    run_bench(b, [&](EdmaBench& b) {
        b.edma.on_event(high_first ? 9 : 3);
        b.edma.on_event(high_first ? 3 : 9);
        wait(sc_time(1, sc_core::SC_NS));  // during the first TR's set-up
        b.edma.on_event(12);
        b.drain();
    });
    ASSERT_EQ(b.records.size(), 3u);
    EXPECT_EQ(b.records[0].channel, 3u);
    EXPECT_EQ(b.records[1].channel, 9u);
    EXPECT_EQ(b.records[2].channel, 12u);
    EXPECT_EQ(b.records[0].event_time, b.records[1].event_time);
}

TEST(EdmaModel, SimultaneousEventsQueueLowestChannelFirstWhenTheHigherCameFirst) {
    expect_lowest_channel_first(true);
}

TEST(EdmaModel, SimultaneousEventsQueueLowestChannelFirstWhenTheLowerCameFirst) {
    expect_lowest_channel_first(false);
}

TEST(EdmaModel, LongLowTransferDelaysUrgentByAtMostOneBurst) {
    EdmaBench b("bench");
    // Low: 64 KiB (1024 bursts, ~200 us). Urgent: one 64-byte burst, raised mid-burst.
    b.edma.set_param(3, make_param(opts(3, EdmaElementSize::k32Bit, kInc, kInc, true), 0x0000,
                                   kSdramBase, 0, 16384));
    b.edma.set_param(4, make_param(opts(0, EdmaElementSize::k32Bit, kInc, kInc, true), 0x20000,
                                   kSdramBase + 0x20000, 0, 16));
    b.edma.write_eer(1u << 4);
    run_bench(b, [&](EdmaBench& b) {
        b.edma.write_esr(1u << 3);
        wait(sc_time(50'033, sc_core::SC_PS) + sc_time(5, SC_US));  // not on a burst edge
        b.edma.on_event(4);
        b.drain();
    });
    ASSERT_EQ(b.records.size(), 2u);
    const EdmaTrRecord& urgent = b.records[0];
    const EdmaTrRecord& low = b.records[1];
    ASSERT_EQ(urgent.channel, 4u);
    const sc_time start_delay = urgent.start_time - urgent.event_time;
    // One low burst: a 64-byte read and write, 2 + 8 cycles each at 100 MHz, plus at most one
    // cycle to reach a clock edge; then the urgent TR's own set-up of 4 EDMA cycles.
    const sc_time burst = b.mem_clock.duration(2 * b.l2.cycles(64) + 1);
    const sc_time setup = b.edma_clock.duration(4);
    EXPECT_LE(start_delay, burst + setup);
    EXPECT_GE(start_delay, setup);
    EXPECT_GT(low.end_time, urgent.end_time);  // the low transfer was still running
    EXPECT_LT(urgent.event_time, low.end_time - sc_time(100, SC_US));
    const double measured_burst_ns =
        b.edma.queue_stats(3).busy.to_seconds() * 1e9 / b.edma.queue_stats(3).bursts;
    RecordProperty("urgent_start_delay_ns", std::to_string(start_delay.to_seconds() * 1e9));
    RecordProperty("low_burst_mean_ns", std::to_string(measured_burst_ns));
    std::printf("urgent start delay %.3f ns, low burst %.3f ns, set-up %.3f ns\n",
                start_delay.to_seconds() * 1e9, measured_burst_ns, setup.to_seconds() * 1e9);
}

TEST(EdmaModel, CompletionCodesPendInCiprAndPulseEdmaIntWhenEnabled) {
    EdmaBench b("bench");
    EdmaOptions o = opts(1, EdmaElementSize::k32Bit, kInc, kInc, false);
    o.src_2d = o.dst_2d = true;  // 2D array sync: 3 arrays, 3 events
    o.tcint = true;
    o.tcc = 40;  // TCCM = 2: lands in CIPRH
    o.atcint = true;
    o.atcc = 5;
    b.edma.set_param(6, make_param(o, 0x0, kSdramBase, 2, 16, 64));
    b.edma.write_eer(1u << 6);
    uint32_t ciprh = 0, ciprl = 0;
    size_t pulses_before_enable = 0;
    run_bench(b, [&](EdmaBench& b) {
        for (int i = 0; i < 3; ++i) {
            b.edma.on_event(6);
            b.drain();
        }
        pulses_before_enable = b.irq.times.size();
        ASSERT_EQ(b.cpu_write(kEdmaParamBase + edma_reg::kCierh, 1u << (40 - 32)),
                  tlm::TLM_OK_RESPONSE);  // enabling a pending code raises EDMA_INT
        uint32_t v = 0;
        b.edma.debug_read32(edma_reg::kCiprh, v);
        ciprh = v;
        b.edma.debug_read32(edma_reg::kCiprl, v);
        ciprl = v;
        b.cpu_write(kEdmaParamBase + edma_reg::kCiprh, 1u << (40 - 32));  // write 1 to clear
    });
    EXPECT_EQ(pulses_before_enable, 0u);
    EXPECT_EQ(b.irq.times.size(), 1u);
    EXPECT_EQ(ciprh, 1u << 8);
    EXPECT_EQ(ciprl, 1u << 5);  // the intermediate (alternate) completion code
    EXPECT_EQ(b.edma.cipr(), 1u << 5);
}

TEST(EdmaModel, QdmaTransferThroughThePseudoRegisters) {
    EdmaBench b("bench");
    b.fill(b.sdram, 0x8000, 2048, 77);
    EdmaOptions o = opts(2, EdmaElementSize::k32Bit, kInc, kInc, true);
    o.tcint = true;
    o.tcc = 2;
    const EdmaParam p = make_param(o, kSdramBase + 0x8000, kL2Base + 0x9000, 0, 512);
    run_bench(b, [&](EdmaBench& b) {
        b.cpu_write(kQdmaBase + edma_reg::kQopt, p.opt);
        b.cpu_write(kQdmaBase + edma_reg::kQsrc, p.src);
        b.cpu_write(kQdmaBase + edma_reg::kQcnt, p.cnt);
        b.cpu_write(kQdmaBase + edma_reg::kQidx, 0);
        b.cpu_write(kQdmaBase + edma_reg::kQsdst, p.dst);  // submits
        b.drain();
    });
    EXPECT_TRUE(std::equal(b.sdram.bytes.begin() + 0x8000, b.sdram.bytes.begin() + 0x8800,
                           b.l2.bytes.begin() + 0x9000));
    EXPECT_EQ(b.edma.channel_stats(Edma::kQdmaChannel).bytes, 2048u);
    EXPECT_EQ(b.edma.channel_stats(Edma::kQdmaChannel).completions, 1u);
    EXPECT_EQ(b.edma.cipr(), 1u << 2);
    ASSERT_FALSE(b.l2.seen.empty());
    EXPECT_EQ(b.l2.seen.back().master.kind, MasterKind::kQdma);
    EXPECT_EQ(b.l2.seen.back().master.channel, Edma::kQdmaChannel);
}

TEST(EdmaModel, DecrementAndIndexModesPlaceElementsCorrectly) {
    EdmaBench b("bench");
    b.fill(b.l2, 0, 256, 11);
    // Reverse 32 16-bit elements: source increments, destination decrements.
    b.edma.set_param(
        30, make_param(opts(2, EdmaElementSize::k16Bit, kInc, EdmaAddressMode::kDecrement, true),
                       0x00, kSdramBase + 0x100 + 62, 0, 32));
    // Gather every 4th byte: index mode with ELEIDX 4 on the source.
    b.edma.set_param(
        31, make_param(opts(2, EdmaElementSize::k8Bit, EdmaAddressMode::kIndex, kInc, true), 0x80,
                       kSdramBase + 0x200, 0, 16, 0, 4));
    run_bench(b, [&](EdmaBench& b) {
        b.edma.write_esr((1u << 30) | (1u << 31));
        b.drain();
    });
    for (uint32_t j = 0; j < 32; ++j) {
        ASSERT_EQ(b.sdram.bytes[0x100 + 62 - 2 * j], b.l2.bytes[2 * j]) << j;
        ASSERT_EQ(b.sdram.bytes[0x100 + 63 - 2 * j], b.l2.bytes[2 * j + 1]) << j;
    }
    for (uint32_t j = 0; j < 16; ++j)
        ASSERT_EQ(b.sdram.bytes[0x200 + j], b.l2.bytes[0x80 + 4 * j]);
    EXPECT_EQ(b.edma.channel_stats(31).bursts, 16u);  // scattered: one element per burst
}

TEST(EdmaModel, BusErrorAbortsTheTransferWithoutCompletion) {
    EdmaBench b("bench");
    EdmaOptions o = opts(2, EdmaElementSize::k32Bit, kInc, kInc, true);
    o.tcint = true;
    o.tcc = 7;
    b.edma.set_param(7, make_param(o, 0x60000000, kSdramBase, 0, 64));  // unmapped source
    run_bench(b, [&](EdmaBench& b) {
        b.edma.write_esr(1u << 7);
        b.drain();
    });
    EXPECT_EQ(b.edma.channel_stats(7).bus_errors, 1u);
    EXPECT_EQ(b.edma.channel_stats(7).completions, 0u);
    EXPECT_EQ(b.edma.cipr(), 0u);
    EXPECT_EQ(b.bus.decode_errors(), 1u);
}
