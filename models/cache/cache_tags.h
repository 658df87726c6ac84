// Set-associative LRU tag model (no data) for L1D and the L2 cache, plus a closed-form miss
// estimate for streaming access patterns that the C64x cost model calls instead of replaying
// every access. Plain C++, no SystemC.
#pragma once

#include <cstdint>
#include <vector>

namespace dm642 {

struct CacheGeometry {
    uint32_t size_bytes = 16 * 1024;
    uint32_t ways = 2;
    uint32_t line_bytes = 64;
    bool write_allocate = false;  // L1D: read-allocate only (dm642-facts.md 2, S5)

    uint32_t sets() const { return size_bytes / (ways * line_bytes); }
    // Throws std::invalid_argument unless sizes are powers of two and sets() >= 1.
    void validate() const;
};

// dm642-facts.md 2: L1D 16 KiB 2-way 64 B read-allocate (S5); L2 4-way 128 B (S6).
CacheGeometry l1d_geometry();
// cache_kb of 0 gives a geometry with size 0 (no L2 cache: every access bypasses it).
CacheGeometry l2_cache_geometry(uint32_t cache_kb);

struct CacheAccessResult {
    bool hit = false;
    bool allocated = false;  // a line was filled (miss with allocation)
    bool writeback = false;  // the victim was dirty
    uint64_t victim_line_address = 0;
};

struct CacheStats {
    uint64_t read_hits = 0, read_misses = 0;
    uint64_t write_hits = 0, write_misses = 0;
    uint64_t writebacks = 0;
    uint64_t misses() const { return read_misses + write_misses; }
    uint64_t accesses() const { return read_hits + read_misses + write_hits + write_misses; }
};

class CacheTags {
public:
    explicit CacheTags(CacheGeometry geometry);

    const CacheGeometry& geometry() const { return geometry_; }
    const CacheStats& stats() const { return stats_; }

    // One access that lies within one line. Hits update LRU; write hits mark the line dirty.
    CacheAccessResult access(uint64_t address, bool is_write);
    // An access of `bytes` at `address`, split per line; returns the number of misses.
    uint64_t access_range(uint64_t address, uint64_t bytes, bool is_write);

    bool contains(uint64_t address) const;
    // Invalidate everything (no write-back accounting), e.g. after an L2 mode change.
    void invalidate_all();
    void reset_stats() { stats_ = {}; }

private:
    struct Way {
        uint64_t tag = 0;
        uint64_t last_use = 0;
        bool valid = false;
        bool dirty = false;
    };

    CacheGeometry geometry_;
    uint32_t sets_;
    std::vector<Way> ways_;  // sets_ x geometry_.ways
    uint64_t clock_ = 0;
    CacheStats stats_;
};

// A streaming pattern: `passes` sweeps over the same addresses; each sweep makes
// `count` accesses of `access_bytes` at base, base + stride, base + 2 stride, ...
struct StreamPattern {
    uint64_t base = 0;
    uint64_t count = 0;
    int64_t stride = 1;  // bytes between accesses; 0 repeats one address; < 0 goes down
    uint32_t access_bytes = 1;
    uint32_t passes = 1;
    bool is_write = false;
};

struct StreamMissEstimate {
    uint64_t l1d_misses = 0;
    uint64_t l2_misses = 0;          // 0 when the addresses are in L2 SRAM (l2_cached false)
    uint64_t lines_per_pass_l1 = 0;  // distinct L1 lines one pass touches
    uint64_t lines_per_pass_l2 = 0;
    bool l1_fits = false;  // later passes hit in L1
    bool l2_fits = false;
};

// Misses of `pattern` in a cold cache of geometry `g` under LRU. Exact when every set sees
// its lines in the same cyclic order each pass (true for constant-stride sweeps): a set
// holding <= ways of the pattern's lines misses only on the first pass, a set holding more
// misses on every access to them on every pass. Writes to a no-write-allocate cache miss on
// every access to a line not brought in by a read.
struct LevelMisses {
    uint64_t misses = 0;
    uint64_t lines_per_pass = 0;
    uint64_t overflow_lines = 0;  // lines in sets that hold more than `ways` of them
};
LevelMisses estimate_level_misses(const CacheGeometry& g, const StreamPattern& pattern);

// L1D misses and the L2 misses they cause. `l2_cached` false: the addresses are L2 SRAM (or
// non-cacheable), so l2_misses is 0. The L2 sees only L1 misses: if L1 holds the footprint,
// the L2 misses only on the first pass.
StreamMissEstimate estimate_stream_misses(const CacheGeometry& l1, const CacheGeometry& l2,
                                          const StreamPattern& pattern, bool l2_cached);

// A 2-D block: `rows` rows of `row_bytes` each, `pitch` bytes apart (an image band or a
// window swept over a frame), read or written in `access_bytes` units, `passes` times.
// access_bytes must divide the line size and the rows must be access_bytes aligned.
struct BlockPattern {
    uint64_t base = 0;
    uint64_t row_bytes = 0;
    uint64_t rows = 0;
    uint64_t pitch = 0;
    uint32_t access_bytes = 1;
    uint32_t passes = 1;
    bool is_write = false;
};
LevelMisses estimate_block_level_misses(const CacheGeometry& g, const BlockPattern& pattern);
StreamMissEstimate estimate_block_misses(const CacheGeometry& l1, const CacheGeometry& l2,
                                         const BlockPattern& pattern, bool l2_cached);

// Stall cycles of a stream from its misses: every L1D miss pays the L2 access
// (l1d.miss_cycles); every L2 miss pays in addition its line fill (l2.miss_overhead_cycles +
// the EMIF time of a 128-byte line, in CPU cycles). miss_penalties_from(Config) in
// l2_controller.h fills these from the platform parameters.
struct MissPenalties {
    double l1d_miss_cycles = 6;
    double l2_miss_cycles = 0;
};
double stream_stall_cycles(const StreamMissEstimate& estimate, const MissPenalties& penalties);

}  // namespace dm642
