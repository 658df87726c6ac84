// The timeline.json (Chrome trace events) and waves.vcd writers on hand-made TraceData: the
// structure a viewer needs (tests/support/trace_checks.h), track and span naming, exact time
// formatting, and the VCD's one-value-per-time rule. The same checks run on a real run's files
// in tests/system/run.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tb/run/trace_format.h"
#include "tests/support/trace_checks.h"

namespace dm642 {
namespace {

using testing::check_timeline;
using testing::check_vcd;

const std::map<std::string, double> kCapacities = {{"VP0 Y", 2560}, {"VP0 Cb", 1280}};

// A ranging task preempted by the CLK tick inside "gaussian", then relabelled to "sobel" with
// no gap; two TRs on the Y channel and one on Cb; fill samples, two at the same time on Cb.
TraceData sample() {
    TraceData d;
    d.contexts = {{"edma_isr", "HWI", 100}, {"clk", "HWI", 90}, {"ranging", "TSK", 5}};
    d.labels = {"", "gaussian", "sobel"};
    d.spans = {{2, 1, 1'000'000, 2'000'000},
               {1, 0, 2'000'000, 2'500'000},
               {2, 1, 2'500'000, 4'000'000},
               {2, 2, 4'000'000, 5'000'000},
               {0, 0, 5'200'000, 5'300'000}};
    d.fifos = {{0, 0, 16, 2560}, {0, 1, 17, 1280}};
    d.transfers = {{16, 0, 900'000, 1'000'000, 1'200'000, 360, false, false},
                   {16, 0, 1'250'000, 1'300'000, 1'500'000, 360, true, false},
                   {17, 0, 1'250'000, 1'300'000, 1'400'000, 184, false, false}};
    d.fills = {{0, 1'000'000, 400}, {0, 1'200'000, 40},  {1, 1'300'000, 300},
               {1, 1'300'000, 100}, {0, 1'300'000, 420}, {0, 1'500'000, 60}};
    d.irq_lines = {8, 1};
    d.irqs = {{8, 1'500'000}, {1, 2'000'000}, {25, 3'000'000}};
    d.ifr = {{1'500'000, 0x100}, {1'500'000, 0}, {2'000'000, 0x4000}, {2'100'000, 0}};
    d.frames = {{0, 1'000'000, 5'000'000, 4.0, 12}};
    d.ownership = {{0, 1, 900'000, 5'000'000}};
    d.races = {{0, 1, 16, 1'400'000}};
    d.end_ps = 6'000'000;
    return d;
}

const nlohmann::json* thread_named(const nlohmann::json& events, const std::string& name) {
    for (const auto& e : events) {
        if (e["ph"] == "M" && e["name"] == "thread_name" && e["args"]["name"] == name)
            return &e;
    }
    return nullptr;
}

std::vector<std::string> names_on(const nlohmann::json& events, int64_t tid, const char* ph) {
    std::vector<std::string> names;
    for (const auto& e : events) {
        if (e["ph"] == ph && e["tid"] == tid)
            names.push_back(e["name"]);
    }
    return names;
}

TEST(TraceFormat, FormatUsRoundsToTheNanosecond) {
    EXPECT_EQ(format_us(0), "0.000");
    EXPECT_EQ(format_us(499), "0.000");
    EXPECT_EQ(format_us(500), "0.001");
    EXPECT_EQ(format_us(999'499), "0.999");
    EXPECT_EQ(format_us(999'500), "1.000");
    EXPECT_EQ(format_us(1'234'567'890'123), "1234567.890");
}

// Spans that touch in picoseconds still touch once printed in nanoseconds, whatever the
// rounding of each end.
TEST(TraceFormat, RoundedSpansStillTouch) {
    TraceData d = sample();
    d.spans = {{2, 1, 1'000'400, 2'000'600}, {1, 0, 2'000'600, 2'500'499}};
    const nlohmann::json j = nlohmann::json::parse(make_timeline_json(d));
    std::vector<std::pair<double, double>> spans;
    for (const auto& e : j["traceEvents"]) {
        if (e["ph"] == "X" && e["tid"].get<int>() < 100)
            spans.push_back({e["ts"].get<double>(), e["dur"].get<double>()});
    }
    ASSERT_EQ(spans.size(), 2u);
    EXPECT_DOUBLE_EQ(spans[0].first, 1.0);
    EXPECT_DOUBLE_EQ(spans[0].first + spans[0].second, spans[1].first);
    EXPECT_DOUBLE_EQ(spans[1].first, 2.001);
}

TEST(TraceFormat, FillDecimationKeepsEachWindowsLowestAndHighest) {
    const std::vector<TraceData::FillSample> fills = {
        {0, 100, 10},  {0, 200, 50},  {0, 300, 5}, {0, 400, 20},  // window 0 (0..999 ps)
        {1, 150, 7},                                              // another FIFO
        {0, 1000, 30}, {0, 1100, 30},                             // window 1: flat
        {0, 2500, 60}};                                           // window 2: one sample
    const auto out = decimate_fills(fills, 2, 1000);
    std::vector<std::pair<uint64_t, uint32_t>> fifo0;
    size_t fifo1 = 0;
    for (const auto& s : out) {
        if (s.fifo == 0)
            fifo0.push_back({s.t_ps, s.level});
        else
            ++fifo1;
    }
    EXPECT_EQ(fifo0, (std::vector<std::pair<uint64_t, uint32_t>>{
                         {200, 50}, {300, 5}, {1000, 30}, {2500, 60}}));
    EXPECT_EQ(fifo1, 1u);
    EXPECT_EQ(decimate_fills(fills, 2, 0).size(), fills.size());
}

TEST(TraceFormat, TimelineIsAValidChromeTrace) {
    const nlohmann::json j = nlohmann::json::parse(make_timeline_json(sample()));
    for (const std::string& e : check_timeline(j, kCapacities))
        ADD_FAILURE() << e;
    EXPECT_EQ(j["displayTimeUnit"], "ns");
    EXPECT_EQ(j["otherData"]["fifo_capacity_bytes"]["VP0 Y"], 2560);
    EXPECT_EQ(j["otherData"]["end_us"].get<double>(), 6.0);
}

TEST(TraceFormat, CpuTracksCarryTheKernelSpansPerContext) {
    const nlohmann::json j = nlohmann::json::parse(make_timeline_json(sample()));
    const nlohmann::json& ev = j["traceEvents"];
    const nlohmann::json* task = thread_named(ev, "CPU TSK ranging");
    ASSERT_NE(task, nullptr);
    const int64_t tid = (*task)["tid"];
    EXPECT_EQ(names_on(ev, tid, "X"), (std::vector<std::string>{"gaussian", "gaussian", "sobel"}));
    // An unlabelled span is named by its context.
    const nlohmann::json* clk = thread_named(ev, "CPU HWI clk");
    ASSERT_NE(clk, nullptr);
    EXPECT_EQ(names_on(ev, (*clk)["tid"], "X"), std::vector<std::string>{"clk"});
    // The preempted kernel's second piece starts where the tick ended.
    for (const auto& e : ev) {
        if (e["ph"] == "X" && e["tid"] == tid && e["name"] == "gaussian" &&
            e["ts"].get<double>() > 2.0) {
            EXPECT_DOUBLE_EQ(e["ts"].get<double>(), 2.5);
            EXPECT_DOUBLE_EQ(e["dur"].get<double>(), 1.5);
        }
    }
}

TEST(TraceFormat, EdmaChannelsCountersAndFirmwareTracks) {
    const std::string text = make_timeline_json(sample());
    const nlohmann::json j = nlohmann::json::parse(text);
    const nlohmann::json& ev = j["traceEvents"];
    const nlohmann::json* y = thread_named(ev, "EDMA ch16 (VP0 Y), urgent queue");
    ASSERT_NE(y, nullptr);
    EXPECT_EQ(names_on(ev, (*y)["tid"], "X"), (std::vector<std::string>{"TR", "TR final"}));
    ASSERT_NE(thread_named(ev, "EDMA ch17 (VP0 Cb), urgent queue"), nullptr);
    // Fixed formatting: three decimals of microseconds.
    EXPECT_NE(text.find(R"("name":"TR","pid":1,"tid":216,"ts":1.000,"dur":0.200})"),
              std::string::npos);
    std::vector<int> y_levels;
    for (const auto& e : ev) {
        if (e["ph"] == "C" && e["name"] == "VP0 Y fill")
            y_levels.push_back(e["args"]["bytes"]);
    }
    EXPECT_EQ(y_levels, (std::vector<int>{400, 40, 420, 60}));
    const nlohmann::json* frames = thread_named(ev, "frames (ranging)");
    ASSERT_NE(frames, nullptr);
    EXPECT_EQ(names_on(ev, (*frames)["tid"], "X"), std::vector<std::string>{"frame 0"});
    const nlohmann::json* owned = thread_named(ev, "buffers owned, camera 0");
    ASSERT_NE(owned, nullptr);
    EXPECT_EQ(names_on(ev, (*owned)["tid"], "X"), std::vector<std::string>{"slot 1"});
    EXPECT_EQ(names_on(ev, (*owned)["tid"], "i"),
              std::vector<std::string>{"race: ch16 wrote slot 1"});
    const nlohmann::json* irq = thread_named(ev, "interrupt events");
    ASSERT_NE(irq, nullptr);
    EXPECT_EQ(names_on(ev, (*irq)["tid"], "i"),
              (std::vector<std::string>{"EDMA_INT", "TINT0", "VINT0"}));
}

TEST(TraceFormat, EventsAfterTheMetadataAreInTimeOrder) {
    const nlohmann::json j = nlohmann::json::parse(make_timeline_json(sample()));
    double last = -1;
    bool seen_event = false;
    for (const auto& e : j["traceEvents"]) {
        if (e["ph"] == "M") {
            EXPECT_FALSE(seen_event) << "metadata after events";
            continue;
        }
        seen_event = true;
        EXPECT_GE(e["ts"].get<double>(), last) << e.dump();
        last = e["ts"].get<double>();
    }
}

TEST(TraceFormat, NamesAreJsonEscaped) {
    TraceData d = sample();
    d.contexts[2].name = "rang\"ing\\x";
    d.labels[1] = "gau\nss";
    const nlohmann::json j = nlohmann::json::parse(make_timeline_json(d));
    ASSERT_NE(thread_named(j["traceEvents"], "CPU TSK rang\"ing\\x"), nullptr);
    bool found = false;
    for (const auto& e : j["traceEvents"])
        found = found || (e["ph"] == "X" && e["name"] == "gau\nss");
    EXPECT_TRUE(found);
    // VCD identifiers cannot hold such characters.
    const testing::VcdSummary v = check_vcd(make_waves_vcd(d));
    EXPECT_TRUE(v.errors.empty());
    bool var = false;
    for (const auto& [id, name] : v.names)
        var = var || name == "dm642.cpu.rang_ing_x";
    EXPECT_TRUE(var);
}

std::string id_of(const testing::VcdSummary& v, const std::string& name) {
    for (const auto& [id, n] : v.names) {
        if (n == name)
            return id;
    }
    return "";
}

TEST(TraceFormat, VcdHeaderVariablesAndMonotonicTimes) {
    const std::string text = make_waves_vcd(sample());
    const testing::VcdSummary v = check_vcd(text);
    for (const std::string& e : v.errors)
        ADD_FAILURE() << e;
    EXPECT_EQ(v.timescale, "1ps");
    EXPECT_EQ(text.find("$date"), std::string::npos);  // nothing of the host
    for (const char* name : {"dm642.irq.EDMA_INT", "dm642.irq.TINT0", "dm642.irq.VINT0",
                             "dm642.cpu.ifr", "dm642.cpu.ranging", "dm642.cpu.clk",
                             "dm642.cpu.edma_isr", "dm642.vp0.Y_fill", "dm642.vp0.Cb_fill"})
        EXPECT_NE(id_of(v, name), "") << name;
    EXPECT_EQ(v.types.at(id_of(v, "dm642.irq.EDMA_INT")), "event");
    EXPECT_EQ(v.widths.at(id_of(v, "dm642.cpu.ifr")), 16u);
    // Levels up to 2560 need 12 bits.
    EXPECT_EQ(v.widths.at(id_of(v, "dm642.vp0.Y_fill")), 12u);
    EXPECT_EQ(v.last_time, 6'000'000u);  // the end of the run closes the dump
}

TEST(TraceFormat, VcdWritesOneValuePerTimeAndOnlyChanges) {
    const testing::VcdSummary v = check_vcd(make_waves_vcd(sample()));
    ASSERT_TRUE(v.errors.empty());
    // Running: 1 at 1.0, 0 at 2.0, 1 at 2.5, 0 at 5.0 us; the relabel at 4.0 us is no change.
    EXPECT_EQ(v.changes.at(id_of(v, "dm642.cpu.ranging")), 4u);
    EXPECT_EQ(v.last.at(id_of(v, "dm642.cpu.ranging")), "0");
    // Cb: 300 then 100 at the same time -> one change, to the later value.
    EXPECT_EQ(v.changes.at(id_of(v, "dm642.vp0.Cb_fill")), 1u);
    EXPECT_EQ(v.last.at(id_of(v, "dm642.vp0.Cb_fill")), "1100100");
    // IFR set and taken at the same time leaves no trace; the TINT0 flag pending 0.1 us does.
    EXPECT_EQ(v.changes.at(id_of(v, "dm642.cpu.ifr")), 2u);
    EXPECT_EQ(v.changes.at(id_of(v, "dm642.irq.EDMA_INT")), 1u);
    EXPECT_EQ(v.changes.count(id_of(v, "dm642.irq.TINT1")), 0u);  // declared, silent
}

// A trace of several MiB reaches the sink in pieces of about 1 MiB (not whole), and the
// pieces joined are still a valid timeline and VCD.
TEST(TraceFormat, LongTracesReachTheSinkInPieces) {
    TraceData d = sample();
    d.spans.clear();
    for (uint64_t i = 0; i < 150'000; ++i)
        d.spans.push_back(
            {2, 1 + static_cast<uint32_t>(i % 2), i * 1'000'000, i * 1'000'000 + 500'000});
    d.end_ps = 150'000ull * 1'000'000;
    for (const bool vcd : {false, true}) {
        std::vector<size_t> pieces;
        std::string text;
        const TextSink sink = [&](std::string_view piece) {
            pieces.push_back(piece.size());
            text += piece;
        };
        if (vcd)
            write_waves_vcd(d, sink);
        else
            write_timeline_json(d, sink);
        ASSERT_GT(text.size(), size_t{3} << 20) << vcd;
        EXPECT_GE(pieces.size(), 3u) << vcd;
        for (size_t i = 0; i + 1 < pieces.size(); ++i)
            EXPECT_LT(pieces[i], (size_t{1} << 20) + 4096) << vcd << " piece " << i;
        if (vcd) {
            const testing::VcdSummary v = check_vcd(text);
            EXPECT_TRUE(v.errors.empty()) << v.errors.front();
            EXPECT_EQ(v.changes.at(id_of(v, "dm642.cpu.ranging")), 2u * 150'000u);
        } else {
            const nlohmann::json j = nlohmann::json::parse(text);
            EXPECT_EQ(names_on(j["traceEvents"], 3, "X").size(), 150'000u);
        }
    }
}

// The checkers themselves must catch what they are meant to catch.
TEST(TraceChecks, TimelineCheckerFindsOverlapsCountersAndMissingFields) {
    const nlohmann::json bad = nlohmann::json::parse(R"({"traceEvents":[
        {"ph":"M","name":"thread_name","pid":1,"tid":1,"ts":0,"args":{"name":"t"}},
        {"ph":"X","name":"a","pid":1,"tid":1,"ts":1.0,"dur":2.0},
        {"ph":"X","name":"b","pid":1,"tid":1,"ts":2.0,"dur":2.0},
        {"ph":"X","name":"c","pid":1,"tid":1,"ts":1.5,"dur":0.5},
        {"ph":"C","name":"VP0 Y fill","pid":1,"tid":0,"ts":1.0,"args":{"bytes":2561}},
        {"ph":"C","name":"VP0 Y fill","pid":1,"tid":0,"ts":1.0,"args":{"bytes":-1}},
        {"ph":"C","name":"VP9 Y fill","pid":1,"tid":0,"ts":1.0,"args":{"bytes":1}},
        {"ph":"i","name":"x","pid":1,"tid":7,"ts":1.0},
        {"ph":"X","name":"d","pid":1,"ts":1.0,"dur":1.0}]})");
    const std::vector<std::string> errors = check_timeline(bad, kCapacities);
    auto has = [&errors](const std::string& what) {
        for (const auto& e : errors) {
            if (e.find(what) != std::string::npos)
                return true;
        }
        return false;
    };
    EXPECT_TRUE(has("event 2 overlaps event 1")) << ::testing::PrintToString(errors);
    EXPECT_FALSE(has("event 3 overlaps"));  // c nests inside a
    EXPECT_TRUE(has("2561"));
    EXPECT_TRUE(has("-1"));
    EXPECT_TRUE(has("VP9 Y fill has no known capacity"));
    EXPECT_TRUE(has("tid 7 has no thread_name"));
    EXPECT_TRUE(has("event 8: missing ph/ts/pid/tid"));
}

TEST(TraceChecks, VcdCheckerFindsBackwardTimesAndUnknownIds) {
    const testing::VcdSummary v = check_vcd(
        "$timescale 1ps $end\n$scope module m $end\n$var wire 2 ! a $end\n$var wire 1 ! b "
        "$end\n$upscope $end\n$enddefinitions $end\n#5\nb101 !\n#5\n1\"\n#4\n");
    auto has = [&v](const std::string& what) {
        for (const auto& e : v.errors) {
            if (e.find(what) != std::string::npos)
                return true;
        }
        return false;
    };
    EXPECT_TRUE(has("duplicate $var id !"));
    EXPECT_TRUE(has("wider than"));
    EXPECT_TRUE(has("undeclared id \""));
    EXPECT_TRUE(has("time #5 not after #5"));
    EXPECT_TRUE(has("time #4 not after #5"));
    EXPECT_FALSE(check_vcd("$scope module m $end\n$upscope $end\n").errors.empty());
}

}  // namespace
}  // namespace dm642
