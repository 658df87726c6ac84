#include "models/core/bus.h"

#include <algorithm>
#include <stdexcept>

namespace dm642 {

Bus::Bus(sc_core::sc_module_name name) : sc_core::sc_module(name), in("in"), out("out") {
    in.register_b_transport(this, &Bus::b_transport);
    in.register_transport_dbg(this, &Bus::transport_dbg);
    in.register_get_direct_mem_ptr(this, &Bus::get_direct_mem_ptr);
    out.register_invalidate_direct_mem_ptr(this, &Bus::invalidate_direct_mem_ptr);
}

std::vector<size_t>::const_iterator Bus::first_above(uint64_t address) const {
    return std::upper_bound(by_base_.begin(), by_base_.end(), address,
                            [this](uint64_t a, size_t i) { return a < map_[i].base; });
}

void Bus::map(uint64_t base, uint64_t size, unsigned target_index, std::string target_name) {
    for (const Mapping& m : map_) {
        if (base < m.base + m.size && m.base < base + size) {
            throw std::logic_error(std::string(name()) + ": " + target_name + " overlaps " +
                                   m.name);
        }
    }
    map_.push_back({base, size, target_index, std::move(target_name)});
    by_base_.insert(first_above(base), map_.size() - 1);
}

const Bus::Mapping* Bus::decode(uint64_t address) const {
    // Mappings never overlap, so the first match is the only one.
    auto contains = [address](const Mapping& m) {
        return address >= m.base && address - m.base < m.size;
    };
    if (map_.empty())
        return nullptr;
    if (contains(map_[recent_hits_[0]]))
        return &map_[recent_hits_[0]];
    if (contains(map_[recent_hits_[1]])) {
        std::swap(recent_hits_[0], recent_hits_[1]);
        return &map_[recent_hits_[0]];
    }
    // The last mapping whose base is <= address is the only candidate.
    const auto after = first_above(address);
    if (after != by_base_.begin()) {
        const size_t i = *(after - 1);
        const Mapping& m = map_[i];
        if (address - m.base < m.size) {
            recent_hits_ = {i, recent_hits_[0]};
            return &m;
        }
    }
    return nullptr;
}

void Bus::b_transport(int, tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
    const uint64_t address = tx.get_address();
    const Mapping* m = decode(address);
    // A streaming burst (fixed-address FIFO window) only touches its streaming width.
    const unsigned width = tx.get_streaming_width();
    const uint64_t span = width != 0 && width < tx.get_data_length() ? width : tx.get_data_length();
    if (m == nullptr || span > m->size - (address - m->base)) {
        ++decode_errors_;
        tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    tx.set_address(address - m->base);
    out[m->target]->b_transport(tx, delay);
    tx.set_address(address);
}

unsigned int Bus::transport_dbg(int, tlm::tlm_generic_payload& tx) {
    const uint64_t address = tx.get_address();
    const Mapping* m = decode(address);
    if (m == nullptr) {
        tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return 0;
    }
    tx.set_address(address - m->base);
    const unsigned int n = out[m->target]->transport_dbg(tx);
    tx.set_address(address);
    return n;
}

bool Bus::get_direct_mem_ptr(int, tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi) {
    const uint64_t address = tx.get_address();
    const Mapping* m = decode(address);
    if (m == nullptr)
        return false;
    tx.set_address(address - m->base);
    const bool ok = out[m->target]->get_direct_mem_ptr(tx, dmi);
    tx.set_address(address);
    if (ok) {
        dmi.set_start_address(dmi.get_start_address() + m->base);
        dmi.set_end_address(dmi.get_end_address() + m->base);
    }
    return ok;
}

void Bus::invalidate_direct_mem_ptr(int id, sc_dt::uint64 start, sc_dt::uint64 end) {
    for (const Mapping& m : map_) {
        if (static_cast<int>(m.target) == id) {
            for (unsigned i = 0; i < in.size(); ++i) {
                in[i]->invalidate_direct_mem_ptr(m.base + start, m.base + end);
            }
        }
    }
}

}  // namespace dm642
