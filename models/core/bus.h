// Address decoder between initiators (C64x, EDMA, traffic) and targets. Targets see offsets
// from their base; unmapped addresses get TLM_ADDRESS_ERROR_RESPONSE. Decoding is free in
// time: bus contention is modelled where it happens (the EMIF arbiter), not here.
#pragma once

#include <tlm_utils/multi_passthrough_initiator_socket.h>
#include <tlm_utils/multi_passthrough_target_socket.h>
#include <systemc>
#include <tlm>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dm642 {

class Bus : public sc_core::sc_module {
public:
    tlm_utils::multi_passthrough_target_socket<Bus> in;
    tlm_utils::multi_passthrough_initiator_socket<Bus> out;

    explicit Bus(sc_core::sc_module_name name);

    // Maps [base, base + size) to the target bound to out[target_index]. Throws std::logic_error
    // on an overlap.
    void map(uint64_t base, uint64_t size, unsigned target_index, std::string target_name);

    struct Mapping {
        uint64_t base;
        uint64_t size;
        unsigned target;
        std::string name;
    };
    const std::vector<Mapping>& mappings() const { return map_; }
    // nullptr when the address is unmapped.
    const Mapping* decode(uint64_t address) const;

    uint64_t decode_errors() const { return decode_errors_; }

private:
    void b_transport(int id, tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);
    unsigned int transport_dbg(int id, tlm::tlm_generic_payload& tx);
    bool get_direct_mem_ptr(int id, tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi);
    void invalidate_direct_mem_ptr(int id, sc_dt::uint64 start, sc_dt::uint64 end);

    std::vector<Mapping> map_;  // in the order mapped
    // Indices into map_ by ascending base, for a binary search when neither recent hit
    // matches.
    std::vector<size_t> by_base_;
    // The first entry of by_base_ whose mapping starts above `address`.
    std::vector<size_t>::const_iterator first_above(uint64_t address) const;
    // The two mappings hit last, most recent first: line fills and CPU accesses come in runs
    // to one target, and the EDMA alternates between a video-port FIFO and SDRAM, so nearly
    // every decode ends at one of these (with one entry, half the EDMA's searched).
    mutable std::array<size_t, 2> recent_hits_{0, 0};
    uint64_t decode_errors_ = 0;
};

}  // namespace dm642
