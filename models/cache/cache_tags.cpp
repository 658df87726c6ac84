#include "models/cache/cache_tags.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace dm642 {

namespace {

bool is_pow2(uint64_t v) {
    return v != 0 && (v & (v - 1)) == 0;
}

// Adds `lines` lines spread evenly over `cycle` sets (q each, r of them one more) and
// returns how many of them sit in sets holding more than `ways` lines.
uint64_t overflow_of_even_spread(uint64_t lines, uint64_t cycle, uint64_t ways) {
    const uint64_t q = lines / cycle;
    const uint64_t r = lines % cycle;
    uint64_t overflow = 0;
    if (q + 1 > ways)
        overflow += r * (q + 1);
    if (q > ways)
        overflow += (cycle - r) * q;
    return overflow;
}

}  // namespace

void CacheGeometry::validate() const {
    if (!is_pow2(line_bytes) || ways == 0 || size_bytes % (ways * line_bytes) != 0 ||
        !is_pow2(sets())) {
        throw std::invalid_argument(
            "cache: size, ways and line size must give a power-of-two "
            "number of sets");
    }
}

CacheGeometry l1d_geometry() {
    return CacheGeometry{16 * 1024, 2, 64, false};
}

CacheGeometry l2_cache_geometry(uint32_t cache_kb) {
    // C64x L2 is write-back with write allocation (assumption, docs/models/cache.md).
    return CacheGeometry{cache_kb * 1024, 4, 128, true};
}

CacheTags::CacheTags(CacheGeometry geometry) : geometry_(geometry) {
    geometry_.validate();
    sets_ = geometry_.sets();
    ways_.assign(static_cast<size_t>(sets_) * geometry_.ways, Way{});
}

CacheAccessResult CacheTags::access(uint64_t address, bool is_write) {
    CacheAccessResult r;
    const uint64_t line = address / geometry_.line_bytes;
    const uint32_t set = static_cast<uint32_t>(line & (sets_ - 1));
    const uint64_t tag = line / sets_;
    Way* base = &ways_[static_cast<size_t>(set) * geometry_.ways];
    ++clock_;
    for (uint32_t w = 0; w < geometry_.ways; ++w) {
        if (base[w].valid && base[w].tag == tag) {
            base[w].last_use = clock_;
            if (is_write) {
                base[w].dirty = true;
                ++stats_.write_hits;
            } else {
                ++stats_.read_hits;
            }
            r.hit = true;
            return r;
        }
    }
    (is_write ? stats_.write_misses : stats_.read_misses)++;
    if (is_write && !geometry_.write_allocate)
        return r;
    // Victim: an invalid way if any, else the least recently used.
    Way* victim = base;
    for (uint32_t w = 0; w < geometry_.ways; ++w) {
        if (!base[w].valid) {
            victim = &base[w];
            break;
        }
        if (base[w].last_use < victim->last_use)
            victim = &base[w];
    }
    if (victim->valid && victim->dirty) {
        r.writeback = true;
        r.victim_line_address = (victim->tag * sets_ + set) * geometry_.line_bytes;
        ++stats_.writebacks;
    }
    victim->valid = true;
    victim->tag = tag;
    victim->dirty = is_write;
    victim->last_use = clock_;
    r.allocated = true;
    return r;
}

uint64_t CacheTags::access_range(uint64_t address, uint64_t bytes, bool is_write) {
    if (bytes == 0)
        return 0;
    uint64_t misses = 0;
    const uint64_t first = address / geometry_.line_bytes;
    const uint64_t last = (address + bytes - 1) / geometry_.line_bytes;
    for (uint64_t l = first; l <= last; ++l) {
        if (!access(l * geometry_.line_bytes, is_write).hit)
            ++misses;
    }
    return misses;
}

bool CacheTags::contains(uint64_t address) const {
    const uint64_t line = address / geometry_.line_bytes;
    const uint32_t set = static_cast<uint32_t>(line & (sets_ - 1));
    const uint64_t tag = line / sets_;
    const Way* base = &ways_[static_cast<size_t>(set) * geometry_.ways];
    for (uint32_t w = 0; w < geometry_.ways; ++w) {
        if (base[w].valid && base[w].tag == tag)
            return true;
    }
    return false;
}

void CacheTags::invalidate_all() {
    std::fill(ways_.begin(), ways_.end(), Way{});
}

LevelMisses estimate_level_misses(const CacheGeometry& g, const StreamPattern& p) {
    g.validate();
    LevelMisses m;
    if (p.count == 0 || p.passes == 0 || p.access_bytes == 0)
        return m;
    const uint64_t line = g.line_bytes;
    const uint64_t sets = g.sets();
    const uint64_t ways = g.ways;
    const uint64_t abs_stride = static_cast<uint64_t>(p.stride < 0 ? -p.stride : p.stride);
    // Lowest address of the sweep; a downward sweep touches the same lines as an upward one.
    const uint64_t lo = p.stride < 0 ? p.base - abs_stride * (p.count - 1) : p.base;
    const bool within_line = (lo % line) + p.access_bytes <= line;

    // Writes that never allocate miss on every line they touch, on every pass.
    if (p.is_write && !g.write_allocate) {
        uint64_t line_accesses = 0;
        if (within_line && abs_stride % line == 0) {
            line_accesses = p.count;
        } else {
            for (uint64_t i = 0; i < p.count; ++i) {
                const uint64_t a = lo + i * abs_stride;
                line_accesses += (a + p.access_bytes - 1) / line - a / line + 1;
            }
        }
        m.lines_per_pass = line_accesses;
        m.misses = line_accesses * p.passes;
        m.overflow_lines = line_accesses;
        return m;
    }

    if (abs_stride <= line) {
        // Dense sweep: every line between the first and the last byte is touched once.
        const uint64_t first = lo / line;
        const uint64_t last = (lo + abs_stride * (p.count - 1) + p.access_bytes - 1) / line;
        m.lines_per_pass = last - first + 1;
        m.overflow_lines = overflow_of_even_spread(m.lines_per_pass, sets, ways);
    } else if (abs_stride % line == 0 && within_line) {
        // One line per access, line index step k: the sets visited repeat with period
        // sets / gcd(k, sets), each receiving an even share.
        const uint64_t k = (abs_stride / line) % sets;
        const uint64_t cycle = k == 0 ? 1 : sets / std::gcd(k, sets);
        m.lines_per_pass = p.count;
        m.overflow_lines = overflow_of_even_spread(p.count, cycle, ways);
    } else {
        // Irregular line steps: count lines per set (one pass, no LRU replay).
        std::vector<uint64_t> per_set(sets, 0);
        uint64_t prev = UINT64_MAX;
        for (uint64_t i = 0; i < p.count; ++i) {
            const uint64_t a = lo + i * abs_stride;
            const uint64_t l_end = (a + p.access_bytes - 1) / line;
            for (uint64_t l = std::max(a / line, prev == UINT64_MAX ? 0 : prev + 1); l <= l_end;
                 ++l) {
                ++per_set[l % sets];
                ++m.lines_per_pass;
                prev = l;
            }
        }
        for (uint64_t c : per_set) {
            if (c > ways)
                m.overflow_lines += c;
        }
    }
    m.misses = m.lines_per_pass + (p.passes - 1) * m.overflow_lines;
    return m;
}

namespace {

// Both levels from one per-level estimator: the L2 sees only what the L1 missed, and on later
// passes only the lines the L1 lost.
template <typename Pattern, typename LevelEstimate>
StreamMissEstimate estimate_two_levels(const CacheGeometry& l1, const CacheGeometry& l2,
                                       const Pattern& pattern, bool l2_cached,
                                       LevelEstimate level_misses) {
    StreamMissEstimate e;
    const LevelMisses m1 = level_misses(l1, pattern);
    e.l1d_misses = m1.misses;
    e.lines_per_pass_l1 = m1.lines_per_pass;
    e.l1_fits = m1.overflow_lines == 0;
    if (!l2_cached || l2.size_bytes == 0 || m1.misses == 0) {
        e.l2_fits = true;
        return e;
    }
    const LevelMisses m2 = level_misses(l2, pattern);
    e.lines_per_pass_l2 = m2.lines_per_pass;
    e.l2_fits = m2.overflow_lines == 0;
    const uint64_t later_passes = pattern.passes > 0 ? pattern.passes - 1 : 0;
    e.l2_misses = m2.lines_per_pass + (e.l1_fits ? 0 : later_passes * m2.overflow_lines);
    return e;
}

}  // namespace

StreamMissEstimate estimate_stream_misses(const CacheGeometry& l1, const CacheGeometry& l2,
                                          const StreamPattern& pattern, bool l2_cached) {
    return estimate_two_levels(l1, l2, pattern, l2_cached, estimate_level_misses);
}

LevelMisses estimate_block_level_misses(const CacheGeometry& g, const BlockPattern& p) {
    g.validate();
    LevelMisses m;
    if (p.rows == 0 || p.row_bytes == 0 || p.passes == 0 || p.access_bytes == 0)
        return m;
    const uint64_t line = g.line_bytes;
    if (p.is_write && !g.write_allocate) {
        // Every write access misses: one line per access (access_bytes divides the line).
        const uint64_t per_pass = p.rows * ((p.row_bytes + p.access_bytes - 1) / p.access_bytes);
        m.lines_per_pass = per_pass;
        m.overflow_lines = per_pass;
        m.misses = per_pass * p.passes;
        return m;
    }
    // Rows are visited in address order, so a line shared by two rows is touched once per
    // pass only if the rows are adjacent in the line sequence: dedupe against the last line.
    std::vector<uint64_t> per_set(g.sets(), 0);
    uint64_t prev = 0;
    bool have_prev = false;
    for (uint64_t r = 0; r < p.rows; ++r) {
        const uint64_t start = p.base + r * p.pitch;
        uint64_t first = start / line;
        const uint64_t last = (start + p.row_bytes - 1) / line;
        if (have_prev && first <= prev)
            first = prev + 1;
        for (uint64_t l = first; l <= last; ++l)
            ++per_set[l % per_set.size()];
        if (last >= first)
            m.lines_per_pass += last - first + 1;
        if (!have_prev || last > prev)
            prev = last;
        have_prev = true;
    }
    for (uint64_t c : per_set) {
        if (c > g.ways)
            m.overflow_lines += c;
    }
    m.misses = m.lines_per_pass + (p.passes - 1) * m.overflow_lines;
    return m;
}

StreamMissEstimate estimate_block_misses(const CacheGeometry& l1, const CacheGeometry& l2,
                                         const BlockPattern& pattern, bool l2_cached) {
    return estimate_two_levels(l1, l2, pattern, l2_cached, estimate_block_level_misses);
}

double stream_stall_cycles(const StreamMissEstimate& e, const MissPenalties& p) {
    return static_cast<double>(e.l1d_misses) * p.l1d_miss_cycles +
           static_cast<double>(e.l2_misses) * p.l2_miss_cycles;
}

}  // namespace dm642
