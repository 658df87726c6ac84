#include "models/core/register.h"

namespace dm642 {

Register::Register(std::string name, uint32_t offset, uint32_t reset_value, Access access,
                   uint32_t write_mask)
    : name_(std::move(name)),
      offset_(offset),
      reset_value_(reset_value),
      access_(access),
      write_mask_(write_mask),
      value_(reset_value) {}

uint32_t Register::bus_read() {
    return read_hook_ ? read_hook_(value_) : value_;
}

void Register::bus_write(uint32_t value) {
    const uint32_t merged = (value_ & ~write_mask_) | (value & write_mask_);
    value_ = write_hook_ ? write_hook_(merged, value_) : merged;
}

}  // namespace dm642
