#include "models/core/peripheral.h"

#include "models/core/payload.h"

#include <cstring>
#include <stdexcept>

namespace dm642 {

Peripheral::Peripheral(sc_core::sc_module_name name, uint64_t window_bytes,
                       const ClockDomain& clock, uint32_t read_latency_cycles,
                       uint32_t write_latency_cycles)
    : sc_core::sc_module(name),
      in("in"),
      window_bytes_(window_bytes),
      clock_(clock),
      read_latency_cycles_(read_latency_cycles),
      write_latency_cycles_(write_latency_cycles) {
    in.register_b_transport(this, &Peripheral::transport);
    in.register_transport_dbg(this, &Peripheral::transport_dbg);
}

void Peripheral::add_register(Register& reg) {
    if (static_cast<uint64_t>(reg.offset()) + 4 > window_bytes_ || (reg.offset() & 3u) != 0) {
        throw std::logic_error(std::string(name()) + ": register " + reg.name() +
                               " lies outside the window or is unaligned");
    }
    if (!registers_.emplace(reg.offset(), &reg).second) {
        throw std::logic_error(std::string(name()) + ": register " + reg.name() +
                               " overlaps another register");
    }
}

Register* Peripheral::find_register(uint32_t offset) {
    auto it = registers_.find(offset);
    return it == registers_.end() ? nullptr : it->second;
}

Register* Peripheral::find_register(const std::string& reg_name) {
    for (auto& [offset, reg] : registers_) {
        if (reg->name() == reg_name)
            return reg;
    }
    return nullptr;
}

void Peripheral::reset_registers() {
    for (auto& [offset, reg] : registers_)
        reg->reset();
}

bool Peripheral::window_access(tlm::tlm_generic_payload&, uint64_t, bool) {
    return false;
}

uint32_t Peripheral::access_latency_cycles(bool is_read, uint64_t) const {
    return is_read ? read_latency_cycles_ : write_latency_cycles_;
}

void Peripheral::access(tlm::tlm_generic_payload& tx, bool debug) {
    const uint64_t offset = tx.get_address();
    const unsigned length = tx.get_data_length();
    if (offset >= window_bytes_ || length > window_bytes_ - offset) {
        ++stats_.address_errors;
        tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    if (window_access(tx, offset, debug))
        return;

    if (tx.get_command() != tlm::TLM_READ_COMMAND && tx.get_command() != tlm::TLM_WRITE_COMMAND) {
        ++stats_.command_errors;
        tx.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
        return;
    }
    if (tx.get_byte_enable_ptr() != nullptr) {
        ++stats_.byte_enable_errors;
        tx.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
        return;
    }
    if (length != 4 || tx.get_streaming_width() != 4) {
        ++stats_.burst_errors;
        tx.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
        return;
    }
    Register* reg = (offset & 3u) == 0 ? find_register(static_cast<uint32_t>(offset)) : nullptr;
    if (reg == nullptr) {
        ++stats_.address_errors;
        tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    if (tx.is_read()) {
        if (!reg->readable()) {
            ++stats_.command_errors;
            tx.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
            return;
        }
        // A debug read must not trigger read side effects (clear-on-read and the like).
        const uint32_t value = debug ? reg->value() : reg->bus_read();
        std::memcpy(tx.get_data_ptr(), &value, 4);
        if (!debug)
            ++stats_.reads;
    } else {
        if (!reg->writable()) {
            ++stats_.command_errors;
            tx.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
            return;
        }
        uint32_t value = 0;
        std::memcpy(&value, tx.get_data_ptr(), 4);
        reg->bus_write(value);
        if (!debug)
            ++stats_.writes;
    }
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
}

void Peripheral::transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
    access(tx, false);
    delay += clock_.delay_for(sc_core::sc_time_stamp() + delay,
                              access_latency_cycles(tx.is_read(), tx.get_address()));
}

unsigned int Peripheral::transport_dbg(tlm::tlm_generic_payload& tx) {
    access(tx, true);
    return tx.is_response_ok() ? tx.get_data_length() : 0;
}

tlm::tlm_response_status Peripheral::debug_read32(uint32_t offset, uint32_t& value) {
    tlm::tlm_generic_payload tx;
    prepare_payload(tx, tlm::TLM_READ_COMMAND, offset, &value, 4);
    access(tx, true);
    return tx.get_response_status();
}

tlm::tlm_response_status Peripheral::debug_write32(uint32_t offset, uint32_t value) {
    tlm::tlm_generic_payload tx;
    prepare_payload(tx, tlm::TLM_WRITE_COMMAND, offset, &value, 4);
    access(tx, true);
    return tx.get_response_status();
}

}  // namespace dm642
