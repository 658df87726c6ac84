// C64x cycle cost model (DESIGN.md 4, docs/models/c64x.md). Plain C++, no SystemC, so it can be
// validated against TI's published IMGLIB cycle formulas on its own.
//
// A kernel is a straight-line setup chain, a sequence of software-pipelined loops (each possibly
// wrapped in a non-pipelined outer loop), and a straight-line finish chain. Each loop body lists
// its operations per iteration by instruction name; the instruction table gives each one's unit
// classes (.L .S .M .D, two units each) and latency. From that:
//   II      = max(resource bound, ceil(recurrence latency / distance), 1)
//   stages  = ceil(max(longest dependence path, branch latency) / II)
//   loop    = trips * II + (stages - 1) * II               (prologue + epilogue)
//   outer   = outer_trips * (loop + max(branch latency, outer-op resource bound, outer path))
//             (no branch term for a loop that shares the previous loop's outer loop)
//   setup   = (resource bound of setup ops - 1) + latency of the setup path (its last op waits
//             for the issue of the others)
//   kernel  = call overhead + setup + loops + finish chain              (= cpu_cycles)
// Memory stalls (L1D misses served by L2, L2 misses served by SDRAM over EMIF) are counted from
// the kernel's memory streams and reported apart (stall_cycles), like TI's cycle.CPU vs
// cycle.Total.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dm642 {

// Unit classes as a bit mask: an instruction may issue on any class in its mask.
enum UnitClass : uint8_t { kUnitL = 1, kUnitS = 2, kUnitM = 4, kUnitD = 8 };
constexpr int kUnitClassCount = 4;
constexpr int kUnitsPerClass = 2;        // .L1/.L2, .S1/.S2, .M1/.M2, .D1/.D2
const char* unit_class_name(int index);  // 0 -> "L", 1 -> "S", 2 -> "M", 3 -> "D"

struct InstrClass {
    std::string name;    // mnemonic, e.g. "SUBABS4"
    uint8_t units = 0;   // UnitClass mask
    int latency = 1;     // cycles until the result can be used (delay slots + 1)
    std::string source;  // where the unit/latency comes from (docs/models/c64x.md table)
};

// The instruction table (docs/models/c64x.md, "Instruction classes").
const std::vector<InstrClass>& instruction_table();
// Throws std::invalid_argument naming the mnemonic when it is not in the table.
const InstrClass& instr(const std::string& name);

struct OpCount {
    std::string name;  // mnemonic from the instruction table
    int64_t count = 0;
};

struct LoopDesc {
    std::string name;
    int64_t trips = 0;                    // iterations of the pipelined loop per execution
    std::vector<OpCount> body;            // operations issued per iteration
    std::vector<std::string> path;        // longest dependence path through one iteration
    int recurrence_latency = 0;           // loop-carried chain latency (0 = none)
    int recurrence_distance = 1;          // iterations that chain spans
    int64_t outer_trips = 1;              // executions of this loop (a non-pipelined outer loop)
    std::vector<OpCount> outer_ops;       // per outer iteration (pointer updates, stores, ...)
    std::vector<std::string> outer_path;  // dependence chain per outer iteration (serial part)
    // True when this loop runs inside the outer loop of the previous one (same outer_trips), so
    // the outer branch is charged there only.
    bool shares_outer = false;
    std::string why;  // one line: what the description is based on
};

enum class MemLocation {
    kL2Sram,    // on-chip L2 SRAM: L1D misses only
    kExternal,  // SDRAM on EMIF, cacheable (MAR) through the L2 cache
};

struct MemStream {
    std::string name;
    int64_t bytes = 0;   // bytes touched per pass (sequential/streaming)
    int64_t passes = 1;  // how often the same bytes are touched
    MemLocation where = MemLocation::kExternal;
    bool write = false;  // L1D is read-allocate: writes go through the write buffer
};

struct KernelDesc {
    std::string name;
    bool c_callable = true;                // pays the call overhead
    std::vector<OpCount> setup_ops;        // issued before the first loop (e.g. preloads)
    std::vector<std::string> setup_path;   // dependence chain ending the setup
    std::vector<LoopDesc> loops;           // run one after another
    std::vector<std::string> finish_path;  // serial chain after the last loop
    std::vector<MemStream> streams;
};

// SDRAM line-fill timing for the default L2 miss penalty (replaceable by the EMIF model).
struct EmifTiming {
    double cpu_mhz = 600;
    double emif_mhz = 133;
    int width_bits = 64;
    int trcd = 2;         // ECLK cycles, ACTV to READ
    int cas_latency = 3;  // ECLK cycles
};

// CPU cycles to fill one line of `line_bytes` from SDRAM: (tRCD + CL + line/width) ECLK cycles,
// converted to CPU cycles and rounded up. Assumes a row miss per line and no competing master.
int64_t emif_line_fill_cpu_cycles(const EmifTiming& timing, int line_bytes);

// How the ranging firmware computes the SAD costs (docs/fidelity.md): window sums per feature
// and disparity, running column/row sums over every pixel, or whichever is cheaper for the
// frame (the feature count is known before matching starts).
enum class SadMethod { kDirect, kRunning, kAuto };

struct CostParams {
    int call_overhead_cycles =
        6;                    // IMG_pix_sat header: "includes 6 cycles of function call overhead"
    int branch_latency = 6;   // dm642-facts.md 1: branch 5 delay slots
    int l1d_miss_cycles = 6;  // assumption: L1D miss served by L2 (not found)
    int64_t l2_miss_cycles = 0;  // 0 = derive: EMIF line fill + l2_miss_overhead_cycles
    int l2_miss_overhead_cycles =
        8;  // assumption: L2 controller overhead (l2.miss_overhead_cycles)
    EmifTiming emif;
    int l1d_line_bytes = 64;                  // dm642-facts.md 2 (S5)
    int l2_line_bytes = 128;                  // dm642-facts.md 2 (S6)
    int64_t l1d_bytes = 16 * 1024;            // dm642-facts.md 2 (S5)
    int64_t l2_cache_bytes = 64 * 1024;       // l2.cache_kb
    bool frame_in_l2sram = false;             // ranging kernels: where the frame buffers live
    SadMethod sad_method = SadMethod::kAuto;  // c64x.sad_method

    int64_t effective_l2_miss_cycles() const;
};

struct LoopCost {
    std::string name;
    int64_t trips = 0;
    int64_t outer_trips = 1;
    int resource_ii = 0;
    int recurrence_ii = 0;
    int ii = 0;
    int schedule_length = 0;
    int stages = 0;
    int outer_overhead = 0;
    std::array<int64_t, kUnitClassCount> unit_ops{};  // ops per iteration per class (assignment)
    int64_t cycles = 0;
};

struct MemCost {
    int64_t l1d_misses = 0;
    int64_t l2_misses = 0;  // lines filled from SDRAM
    int64_t l1d_stall_cycles = 0;
    int64_t l2_stall_cycles = 0;
    int64_t stall_cycles() const { return l1d_stall_cycles + l2_stall_cycles; }
};

struct KernelCost {
    std::string name;
    int64_t cpu_cycles = 0;    // issue cycles (TI's cycle.CPU)
    int64_t stall_cycles = 0;  // memory stalls (cycle.Total - cycle.CPU)
    int64_t call_cycles = 0;
    int64_t setup_cycles = 0;
    int64_t finish_cycles = 0;
    std::vector<LoopCost> loops;
    MemCost mem;
    int64_t total_cycles() const { return cpu_cycles + stall_cycles; }
};

// Resource bound of one iteration: the smallest T such that the ops can be assigned to the unit
// classes allowed by their masks with at most 2*T ops per class. By Hall's theorem for this
// transportation problem, T = max over class subsets U of ceil(ops restricted to U / (2|U|)).
// `assignment` (optional) receives one optimal per-class op count.
int resource_bound(const std::vector<OpCount>& ops,
                   std::array<int64_t, kUnitClassCount>* assignment = nullptr);
// Sum of latencies along the path (0 for an empty path).
int path_latency(const std::vector<std::string>& path);

LoopCost predict_loop(const LoopDesc& loop, const CostParams& params);
MemCost predict_memory(const std::vector<MemStream>& streams, const CostParams& params);
KernelCost predict_kernel(const KernelDesc& kernel, const CostParams& params);

}  // namespace dm642
