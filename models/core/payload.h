// One way to fill a generic payload, so every initiator (models, debug ports, tests) sets the
// same fields and starts from TLM_INCOMPLETE_RESPONSE as the TLM-2.0 base protocol requires.
#pragma once

#include <tlm>

#include <cstdint>

namespace dm642 {

inline void prepare_payload(tlm::tlm_generic_payload& tx, tlm::tlm_command command,
                            uint64_t address, void* data, unsigned length) {
    tx.set_command(command);
    tx.set_address(address);
    tx.set_data_ptr(static_cast<unsigned char*>(data));
    tx.set_data_length(length);
    tx.set_streaming_width(length);
    tx.set_byte_enable_ptr(nullptr);
    tx.set_dmi_allowed(false);
    tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
}

}  // namespace dm642
