#include "models/core/clock.h"

#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace dm642 {

namespace {
constexpr uint64_t kPsPerSecond = 1'000'000'000'000ULL;
using u128 = unsigned __int128;
}  // namespace

ClockDomain::ClockDomain(std::string name, uint64_t frequency_hz)
    : name_(std::move(name)), frequency_hz_(frequency_hz) {
    if (frequency_hz_ == 0) {
        throw std::invalid_argument("clock " + name_ + ": frequency must be positive");
    }
    const uint64_t g = std::gcd(kPsPerSecond, frequency_hz_);
    num_ = kPsPerSecond / g;
    den_ = frequency_hz_ / g;
    constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
    max_fast_cycles_ = (kMax - (den_ - 1)) / num_;
    max_fast_ps_ = kMax / den_;
}

uint64_t ClockDomain::ps_of_cycle_wide(uint64_t cycles) const {
    const u128 ps = (static_cast<u128>(cycles) * kPsPerSecond + frequency_hz_ - 1) / frequency_hz_;
    return static_cast<uint64_t>(ps);
}

uint64_t ClockDomain::cycle_at_wide(uint64_t ps) const {
    const u128 cycles = static_cast<u128>(ps) * frequency_hz_ / kPsPerSecond;
    return static_cast<uint64_t>(cycles);
}

uint64_t to_ps(const sc_core::sc_time& t) {
    return t.value();
}

void check_time_resolution() {
    if (sc_core::sc_get_time_resolution() != sc_core::sc_time(1, sc_core::SC_PS)) {
        throw std::logic_error("the platform needs a 1 ps SystemC time resolution");
    }
}

uint64_t mhz_to_hz(double mhz) {
    if (!(mhz > 0.0) || !std::isfinite(mhz)) {
        throw std::invalid_argument("clock frequency must be a positive number of MHz");
    }
    return static_cast<uint64_t>(std::llround(mhz * 1e6));
}

}  // namespace dm642
