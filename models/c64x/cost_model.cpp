// C64x cycle cost model: see cost_model.h and docs/models/c64x.md for the formulas and sources.
#include "models/c64x/cost_model.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <stdexcept>

namespace dm642 {

namespace {

constexpr uint8_t kLSD = kUnitL | kUnitS | kUnitD;
constexpr uint8_t kLS = kUnitL | kUnitS;

// Keys into the source list of docs/models/c64x.md (dm642-facts.md source keys).
const char* const kSrcLoad = "dm642-facts.md 1: loads 4 delay slots (S7, S9); .D (S8)";
const char* const kSrcStore = "dm642-facts.md 1: stores on .D (S8); no result, latency 1";
const char* const kSrcAlu = "C6000 ALU op on .L/.S/.D, single cycle (S8 mapping; S7 cycles=1)";
const char* const kSrcPacked = "dm642-facts.md 1 'Units of packed ops' (S8), single cycle (S7)";
const char* const kSrcSubabs = "dm642-facts.md 1: SUBABS4 .L, 1 cycle (S8, S9)";
const char* const kSrcDotpu4 = "dm642-facts.md 1: DOTPU4 .M, latency 4 (S9)";
const char* const kSrcMpy4 = "dm642-facts.md 1: 4-cycle .M ops MPYU4/MPY2/DOTP2 (S7)";
const char* const kSrcMpy2 = "dm642-facts.md 1: 16x16 multiply latency 2 (S7)";
const char* const kSrcMpy2Class = ".M (S8), latency 2 like AVGU4/ROTL (S7 mpy2 type); assumption";
const char* const kSrcBranch = "dm642-facts.md 1: branch 5 delay slots, .S (S7, S8)";
const char* const kSrcAddA = ".D address arithmetic a + (b << k) (S8 ADDAH/ADDAD_d1), 1 cycle";
const char* const kSrcIsa =
    "C6000 ISA convention (unit from S8 mapping family), 1 cycle; assumption";

std::vector<InstrClass> build_table() {
    std::vector<InstrClass> t;
    auto add = [&](const char* name, uint8_t units, int latency, const char* source) {
        t.push_back({name, units, latency, source});
    };
    for (const char* n : {"LDB", "LDBU", "LDH", "LDHU", "LDW", "LDNW", "LDDW", "LDNDW"})
        add(n, kUnitD, 5, kSrcLoad);
    for (const char* n : {"STB", "STH", "STW", "STNW", "STDW", "STNDW"})
        add(n, kUnitD, 1, kSrcStore);
    for (const char* n : {"ADD", "SUB", "AND", "OR", "XOR", "MV"})
        add(n, kLSD, 1, kSrcAlu);
    add("MVK", kLSD, 1, kSrcAlu);
    add("ADD2", kLSD, 1, kSrcPacked);
    add("SUB2", kLSD, 1, kSrcPacked);
    for (const char* n : {"ADD4", "SUB4", "MAXU4", "MINU4", "MAX2", "MIN2", "PACKL4", "PACKH4"})
        add(n, kUnitL, 1, kSrcPacked);
    add("SUBABS4", kUnitL, 1, kSrcSubabs);
    for (const char* n : {"UNPKHU4", "UNPKLU4", "SHLMB", "SHRMB"})
        add(n, kLS, 1, kSrcPacked);
    for (const char* n : {"CMPGT2", "CMPEQ2", "CMPGTU4", "CMPEQ4", "SPACKU4", "SADDU4", "SADD2"})
        add(n, kUnitS, 1, kSrcPacked);
    for (const char* n : {"PACK2", "PACKH2", "PACKLH2"})
        add(n, kLS, 1, kSrcIsa);
    for (const char* n : {"SHL", "SHR", "SHRU", "EXT", "EXTU", "SHRU2", "SHR2"})
        add(n, kUnitS, 1, kSrcIsa);
    for (const char* n : {"ABS", "CMPGT", "CMPGTU", "CMPLT", "CMPLTU", "CMPEQ", "SUBC", "LMBD"})
        add(n, kUnitL, 1, kSrcIsa);
    for (const char* n : {"ADDAB", "ADDAH", "ADDAW", "ADDAD"})
        add(n, kUnitD, 1, kSrcAddA);
    // 40-bit (long) arithmetic is an .L-only form of ADD/SUB on the C6000.
    add("ADD40", kUnitL, 1, kSrcIsa);
    add("SHR40", kUnitS, 1, kSrcIsa);
    for (const char* n :
         {"MPY", "MPYU", "MPYSU", "MPYH", "MPYHU", "MPYHL", "MPYLH", "MPYHLU", "MPYLHU"})
        add(n, kUnitM, 2, kSrcMpy2);
    add("DOTPU4", kUnitM, 4, kSrcDotpu4);
    for (const char* n : {"MPYU4", "MPYUS4", "MPY2", "DOTP2", "DOTPSU4", "SMPY2"})
        add(n, kUnitM, 4, kSrcMpy4);
    add("AVGU4", kUnitM, 2, "dm642-facts.md 1: AVGU4 .M latency 2 (S7)");
    for (const char* n : {"XPND2", "XPND4", "BITC4", "SHFL", "DEAL", "ROTL"})
        add(n, kUnitM, 2, kSrcMpy2Class);
    add("B", kUnitS, 6, kSrcBranch);
    add("BDEC", kUnitS, 6, kSrcBranch);
    add("BPOS", kUnitS, 6, kSrcBranch);
    return t;
}

const std::map<std::string, size_t>& table_index() {
    static const std::map<std::string, size_t> index = [] {
        std::map<std::string, size_t> m;
        const auto& t = instruction_table();
        for (size_t i = 0; i < t.size(); ++i)
            m[t[i].name] = i;
        return m;
    }();
    return index;
}

int64_t ceil_div(int64_t a, int64_t b) {
    return b <= 0 ? 0 : (a + b - 1) / b;
}

int popcount4(unsigned mask) {
    int n = 0;
    for (int i = 0; i < kUnitClassCount; ++i)
        n += (mask >> i) & 1u;
    return n;
}

// Ops per distinct unit mask (an iteration has at most 15 distinct masks).
std::map<uint8_t, int64_t> group_by_mask(const std::vector<OpCount>& ops) {
    std::map<uint8_t, int64_t> groups;
    for (const OpCount& op : ops) {
        if (op.count < 0)
            throw std::invalid_argument("negative op count for " + op.name);
        if (op.count > 0)
            groups[instr(op.name).units] += op.count;
    }
    return groups;
}

// Max flow from mask groups to unit classes of capacity `cap` each; fills per-class loads.
// The graph is tiny (source, <= 15 groups, 4 classes, sink), so Edmonds-Karp on a matrix.
void assign(const std::map<uint8_t, int64_t>& groups, int64_t cap,
            std::array<int64_t, kUnitClassCount>& load) {
    const int n = static_cast<int>(groups.size());
    const int source = 0, first_class = n + 1, sink = n + 1 + kUnitClassCount;
    const int nodes = sink + 1;
    std::vector<std::vector<int64_t>> residual(nodes, std::vector<int64_t>(nodes, 0));
    int g = 1;
    for (const auto& [mask, count] : groups) {
        residual[source][g] = count;
        for (int c = 0; c < kUnitClassCount; ++c)
            if (mask & (1u << c))
                residual[g][first_class + c] = count;
        ++g;
    }
    for (int c = 0; c < kUnitClassCount; ++c)
        residual[first_class + c][sink] = cap;
    for (;;) {
        std::vector<int> prev(nodes, -1);
        prev[source] = source;
        std::vector<int> queue{source};
        for (size_t q = 0; q < queue.size() && prev[sink] < 0; ++q) {
            const int u = queue[q];
            for (int v = 0; v < nodes; ++v) {
                if (prev[v] < 0 && residual[u][v] > 0) {
                    prev[v] = u;
                    queue.push_back(v);
                }
            }
        }
        if (prev[sink] < 0)
            break;
        int64_t push = INT64_MAX;
        for (int v = sink; v != source; v = prev[v])
            push = std::min(push, residual[prev[v]][v]);
        for (int v = sink; v != source; v = prev[v]) {
            residual[prev[v]][v] -= push;
            residual[v][prev[v]] += push;
        }
    }
    for (int c = 0; c < kUnitClassCount; ++c)
        load[c] = residual[sink][first_class + c];
}

}  // namespace

const char* unit_class_name(int index) {
    static const char* const names[kUnitClassCount] = {"L", "S", "M", "D"};
    return (index >= 0 && index < kUnitClassCount) ? names[index] : "?";
}

const std::vector<InstrClass>& instruction_table() {
    static const std::vector<InstrClass> table = build_table();
    return table;
}

const InstrClass& instr(const std::string& name) {
    const auto& index = table_index();
    auto it = index.find(name);
    if (it == index.end())
        throw std::invalid_argument("unknown C64x instruction '" + name + "'");
    return instruction_table()[it->second];
}

int64_t emif_line_fill_cpu_cycles(const EmifTiming& timing, int line_bytes) {
    if (timing.emif_mhz <= 0 || timing.cpu_mhz <= 0 || timing.width_bits <= 0)
        throw std::invalid_argument("EMIF timing needs positive clocks and width");
    const int64_t bytes_per_beat = std::max(1, timing.width_bits / 8);
    const int64_t eclk = timing.trcd + timing.cas_latency + ceil_div(line_bytes, bytes_per_beat);
    return static_cast<int64_t>(std::ceil(eclk * timing.cpu_mhz / timing.emif_mhz - 1e-9));
}

int64_t CostParams::effective_l2_miss_cycles() const {
    return l2_miss_cycles > 0
               ? l2_miss_cycles
               : emif_line_fill_cpu_cycles(emif, l2_line_bytes) + l2_miss_overhead_cycles;
}

int resource_bound(const std::vector<OpCount>& ops,
                   std::array<int64_t, kUnitClassCount>* assignment) {
    const auto groups = group_by_mask(ops);
    int64_t bound = 0;
    for (unsigned subset = 1; subset < (1u << kUnitClassCount); ++subset) {
        int64_t inside = 0;
        for (const auto& [mask, count] : groups)
            if ((mask & ~subset) == 0)
                inside += count;
        bound = std::max(bound, ceil_div(inside, int64_t{kUnitsPerClass} * popcount4(subset)));
    }
    if (assignment)
        assign(groups, bound * kUnitsPerClass, *assignment);
    return static_cast<int>(bound);
}

int path_latency(const std::vector<std::string>& path) {
    int sum = 0;
    for (const auto& name : path)
        sum += instr(name).latency;
    return sum;
}

LoopCost predict_loop(const LoopDesc& loop, const CostParams& params) {
    if (loop.trips < 0 || loop.outer_trips < 0)
        throw std::invalid_argument("negative trip count in loop " + loop.name);
    if (loop.recurrence_distance < 1)
        throw std::invalid_argument("recurrence distance < 1 in loop " + loop.name);
    LoopCost c;
    c.name = loop.name;
    c.trips = loop.trips;
    c.outer_trips = loop.outer_trips;
    c.resource_ii = resource_bound(loop.body, &c.unit_ops);
    c.recurrence_ii = static_cast<int>(ceil_div(loop.recurrence_latency, loop.recurrence_distance));
    c.ii = std::max({c.resource_ii, c.recurrence_ii, 1});
    c.schedule_length = std::max(path_latency(loop.path), params.branch_latency);
    c.stages = static_cast<int>(ceil_div(c.schedule_length, c.ii));
    const int outer_work = std::max(resource_bound(loop.outer_ops), path_latency(loop.outer_path));
    const bool outer_branch = loop.outer_trips > 1 && !loop.shares_outer;
    c.outer_overhead = outer_branch ? std::max(params.branch_latency, outer_work) : outer_work;
    const int64_t inner =
        loop.trips > 0 ? loop.trips * c.ii + int64_t{c.stages - 1} * c.ii : int64_t{0};
    c.cycles = loop.outer_trips * (inner + c.outer_overhead);
    return c;
}

MemCost predict_memory(const std::vector<MemStream>& streams, const CostParams& params) {
    MemCost m;
    const int64_t l2_miss = params.effective_l2_miss_cycles();
    const bool l2_cache = params.l2_cache_bytes > 0;
    // Without an L2 cache, external lines are filled straight into L1D (64-byte fills).
    EmifTiming direct = params.emif;
    const int64_t l1_fill_external =
        emif_line_fill_cpu_cycles(direct, params.l1d_line_bytes) + params.l2_miss_overhead_cycles;
    for (const MemStream& s : streams) {
        if (s.bytes < 0 || s.passes < 0)
            throw std::invalid_argument("negative stream " + s.name);
        if (s.bytes == 0 || s.passes == 0)
            continue;
        // A stream that fits the cache is missed on its first pass only.
        const int64_t l1_lines = ceil_div(s.bytes, params.l1d_line_bytes);
        const int64_t l1_misses =
            s.write ? 0 : l1_lines * (s.bytes <= params.l1d_bytes ? 1 : s.passes);
        m.l1d_misses += l1_misses;
        if (s.where != MemLocation::kExternal) {
            m.l1d_stall_cycles += l1_misses * params.l1d_miss_cycles;
            continue;
        }
        if (l2_cache) {
            const int64_t l2_lines = ceil_div(s.bytes, params.l2_line_bytes);
            const int64_t l2_misses = l2_lines * (s.bytes <= params.l2_cache_bytes ? 1 : s.passes);
            m.l1d_stall_cycles += l1_misses * params.l1d_miss_cycles;
            m.l2_misses += l2_misses;
            m.l2_stall_cycles += l2_misses * l2_miss;
        } else if (!s.write) {
            m.l2_misses += l1_misses;
            m.l2_stall_cycles += l1_misses * l1_fill_external;
        }
    }
    return m;
}

KernelCost predict_kernel(const KernelDesc& kernel, const CostParams& params) {
    KernelCost k;
    k.name = kernel.name;
    k.call_cycles = kernel.c_callable ? params.call_overhead_cycles : 0;
    const int setup_issue = resource_bound(kernel.setup_ops);
    k.setup_cycles = (setup_issue > 0 ? setup_issue - 1 : 0) + path_latency(kernel.setup_path);
    k.finish_cycles = path_latency(kernel.finish_path);
    k.cpu_cycles = k.call_cycles + k.setup_cycles + k.finish_cycles;
    for (const LoopDesc& loop : kernel.loops) {
        k.loops.push_back(predict_loop(loop, params));
        k.cpu_cycles += k.loops.back().cycles;
    }
    k.mem = predict_memory(kernel.streams, params);
    k.stall_cycles = k.mem.stall_cycles();
    return k;
}

}  // namespace dm642
