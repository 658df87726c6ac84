#include "models/cache/l2_controller.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "models/core/params.h"
#include "models/sdram/sdram.h"

namespace dm642 {

void L2Config::validate() const {
    if (cache_kb != 0 && cache_kb != 32 && cache_kb != 64 && cache_kb != 128 && cache_kb != 256) {
        throw std::invalid_argument("l2.cache_kb must be 0, 32, 64, 128 or 256");
    }
}

L2Config L2Config::from(const Config& config) {
    L2Config c;
    c.cache_kb = static_cast<uint32_t>(config.get_int("l2.cache_kb"));
    c.cpu_clock_mhz = config.get_double("cpu.clock_mhz");
    c.hit_cycles = static_cast<uint32_t>(config.get_int("l1d.miss_cycles"));
    c.miss_overhead_cycles = static_cast<uint32_t>(config.get_int("l2.miss_overhead_cycles"));
    c.sdram_cacheable = config.get_bool("l2.sdram_cacheable");
    c.validate();
    return c;
}

MissPenalties miss_penalties_from(const Config& config) {
    MissPenalties p;
    p.l1d_miss_cycles = static_cast<double>(config.get_int("l1d.miss_cycles"));
    const SdramGeometry g = sdram_geometry_from(config);
    const SdramTiming t = sdram_timing_from(config);
    const uint32_t line = l2_cache_geometry(64).line_bytes;
    const uint64_t span = 1u << 20;
    const double eclk_per_line = sequential_transfer_cycles(g, t, span, line, true) / (span / line);
    const double cpu_per_eclk =
        config.get_double("cpu.clock_mhz") / config.get_double("emif.clock_mhz");
    p.l2_miss_cycles = static_cast<double>(config.get_int("l2.miss_overhead_cycles")) +
                       eclk_per_line * cpu_per_eclk;
    return p;
}

// ---------------------------------------------------------------------------- registers

uint32_t L2Registers::l2mode_of(uint32_t cache_kb) {
    // CSL CACHE_L2Mode for CHIP_DM642 (dm642-facts.md 2, S6).
    switch (cache_kb) {
        case 0:
            return 0;
        case 32:
            return 1;
        case 64:
            return 2;
        case 128:
            return 3;
        default:
            return 7;
    }
}

L2Registers::L2Registers(sc_core::sc_module_name name, const ClockDomain& cpu, uint32_t cache_kb,
                         bool sdram_cacheable)
    : Peripheral(name, kCacheRegisterWindow, cpu),
      // L2MODE (bits 2..0) is fixed by the platform parameter; writes leave it alone.
      ccfg("CCFG", 0x0000, l2mode_of(cache_kb), Access::kReadWrite, ~field_mask(0, 3)) {
    add_register(ccfg);
    for (uint32_t i = kFirstEmifaMar; i <= kLastEmifaMar; ++i) {
        // MAR128..143 cover CE0 (0x80000000..0x8FFFFFFF), where the SDRAM lives.
        const bool ce0 = i < kFirstEmifaMar + 16;
        mar.push_back(std::make_unique<Register>("MAR" + std::to_string(i), 0x8000 + 4 * i,
                                                 ce0 && sdram_cacheable ? 1u : 0u,
                                                 Access::kReadWrite, 1u));
        add_register(*mar.back());
    }
}

// ---------------------------------------------------------------------------- controller

L2Controller::L2Controller(sc_core::sc_module_name name, const L2Config& config)
    : sc_core::sc_module(name),
      in("in"),
      ext("ext"),
      config_(config),
      cpu_(std::string(this->name()) + ".cpu", mhz_to_hz(config.cpu_clock_mhz)),
      sram_("sram", std::max<uint64_t>(config.sram_bytes(), 1), cpu_,
            MemoryTiming{config.hit_cycles, config.hit_cycles, 0}),
      sram_link_("sram_link"),
      regs_("regs", cpu_, config.cache_kb, config.sdram_cacheable) {
    config_.validate();
    sram_link_.bind(sram_.in);
    if (config_.cache_kb > 0) {
        cache_ = std::make_unique<CacheTags>(l2_cache_geometry(config_.cache_kb));
        line_buffer_.assign(cache_->geometry().line_bytes, 0);
    }
    in.register_b_transport(this, &L2Controller::transport);
    in.register_transport_dbg(this, &L2Controller::transport_dbg);
    in.register_get_direct_mem_ptr(this, &L2Controller::get_direct_mem_ptr);
}

bool L2Controller::cacheable(uint64_t address) const {
    const uint64_t index = address / kMarBytes;
    if (index < kFirstEmifaMar || index > kLastEmifaMar)
        return false;
    return (regs_.mar[index - kFirstEmifaMar]->value() & 1u) != 0;
}

bool L2Controller::external(uint64_t address, uint32_t bytes, bool is_write, MasterKind kind,
                            sc_core::sc_time& delay) {
    tlm::tlm_generic_payload tx;
    MasterIdExtension id;
    id.kind = kind;
    id.priority = config_.fill_priority;
    tx.set_command(is_write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
    tx.set_address(address);
    // Timing only: a write-back must not overwrite the home copy (the data already lives
    // there), so it moves the line buffer with byte enables off.
    std::vector<uint8_t> disabled;
    if (is_write) {
        disabled.assign(bytes, TLM_BYTE_DISABLED);
        tx.set_byte_enable_ptr(disabled.data());
        tx.set_byte_enable_length(bytes);
    }
    tx.set_data_ptr(line_buffer_.data());
    tx.set_data_length(bytes);
    tx.set_streaming_width(bytes);
    tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    tx.set_extension(&id);
    ext->b_transport(tx, delay);
    tx.clear_extension(&id);
    return tx.is_response_ok();
}

void L2Controller::cached_access(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
    const uint64_t address = tx.get_address();
    const uint64_t length = tx.get_data_length();
    const bool is_write = tx.is_write();
    // Functional part first: if the home memory rejects the access, no time is charged.
    tlm::tlm_generic_payload copy;
    copy.deep_copy_from(tx);
    copy.set_data_ptr(tx.get_data_ptr());
    copy.set_byte_enable_ptr(tx.get_byte_enable_ptr());
    copy.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    ext->transport_dbg(copy);
    if (!copy.is_response_ok()) {
        ++stats_.errors;
        tx.set_response_status(copy.get_response_status());
        return;
    }
    const uint32_t line = cache_->geometry().line_bytes;
    const uint64_t first = address / line;
    const uint64_t last = (address + std::max<uint64_t>(length, 1) - 1) / line;
    delay += cpu_.delay_for(sc_core::sc_time_stamp() + delay, config_.hit_cycles);
    for (uint64_t l = first; l <= last; ++l) {
        const CacheAccessResult r = cache_->access(l * line, is_write);
        if (r.hit) {
            ++stats_.cache_hits;
            continue;
        }
        ++stats_.cache_misses;
        const sc_core::sc_time before = delay;
        delay += cpu_.delay_for(sc_core::sc_time_stamp() + delay, config_.miss_overhead_cycles);
        bool ok = true;
        if (r.writeback) {
            ++stats_.writebacks;
            ok = external(r.victim_line_address, line, true, MasterKind::kL2Cache, delay);
        }
        ok = ok && external(l * line, line, false, MasterKind::kL2Cache, delay);
        stats_.miss_wait_ps += to_ps(delay) - to_ps(before);
        if (!ok) {
            ++stats_.errors;
            tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
            return;
        }
    }
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
}

void L2Controller::transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
    const uint64_t address = tx.get_address();
    const uint64_t length = tx.get_data_length();
    if (address < kL2TotalBytes) {
        if (address >= config_.sram_bytes() || length > config_.sram_bytes() - address) {
            // The cache part of L2 is not addressable memory.
            ++stats_.errors;
            tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
            return;
        }
        ++stats_.sram_accesses;
        sram_.transport(tx, delay);
        if (!tx.is_response_ok())
            ++stats_.errors;
        return;
    }
    if (cache_ && cacheable(address) && tx.get_command() != tlm::TLM_IGNORE_COMMAND) {
        cached_access(tx, delay);
        return;
    }
    ++stats_.uncached_accesses;
    MasterIdExtension* ext_id = nullptr;
    tx.get_extension(ext_id);
    MasterIdExtension cpu_id;
    if (ext_id == nullptr)
        tx.set_extension(&cpu_id);
    ext->b_transport(tx, delay);
    if (ext_id == nullptr)
        tx.clear_extension(&cpu_id);
    if (!tx.is_response_ok())
        ++stats_.errors;
}

unsigned int L2Controller::transport_dbg(tlm::tlm_generic_payload& tx) {
    const uint64_t address = tx.get_address();
    if (address < kL2TotalBytes) {
        if (address >= config_.sram_bytes()) {
            tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
            return 0;
        }
        return sram_.transport_dbg(tx);
    }
    return ext->transport_dbg(tx);
}

bool L2Controller::get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi) {
    // Only the SRAM is direct memory; external memory behind the cache must be timed.
    if (tx.get_address() >= config_.sram_bytes())
        return false;
    return sram_.get_direct_mem_ptr(tx, dmi);
}

}  // namespace dm642
