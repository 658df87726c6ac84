// The C64x cost model's mechanics: resource bound with flexible ops, II, prologue/epilogue,
// outer loops, memory stalls, EMIF-derived L2 miss penalty.
#include <gtest/gtest.h>

#include <stdexcept>

#include "models/c64x/cost_model.h"

namespace dm642 {
namespace {

TEST(CostModelInstr, TableHasTheFactSheetUnitsAndLatencies) {
    EXPECT_EQ(instr("SUBABS4").units, kUnitL);
    EXPECT_EQ(instr("SUBABS4").latency, 1);
    EXPECT_EQ(instr("DOTPU4").units, kUnitM);
    EXPECT_EQ(instr("DOTPU4").latency, 4);
    EXPECT_EQ(instr("LDNDW").units, kUnitD);
    EXPECT_EQ(instr("LDNDW").latency, 5);
    EXPECT_EQ(instr("ADD").units, kUnitL | kUnitS | kUnitD);
    EXPECT_EQ(instr("UNPKHU4").units, kUnitL | kUnitS);
    EXPECT_EQ(instr("BDEC").latency, 6);
    EXPECT_THROW(instr("RCPSP"), std::invalid_argument);  // C67x only, not a C64x instruction
}

TEST(CostModelResource, FixedUnitOpsUseTwoUnitsPerClass) {
    EXPECT_EQ(resource_bound({{"SUBABS4", 4}}), 2);
    EXPECT_EQ(resource_bound({{"SUBABS4", 5}}), 3);
    EXPECT_EQ(resource_bound({{"DOTPU4", 4}, {"SUBABS4", 4}}), 2);
    EXPECT_EQ(resource_bound({}), 0);
}

TEST(CostModelResource, FlexibleOpsFillFreeSlotsOptimally) {
    // 4 .L-only ops and 8 ADDs (L/S/D): 12 ops on 6 units -> 2 cycles if the ADDs avoid .L.
    std::array<int64_t, kUnitClassCount> load{};
    EXPECT_EQ(resource_bound({{"SUBABS4", 4}, {"ADD", 8}}, &load), 2);
    EXPECT_EQ(load[0] + load[1] + load[2] + load[3], 12);
    for (int64_t l : load)
        EXPECT_LE(l, 4);
    EXPECT_EQ(load[2], 0);  // nothing may go on .M
    // A greedy that put ADDs on .L first would need 3 cycles here; the bound must not.
    EXPECT_EQ(resource_bound({{"ADD", 2}, {"SUBABS4", 4}, {"SHRU", 4}, {"LDW", 2}}), 2);
    // 13 ops on .L/.S/.D (IMG_sad_16x16's row) need 3 cycles.
    EXPECT_EQ(
        resource_bound(
            {{"LDNDW", 2}, {"LDDW", 2}, {"SUBABS4", 4}, {"DOTPU4", 4}, {"ADD", 4}, {"BDEC", 1}}),
        3);
}

TEST(CostModelLoop, IiIsTheLargestOfResourceRecurrenceAndOne) {
    CostParams p;
    LoopDesc l;
    l.name = "t";
    l.trips = 10;
    l.body = {{"ADD", 1}};
    EXPECT_EQ(predict_loop(l, p).ii, 1);
    l.recurrence_latency = 4;
    l.recurrence_distance = 2;
    EXPECT_EQ(predict_loop(l, p).recurrence_ii, 2);
    EXPECT_EQ(predict_loop(l, p).ii, 2);
    l.body = {{"SUBABS4", 10}};
    EXPECT_EQ(predict_loop(l, p).ii, 5);
}

TEST(CostModelLoop, CyclesAreTripsTimesIiPlusPipelineDepth) {
    CostParams p;
    LoopDesc l;
    l.name = "t";
    l.trips = 16;
    l.body = {{"LDDW", 6}};                         // II 3
    l.path = {"LDDW", "SUBABS4", "DOTPU4", "ADD"};  // 5 + 1 + 4 + 1 = 11 -> 4 stages
    const LoopCost c = predict_loop(l, p);
    EXPECT_EQ(c.ii, 3);
    EXPECT_EQ(c.schedule_length, 11);
    EXPECT_EQ(c.stages, 4);
    EXPECT_EQ(c.cycles, 16 * 3 + 3 * 3);
    // A short path still spans the branch latency.
    l.path = {"ADD"};
    EXPECT_EQ(predict_loop(l, p).schedule_length, p.branch_latency);
    // No trips, no loop cycles.
    l.trips = 0;
    EXPECT_EQ(predict_loop(l, p).cycles, 0);
}

TEST(CostModelLoop, OuterLoopPaysBranchAndPrologueEveryIteration) {
    CostParams p;
    LoopDesc l;
    l.name = "t";
    l.trips = 8;
    l.body = {{"SUBABS4", 4}};    // II 2
    l.path = {"LDW", "SUBABS4"};  // 6 -> 3 stages
    l.outer_trips = 5;
    l.outer_ops = {{"ADD", 2}};
    const LoopCost c = predict_loop(l, p);
    EXPECT_EQ(c.outer_overhead, 6);
    EXPECT_EQ(c.cycles, 5 * (8 * 2 + 2 * 2 + 6));
    l.shares_outer = true;  // part of a previous loop's outer body: no second branch
    EXPECT_EQ(predict_loop(l, p).outer_overhead, 1);
}

TEST(CostModelKernel, CallSetupAndFinishAddUp) {
    CostParams p;
    KernelDesc k;
    k.name = "k";
    k.setup_ops = {{"LDDW", 8}};  // issue over 4 cycles, the last one's result 5 later
    k.setup_path = {"LDDW"};
    k.finish_path = {"ADD", "STW"};
    const KernelCost c = predict_kernel(k, p);
    EXPECT_EQ(c.call_cycles, 6);
    EXPECT_EQ(c.setup_cycles, 3 + 5);
    EXPECT_EQ(c.finish_cycles, 2);
    EXPECT_EQ(c.cpu_cycles, 6 + 8 + 2);
    k.c_callable = false;
    EXPECT_EQ(predict_kernel(k, p).cpu_cycles, 10);
}

TEST(CostModelEmif, LineFillFollowsSdramTiming) {
    EmifTiming t;  // 600 MHz CPU, 133 MHz ECLK, 64-bit, tRCD 2, CL 3
    // (2 + 3 + 128 / 8) = 21 ECLK = 94.7 CPU cycles -> 95
    EXPECT_EQ(emif_line_fill_cpu_cycles(t, 128), 95);
    t.width_bits = 32;  // 32 beats
    EXPECT_EQ(emif_line_fill_cpu_cycles(t, 128), 167);
    t.emif_mhz = 0;
    EXPECT_THROW(emif_line_fill_cpu_cycles(t, 128), std::invalid_argument);
    CostParams p;
    EXPECT_EQ(p.effective_l2_miss_cycles(), 95 + p.l2_miss_overhead_cycles);
    p.l2_miss_cycles = 40;
    EXPECT_EQ(p.effective_l2_miss_cycles(), 40);
}

TEST(CostModelMemory, StreamingReadsMissOncePerLine) {
    CostParams p;
    p.l2_miss_cycles = 100;
    // 64 KiB + 1 line from SDRAM, read twice: too big for L1D and for a 64 KiB L2 cache.
    const int64_t bytes = 64 * 1024 + 128;
    MemCost m = predict_memory({{"s", bytes, 2, MemLocation::kExternal, false}}, p);
    EXPECT_EQ(m.l1d_misses, 2 * (bytes / 64));
    EXPECT_EQ(m.l2_misses, 2 * (bytes / 128));
    EXPECT_EQ(m.stall_cycles(), m.l1d_misses * p.l1d_miss_cycles + m.l2_misses * 100);
    // The same stream in L2 SRAM: no L2 misses.
    m = predict_memory({{"s", bytes, 2, MemLocation::kL2Sram, false}}, p);
    EXPECT_EQ(m.l2_misses, 0);
    EXPECT_EQ(m.l1d_misses, 2 * (bytes / 64));
    // A small stream stays in L1D after its first pass.
    m = predict_memory({{"s", 4096, 10, MemLocation::kL2Sram, false}}, p);
    EXPECT_EQ(m.l1d_misses, 64);
    // Writes do not allocate in L1D (read-allocate only).
    m = predict_memory({{"w", 4096, 1, MemLocation::kL2Sram, true}}, p);
    EXPECT_EQ(m.l1d_misses, 0);
    EXPECT_EQ(m.stall_cycles(), 0);
}

TEST(CostModelMemory, WithoutL2CacheExternalLinesFillL1DirectlyFromEmif) {
    CostParams p;
    p.l2_cache_bytes = 0;
    const MemCost m = predict_memory({{"s", 6400, 1, MemLocation::kExternal, false}}, p);
    EXPECT_EQ(m.l2_misses, 100);
    EXPECT_EQ(m.l2_stall_cycles,
              100 * (emif_line_fill_cpu_cycles(p.emif, 64) + p.l2_miss_overhead_cycles));
}

TEST(CostModelLoop, RejectsBadDescriptions) {
    CostParams p;
    LoopDesc l;
    l.name = "bad";
    l.trips = -1;
    EXPECT_THROW(predict_loop(l, p), std::invalid_argument);
    l.trips = 1;
    l.recurrence_distance = 0;
    EXPECT_THROW(predict_loop(l, p), std::invalid_argument);
    l.recurrence_distance = 1;
    l.body = {{"NOSUCHOP", 1}};
    EXPECT_THROW(predict_loop(l, p), std::invalid_argument);
}

}  // namespace
}  // namespace dm642
