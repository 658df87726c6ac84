// A 32-bit register access for direct-call unit tests (no sc_start): the payload, its data
// word and the delay the target annotates.
#pragma once

#include <systemc>
#include <tlm>

#include "models/core/payload.h"

namespace dm642::testing {

struct RegisterAccess {
    tlm::tlm_generic_payload tx;
    uint32_t data = 0;
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    RegisterAccess(tlm::tlm_command command, uint64_t address, unsigned length = 4) {
        prepare_payload(tx, command, address, &data, length);
    }
};

}  // namespace dm642::testing
