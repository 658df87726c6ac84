// A 32-bit memory-mapped register: name, offset, reset value, access rights and callbacks.
// Models declare their registers as members and wire behaviour in the constructor, so a
// peripheral's source lists its register map and nothing else (the VCML reg<> idea).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace dm642 {

enum class Access : uint8_t { kReadOnly = 1, kWriteOnly = 2, kReadWrite = 3 };

class Register {
public:
    using ReadHook = std::function<uint32_t(uint32_t stored)>;
    // Receives the value after the write mask was applied; returns the value to store.
    using WriteHook = std::function<uint32_t(uint32_t written, uint32_t old)>;

    Register(std::string name, uint32_t offset, uint32_t reset_value,
             Access access = Access::kReadWrite, uint32_t write_mask = 0xFFFFFFFFu);

    const std::string& name() const { return name_; }
    uint32_t offset() const { return offset_; }
    uint32_t reset_value() const { return reset_value_; }
    Access access() const { return access_; }
    bool readable() const { return static_cast<uint8_t>(access_) & 1; }
    bool writable() const { return static_cast<uint8_t>(access_) & 2; }

    // Bus-side access: runs the hooks. Callers check readable()/writable() first.
    uint32_t bus_read();
    void bus_write(uint32_t value);

    // Model-side access: no hooks, no masks.
    uint32_t value() const { return value_; }
    void set(uint32_t value) { value_ = value; }
    void reset() { value_ = reset_value_; }

    void on_read(ReadHook hook) { read_hook_ = std::move(hook); }
    void on_write(WriteHook hook) { write_hook_ = std::move(hook); }

private:
    std::string name_;
    uint32_t offset_;
    uint32_t reset_value_;
    Access access_;
    uint32_t write_mask_;
    uint32_t value_;
    ReadHook read_hook_;
    WriteHook write_hook_;
};

// Bit-field helpers for register layouts documented as (lsb, width).
constexpr uint32_t field_mask(unsigned lsb, unsigned width) {
    return (width >= 32 ? 0xFFFFFFFFu : ((1u << width) - 1u)) << lsb;
}
constexpr uint32_t get_field(uint32_t reg, unsigned lsb, unsigned width) {
    return (reg & field_mask(lsb, width)) >> lsb;
}
constexpr uint32_t set_field(uint32_t reg, unsigned lsb, unsigned width, uint32_t v) {
    return (reg & ~field_mask(lsb, width)) | ((v << lsb) & field_mask(lsb, width));
}

}  // namespace dm642
