#include "models/core/memory.h"

#include <cstring>
#include <new>
#include <stdexcept>

namespace dm642 {

Memory::Memory(sc_core::sc_module_name name, uint64_t size_bytes, const ClockDomain& clock,
               MemoryTiming timing)
    : sc_core::sc_module(name), in("in"), clock_(clock), timing_(timing) {
    if (size_bytes == 0) {
        throw std::invalid_argument(std::string(this->name()) + ": size must be positive");
    }
    storage_ = std::unique_ptr<uint8_t[], FreeBytes>(
        static_cast<uint8_t*>(allocate_zeroed_pages(size_bytes)), FreeBytes{size_bytes});
    size_ = size_bytes;
    in.register_b_transport(this, &Memory::transport);
    in.register_transport_dbg(this, &Memory::transport_dbg);
    in.register_get_direct_mem_ptr(this, &Memory::get_direct_mem_ptr);
}

uint64_t Memory::access_cycles(bool is_read, uint64_t bytes) const {
    const uint64_t latency = is_read ? timing_.read_latency_cycles : timing_.write_latency_cycles;
    if (timing_.bytes_per_cycle == 0)
        return latency;
    return latency + (bytes + timing_.bytes_per_cycle - 1) / timing_.bytes_per_cycle;
}

bool Memory::read(uint64_t offset, void* dst, uint64_t bytes) const {
    if (offset > size_ || bytes > size_ - offset)
        return false;
    std::memcpy(dst, storage_.get() + offset, bytes);
    return true;
}

bool Memory::write(uint64_t offset, const void* src, uint64_t bytes) {
    if (offset > size_ || bytes > size_ - offset)
        return false;
    std::memcpy(storage_.get() + offset, src, bytes);
    return true;
}

bool Memory::execute(tlm::tlm_generic_payload& tx) {
    const uint64_t offset = tx.get_address();
    const uint64_t length = tx.get_data_length();
    const tlm::tlm_command cmd = tx.get_command();
    if (offset >= size_ || length > size_ - offset) {
        ++stats_.errors;
        tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return false;
    }
    if (cmd == tlm::TLM_IGNORE_COMMAND) {
        tx.set_response_status(tlm::TLM_OK_RESPONSE);
        return true;
    }
    if (cmd != tlm::TLM_READ_COMMAND && cmd != tlm::TLM_WRITE_COMMAND) {
        ++stats_.errors;
        tx.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
        return false;
    }
    // Streaming (FIFO-style) bursts make no sense for a RAM; a width shorter than the length
    // is an initiator bug, so report it rather than wrap silently.
    if (tx.get_streaming_width() != 0 && tx.get_streaming_width() < length) {
        ++stats_.errors;
        tx.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
        return false;
    }
    uint8_t* mem = storage_.get() + offset;
    uint8_t* buf = tx.get_data_ptr();
    const uint8_t* be = tx.get_byte_enable_ptr();
    const unsigned be_len = tx.get_byte_enable_length();
    if (be != nullptr && be_len == 0) {
        ++stats_.errors;
        tx.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
        return false;
    }
    if (cmd == tlm::TLM_READ_COMMAND) {
        if (be == nullptr) {
            std::memcpy(buf, mem, length);
        } else {
            for (uint64_t i = 0; i < length; ++i) {
                if (be[i % be_len] == TLM_BYTE_ENABLED)
                    buf[i] = mem[i];
            }
        }
        ++stats_.reads;
        stats_.bytes_read += length;
    } else {
        if (be == nullptr) {
            std::memcpy(mem, buf, length);
        } else {
            for (uint64_t i = 0; i < length; ++i) {
                if (be[i % be_len] == TLM_BYTE_ENABLED)
                    mem[i] = buf[i];
            }
        }
        ++stats_.writes;
        stats_.bytes_written += length;
    }
    tx.set_dmi_allowed(true);
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
    return true;
}

void Memory::transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay) {
    if (!execute(tx))
        return;
    const uint64_t cycles = access_cycles(tx.is_read(), tx.get_data_length());
    delay += clock_.delay_for(sc_core::sc_time_stamp() + delay, cycles);
}

unsigned int Memory::transport_dbg(tlm::tlm_generic_payload& tx) {
    // Debug accesses must not disturb the statistics the reports are built from.
    const MemoryStats saved = stats_;
    const bool ok = execute(tx);
    stats_ = saved;
    return ok ? tx.get_data_length() : 0;
}

bool Memory::get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi) {
    if (tx.get_address() >= size_)
        return false;
    dmi.set_dmi_ptr(storage_.get());
    dmi.set_start_address(0);
    dmi.set_end_address(size_ - 1);
    dmi.allow_read_write();
    // DMI users charge time themselves; the per-access latency is what they should add.
    dmi.set_read_latency(clock_.duration(timing_.read_latency_cycles));
    dmi.set_write_latency(clock_.duration(timing_.write_latency_cycles));
    ++stats_.dmi_grants;
    return true;
}

}  // namespace dm642
